#!/usr/bin/env bash
# Chooses a depth net's epoch by how well the dual-loop tracker does with it instead of by its depth RMSE
# (docs/tuning.md, "The depth net's epoch: chosen by tracking"). Every RUN_DIR/epochs/g_depth_NNN.pt of a
# `ddvnb-train depth --set train.keep_epoch_weights=true` run, with the ego-motion net of POSE_DIR, tracks every
# simulated sequence under the DATASET roots; the epoch of lowest mean ATE goes, with its configs and a record of
# the choice (chosen_epoch.yaml), to RUN_DIR/chosen_by_tracking/ (a models folder for `ddvnb-infer track
# --models`), the table of all epochs to RUN_DIR/epoch_tracking.md and beside the record. Choose on airways that
# are neither training nor test airways. Resumes: tracked sequences are kept in RUN_DIR/epoch_tracking/, and tracked
# again when the nets, the configs or the sequences they were tracked with have changed.
#   scripts/choose-epoch.sh [--check] RUN_DIR POSE_DIR DATASET...
#   --check: choose nothing; exit 0 when RUN_DIR/chosen_by_tracking/ was chosen from these nets, configs and
#   sequences as they are now (or before such records were kept), 1 when not (what a report of it asks).
# Environment: FIRST_EPOCH (default: the first after the run's warm-up, losses.warmup_epochs + 1 of RUN_DIR/depth.yaml;
# the warm-up trains every variant without its consistency losses, so its epochs are no variant's), TRACK_CONFIG
# (default configs/lite/track-flow.yaml, the tracker the nets ship for; configs/lite/track.yaml the paper's loop,
# which loses whole procedures with every epoch and so ranks them by noise), INFER (default
# BUILD_DIR/infer/ddvnb-infer, BUILD_DIR default build).
# Cost: ~8 s per 300-frame sequence and epoch on 2 CPU cores, ~1 min per whole procedure.
set -euo pipefail
cd "$(dirname "$0")/.."
check=0; [ "${1:-}" != --check ] || { check=1; shift; }
[ $# -ge 3 ] || { echo "usage: scripts/choose-epoch.sh [--check] RUN_DIR POSE_DIR DATASET..." >&2; exit 2; }
run=$1 pose=$2; shift 2
track_config=${TRACK_CONFIG:-configs/lite/track-flow.yaml}
infer=${INFER:-${BUILD_DIR:-build}/infer/ddvnb-infer}
fail() { echo "choose-epoch.sh: $*" >&2; exit 2; }
[ -x "$infer" ] || fail "$infer: not built (cmake --build build)"
[ -f "$run/depth.yaml" ] || fail "$run/depth.yaml: missing (not a ddvnb-train depth output folder)"
warmup=$(sed -n 's/^  warmup_epochs: *\([0-9][0-9]*\) *$/\1/p' "$run/depth.yaml")
[ -n "$warmup" ] || [ -n "${FIRST_EPOCH:-}" ] || fail "$run/depth.yaml: losses.warmup_epochs missing or not a number"
first=${FIRST_EPOCH:-$((warmup + 1))}
[[ $first =~ ^[0-9]+$ ]] || fail "FIRST_EPOCH must be a whole number (got '$first')"
# One writer per run folder, ddvnb-train's lock: not while the run is still training, not two choosers at once.
if [ $check = 0 ]; then
  exec 9<>"$run/.ddvnb.lock"
  flock -n 9 || fail "$run: another ddvnb-train or choose-epoch.sh is writing here ($(cat "$run/.ddvnb.lock"));" \
    "wait for it to end"
  echo "pid $$" > "$run/.ddvnb.lock"
fi
for f in pose.yaml pose_net.pt; do [ -f "$pose/$f" ] || fail "$pose/$f: missing (not an ego-motion net folder)"; done
mapfile -t epochs < <(ls "$run"/epochs/g_depth_[0-9][0-9][0-9].pt 2>/dev/null |
                      awk -v first="$first" '{n = $0; sub(/.*g_depth_/, "", n); sub(/\.pt$/, "", n)} n + 0 >= first')
[ ${#epochs[@]} -gt 0 ] ||
  fail "$run/epochs: no g_depth_NNN.pt from epoch $first on (trained without --set train.keep_epoch_weights=true," \
    "or its kept epochs were deleted: move $run away and train it again with that setting)"
sequences=() ids=()  # ids: ROOTNAME_case_NNN_seq_NNN
for root in "$@"; do
  [ -d "$root" ] || fail "$root: no such dataset folder"
  mapfile -t found < <(find "$root/" -name poses.txt -printf '%P\n' | sed 's|/\?poses.txt$||' | sort)
  [ ${#found[@]} -gt 0 ] || fail "$root: no sequences (folders with poses.txt)"
  for rel in "${found[@]}"; do
    sequences+=("$root/$rel")
    ids+=("$(basename "$root")${rel:+_${rel//\//_}}")
  done
done

source scripts/tracking.sh
# The validation RMSE of an epoch from the run's log (blank without a validation set).
rmse_of() {
  awk -F, -v e="$1" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "val_rmse_mm") c = i; next}
                     c && $1 == e {print $c}' "$run/train_log.csv" 2>/dev/null || true
}

# What the tracks are of besides the nets: each sequence's true poses and camera, so that a dataset simulated again
# into the same folder is tracked again.
mapfile -t sequence_files < <(sequence_inputs "${sequences[@]}")
chosen="$run/chosen_by_tracking"
# What the choice is of: every candidate net, the configs, the sequences.
choice_inputs=("${epochs[@]}" "$run/depth.yaml" "$pose/pose.yaml" "$pose/pose_net.pt" "$track_config"
               "${sequence_files[@]}")
if [ $check = 1 ]; then [ -d "$chosen" ] && made_from "$chosen" "${choice_inputs[@]}"; exit; fi

rows=()
for file in "${epochs[@]}"; do
  epoch=$(basename "$file" .pt | sed 's/g_depth_//')
  models="$run/epoch_tracking/$epoch/models"
  # Tracks kept from an earlier call count only while the nets, the configs and the sequences are the same.
  fresh_results "$run/epoch_tracking/$epoch" "$file" "$run/depth.yaml" "$pose/pose.yaml" "$pose/pose_net.pt" \
    "$track_config" "${sequence_files[@]}" || fail "epoch $epoch: see above"
  mkdir -p "$models"
  cp "$run/depth.yaml" "$pose/pose.yaml" "$pose/pose_net.pt" "$models/"
  cp "$file" "$models/g_depth.pt"
  reports=()
  for i in "${!sequences[@]}"; do
    seq=${sequences[$i]}
    out="$run/epoch_tracking/$epoch/${ids[$i]}"
    [ -f "$out.json" ] || track_sequence "$infer" "$track_config" "$seq" "$out" --models "$models" ||
      fail "epoch $epoch: see above"
    reports+=("$out.json")
  done
  ate=$(mean_of "${reports[@]}" ate_mean_mm)
  [ "$ate" != n/a ] || fail "epoch $epoch: no ATE in its reports ($run/epoch_tracking/$epoch/*.json)"
  sr5=$(mean_of "${reports[@]}" sr5_percent) sr10=$(mean_of "${reports[@]}" sr10_percent)
  rows+=("$((10#$epoch)) $ate $sr5 $sr10 $(rmse_of "$((10#$epoch))")")
  echo "epoch $((10#$epoch)): mean ATE $ate mm over ${#reports[@]} sequences" >&2
done

# The lowest mean ATE; the earliest epoch on a tie.
best_row=$(printf '%s\n' "${rows[@]}" | sort -s -g -k2,2 | head -1)
read -r best best_ate best_sr5 best_sr10 best_rmse <<< "$best_row"
{
  echo "# Epochs of $run by tracking"
  echo
  echo "Ego-motion net $pose, $track_config, ${#sequences[@]} sequences under: $*. Chosen: epoch $best" \
       "(lowest mean ATE), in $chosen/."
  echo
  echo "| epoch | ATE (mm) | SR-5 (%) | SR-10 (%) | validation RMSE (mm) |"
  echo "|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}" | awk -v best="$best" \
    '{e = ($1 == best) ? $1 " (chosen)" : $1; printf "| %s | %s | %s | %s | %s |\n", e, $2, $3, $4, $5}'
} > "$run/epoch_tracking.md.tmp"
rm -rf "$chosen.tmp"
cp -r "$run/epoch_tracking/$(printf '%03d' "$best")/models" "$chosen.tmp"
# What the models folder is, for whoever ships it (weights/lite's regression guard reads the epoch).
cat > "$chosen.tmp/chosen_epoch.yaml" <<YAML
epoch: $best
chosen_by: lowest mean ATE of the dual-loop tracker over ${#sequences[@]} sequences
datasets: [$(printf '%s\n' "$@" | paste -sd, | sed 's/,/, /g')]
mean_ate_mm: $best_ate
mean_sr5_percent: $best_sr5
mean_sr10_percent: $best_sr10
validation_rmse_mm: ${best_rmse:-null}
YAML
cp "$run/epoch_tracking.md.tmp" "$chosen.tmp/epoch_tracking.md"
inputs_sum "${choice_inputs[@]}" > "$chosen.tmp/inputs.sha1"
rm -rf "$chosen"
mv "$chosen.tmp" "$chosen"
mv "$run/epoch_tracking.md.tmp" "$run/epoch_tracking.md"
echo "$best"
