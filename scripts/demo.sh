#!/usr/bin/env bash
# The main job on built-in defaults: install and build, simulate an unseen airway and a whole bronchoscopy in it
# (into both lungs to generation 5 and back out), track the sequence with the shipped lite weights (weights/lite/,
# the dual loop with flow ego-motion, configs/lite/track-flow.yaml; PAPER=1 for the paper's dual loop,
# configs/lite/track.yaml), print ATE / SR-5 / SR-10 / Hz, overall and by airway generation, and leave the
# trajectory plot and the depth mosaic in OUT (default out/demo). The tracker finds the first pose itself, in the
# trachea where the video begins, as it must for a patient (TRUE_START=1: from the simulator's first pose instead).
# Without weights/lite (a checkout that removed them) the tracker runs on the simulator's true depth with
# registration only (--mode r --depth-source gt).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/demo}
build=build

bash scripts/install-deps.sh
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"
sim="$build/sim/ddvnb-sim"
infer="$build/infer/ddvnb-infer"

rm -rf "$out"
mkdir -p "$out"
echo "== simulating an unseen airway (seed 9001) and a whole bronchoscopy in it"
"$sim" airway --seed 9001 --out "$out/airway"
"$sim" path --airway "$out/airway" --out "$out/poses.txt" --seed 7 --fps 30
"$sim" render --mesh "$out/airway/airway.ply" --poses "$out/poses.txt" --camera configs/camera.yaml \
  --out "$out/sequence" --rgb --style patient --seed 9001

echo "== tracking"
tracker_config=configs/lite/track-flow.yaml
[ "${PAPER:-0}" = 1 ] && tracker_config=configs/lite/track.yaml
start=()
[ "${TRUE_START:-0}" = 1 ] && start=(--init-pose "$out/sequence/poses.txt")
if [ -f weights/lite/g_depth.pt ] && [ -f weights/lite/pose_net.pt ]; then
  "$infer" track --config "$tracker_config" --models weights/lite --airway "$out/airway/airway.ply" \
    --camera "$out/sequence/camera.yaml" --frames "$out/sequence/rgb" "${start[@]}" --out "$out/trajectory.txt"
else
  "$infer" track --config configs/lite/track.yaml --airway "$out/airway/airway.ply" \
    --camera "$out/sequence/camera.yaml" --frames "$out/sequence/rgb" --mode r --depth-source gt \
    --gt-depth "$out/sequence/depth" "${start[@]}" --out "$out/trajectory.txt"
fi

echo "== accuracy against the simulator's ground truth"
"$infer" eval --gt "$out/sequence/poses.txt" --est "$out/trajectory.txt" --centerline "$out/airway/centerline.yaml" \
  --out "$out/metrics.json"
echo "trajectory plot: $out/trajectory_plot.png; frame | estimated depth | rendered depth: $out/trajectory_mosaic.png"
