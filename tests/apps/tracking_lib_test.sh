#!/usr/bin/env bash
# scripts/tracking.sh's helpers by hand: json, average and mean_of on hand-made reports (a null figure, a mean over
# nothing, is left out of a mean, and a mean of no figures is n/a, never 0), the by-generation and loss readers,
# and moved_start's starts.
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
# By airway generation: a group's figure, the frame-weighted mean past the trachea (by hand: (100 x 4 + 300 x 8) /
# 400 = 7), a group no report has, and the mean of a function over reports.
cat >"$work/g.json" <<'JSON'
{
  "ate_mean_mm": 2,
  "by_generation": {
  "trachea (0)": {"frames": 500, "ate_mean_mm": 1, "rotation_mean_deg": 50},
  "1-2": {"frames": 100, "ate_mean_mm": 2, "rotation_mean_deg": 4},
  "3-4": {"frames": 300, "ate_mean_mm": 3, "rotation_mean_deg": 8},
  "5+": {"frames": 0, "ate_mean_mm": null, "rotation_mean_deg": null}
}
}
JSON
expect_equal "a group" "$(generation_of "$work/g.json" "3-4" ate_mean_mm)" 3
expect_equal "json reads the top level only" "$(json "$work/g.json" rotation_mean_deg)" ""
expect_equal "a null group" "$(generation_of "$work/g.json" "5+" ate_mean_mm)" ""
expect_equal "no groups" "$(generation_of "$work/a.json" "3-4" ate_mean_mm)" ""
expect_equal "past the trachea" "$(past_trachea "$work/g.json" rotation_mean_deg)" 7
expect_equal "past the trachea, no groups" "$(past_trachea "$work/a.json" rotation_mean_deg)" ""
expect_equal "mean by a function" "$(mean_by generation_of "1-2" ate_mean_mm -- "$work/g.json" "$work/g.json")" 2.00
expect_equal "mean by a function, none" "$(mean_by past_trachea ate_mean_mm -- "$work/a.json")" n/a
# tracker_losses: frames lost, recoveries, the slowest recovery and the frames lost at the end, from a track log.
printf 'I 16:18 flow\ntracker: 30 frames in 1 s (30 Hz), 3 registrations, 41 frames lost, 3 recoveries (within 17 frames), lost for the last 12 frames, 2 centreline searches, 0 poses kept inside the lumen\n' >"$work/lost.log"
expect_equal "losses" "$(tracker_losses "$work/lost.log")" "41 3 17 12"
printf 'tracker: 30 frames in 1 s (30 Hz), 3 registrations, 0 frames lost, 0 recoveries, 0 centreline searches, 0 poses kept inside the lumen\n' >"$work/held.log"
expect_equal "no loss" "$(tracker_losses "$work/held.log")" "0 0 0 0"
# generation_row: two runs, one with losses, one without.
cp "$work/g.json" "$work/lost.json"; cp "$work/g.json" "$work/held.json"
expect_equal "a by-generation row" "$(generation_row "F+R" "$work/lost.json" "$work/held.json")" \
  "| F+R | 1.00 / n/a | 2.00 / n/a | 3.00 / n/a | n/a / n/a | 7.00 / n/a | 20.5 | 3 (17) | 6.0 |"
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
