#!/usr/bin/env bash
# The README's test command: installs the Debian packages, configures, builds and runs every test.
#   scripts/test.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
jobs=$(nproc)

bash scripts/install-deps.sh
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON
cmake --build "$build" -j "$jobs"
# The loaders' libFuzzer targets (tests/fuzz): clang, with the address and UB sanitizers, a fixed number of
# inputs from a fixed seed each, so the run is bounded and the same every time.
cmake -S . -B "$build-fuzz" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DDDVNB_FUZZ=ON \
  -DDDVNB_WITH_TORCH=OFF -DBUILD_TESTING=OFF -DDDVNB_BUILD_BENCHMARKS=OFF
cmake --build "$build-fuzz" -j "$jobs"
ctest --test-dir "$build-fuzz" --output-on-failure --timeout 300
# Tests that render or train use the machine's threads themselves; run them one at a time per core.
DDVNB_THREADS=1 ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900
