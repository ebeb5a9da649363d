#!/usr/bin/env bash
# Runs every benchmark and prints medians (the figures docs/performance.md quotes).
#   scripts/bench.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"
for bench in "$build"/bench/ddvnb_*_bench; do
  echo "== $(basename "$bench")"
  "$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>&1 | grep -E "median|^Run|CPU"
done
echo "== dataset throughput (configs/sim/patient.yaml, 1 case x 2 sequences x 400 frames, 256x256 RGB + depth)"
out=$(mktemp -d)
"$build"/sim/ddvnb-sim dataset --config configs/sim/patient.yaml --set dataset.cases=1 \
  --set dataset.sequences_per_case=2 --set path.frames=400 --out "$out" 2>&1 |
  grep -E "dataset:|sequence:"
rm -rf "$out"
