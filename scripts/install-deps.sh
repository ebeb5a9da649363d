#!/usr/bin/env bash
# Installs every Debian 12 package ddvnb builds, tests and runs with. Idempotent: when all are present
# it only checks (no apt-get update), so it costs a second.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libtorch-dev                      # LibTorch 1.13 (CPU)
  libopenblas0-openmp               # the BLAS part of LibTorch's CPU kernels call (nets/cpu_blas.h): Debian's default
                                    # (libblas3, the reference loops) makes the nets 1.6-2.8x slower; the OpenMP build
                                    # shares LibTorch's threads instead of starting its own
  libgloo-dev                       # the headers of the Gloo that LibTorch's c10d runs on (data-parallel training)
  libopencv-dev                     # image IO, video, resize, undistort
  libeigen3-dev                     # SE(3), geometry
  libosmesa6-dev                    # offscreen GL renderer
  libassimp-dev                     # STL/OBJ/PLY import
  libyaml-cpp-dev                   # configs
  libcli11-dev                      # command lines
  nlohmann-json3-dev                # the JSON reports and Slicer markups
  libembree-dev                     # fast depth ray casting
  libnlopt-cxx-dev                  # derivative-free optimisers (registration)
  zlib1g-dev                        # PNG chunk and checkpoint CRCs
  libopenigtlink-dev                # poses to 3D Slicer (ddvnb-infer track --igtl)
  openigtlink-examples              # the OpenIGTLink authors' receiver, which the streaming test builds
  python3-jsonschema                # the test that validates .mrk.json files against Slicer's schema
  gstreamer1.0-plugins-base         # live cameras as GStreamer pipelines (ddvnb-infer track --frames '... ! appsink')
  python3-opencv                    # the live-feed test writes its video with it
  clang libclang-rt-14-dev          # libFuzzer targets of the loaders (tests/fuzz)
  jq                                # reading the metrics JSON in scripts
  libgtest-dev libgmock-dev         # tests
  libbenchmark-dev                  # benchmarks
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
