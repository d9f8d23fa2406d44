#!/usr/bin/env bash
# Builds the libFuzzer targets in build-fuzz/ (or $COSIM_FUZZ_BUILD; clang, ASan + UBSan) and
# runs them one at a time, niced. See fuzz/README.md.
#   fuzz/run.sh                      every target, 600 s or 5,000,000 executions each
#   fuzz/run.sh -t 60 trc c3d        these targets, 60 s each
#   fuzz/run.sh --smoke              every target for 5 s (the CI smoke run)
# Each run: build-fuzz/fuzz-work/<t>/ is the growing corpus (seeded from fuzz/corpus/<t>/),
# build-fuzz/fuzz-logs/<t>.log the libFuzzer log, build-fuzz/fuzz-artifacts/ any crash,
# leak or timeout input. The summary (one line per target) goes to stdout and
# build-fuzz/fuzz-logs/summary.txt. Exits non-zero if any target found a problem.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
seconds=600
runs=5000000
nice_level=15
seed=0          # 0: libFuzzer picks one (exploration); the smoke run fixes it so CI repeats itself
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    -t) seconds="$2"; shift 2 ;;
    -n) runs="$2"; shift 2 ;;
    --smoke) seconds=5; seed=1; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all=(c3d trc sto emg_csv emg_xml gmsh vtu tetgen stl obj vtp problem feb checkpoint experiment osim urdf model_config)
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

build="${COSIM_FUZZ_BUILD:-build-fuzz}"   # build-asan in CI (scripts/sanitize.sh made it)
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
export CCACHE_NOHASHDIR=1  # -g objects: do not key on the build folder (build-asan and build-fuzz share)
cxx="${COSIM_FUZZ_CXX:-clang++-14}"
cc="${COSIM_FUZZ_CC:-clang-14}"
command -v "$cxx" >/dev/null || { echo "fuzz: $cxx not found (scripts/setup.sh installs clang-14)" >&2; exit 2; }
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCOSIM_BUILD_FUZZERS=ON -DCOSIM_BUILD_TESTS=OFF \
    -DCOSIM_BUILD_BENCH=OFF -DCOSIM_WITH_PETSC=OFF >/dev/null
fi
nice -n "$nice_level" cmake --build "$build" -j "${COSIM_JOBS:-1}" --target fuzzers >/dev/null

mkdir -p $build/fuzz-logs $build/fuzz-artifacts
summary=$build/fuzz-logs/summary.txt
status=0
for t in "${targets[@]}"; do
  exe=$build/fuzz/${t}_fuzz
  [ -x "$exe" ] || { echo "fuzz: no target $t" >&2; exit 2; }
  work=$build/fuzz-work/$t
  mkdir -p "$work"
  max_len=8192
  case "$t" in c3d|gmsh|vtu|vtp|osim|feb|stl) max_len=65536 ;; esac
  log=$build/fuzz-logs/$t.log
  start=$(date +%s)
  set +e
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    nice -n "$nice_level" "$exe" "$work" "fuzz/corpus/$t" -max_total_time="$seconds" -runs="$runs" -seed="$seed" \
    -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=256 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz-artifacts/$t-" >"$log" 2>&1
  rc=$?
  set -e
  elapsed=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  corpus=$(find "$work" -type f | wc -l)
  result="clean"
  if [ $rc -ne 0 ]; then result="FAILED (exit $rc, see $log)"; status=1; fi
  line=$(printf "%-13s %10s execs %5d s corpus %5d  %s" "$t" "$execs" "$elapsed" "$corpus" "$result")
  echo "$line" | tee -a "$summary"
done
exit $status
