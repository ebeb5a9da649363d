#!/usr/bin/env bash
# Trains the shipped lite weights from simulated data and copies them, with their configs and logs, to
# weights/lite/ (what scripts/demo.sh and the tracker load). Every step resumes: run it again after an interruption.
#   scripts/train-lite.sh [WORK_DIR]        (default out/train-lite; ~35 min on 2 CPU cores)
# Steps: 6 patient-style airways x 2 sequences x 400 frames at 128x128 (RGB + depth; the last airway is the pose
# net's held-out validation), an unseen airway for the depth net's validation, the ego-motion net, the depth net.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-out/train-lite}
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"
sim="$build/sim/ddvnb-sim"
train="$build/train/ddvnb-train"
source scripts/datasets.sh
mkdir -p "$work"

if [ ! -f "$work/train/dataset.yaml" ]; then
  echo "== simulating the training airways"
  rm -rf "$work/train"
  "$sim" dataset --config configs/sim/patient.yaml --set dataset.cases=6 --set dataset.image_size=128 \
    --out "$work/train"
fi
if [ ! -f "$work/validation/dataset.yaml" ]; then
  echo "== simulating an unseen validation airway"
  rm -rf "$work/validation"
  "$sim" dataset --config configs/sim/patient.yaml --set dataset.cases=1 --set dataset.sequences_per_case=1 \
    --set path.frames=200 --set dataset.seed=4242 --set dataset.image_size=128 --out "$work/validation"
fi

# Nets trained on an older simulator's data are not extended with a newer one's.
for data in "$work/train" "$work/validation"; do
  stale=$(dataset_staleness "$("$sim" --version)" "$data")
  [ -z "$stale" ] || { echo "train-lite.sh: $stale: move $work away (its nets were trained on it) or pass another WORK_DIR" >&2; exit 2; }
done

# A finished run is extended (or left alone) with --resume; a fresh one starts when there is no checkpoint.
resume_flag() { [ -f "$1/checkpoint.pt" ] && echo --resume || true; }

echo "== training the ego-motion net (configs/lite/pose.yaml)"
"$train" pose --config configs/lite/pose.yaml --data "$work/train" --out "$work/pose" $(resume_flag "$work/pose")
echo "== training the depth net (configs/lite/depth.yaml)"
"$train" depth --config configs/lite/depth.yaml --real "$work/train" --virtual "$work/train" --pose-net "$work/pose" \
  --validation "$work/validation" --out "$work/depth" $(resume_flag "$work/depth")

echo "== copying to weights/lite"
mkdir -p weights/lite
cp "$work/pose/pose_net.pt" "$work/pose/pose.yaml" weights/lite/
cp "$work/pose/train_log.csv" weights/lite/pose_train_log.csv
# The epoch that scored best on the unseen validation airway (GAN training wanders between epochs).
cp "$work/depth/g_depth_best.pt" weights/lite/g_depth.pt
cp "$work/depth/depth.yaml" weights/lite/
cp "$work/depth/train_log.csv" weights/lite/depth_train_log.csv
cp "$work/pose/train_log.png" weights/lite/pose_train_log.png
cp "$work/depth/train_log.png" weights/lite/depth_train_log.png
last=$(ls "$work/depth/mosaics" | tail -1)
cp "$work/depth/mosaics/$last" weights/lite/depth_mosaic.png
# What each net was trained on, the simulator's version included (reproduce.sh uses these weights only with data of
# the same version; ShippedWeights.TrainedOnThisSimulatorVersion checks it).
cp "$work/pose/training_data.yaml" weights/lite/pose_training_data.yaml
cp "$work/depth/training_data.yaml" weights/lite/depth_training_data.yaml
rm -f weights/lite/generator_version  # what the records above replaced
ls -l weights/lite
