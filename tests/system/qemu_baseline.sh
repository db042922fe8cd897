#!/bin/bash
# Runs the matcher equality tests, the fusion tests and a two-image generate under qemu-user on
# a CPU model without AVX2 and FMA (the baseline copies of the matcher's and the fusion's kernels,
# libm's fma without FMA3), and checks that the exported hints equal those of the same command
# run natively (on this machine's best kernels), bit for bit.
# Usage: qemu_baseline.sh <depth-hints> <stereo_tests> <fusion_tests> <shared dir> <scratch>
# Exits 77 (skipped) without qemu-x86_64 or ../shared.
set -euo pipefail
depth_hints=$1 stereo_tests=$2 fusion_tests=$3 shared=$4 scratch=$5
cpu=Nehalem
if ! command -v qemu-x86_64 > /dev/null; then
  echo "qemu-x86_64 not found (Debian package qemu-user)"; exit 77
fi
if [ ! -d "$shared/reference_hints" ]; then echo "$shared/reference_hints not found"; exit 77; fi
run() { qemu-x86_64 -cpu "$cpu" "$@"; }

# NativeSgbm.ReportsItsKernels and FusionKernels.ReportsTheCopyItRuns fail unless the emulated
# CPU makes the matcher and the fusion pick the baseline kernels, so this cannot pass on AVX2
# code by accident.
DEPTH_HINTS_EXPECT_KERNELS=baseline DEPTH_HINTS_EQUALITY_LIMIT=1 run "$stereo_tests" \
  --gtest_filter='NativeSgbm.ReportsItsKernels:NativeSgbm.EqualsOpenCvOnRandomImagesOfOddSizes:NativeSgbm.EqualsOpenCvOnSharedKittiPairsAt1024x320:NativeSgbm.EqualsOpenCvOnTheSyntheticStreet'
DEPTH_HINTS_EXPECT_KERNELS=baseline run "$fusion_tests" --gtest_filter='Fusion.*:FusionKernels.*'

rm -rf "$scratch" && mkdir -p "$scratch"
head -n 2 "$shared/reference_hints/files.txt" > "$scratch/split.txt"
for how in native qemu; do
  prefix=()
  [ "$how" = qemu ] && prefix=(qemu-x86_64 -cpu "$cpu")
  "${prefix[@]}" "$depth_hints" generate --quiet --kitti-root "$shared/data/kitti_raw" \
    --split "$scratch/split.txt" --out "$scratch/$how.h5" --threads 2
  "$depth_hints" export --format npy "$scratch/$how.h5" "$scratch/$how"
done
diff -r -x .depth-hints-job "$scratch/native" "$scratch/qemu"  # the markers name their stores
echo "qemu ($cpu): baseline kernels equal OpenCV; generated hints equal the native run's"
rm -rf "$scratch"
