#!/usr/bin/env bash
# scripts/goals.sh's goals_line against hand-made localisation rows: each goal said met or missed at its
# threshold, ours against the best other method (never against the bounds), and ours or a row missing.
set -u
source "$(dirname "$0")/cli_test_lib.sh"
source "$(dirname "$0")/../../scripts/goals.sh"
expect_line() {  # WHAT PATTERN...: goals_line (of JUDGED, when set) holds every pattern
  local what=$1 line; shift
  line=$(goals_line ${JUDGED:+"$JUDGED"})
  for pattern in "$@"; do grep -qF -- "$pattern" <<<"$line" || fail "$what: '$pattern' not in: $line"; done
}
declare -A row_ate row_sr5 row_sr10 row_hz
# Every goal met, at the thresholds themselves; the bounds are better than ours and do not count.
row_ate=([ours]=3.00 [ours w/o E]=8.0 [CycleGAN+E+R]=3.01 ["true depth + R"]=0.6 ["ours, true ego-motion"]=2.0)
row_sr5=([ours]=85.00) row_sr10=([ours]=98.00) row_hz=([ours]=30.0 [ours w/o E]=10.0)
expect_line "all met" "ATE 3.00 mm met" "SR-5 85.00 % met" "SR-10 98.00 % met" \
  "lowest ATE met (the best other: CycleGAN+E+R, 3.01 mm)" "tracker 30.0 Hz met" "(ours w/o E) 10.0 Hz met"
# Just past every threshold, and another method ahead: all missed.
row_ate=([ours]=3.01 [ours w/o E]=8.0 [CycleGAN+E+R]=3.24 [CycleGAN+R]=2.9)
row_sr5=([ours]=84.99) row_sr10=([ours]=97.99) row_hz=([ours]=29.9 [ours w/o E]=9.9)
expect_line "all missed" "ATE 3.01 mm **missed**" "SR-5 84.99 % **missed**" "SR-10 97.99 % **missed**" \
  "lowest ATE **missed** (the best other: CycleGAN+R, 2.9 mm)" "tracker 29.9 Hz **missed**" "9.9 Hz **missed**"
# No other method and no registration row.
row_ate=([ours]=2.5) row_sr5=([ours]=90) row_sr10=([ours]=99) row_hz=([ours]=40)
expect_line "ours alone" "lowest ATE met;" "registration alone (ours w/o E) not run (offline"
# A figure no report had (n/a, scripts/tracking.sh's average) is never met, and another method's n/a is not the best.
row_ate=([ours]=2.5 [CycleGAN+E+R]=n/a [CycleGAN+R]=4.0) row_sr5=([ours]=n/a) row_sr10=([ours]=99)
row_hz=([ours]=n/a [ours w/o E]=n/a)
expect_line "n/a figures" "SR-5 n/a % **not measured**" "SR-10 99 % met" "lowest ATE met (the best other: CycleGAN+R, 4.0 mm)" \
  "tracker n/a Hz **not measured**" "(ours w/o E) n/a Hz **not measured**"
row_ate=([ours]=n/a [CycleGAN+R]=4.0) row_sr5=([ours]=90)
expect_line "ours' ATE n/a" "ATE n/a mm **not measured**" "lowest ATE **not measured** (the best other: CycleGAN+R, 4.0 mm)"
row_ate=([CycleGAN+E+R]=3.2)
expect_line "ours not run" "**Goals:** ours not run."
# The flow row is judged against every row, the paper's ours too; the paper's ours is not judged against it.
flow="ours, flow ego-motion (F+R)"
row_ate=([ours]=4.0 ["$flow"]=1.5 [CycleGAN+E+R]=3.5 ["CycleGAN, flow ego-motion (F+R)"]=1.4)
row_sr5=([ours]=70 ["$flow"]=99) row_sr10=([ours]=90 ["$flow"]=100) row_hz=([ours]=50 ["$flow"]=40 [ours w/o E]=20)
expect_line "paper's ours beside the flow rows" "**Goals** (ours;" "lowest ATE **missed** (the best other: CycleGAN+E+R, 3.5 mm)"
JUDGED=$flow expect_line "the flow row" "**Goals** ($flow;" "ATE 1.5 mm met" "SR-5 99 % met" "tracker 40 Hz met" \
  "lowest ATE **missed** (the best other: CycleGAN, flow ego-motion (F+R), 1.4 mm)" "(ours w/o E) 20 Hz met"
row_ate=([ours]=4.0)
JUDGED=$flow expect_line "the flow row not run" "**Goals:** $flow not run."
finish
