#!/usr/bin/env bash
# ddvnb-train refuses an output folder another process is writing into (its lock held here with flock(1), as a
# second training or scripts/choose-epoch.sh holds it), with one line naming the folder, before loading anything.
set -u
train=$1
source_dir=$2
source "$(dirname "$0")/cli_test_lib.sh"

mkdir -p "$work/run"
held=(flock "$work/run/.ddvnb.lock")
expect_error "$work/run" "another ddvnb-train depth is writing here" -- "${held[@]}" "$train" depth \
  --config "$source_dir/configs/lite/depth.yaml" --real "$work/none" --virtual "$work/none" --out "$work/run"
expect_error "$work/run" "another ddvnb-train pose is writing here" -- "${held[@]}" "$train" pose \
  --config "$source_dir/configs/lite/pose.yaml" --data "$work/none" --out "$work/run"
# Free again once the holder is gone: the same command now fails on its data, not on the folder.
"$train" pose --config "$source_dir/configs/lite/pose.yaml" --data "$work/none" --out "$work/run" 2>"$work/err"
grep -q "writing here" "$work/err" && fail "still refused after the holder ended: $(cat "$work/err")"
grep -qF "$work/none" "$work/err" || fail "not an error about the data: $(cat "$work/err")"
finish
