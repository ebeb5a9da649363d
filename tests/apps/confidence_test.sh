#!/usr/bin/env bash
# scripts/confidence.sh on a hand-made track: five frames whose errors (0, 3, 4, 12, 0.5 mm along x) and
# confidences (0, 0.1, 0.3, 0.3, 0.9) put known frames in each bin; bad input is one line naming the file.
set -u
source "$(dirname "$0")/cli_test_lib.sh"
script="$(dirname "$0")/../../scripts/confidence.sh"
{ echo "# timestamp tx ty tz qx qy qz qw"; for t in 0 1 2 3 4; do echo "$t 0 0 0 0 0 0 1"; done; } >"$work/poses.txt"
{ echo "# estimate"; i=0; for x in 0 3 4 12 0.5; do echo "$i $x 0 0 0 0 0 1"; i=$((i + 1)); done; } >"$work/track.txt"
{ echo "timestamp,lost,confidence,latency_ms"
  i=0; for c in 0 0.1 0.3 0.3 0.9; do echo "$i,0,$c,1"; i=$((i + 1)); done; } >"$work/track_frames.csv"
bash "$script" "$work/track.txt" "$work/poses.txt" >"$work/table" 2>"$work/err" || fail "confidence.sh: $(cat "$work/err")"
expected='| confidence | frames | within 5 mm | median error |
|---|---|---|---|
| 0 | 20 % | 100.0 % | 0.00 mm |
| (0,0.25) | 20 % | 100.0 % | 3.00 mm |
| [0.25,0.5) | 40 % | 50.0 % | 4.00 mm |
| [0.75,1] | 20 % | 100.0 % | 0.50 mm |'
[ "$(cat "$work/table")" = "$expected" ] || fail "table: $(cat "$work/table")"
# The same track twice: the shares stay, the counts double.
bash "$script" "$work/track.txt" "$work/poses.txt" "$work/track.txt" "$work/poses.txt" >"$work/twice" 2>/dev/null
[ "$(cat "$work/twice")" = "$expected" ] || fail "twice: $(cat "$work/twice")"
expect_error "nowhere.txt" -- bash "$script" "$work/nowhere.txt" "$work/poses.txt"
sed 's/confidence/other/' "$work/track_frames.csv" >"$work/old_frames.csv"
cp "$work/track.txt" "$work/old.txt"
expect_error "old_frames.csv" "confidence" -- bash "$script" "$work/old.txt" "$work/poses.txt"
sed 's/^4 /9 /' "$work/poses.txt" >"$work/other.txt"
expect_error "track.txt" "timestamp 4" -- bash "$script" "$work/track.txt" "$work/other.txt"
finish
