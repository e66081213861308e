#!/usr/bin/env bash
# The install check of docs/python.md: a venv with the system's site packages (Debian's numpy),
# `pip install --no-build-isolation` of the source tree offline (--no-index: nothing is
# downloaded), and `import facet` from a folder outside the tree.
# Usage: install_check.sh PYTHON SOURCE_DIR   (FACET_BUILD_DIR: the build folder to reuse)
set -euo pipefail
unset PYTHONPATH  # the import below must find the installed package, not a build folder
python=$1
source_dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$python" -m venv --system-site-packages "$tmp/venv"
PIP_DISABLE_PIP_VERSION_CHECK=1 "$tmp/venv/bin/pip" install --no-build-isolation --no-index -q "$source_dir"
cd "$tmp"
"$tmp/venv/bin/python" - "$tmp" <<'PY'
import pathlib, sys
import facet
where = pathlib.Path(facet.__file__).resolve()
assert str(where).startswith(str(pathlib.Path(sys.argv[1]).resolve() / "venv")), where
mesh = facet.generate("quad-grid", resolution=4)
planar, report = facet.planarize(mesh)
assert report["quality"]["verified_max_planarity"] < 1e-9
assert callable(facet.zome.approx) and callable(facet.zome.panel)
print(f"facet {facet.__version__} installed in {where.parent}")
PY
