#!/usr/bin/env bash
# Runs the whole cosim test suite (builds first via scripts/setup.sh): the C++ tests, the CLI
# and MPI tests and the Python tests (pytest), all through ctest.
# Exits non-zero on any failure. Extra arguments go to ctest (e.g. -R Ogden).
# Tests write their scratch files into per-test temporary folders, never into build/:
# after ctest, any file the tests created or changed in build/ (other than ctest's own
# Testing/ logs) fails the run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
"$here/scripts/setup.sh"
cd build
stamp=$(mktemp)
trap 'rm -f "$stamp"' EXIT
# The Python tests (python/tests, pytest with /usr/bin/python3) are the ctest test python.pytest:
# it must exist, so that a build without the module cannot pass silently.
# (grep reads the whole list: with -q it would stop at the match, ctest would get SIGPIPE and
# pipefail would report a missing test that is there.)
ctest -N | grep "python.pytest" > /dev/null || { echo "test.sh: the Python module was not built (no python.pytest test)" >&2; exit 1; }
ctest --output-on-failure -j "${COSIM_JOBS:-$(nproc)}" "$@"
left=$(find . -newer "$stamp" -type f -not -path './Testing/*' | head -20)
if [ -n "$left" ]; then
  echo "test.sh: the tests left files in build/ (use cosim::test::ScratchDir, tests/cli_test_util.h):" >&2
  echo "$left" >&2
  exit 1
fi
