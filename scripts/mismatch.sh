#!/usr/bin/env bash
# The tracker against CT-to-body mismatch: one airway and one whole bronchoscopy in it, its frames rendered from the
# body (sim/body_motion.h) with a static deformation of RMS 0, 1, 2, 4, 8 mm (no breathing) and with breathing of
# 5 and 10 mm in the lower lobes (no static deformation), each tracked against the undeformed model from the true
# first pose by F+R (configs/lite/track-flow.yaml) with the shipped lite nets and with the simulator's true depth
# (registration then sees only the mismatch), and the two together with real frames' artefacts as
# configs/sim/mismatch.yaml has them (2 mm, 5 mm, typical artefacts: the "mismatch" protocol). Through the default
# camera (configs/camera.yaml). Scored in the model's frame (poses.txt: where on the CT the scope is). Writes
# OUT/mismatch.csv, OUT/mismatch.md (the table) and OUT/mismatch.png (ATE and SR-5 against each mismatch alone). A
# rerun into the same OUT keeps what is there (renders and tracks) and runs the rest.
#
#   scripts/mismatch.sh [OUT]   (default out/mismatch; AIRWAY_SEED=9001 PATH_SEED=7 as the demo; BUILD=build;
#                                ONLY="static-0 both-2-5": those settings alone)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/mismatch}
build=${BUILD:-build}
airway_seed=${AIRWAY_SEED:-9001}
path_seed=${PATH_SEED:-7}
sim="$build/sim/ddvnb-sim"
infer="$build/infer/ddvnb-infer"
for tool in "$sim" "$infer"; do [ -x "$tool" ] || { echo "mismatch.sh: $tool is not built" >&2; exit 2; }; done
[ -f weights/lite/g_depth.pt ] || { echo "mismatch.sh: weights/lite/g_depth.pt is missing" >&2; exit 2; }

mkdir -p "$out"
if [ ! -f "$out/poses.txt" ]; then
  "$sim" airway --seed "$airway_seed" --out "$out/airway"
  "$sim" path --airway "$out/airway" --out "$out/poses.txt.tmp" --seed "$path_seed" --fps 30
  mv "$out/poses.txt.tmp" "$out/poses.txt"
fi

# name series static_rms_mm breathing_mm [render flags]
settings=("static-0 static 0 0" "static-1 static 1 0" "static-2 static 2 0" "static-4 static 4 0" "static-8 static 8 0"
          "breathing-5 breathing 0 5" "breathing-10 breathing 0 10" "both-2-5 both 2 5 --artefacts")
csv="$out/mismatch.csv.tmp"
echo "series,mismatch_mm,depth,ate_mm,sr5_percent,sr10_percent,rotation_deg" >"$csv"
for setting in "${settings[@]}"; do
  read -r name series rms breathing render_flags <<<"$setting"
  [ -z "${ONLY:-}" ] || [[ " $ONLY " == *" $name "* ]] || continue
  seq="$out/$name/sequence"
  [ -f "$seq/poses.txt" ] ||
    "$sim" render --mesh "$out/airway/airway.ply" --poses "$out/poses.txt" --camera configs/camera.yaml \
      --out "$seq" --rgb --style patient --seed "$airway_seed" --static-rms "$rms" --breathing "$breathing" $render_flags
  for depth in nets gt; do
    depth_flags=(--models weights/lite)
    [ $depth = gt ] && depth_flags+=(--depth-source gt --gt-depth "$seq/depth")
    if [ ! -f "$out/$name/metrics_$depth.json" ]; then
      "$infer" track --config configs/lite/track-flow.yaml "${depth_flags[@]}" --airway "$out/airway/airway.ply" \
        --camera "$seq/camera.yaml" --frames "$seq/rgb" --init-pose "$seq/poses.txt" \
        --out "$out/$name/track_$depth.txt" 2>"$out/$name/track_$depth.log"
      "$infer" eval --gt "$seq/poses.txt" --est "$out/$name/track_$depth.txt" --out "$out/$name/metrics_$depth.json" \
        >/dev/null
    fi
    mm=$rms
    [ "$series" = breathing ] && mm=$breathing
    jq -r --arg s "$series-$depth" --arg mm "$mm" --arg d "$depth" \
      '[$s, $mm, $d, .ate_mean_mm, .sr5_percent, .sr10_percent, .rotation_mean_deg] | @csv' \
      "$out/$name/metrics_$depth.json" | tr -d '"' >>"$csv"
    echo "$name, depth $depth: $(tail -1 "$csv")"
  done
done
# The undeformed run is the first point of the breathing series too.
grep '^static-' "$csv" | awk -F, '$2 == 0' | sed 's/^static-/breathing-/' >"$csv.rigid"
{ head -1 "$csv"; grep '^static-' "$csv"; cat "$csv.rigid"; grep '^breathing-' "$csv"; grep '^both-' "$csv"; } \
  >"$out/mismatch.csv"
grep -v '^both-' "$out/mismatch.csv" >"$csv.alone"  # the plot: each mismatch alone

{
  echo "| mismatch | depth | ATE (mm) | SR-5 (%) | SR-10 (%) | rotation (deg) |"
  echo "|---|---|---|---|---|---|"
  tail -n +2 "$out/mismatch.csv" |
    awk -F, '{sub(/-.*/, "", $1); m = $1 " " $2 " mm";
              if ($1 == "static") m = "static RMS " $2 " mm"; if ($1 == "both") m = "static RMS 2 mm + breathing 5 mm + artefacts";
              printf "| %s | %s | %.2f | %.1f | %.1f | %.1f |\n", m, $3, $4, $5, $6, $7}'
} >"$out/mismatch.md"
"$infer" plot --csv "$csv.alone" --x mismatch_mm --y ate_mm --y sr5_percent --group series \
  --x-label "mismatch (mm): static RMS, or breathing in the lower lobes" --out "$out/mismatch.png"
rm -f "$csv" "$csv.rigid" "$csv.alone"
cat "$out/mismatch.md"
