#!/usr/bin/env bash
# lib_graph_test.sh on small made-up trees: it passes a tree that follows the graph and fails,
# naming the file and the problem, a stage that includes a later stage, a link nothing includes,
# an include nothing links and a folder the graph does not name; dh_warnings is no stage.
# Usage: lib_graph_selftest.sh
set -euo pipefail
check=$(dirname "$0")/lib_graph_test.sh
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT

# make_tree: dataset and image, image including and linking dataset.
make_tree() {
  rm -rf "$tree/lib" && mkdir -p "$tree/lib/dataset" "$tree/lib/image"
  echo '#include "dataset/a.h"' >"$tree/lib/dataset/a.cc"
  echo '#include "dataset/a.h"' >"$tree/lib/image/b.cc"
  echo 'add_library(dh_dataset STATIC a.cc)' >"$tree/lib/dataset/CMakeLists.txt"
  echo 'target_link_libraries(dh_image PUBLIC dh_dataset)' >"$tree/lib/image/CMakeLists.txt"
}
# expect_failure WHAT MESSAGE: the check fails on the tree and says MESSAGE.
expect_failure() {
  local output
  if output=$("$check" "$tree" 2>&1); then
    echo "lib_graph_selftest: $1 passed the check" >&2
    exit 1
  fi
  grep -qF "$2" <<<"$output" || { echo "lib_graph_selftest: $1: no '$2' in: $output" >&2; exit 1; }
}

make_tree
"$check" "$tree" >/dev/null || { echo "lib_graph_selftest: a good tree failed" >&2; exit 1; }
echo 'target_link_libraries(dh_image PRIVATE dh_warnings)' >>"$tree/lib/image/CMakeLists.txt"
"$check" "$tree" >/dev/null ||
  { echo "lib_graph_selftest: dh_warnings counted as a stage" >&2; exit 1; }

make_tree
echo '#include "image/b.h"' >>"$tree/lib/dataset/a.cc"
expect_failure "dataset including image" "lib/dataset/a.cc:2:#include \"image/b.h\" : lib/dataset must not include lib/image"

make_tree
echo 'target_link_libraries(dh_dataset PUBLIC dh_util)' >>"$tree/lib/dataset/CMakeLists.txt"
expect_failure "a link nothing includes" "lib/dataset/CMakeLists.txt links dh_ libraries it does not include: util"

make_tree
echo 'target_link_libraries(dh_image PUBLIC fmt::fmt)' >"$tree/lib/image/CMakeLists.txt"
expect_failure "an include nothing links" "lib/image/CMakeLists.txt does not link what it includes: dataset"

make_tree
mkdir -p "$tree/lib/gui" && touch "$tree/lib/gui/CMakeLists.txt"
expect_failure "an unknown folder" "lib/gui: a folder the graph does not name"
echo "lib_graph_selftest: ok"
