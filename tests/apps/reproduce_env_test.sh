#!/usr/bin/env bash
# scripts/reproduce.sh's environment is input like a flag: each bad value is one line naming the variable, exit 2,
# before anything is built, simulated or written.
set -u
source "$(dirname "$0")/cli_test_lib.sh"
reproduce="$(dirname "$0")/../../scripts/reproduce.sh"
# A cmake that fails at once: a value the script lets through then ends this test in a second (exit 3, not 2)
# instead of starting hours of training.
mkdir -p "$work/bin" && printf '#!/bin/sh\nexit 3\n' >"$work/bin/cmake" && chmod +x "$work/bin/cmake"
export PATH="$work/bin:$PATH"
out="$work/never_written"
expect_error PROTOCOLS "'lung'" -- env PROTOCOLS="patient lung" "$reproduce" "$out"
expect_error VARIANTS "'ours_v2'" -- env VARIANTS="ours ours_v2" "$reproduce" "$out"
expect_error FRAMES "'-1'" -- env FRAMES=-1 "$reproduce" "$out"
expect_error FRAMES "'3OO'" -- env FRAMES=3OO "$reproduce" "$out"
expect_error JOBS "'0'" -- env JOBS=0 "$reproduce" "$out"
expect_error SEED "'-1'" -- env SEED=-1 "$reproduce" "$out"
expect_error STARTS "'10'" -- env STARTS=10 "$reproduce" "$out"
expect_error STARTS "'0'" -- env STARTS=0 "$reproduce" "$out"
expect_error REPORT_ONLY "'yes'" -- env REPORT_ONLY=yes "$reproduce" "$out"
[ ! -e "$out" ] || fail "a refused run wrote $out"
finish
