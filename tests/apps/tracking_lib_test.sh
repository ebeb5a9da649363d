#!/usr/bin/env bash
# scripts/tracking.sh's helpers by hand: json, average and mean_of on hand-made reports (a null figure, a mean over
# nothing, is left out of a mean, and a mean of no figures is n/a, never 0), and moved_start's starts.
set -u
source "$(dirname "$0")/cli_test_lib.sh"
source "$(dirname "$0")/../../scripts/tracking.sh"
expect_equal() { [ "$2" = "$3" ] || fail "$1: '$2', want '$3'"; }
printf '{\n  "ate_mean_mm": 2.5,\n  "rpe_translation_mean_mm": null,\n  "scale_drift": -0.05\n}\n' >"$work/a.json"
printf '{\n  "ate_mean_mm": 3.5,\n  "rpe_translation_mean_mm": 0.25,\n  "scale_drift": 1e-3\n}\n' >"$work/b.json"
expect_equal "a number" "$(json "$work/a.json" ate_mean_mm)" 2.5
expect_equal "the last key (no comma)" "$(json "$work/a.json" scale_drift)" -0.05
expect_equal "null" "$(json "$work/a.json" rpe_translation_mean_mm)" ""
expect_equal "a key no report has" "$(json "$work/a.json" sr5_percent)" ""
expect_equal "mean of two" "$(mean_of "$work/a.json" "$work/b.json" ate_mean_mm)" 3.00
expect_equal "null left out" "$(mean_of "$work/a.json" "$work/b.json" rpe_translation_mean_mm)" 0.25
expect_equal "exponent" "$(mean_of "$work/b.json" scale_drift)" 0.00
expect_equal "only null" "$(mean_of "$work/a.json" rpe_translation_mean_mm)" n/a
expect_equal "no such key" "$(mean_of "$work/a.json" "$work/b.json" sr5_percent)" n/a
expect_equal "average, decimals" "$(printf '59.5\n60.25\n' | average 1)" 59.9
expect_equal "average of nothing" "$(average 1 </dev/null)" n/a
# moved_start: the first position 0.01 mm along a cube's diagonal (K-1's binary digits give the signs of x, y, z),
# the orientation and every other line as they were.
printf '# header\n0.5 10 20 30 0 0 0 1\n1.5 11 21 31 0 0 0.6 0.8\n' >"$work/poses.txt"
step=$(awk 'BEGIN {printf "%.12f", 0.01 / sqrt(3)}')
first_position() { moved_start "$work/poses.txt" "$1" | sed -n 2p | awk '{printf "%.12f %.12f %.12f", $2 - 10, $3 - 20, $4 - 30}'; }
expect_equal "start 1" "$(first_position 1)" "-$step -$step -$step"
expect_equal "start 2" "$(first_position 2)" "$step -$step -$step"
expect_equal "start 7" "$(first_position 7)" "-$step $step $step"
expect_equal "start 8" "$(first_position 8)" "$step $step $step"
moved_start "$work/poses.txt" 5 >"$work/moved.txt"
expect_equal "orientation and time" "$(sed -n 2p "$work/moved.txt" | cut -d' ' -f1,5-)" "0.5 0 0 0 1"
expect_equal "the rest" "$(sed -n '1p;3p' "$work/moved.txt")" "$(sed -n '1p;3p' "$work/poses.txt")"
starts=$(for k in 1 2 3 4 5 6 7 8; do first_position $k; echo; done | sort -u | wc -l)
expect_equal "eight starts, each its own" "$starts" 8
finish
