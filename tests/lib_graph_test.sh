#!/usr/bin/env bash
# Fails when a lib/ folder includes a lib/ folder it must not, or links a dh_ library it does not
# include. The graph (docs/testing.md): data flows dataset -> image -> stereo -> fusion -> store
# -> report / eval, each stage may use the stages before it; pipeline composes them; train reads
# stores (and scores with eval); synthetic writes a dataset; util is for all.
# Usage: lib_graph_test.sh SOURCE_ROOT
set -uo pipefail
root=${1:?usage: lib_graph_test.sh SOURCE_ROOT}

declare -A allowed=(
  [util]=""
  [dataset]="util"
  [synthetic]="util dataset"
  [image]="util dataset"
  [stereo]="util dataset image"
  [fusion]="util dataset image stereo"
  [store]="util dataset image stereo fusion"
  [report]="util dataset image stereo fusion store"
  [eval]="util dataset image stereo fusion store"
  [pipeline]="util dataset image stereo fusion store report eval"
  [train]="util dataset synthetic image store eval"
)

status=0
for dir in "$root"/lib/*/; do
  stage=$(basename "$dir")
  if [[ ! -v allowed[$stage] ]]; then
    echo "lib/$stage: a folder the graph does not name (add it to $0)"
    status=1
    continue
  fi
  # The lib/ folders this one includes, from its own sources.
  used=$(grep -ohE '^[[:space:]]*#[[:space:]]*include[[:space:]]+"[a-z_0-9]+/' "$dir"*.h "$dir"*.cc \
           2>/dev/null | sed -E 's/.*"([a-z_0-9]+)\/$/\1/' | sort -u | grep -vx "$stage")
  for other in $used; do
    [[ -d "$root/lib/$other" ]] || continue  # e.g. <opencv2/...> is not "...", nlohmann/ is not lib
    if [[ " ${allowed[$stage]} " != *" $other "* ]]; then
      grep -nE "^[[:space:]]*#[[:space:]]*include[[:space:]]+\"$other/" "$dir"*.h "$dir"*.cc |
        sed -E "s|^$root/||; s|$| : lib/$stage must not include lib/$other|"
      status=1
    fi
  done
  # Its CMake links to dh_ libraries: exactly the folders it includes.
  # dh_warnings (cmake/CompilerOptions.cmake) is the project's warning flags, not a stage.
  linked=$(grep -oE '\bdh_[a-z_0-9]+' "$dir/CMakeLists.txt" | sed 's/^dh_//' | sort -u |
             grep -vxe "$stage" -e warnings)
  extra=$(comm -13 <(echo "$used") <(echo "$linked") | tr '\n' ' ')
  missing=$(comm -23 <(echo "$used") <(echo "$linked") | tr '\n' ' ')
  if [[ -n "${extra// /}" ]]; then
    echo "lib/$stage/CMakeLists.txt links dh_ libraries it does not include: ${extra% }"
    status=1
  fi
  if [[ -n "${missing// /}" ]]; then
    echo "lib/$stage/CMakeLists.txt does not link what it includes: ${missing% }"
    status=1
  fi
done
[[ $status -eq 0 ]] && echo "lib/: every folder includes and links only what the graph allows"
exit $status
