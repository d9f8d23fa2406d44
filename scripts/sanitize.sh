#!/usr/bin/env bash
# The sanitizer job: the fast unit tests built with AddressSanitizer + UndefinedBehavior-
# Sanitizer (-fno-sanitize-recover=all: any report aborts the test binary) in build-asan/,
# run one binary after the other. Exits non-zero on any failure or report.
# build-asan/ is a clang 14 build that also has the libFuzzer targets (COSIM_BUILD_FUZZERS):
# the CI fuzzing smoke run uses it (COSIM_FUZZ_BUILD=build-asan fuzz/run.sh --smoke), so the
# instrumented libraries are compiled once, not twice (the CI time budget).
#   scripts/sanitize.sh              the CI subset (below)
#   scripts/sanitize.sh fem_tests    other test executables
# CI subset: the readers and writers (mocap_tests, fem_io_tests, emg_tests), the model
# readers and kinematics (multibody_tests), the experiment files and CSV writers
# (experiments_tests ExperimentFile.* ExperimentCsv.*) and the FE core unit tests
# (fem_tests, without the 12 whole-solve tests listed below). Not in it: the end-to-end integration_tests (whole solver runs and the CLI,
# minutes each under ASan), meshing_tests (TetGen model builds) and coupling_tests (CVODE
# runs), which the normal build runs.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(mocap_tests fem_io_tests emg_tests multibody_tests experiments_tests fem_tests)
jobs="${COSIM_JOBS:-$(nproc)}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
export CCACHE_NOHASHDIR=1  # -g objects: do not key on the build folder (build-asan and build-fuzz share)
if [ ! -f build-asan/CMakeCache.txt ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DCOSIM_BUILD_FUZZERS=ON \
    -DCOSIM_BUILD_BENCH=OFF -DCOSIM_WITH_PETSC=OFF >/dev/null
fi
start=$(date +%s)
cmake --build build-asan -j "$jobs" --target "${targets[@]}"
echo "sanitize: built in $(( $(date +%s) - start )) s"
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
status=0
for t in "${targets[@]}"; do
  filter="*"
  [ "$t" = experiments_tests ] && filter="ExperimentFile*:ExperimentCsv*"
  # fem_tests without its whole-solve tests that take over 1 s in Release (together
  # 80 of its 95 s; under ASan + UBSan at -O1 the full binary ran over 17 min).
  [ "$t" = fem_tests ] && filter="-Contact.HertzSphereIndentation:CooksMembraneTest.*:*AttachedEnd*:\
FiberFieldTest.CurvedTubeConvergesToTheExactDirection:SolverTest.TorsionReactionsAreInEquilibrium:\
Convergence.EnergyCriterionAloneGivesTheAnswer:Contact.NonMatchingPatchTestTransmitsUniformPressure:\
Contact.TangentMatchesFiniteDifferencesDeformableTwoPass:Contact.StripDraggedAroundRigidCylinderSlides:\
*DynamicStepLoad*:SolverTest.ViscousStabilizationIsFirstOrderAndRelaxesToEquilibrium"
  t0=$(date +%s)
  if (cd build-asan && "./$t" --gtest_filter="$filter" --gtest_brief=1 > "$t.asan.log" 2>&1); then
    echo "sanitize: $t passed ($(( $(date +%s) - t0 )) s)"
  else
    status=1
    echo "sanitize: $t FAILED ($(( $(date +%s) - t0 )) s); last lines of build-asan/$t.asan.log:"
    tail -40 "build-asan/$t.asan.log"
  fi
done
echo "sanitize: total $(( $(date +%s) - start )) s"
exit $status
