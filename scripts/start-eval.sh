#!/usr/bin/env bash
# The tracker's automatic start (no first pose) on a dataset's airways, against the patient-CT issue's goal: from
# anywhere in the upper trachea, >= 95 % of starts within 3 mm and 10 deg, in <= 2 s each. Per case, ANYWHERE starts
# drawn from 5 mm to half the trachea below its entry and AT15 starts 15 mm below it (where the simulator's
# procedures begin, the tracker's default --start-depth-mm), rendered in the dataset's style (no artefacts: the
# starts are not a sequence, and motion blur would read the jumps between them as speed), each started from on its
# own (`ddvnb-infer start-eval`) with the depth net and with the true depth, told 15 mm and searching the whole
# trachea (-1). Prints a Markdown table of the means over the cases.
#   scripts/start-eval.sh DATASET OUT [MODELS [CONFIG]]
#   (defaults: weights/lite, configs/lite/track-flow.yaml; ANYWHERE=40 AT15=20 starts per case; BUILD=build;
#   SET="KEY=VALUE ..." sets config keys, as --set)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: scripts/start-eval.sh DATASET OUT [MODELS [CONFIG]]" >&2; exit 2; }
dataset=$1 out=$2 models=${3:-weights/lite} config=${4:-configs/lite/track-flow.yaml}
build=${BUILD:-build}
sim=$build/sim/ddvnb-sim infer=$build/infer/ddvnb-infer
overrides=()
for setting in ${SET:-}; do overrides+=(--set "$setting"); done
style=$(sed -n 's/^  style: //p' "$dataset/config.yaml")
[ -n "$style" ] || { echo "scripts/start-eval.sh: $dataset/config.yaml: no dataset.style" >&2; exit 2; }
mkdir -p "$out"
cases=("$dataset"/case_*)
[ -d "${cases[0]}" ] || { echo "scripts/start-eval.sh: $dataset: no case_* folders" >&2; exit 2; }
for case_dir in "${cases[@]}"; do
  name=$(basename "$case_dir") index=$((10#${case_dir##*_}))
  camera=$case_dir/seq_000/camera.yaml
  for set in anywhere at15; do
    if [ $set = anywhere ]; then range=(--starts "${ANYWHERE:-40}"); else range=(--starts "${AT15:-20}" --start-range-mm 15,15); fi
    "$sim" path --airway "$case_dir" "${range[@]}" --seed $((100 + index)) --out "$out/$name-$set.txt" 2>/dev/null
    "$sim" render --mesh "$case_dir/airway.ply" --poses "$out/$name-$set.txt" --camera "$camera" \
      --out "$out/$name-$set" --rgb --style "$style" --seed "$index" 2>/dev/null
    for depth in net true; do
      if [ $depth = net ]; then source_args=(--models "$models"); else source_args=(--gt-depth "$out/$name-$set/depth"); fi
      for told in 15 -1; do
        "$infer" start-eval --config "$config" ${overrides[@]+"${overrides[@]}"} "${source_args[@]}" --airway "$case_dir/airway.ply" --camera "$camera" \
          --frames "$out/$name-$set/rgb" --gt "$out/$name-$set.txt" --start-depth-mm "$told" \
          --out "$out/$name-$set-$depth-$told.json" >/dev/null 2>&1
      done
    done
  done
done
told_name() { [ "$1" = 15 ] && echo "15 mm" || echo "anywhere (-1)"; }
echo "| starts | depth | --start-depth-mm | found (%) | position (mm) | along the trachea (mm, > 0 deeper) | roll (deg) | time, median / most (s) |"
echo "|---|---|---|---|---|---|---|---|"
for set in anywhere at15; do
  for depth in net true; do
    for told in 15 -1; do
      jq -s -r --arg set "$set" --arg depth "$depth" --arg told "$(told_name "$told")" '
        def mean(f): (map(f) | add / length * 100 | round / 100);
        "| \(if $set == "anywhere" then "5 mm - half the trachea" else "15 mm" end) | \($depth) | \($told) | " +
        "\(mean(.found_percent)) | \(mean(.median_position_error_mm)) | \(mean(.median_along_error_mm)) | " +
        "\(mean(.median_roll_error_deg)) | \(mean(.median_seconds)) / \(map(.max_seconds) | max * 100 | round / 100) |"
      ' "$out"/case_*-"$set"-"$depth"-"$told".json
    done
  done
done
