#!/usr/bin/env bash
# Installs the Debian packages facet needs. Idempotent: a no-op when all are present;
# runs `apt-get update` once, and only when something is missing.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev            # dense/sparse linear algebra
  libopenmesh-dev          # PolyMesh/TriMesh and mesh I/O
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev  # AABB trees, exact predicates, VSA
  coinor-libipopt-dev      # Ipopt 3.11 with MUMPS (QCQP solver of Part I/II)
  libmumps-seq-dev         # MUMPS itself, used directly by the VTPI Newton path
  libsuitesparse-dev       # CHOLMOD: supernodal Cholesky of the points-only Newton system, and METIS
                           # (CHOLMOD links it) for the pivot order of its MUMPS KKT factorization
  libopenblas0-pthread     # optimized BLAS for MUMPS (see shared/notes/measurements.md)
  libcli11-dev             # argument parsing
  nlohmann-json3-dev       # reports, .zome.json
  libgtest-dev             # unit tests
  python3-dev pybind11-dev python3-pybind11 python3-numpy  # the Python package (python/)
  python3-pytest           # its tests (run by make test)
  python3-setuptools python3-wheel python3-venv  # pip install --no-build-isolation . into a venv
  python3-matplotlib       # examples/python/planarize_plot.py
)
# `facet view`: node and npm build the page's script (three.js and esbuild from npm, pinned by
# web/package-lock.json), chromium runs its browser test. Asked for by command, not package: a
# node from another source (e.g. NodeSource, which brings its own npm) is kept.
command -v node >/dev/null || PACKAGES+=(nodejs)
command -v npm >/dev/null || PACKAGES+=(npm)
command -v chromium >/dev/null || PACKAGES+=(chromium)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The page script's npm packages, pinned by web/package-lock.json, into the npm cache and
# web/node_modules, so that the build (which runs `npm ci --prefer-offline`) works offline.
npm_ci() {
  local web
  web="$(dirname "$(realpath "$0")")/../web"
  if command -v npm >/dev/null && [ -f "$web/package-lock.json" ] &&
     { [ ! -f "$web/node_modules/.package-lock.json" ] ||
       [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; }; then
    echo "facet deps: npm ci in web/" >&2
    (cd "$web" && npm ci --no-audit --no-fund --loglevel=error >&2)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  npm_ci
  exit 0
fi

echo "facet deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
npm_ci
