#!/usr/bin/env bash
# scripts/tracking.sh's json, average and mean_of against hand-made reports: a null figure (a mean over nothing)
# is left out of a mean, and a mean of no figures is n/a, never 0.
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
finish
