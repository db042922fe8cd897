#!/usr/bin/env bash
# CI: packages the build made by `./setup.sh test` as .deb files, installs them with apt as on a
# clean Debian 12, and checks the installed tool: `sample` + `generate` from /usr/bin give a
# whole store whose hints equal those of the build tree's binary, the trainer is found beside
# depth-hints, the Python reader installs with pip from a copy of its installed folder, at the
# tool's version, and each package has its DEP-5 copyright file, a man page and a description
# whose summary is not repeated.
# Usage: .ci/package_test.sh [BUILD_DIR]   (run as root; BUILD_DIR defaults to build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build}")
fail() { echo "package_test: $*" >&2; exit 1; }
work_man=$(mktemp)
trap 'rm -f "$work_man"' EXIT

rm -f "$build"/depth-hints*.deb
(cd "$build" && cpack -G DEB)
debs=("$build"/depth-hints*.deb)
[[ -e "${debs[0]}" ]] || fail "cpack made no .deb in $build"
for deb in "${debs[@]}"; do
  echo "package_test: $(basename "$deb"): $(dpkg-deb -f "$deb" Depends)"
done
core=$(ls "$build"/depth-hints_*.deb)
depends=$(dpkg-deb -f "$core" Depends)
for deb in "${debs[@]}"; do
  description=$(dpkg-deb -f "$deb" Description)
  summary=$(head -n 1 <<< "$description")
  long_first=$(sed -n '2{s/^ *//;p}' <<< "$description")
  [[ -n "$long_first" && "$long_first" != "$summary" ]] ||
    fail "$(basename "$deb"): the long description is missing or repeats the summary: $description"
done
for lib in libopencv-core libopencv-imgproc libopencv-imgcodecs libopencv-calib3d libtbb \
  libhdf5 libfmt; do
  [[ "$depends" == *"$lib"* ]] || fail "$core does not depend on $lib: $depends"
done

DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${debs[@]}" \
  > "$build/package_install.log"
[[ "$(command -v depth-hints)" == /usr/bin/depth-hints ]] || fail "depth-hints is not /usr/bin"

# Each installed binary's copyright file (DEP-5) and gzipped man page, which man renders.
for deb in "${debs[@]}"; do
  package=$(dpkg-deb -f "$deb" Package)
  binary=/usr/bin/$package
  copyright=/usr/share/doc/$package/copyright
  head -n 1 "$copyright" 2>/dev/null |
    grep -qx 'Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/' ||
    fail "$package: no DEP-5 copyright file at $copyright"
  grep -q '^Files: \*$' "$copyright" || fail "$copyright has no 'Files: *' paragraph"
  page=/usr/share/man/man1/$package.1.gz
  [[ -f "$page" ]] || fail "$package: no man page $page"
  MANWIDTH=100 man -l "$page" > "$work_man" 2>&1 || fail "man -l $page failed: $(cat "$work_man")"
  for shown in "^NAME" "$package" "--help"; do
    grep -q -- "$shown" "$work_man" || fail "man -l $page does not show '$shown': $(head -20 "$work_man")"
  done
  grep -q "$("$binary" --version)" "$work_man" || fail "man page $page is not of version $("$binary" --version)"
done

work=$(mktemp -d)
trap 'rm -rf "$work" "$work_man"' EXIT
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
" "$0/installed.h5" "$0/kitti/split.txt"
    "$0/venv/bin/pip" show depth-hints-store | sed -n "s/^Version: //p" > "$0/python_version"' "$work"
  [[ "$(cat "$work/python_version")" == "$(depth-hints --version)" ]] ||
    fail "the Python package is $(cat "$work/python_version"), the tool $(depth-hints --version)"
fi
echo "package_test: ok (${debs[*]##*/})"
