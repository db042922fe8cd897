#!/usr/bin/env bash
# Builds the libFuzzer targets with clang + ASan/UBSan (libraries instrumented too) and runs each
# for a bounded time from seeds made here (split lists, the shared KITTI calibration files,
# small PNGs and JPEGs), warnings as errors. Usage: tests/fuzz/run_fuzzers.sh BUILD_DIR [SECONDS_EACH]
set -euo pipefail
build=$1
seconds=${2:-20}
source=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$build"
sanitizers="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
CC=clang CXX=clang++ cmake -S "$source" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DDEPTH_HINTS_BUILD_FUZZERS=ON -DDEPTH_HINTS_WERROR=ON -DCMAKE_CXX_FLAGS="$sanitizers" -DCMAKE_C_FLAGS="$sanitizers" \
  >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j2 --target split_list_fuzzer calibration_fuzzer image_fuzzer

seeds=$build/fuzz_seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{split_list,calibration,image}
printf '2011_09_26/2011_09_26_drive_0001_sync 0000000005 l\n2011_09_26/2011_09_26_drive_0001_sync 7 r\n' \
  >"$seeds/split_list/plain.txt"
printf '2011_09_26/2011_09_26_drive_0001_sync 0000000005 l\n\n bad line\r\nx 12345678901 r\n' \
  >"$seeds/split_list/mixed.txt"
/usr/bin/python3 - "$seeds" <<'PY'
import io, sys
import numpy as np
from PIL import Image
seeds = sys.argv[1]
pixels = np.random.default_rng(7).integers(0, 256, (24, 40, 3), dtype=np.uint8)
for name, marker, kwargs in (("png", b"\x01", {}), ("jpg", b"\x00", {"quality": 90})):
    for mode in ("RGB", "L", "P"):
        data = io.BytesIO()
        image = Image.fromarray(pixels).convert(mode)
        if name == "jpg" and mode == "P":
            continue
        image.save(data, format="PNG" if name == "png" else "JPEG", **kwargs)
        with open(f"{seeds}/image/{mode}.{name}", "wb") as out:
            out.write(marker + data.getvalue())
PY
calib=$source/../shared/data/kitti_raw/2011_09_26
if [[ -f $calib/calib_cam_to_cam.txt ]]; then
  cam_size=$(stat -c %s "$calib/calib_cam_to_cam.txt")
  velo_size=$(stat -c %s "$calib/calib_velo_to_cam.txt")
  split_byte=$((255 * cam_size / (cam_size + velo_size)))
  { printf "\\x$(printf %02x $split_byte)"; cat "$calib/calib_cam_to_cam.txt" \
      "$calib/calib_velo_to_cam.txt"; } >"$seeds/calibration/kitti.txt"
fi

export TMPDIR=$build/fuzz_tmp
mkdir -p "$TMPDIR"
for target in split_list calibration image; do
  echo "fuzz: $target for ${seconds}s"
  mkdir -p "$build/fuzz_corpus/$target"
  "$build/tests/fuzz/${target}_fuzzer" -max_total_time="$seconds" -max_len=65536 \
    -print_final_stats=1 "$build/fuzz_corpus/$target" "$seeds/$target" 2>"$build/$target.fuzz.log" ||
    { tail -60 "$build/$target.fuzz.log"; echo "fuzz: $target FAILED"; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss" "$build/$target.fuzz.log" | tr '\n' ' '
  echo
done
echo "fuzz: all targets ran ${seconds}s without a crash"
