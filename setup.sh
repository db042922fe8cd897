#!/usr/bin/env bash
# Sets up depth-hints on Debian 12: installs the packages it needs (idempotent: only what is
# missing), and optionally builds and runs it (docs/install.md lists what each mode installs).
#   ./setup.sh          install what building and running the tool needs
#   ./setup.sh demo     that, build, make hints for the built-in synthetic sample, draw one
#   ./setup.sh test     that plus what the tests need, build with warnings as errors, run every
#                       test (what CI runs)
set -euo pipefail
cd "$(dirname "$0")"

# Building and running both binaries (depth-hints-train needs LibTorch; OpenBLAS's threaded
# build is the BLAS LibTorch runs fastest with here).
packages=(
  build-essential cmake pkg-config help2man
  libopencv-dev libtbb-dev libhdf5-dev libaec-dev libcli11-dev libfmt-dev libssl-dev zlib1g-dev
  nlohmann-json3-dev libxtensor-dev
  libtorch-dev libopenblas0-pthread
)
# The tests, benchmarks, fuzzers and CI's package test on top (docs/testing.md says which
# tests need what).
test_packages=(
  libgtest-dev libbenchmark-dev hdf5-tools            # GoogleTest, Google Benchmark, h5dump
  python3-pil python3-numpy python3-h5py python3-opencv python3-torch   # /usr/bin/python3 checks
  python3-venv python3-setuptools python3-pip         # pip install of the Python reader
  slurm-wlm munge                                     # Slurm.* runs a one-node cluster
  chromium                                            # renders the inspect HTML page
  clang libfuzzer-14-dev                              # tests/fuzz
  file                                                # cpack's runtime dependency scan
  imagemagick                                         # JPEG copies made as monodepth2 makes them
)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]} == 0)); then
    echo "setup: all ${#packages[@]} packages present"
    return
  fi
  local sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# build [CMAKE_OPTIONS...]
build() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@"
  cmake --build build -j"$(nproc)"
}

demo() {
  local sample=build/sample
  ./build/apps/depth-hints sample --out "$sample/kitti" --frames 10
  ./build/apps/depth-hints generate --kitti-root "$sample/kitti" --split "$sample/kitti/split.txt" \
    --out "$sample/hints.h5"
  ./build/apps/depth-hints picture "$sample/hints.h5" --out "$sample/hint.png"
  echo "demo: hints in $sample/hints.h5, summary in $sample/hints.summary.json, picture $sample/hint.png"
}

run_tests() {
  (cd build && ctest --output-on-failure -j"$(nproc)" --timeout 1500)
}

case "${1:-}" in
  "") install_packages ;;
  demo) install_packages && build -DDEPTH_HINTS_BUILD_TESTS=OFF && demo ;;
  test)
    packages+=("${test_packages[@]}")
    install_packages && build -DDEPTH_HINTS_BUILD_TESTS=ON -DDEPTH_HINTS_WERROR=ON && run_tests
    ;;
  *) echo "usage: $0 [demo|test]" >&2; exit 2 ;;
esac
