#!/usr/bin/env bash
# scripts/choose-epoch.sh on a tiny sequence: of three kept epochs, two barely trained and the shipped lite net
# between them, it must choose the one of lowest ATE in its table (on 40 frames the paper's loop does not always
# rank the shipped net first), skip the warm-up's epochs, leave a models folder the tracker loads with a record of
# the choice, tell (--check) whether that choice is of the nets as they are now, track again an epoch whose net or
# dataset changed since (the choice then follows the net), and meet a run another process writes, a run without
# kept epochs or a missing dataset with one line.
set -u
sim=$1
train=$2
infer=$3
source_dir=$4
source "$(dirname "$0")/cli_test_lib.sh"
choose=("$source_dir/scripts/choose-epoch.sh")
export INFER=$infer

# 40 frames at the lite nets' 128 px: on 12 frames at 64 px a barely trained net tracked as well as the shipped one.
sequence_args="--set path.frames=40 --set dataset.image_size=128"
"$sim" dataset --config "$source_dir/configs/sim/tiny.yaml" $sequence_args --out "$work/data" 2>/dev/null || fail "dataset"
# Two epochs of a barely trained depth net of the lite profile (kept weights, no averaging).
"$train" depth --config "$source_dir/configs/lite/depth.yaml" --set device=cpu --set train.epochs=2 \
  --set train.pairs_per_epoch=2 --set train.decay_epochs=0 --set train.ema_decay=0 \
  --set train.keep_epoch_weights=true --real "$work/data" --virtual "$work/data" \
  --pose-net "$source_dir/weights/lite" --out "$work/trained" >/dev/null 2>&1 || fail "depth training"
run=$work/run
mkdir -p "$run/epochs"
# A warm-up of two epochs: epochs from the third on are candidates.
sed 's/^  warmup_epochs: .*/  warmup_epochs: 2/' "$source_dir/weights/lite/depth.yaml" >"$run/depth.yaml"
cp "$work/trained/epochs/g_depth_001.pt" "$run/epochs/g_depth_003.pt"
cp "$source_dir/weights/lite/g_depth.pt" "$run/epochs/g_depth_004.pt"
cp "$work/trained/epochs/g_depth_002.pt" "$run/epochs/g_depth_005.pt"
cp "$source_dir/weights/lite/g_depth.pt" "$run/epochs/g_depth_001.pt"  # in the warm-up: never chosen

chosen=$("${choose[@]}" "$run" "$source_dir/weights/lite" "$work/data" 2>"$work/log") ||
  fail "choose-epoch.sh: $(cat "$work/log")"
# The epoch of the lowest ATE in the table (column 2 of its rows).
lowest=$(awk -F'|' '/^\| [0-9]/ {e = $2 + 0; a = $3 + 0; if (best == "" || a < low) {low = a; best = e}} END {print best}' \
  "$run/epoch_tracking.md")
[ -n "$chosen" ] && [ "$chosen" = "$lowest" ] ||
  fail "chose epoch '$chosen', not $lowest (the lowest ATE): $(cat "$run/epoch_tracking.md")"
[ "$(grep -c '^| [0-9]' "$run/epoch_tracking.md")" -eq 3 ] || fail "table rows: $(cat "$run/epoch_tracking.md")"
grep -q "^| $chosen (chosen) |" "$run/epoch_tracking.md" || fail "table: $(cat "$run/epoch_tracking.md")"
cmp -s "$run/chosen_by_tracking/g_depth.pt" "$run/epochs/g_depth_00$chosen.pt" || fail "chosen_by_tracking holds another net"
grep -q "^epoch: $chosen\$" "$run/chosen_by_tracking/chosen_epoch.yaml" ||
  fail "chosen_epoch.yaml: $(cat "$run/chosen_by_tracking/chosen_epoch.yaml")"
seq=$work/data/case_000/seq_000
"$infer" track --config "$source_dir/configs/lite/track.yaml" --models "$run/chosen_by_tracking" \
  --airway "$work/data/case_000/airway.ply" --camera "$seq/camera.yaml" --frames "$seq/rgb" \
  --init-pose "$seq/poses.txt" --out "$work/track.txt" >/dev/null 2>&1 || fail "tracking with chosen_by_tracking"

# A kept epoch's weights changed since they were tracked (a run trained again): that epoch is tracked again, not read
# from the kept tracks. The chosen epoch and another swap nets, so the choice must follow the chosen net (tracking
# is deterministic offline).
"${choose[@]}" --check "$run" "$source_dir/weights/lite" "$work/data" 2>/dev/null ||
  fail "--check: the choice just made is not of its nets and sequences"
other=3
[ "$chosen" != 3 ] || other=4
cp "$run/epochs/g_depth_00$chosen.pt" "$work/swap.pt"
cp "$run/epochs/g_depth_00$other.pt" "$run/epochs/g_depth_00$chosen.pt"
cp "$work/swap.pt" "$run/epochs/g_depth_00$other.pt"
! "${choose[@]}" --check "$run" "$source_dir/weights/lite" "$work/data" 2>/dev/null ||
  fail "--check: a choice made before the nets changed counts as of them"
first_choice=$chosen
chosen=$("${choose[@]}" "$run" "$source_dir/weights/lite" "$work/data" 2>"$work/log") ||
  fail "choose-epoch.sh again: $(cat "$work/log")"
[ "$chosen" = "$other" ] ||
  fail "after the nets changed, chose epoch '$chosen', not $other (where epoch $first_choice's net went): $(cat "$run/epoch_tracking.md")"
grep -q 'made again' "$work/log" || fail "no word of the changed nets: $(cat "$work/log")"
# The dataset simulated again into the same folder (another seed: other paths): tracked again, not read back.
rm -rf "$work/data"
"$sim" dataset --config "$source_dir/configs/sim/tiny.yaml" $sequence_args --set dataset.seed=5 --out "$work/data" 2>/dev/null ||
  fail "second dataset"
"${choose[@]}" "$run" "$source_dir/weights/lite" "$work/data" >/dev/null 2>"$work/log" ||
  fail "choose-epoch.sh on the new dataset: $(cat "$work/log")"
[ "$(grep -c 'made again' "$work/log")" -eq 3 ] || fail "not every epoch tracked again: $(cat "$work/log")"
# A three-epoch warm-up (the lite profile's): epoch 3 is no candidate.
sed -i 's/^  warmup_epochs: .*/  warmup_epochs: 3/' "$run/depth.yaml"
chosen=$("${choose[@]}" "$run" "$source_dir/weights/lite" "$work/data" 2>"$work/log") ||
  fail "choose-epoch.sh after a longer warm-up: $(cat "$work/log")"
[ "$chosen" != 3 ] && [ "$(grep -c '^| [0-9]' "$run/epoch_tracking.md")" -eq 2 ] ||
  fail "a warm-up epoch was a candidate (chose '$chosen'): $(cat "$run/epoch_tracking.md")"

# Not while another process writes the run (its training, or a second chooser: ddvnb-train's lock, held here).
expect_error "$run" "writing here" -- flock "$run/.ddvnb.lock" "${choose[@]}" "$run" "$source_dir/weights/lite" \
  "$work/data"

mkdir -p "$work/no_epochs"
cp "$source_dir/weights/lite/depth.yaml" "$work/no_epochs/"
expect_error "no_epochs/epochs" "keep_epoch_weights" "kept epochs were deleted" -- "${choose[@]}" "$work/no_epochs" \
  "$source_dir/weights/lite" "$work/data"
grep -v warmup_epochs "$source_dir/weights/lite/depth.yaml" >"$work/no_epochs/depth.yaml"
expect_error "no_epochs/depth.yaml" "losses.warmup_epochs" -- "${choose[@]}" "$work/no_epochs" \
  "$source_dir/weights/lite" "$work/data"
expect_error "nowhere" "no such dataset" -- "${choose[@]}" "$run" "$source_dir/weights/lite" "$work/nowhere"
expect_error "FIRST_EPOCH" "'four'" -- env FIRST_EPOCH=four "${choose[@]}" "$run" "$source_dir/weights/lite" "$work/data"
finish
