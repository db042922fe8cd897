#!/usr/bin/env bash
# Fails when a GoogleTest test that starts the depth-hints binary is labelled unit, or one that
# starts Python, Chromium or Slurm is not labelled system (docs/testing.md). It sees calls made
# in a test's own body, not in fixtures or helpers, and skips, saying so, the folders whose test
# binary (BUILD_DIR/tests/<folder>_tests) was not built (exit 77 when none was).
# Usage: labels_test.sh SOURCE_ROOT BUILD_DIR
set -euo pipefail
source_root=${1:?usage: labels_test.sh SOURCE_ROOT BUILD_DIR}
build=${2:?usage: labels_test.sh SOURCE_ROOT BUILD_DIR}
labelled() { (cd "$build" && ctest -N -L "^$1\$") | sed -nE 's/^ *Test +#[0-9]+: //p'; }
unit=$(labelled unit)
system=$(labelled system)
[[ -n "$unit" && -n "$system" ]] || { echo "labels_test: no unit or no system tests in $build"; exit 1; }

# The test sources of the binaries this build has.
sources=()
for folder in "$source_root"/tests/*/; do
  folder=$(basename "$folder")
  compgen -G "$source_root/tests/$folder/*_test.cc" >/dev/null || continue
  if [[ -x "$build/tests/${folder}_tests" ]]; then
    sources+=("$source_root"/tests/"$folder"/*_test.cc)
  else
    echo "labels_test: skips tests/$folder: $build/tests/${folder}_tests is not built"
  fi
done
[[ ${#sources[@]} -gt 0 ]] || { echo "labels_test: no test binary is built in $build"; exit 77; }

# "<Suite.Test> <needs>" for every test whose body calls a marker; needs = system or binary.
needs=$(awk '
  FNR == 1 { name = "" }
  match($0, /^TEST(_F|_P)?\([A-Za-z0-9_]+, *[A-Za-z0-9_]+/) {
    header = substr($0, RSTART, RLENGTH); sub(/^TEST(_F|_P)?\(/, "", header); sub(/, */, ".", header)
    name = header
  }
  name != "" && /SystemPython|RunPython|[Cc]hromium|sbatch|slurm_cluster/ { print name, "system" }
  name != "" && /DepthHintsBinary|RunDepthHints|MakeSampleTree/ { print name, "binary" }
  /^}/ { name = "" }  # the end of a test body
' "${sources[@]}" | sort -u)

status=0
while read -r name need; do
  [[ -n "$name" ]] || continue
  if [[ $need == system ]] && ! grep -qxF "$name" <<<"$system"; then
    echo "$name starts Python, Chromium or Slurm but is not labelled system (tests/CMakeLists.txt)"
    status=1
  elif [[ $need == binary ]] && grep -qxF "$name" <<<"$unit"; then
    echo "$name starts depth-hints but is labelled unit (tests/CMakeLists.txt)"
    status=1
  fi
done <<<"$needs"
[[ $status -eq 0 ]] && echo "labels_test: $(wc -l <<<"$needs") marked uses checked, every label fits"
exit $status
