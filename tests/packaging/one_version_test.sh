#!/usr/bin/env bash
# Fails unless the tool (`depth-hints --version`) and the Python package (pyproject.toml) carry
# the same version, the one of project() in CMakeLists.txt. Usage: one_version_test.sh BINARY SOURCE_ROOT
set -euo pipefail
binary=${1:?usage: one_version_test.sh BINARY SOURCE_ROOT}
root=${2:?usage: one_version_test.sh BINARY SOURCE_ROOT}
tool=$("$binary" --version)
project=$(sed -nE 's/^project\([a-z_]+ VERSION ([0-9.]+) .*/\1/p' "$root/CMakeLists.txt")
python=$(sed -nE 's/^version = "([^"]+)".*/\1/p' "$root/pipelines/python/pyproject.toml")
echo "Packaging.OneVersion: project() $project, depth-hints --version $tool, pyproject.toml $python"
[[ -n "$project" && "$tool" == "$project" && "$python" == "$project" ]] || {
  echo "Packaging.OneVersion: the versions differ; set each to project()'s $project" >&2
  exit 1
}
