#!/usr/bin/env bash
# CI: packages the build made by `./setup.sh test` as .deb files, installs them with apt as on a
# clean Debian 12, and checks the installed tool: `sample` + `generate` from /usr/bin give a
# whole store whose hints equal those of the build tree's binary, the trainer is found beside
# depth-hints, and the Python reader installs with pip from a copy of its installed folder.
# Usage: .ci/package_test.sh [BUILD_DIR]   (run as root; BUILD_DIR defaults to build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build}")
fail() { echo "package_test: $*" >&2; exit 1; }

rm -f "$build"/depth-hints*.deb
(cd "$build" && cpack -G DEB)
debs=("$build"/depth-hints*.deb)
[[ -e "${debs[0]}" ]] || fail "cpack made no .deb in $build"
for deb in "${debs[@]}"; do
  echo "package_test: $(basename "$deb"): $(dpkg-deb -f "$deb" Depends)"
done
core=$(ls "$build"/depth-hints_*.deb)
depends=$(dpkg-deb -f "$core" Depends)
for lib in libopencv-core libopencv-imgproc libopencv-imgcodecs libopencv-calib3d libtbb \
  libhdf5 libfmt; do
  [[ "$depends" == *"$lib"* ]] || fail "$core does not depend on $lib: $depends"
done

DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${debs[@]}" \
  > "$build/package_install.log"
[[ "$(command -v depth-hints)" == /usr/bin/depth-hints ]] || fail "depth-hints is not /usr/bin"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"  # nothing of the source or build tree is at hand from here on
depth-hints --version
depth-hints sample --out kitti --frames 4 --width 320 --height 100
split=kitti/split.txt
depth-hints generate --quiet --kitti-root kitti --split "$split" --out installed.h5 \
  --size 256x80 --sweep 1x32,3x32,3x48
depth-hints verify installed.h5 --split "$split" | tee verify.txt
grep -q ": whole: 8 images (8 done, 0 failed, 0 pending)" verify.txt ||
  fail "the installed binary's store is not whole with 8 done images"

# The same job with the build tree's binary gives the same hints, bit for bit.
"$build/apps/depth-hints" generate --quiet --kitti-root kitti --split "$split" \
  --out built.h5 --size 256x80 --sweep 1x32,3x32,3x48
depth-hints export --format npy installed.h5 npy-installed > /dev/null
depth-hints export --format npy built.h5 npy-built > /dev/null
[[ $(find npy-installed -name '*.npy' | wc -l) -eq 8 ]] || fail "export wrote no 8 .npy files"
diff -r -x .depth-hints-job npy-installed npy-built || fail "installed and built binaries made different hints"

# The trainer, when packaged: depth-hints hands `train` over to /usr/bin/depth-hints-train.
if [[ -x /usr/bin/depth-hints-train ]]; then
  depth-hints train --help | grep -q -- "--loss" || fail "depth-hints train did not reach the trainer"
fi

# The Slurm scripts and the Python reader's source; pip installs a copy of the latter (pip
# builds in the source folder, which a user cannot write under /usr/share).
[[ -x /usr/share/depth-hints/slurm/submit.sh ]] || fail "no /usr/share/depth-hints/slurm/submit.sh"
[[ -f /usr/share/depth-hints/python/depth_hints_store.py ]] || fail "no Python reader installed"
if [[ -f /usr/share/depth-hints/python/pyproject.toml ]]; then
  chmod 777 "$work"
  setpriv --reuid=65534 --regid=65534 --clear-groups env HOME="$work" bash -euc '
    cp -r /usr/share/depth-hints/python reader
    python3 -m venv --system-site-packages venv
    venv/bin/pip install --quiet --no-index --no-build-isolation --no-deps ./reader
    cd / && "$0/venv/bin/python" -c "
import depth_hints_store, sys
sequence, frame, side = open(sys.argv[2]).readline().split()
hint = depth_hints_store.HintStore(sys.argv[1]).hint(sequence, int(frame), side)
assert hint.shape == (80, 256), hint.shape
print(\"package_test: pip-installed depth_hints_store read a hint of shape\", hint.shape)
" "$0/installed.h5" "$0/kitti/split.txt"' "$work"
fi
echo "package_test: ok (${debs[*]##*/})"
