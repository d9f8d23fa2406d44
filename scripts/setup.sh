#!/usr/bin/env bash
# Installs every Debian package cosim needs (skipping what is present), then
# configures a Release build in build/ and builds it. Idempotent.
#   scripts/setup.sh            install + configure + build
#   COSIM_JOBS=N scripts/setup.sh   parallel build jobs (default: nproc)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

packages=(
  build-essential cmake pkg-config ccache
  libeigen3-dev            # dense/sparse linear algebra (fem)
  libsuitesparse-dev       # CHOLMOD sparse Cholesky (fem)
  libopenblas0-pthread     # optimised BLAS for CHOLMOD's supernodal factorisation
  libtinyxml2-dev          # XML: problem files, .feb, .osim, .vtu
  zlib1g-dev               # zlib: compressed VTU files (fem_io)
  libsimbody-dev           # multibody dynamics, IK (multibody)
  libsundials-dev          # CVODE (coupling: activation dynamics)
  liburdfdom-dev           # URDF models (multibody)
  libtet1.5-dev            # TetGen (tetrahedral meshes in cosim::meshing / cosim model build; AGPL-3.0, never linked into cosim::fem)
  libpetsc-real-dev        # optional PETSc backend: Krylov + AMG (GAMG, hypre), MUMPS, MPI runs
  openmpi-bin              # mpirun: distributed runs and their tests
  libopenmpi-dev           # MPI for `mpirun -np N cosim sweep` (also pulled in by libpetsc-real-dev)
  python3-dev pybind11-dev python3-pybind11  # the Python module `cosim` (python/), for /usr/bin/python3
  python3-numpy            # numpy arrays in and out of the Python module
  python3-pytest           # the Python tests (python/tests, ctest python.pytest)
  python3-matplotlib       # examples/python/activation_sweep.py plots (Agg backend, PNG)
  libgtest-dev googletest  # tests
  libbenchmark-dev         # benchmarks
  clang-14 libclang-rt-14-dev libomp-14-dev  # libFuzzer targets (fuzz/, the CI smoke run): -fsanitize=fuzzer needs clang
  chromium fonts-dejavu-core  # headless browser + its sans-serif: the trial report test renders the page and screenshots it (tests/report_cli_test.cc; the plot layout estimates DejaVu Sans widths)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs="${COSIM_JOBS:-$(nproc)}"
# Paths relative to the checkout in ccache's keys: a clone in another folder (CI) reuses the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
# `python3 -c "import cosim"` for Debian's python (/usr/bin/python3, which has python3-numpy):
# a .pth file in its site-packages names build/python (PYTHONPATH=build/python does the same
# for one shell). Without root or sudo, the user's site-packages instead.
py=/usr/bin/python3
if [ -x "$py" ] && compgen -G "$here/build/python/cosim*.so" > /dev/null; then
  if [ "$(id -u)" -eq 0 ] || sudo -n true 2> /dev/null; then
    site=$("$py" -c 'import site; print(site.getsitepackages()[0])')
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  else
    site=$("$py" -m site --user-site)
    SUDO=""
  fi
  $SUDO mkdir -p "$site"
  echo "$here/build/python" | $SUDO tee "$site/cosim-build.pth" > /dev/null
  "$py" -c "import cosim" || { echo "setup: $py cannot import cosim from $here/build/python" >&2; exit 1; }
  echo "setup: $py imports cosim from $here/build/python ($site/cosim-build.pth)"
fi
echo "setup: build ready in $here/build (CLI: build/cosim)"
