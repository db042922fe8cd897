#!/usr/bin/env bash
# Installs pipelines/python as a pip package into a fresh venv, offline, as a user would:
#   install_reader_package.sh SYSTEM_PYTHON PACKAGE_DIR VENV_DIR
# The venv sees the system's numpy, h5py and torch (--system-site-packages); pip builds with the
# system's setuptools (--no-build-isolation) and never asks an index (--no-index). The package
# is built from a copy, so the source tree gets no build/ or .egg-info folder. Then checks that
# `import depth_hints_store` finds the installed copy from a folder outside the source tree.
set -euo pipefail
python=$1 package=$2 venv=$3
rm -rf "$venv"
"$python" -c "import setuptools, venv" || {
  echo "error: $python lacks setuptools or venv (Debian: python3-setuptools python3-venv)" >&2
  exit 1
}
"$python" -m venv --system-site-packages "$venv"
mkdir -p "$venv/source"
cp "$package"/pyproject.toml "$package"/README.md "$package"/depth_hints_store.py "$venv/source/"
"$venv/bin/python" -m pip install --quiet --no-build-isolation --no-index "$venv/source"
cd "$venv"
"$venv/bin/python" - "$venv" <<'PY'
import os, sys
import depth_hints_store
venv = os.path.realpath(sys.argv[1])
where = os.path.realpath(depth_hints_store.__file__)
assert where.startswith(os.path.join(venv, "lib")), f"imported {where}, not the venv's copy"
assert "HintStore" in dir(depth_hints_store)
print(f"installed: {where}")
PY
"$venv/bin/python" -m pip show depth-hints-store | grep -E '^(Name|Version|Requires):'
