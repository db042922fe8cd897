#!/usr/bin/env bash
# Fails when building the depth-hints target also builds the trainer: make's dry run of
# `--target depth-hints` must name none of its files (lib/train, depth-hints-train), that of
# `--target depth-hints-all` must. Makefile generators.
# Usage: tool_without_trainer_test.sh BUILD_DIR
set -euo pipefail
build=${1:?usage: tool_without_trainer_test.sh BUILD_DIR}
trainer='lib/train/|depth-hints-train'
plan() { cmake --build "$build" --target "$1" -- -n 2>&1; }

tool=$(plan depth-hints)
if grep -E "$trainer" <<<"$tool" | head -3; then
  echo "--target depth-hints also builds the trainer, above (apps/CMakeLists.txt)"
  exit 1
fi
all=$(plan depth-hints-all)
grep -qE "$trainer" <<<"$all" ||
  { echo "--target depth-hints-all does not build the trainer (apps/CMakeLists.txt)"; exit 1; }
echo "tool_without_trainer: depth-hints builds alone, depth-hints-all builds the trainer too"
