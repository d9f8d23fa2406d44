#!/usr/bin/env bash
# End-to-end tests of `cosim sweep` on examples/sweep/activation_sweep.xml (15 cases of about
# 0.2 s). Every run is compared with the serial sweep's summary.csv, byte for byte (each case
# is the same single-threaded `cosim run` whoever runs it, so the numbers are identical).
# Usage: sweep_cli.sh COSIM_EXE SOURCE_DIR MODE [NPROCS]
#   restart   a restarted sweep reruns no finished case, and reruns exactly the unfinished ones
#   mpi N     mpirun -np N gives the serial summary, cases spread over the ranks
#   slurm     --slurm: the scripts are valid bash; the array tasks run by hand
#             (SLURM_ARRAY_TASK_ID) then the merge give the serial summary; submit.sh
#             submits the array and the merge after it (a stand-in sbatch records the calls)
#   errors    a malformed sweep file: exit 1 and a message naming the file and line
# Scratch files in a fresh folder under $TMPDIR (or /tmp), removed when the test passes.
set -euo pipefail
exe=$1 src=$2 mode=$3 np=${4:-2}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d "${TMPDIR:-/tmp}/cosim_sweep_${mode}_XXXXXX")
sweep="$src/examples/sweep/activation_sweep.xml"
fail() { echo "FAIL: $*" >&2; echo "(files kept in $work)" >&2; exit 1; }
serial() {
  "$exe" sweep "$sweep" --out "$work/serial" > "$work/serial.log" 2>&1 || { cat "$work/serial.log"; fail "serial sweep"; }
  [ "$(grep -c '^case_' "$work/serial/summary.csv")" = 15 ] || fail "serial summary has not 15 cases"
  # every case finished with exit 0 and every output is present (no empty cell)
  awk -F, 'NR>1 { if ($4 != "0") bad=1; for (i=1;i<=NF;i++) if ($i == "") bad=1 } END { exit bad }' \
    "$work/serial/summary.csv" || { cat "$work/serial/summary.csv"; fail "a case failed or an output is missing"; }
}
same() { cmp "$work/serial/summary.csv" "$1" || { diff "$work/serial/summary.csv" "$1"; fail "$2: summary differs from the serial one"; }; echo "equal: $2"; }

case "$mode" in
restart)
  serial
  stamp=$(mktemp "$work/stamp.XXXX"); sleep 1.1
  "$exe" sweep "$sweep" --out "$work/serial" > "$work/again.log" 2>&1 || fail "second run"
  [ "$(grep -c 'done earlier (exit 0), skipped' "$work/again.log")" = 15 ] || { cat "$work/again.log"; fail "not every case was skipped"; }
  [ -z "$(find "$work/serial" -name DONE -newer "$stamp")" ] || fail "a DONE marker was rewritten"
  [ -z "$(find "$work/serial" -name 'log.txt' -newer "$stamp")" ] || fail "a finished case was rerun"
  same "$work/serial/summary.csv" "restart with every case done"
  # An interrupted case (no DONE marker, partial outputs) and one never started: both rerun,
  # nothing else.
  cp -r "$work/serial" "$work/partial"
  rm "$work/partial/case_0003/DONE" && echo "garbage" > "$work/partial/case_0003/reactions_zmax.csv"
  rm -r "$work/partial/case_0011" "$work/partial/summary.csv"
  "$exe" sweep "$sweep" --out "$work/partial" > "$work/partial.log" 2>&1 || { cat "$work/partial.log"; fail "restart"; }
  ran=$(grep -E '^cosim sweep: case_[0-9]+ .*: exit' "$work/partial.log" | sed -E 's/^cosim sweep: (case_[0-9]+).*/\1/' | tr '\n' ' ')
  [ "$ran" = "case_0003 case_0011 " ] || { cat "$work/partial.log"; fail "restart ran '$ran', expected case_0003 and case_0011 only"; }
  same "$work/partial/summary.csv" "restart after an interrupted and a missing case"
  # A changed sweep file under the same folder is refused (the cases would mix).
  sed -e 's/values="-2 0 2"/values="-3 0 2"/' -e "s|file=\"active_block.xml\"|file=\"$src/examples/sweep/active_block.xml\"|" \
    "$sweep" > "$work/changed.xml"
  set +e; "$exe" sweep "$work/changed.xml" --out "$work/serial" > "$work/changed.log" 2>&1; rc=$?; set -e
  [ $rc = 1 ] && grep -q "was run with other parameter values" "$work/changed.log" || { cat "$work/changed.log"; fail "a changed sweep was not refused"; }
  ;;
mpi)
  serial
  mpirun -np "$np" "$exe" sweep "$sweep" --out "$work/np$np" > "$work/np$np.log" 2>&1 || { cat "$work/np$np.log"; fail "mpirun -np $np"; }
  grep -q "to run on $np MPI processes" "$work/np$np.log" || { cat "$work/np$np.log"; fail "not distributed"; }
  ranks=$(cat "$work/np$np"/case_*/DONE | grep '^rank ' | sort -u | wc -l)
  [ "$ranks" -ge 2 ] || fail "all cases ran on one rank"
  same "$work/np$np/summary.csv" "mpirun -np $np (cases on $ranks ranks)"
  # A restart under MPI skips everything too.
  mpirun -np "$np" "$exe" sweep "$sweep" --out "$work/np$np" > "$work/np$np.again.log" 2>&1 || fail "mpirun restart"
  grep -q "15 cases, 0 to run" "$work/np$np.again.log" || { cat "$work/np$np.again.log"; fail "mpirun restart reran cases"; }
  ;;
slurm)
  serial
  "$exe" sweep "$sweep" --out "$work/slurm" --slurm --sbatch "--time=00:10:00" --max-parallel 4 > "$work/slurm.log" 2>&1 ||
    { cat "$work/slurm.log"; fail "--slurm"; }
  for s in sweep.sbatch merge.sbatch submit.sh; do bash -n "$work/slurm/$s" || fail "$s is not valid bash"; done
  grep -q '^#SBATCH --array=0-14%4$' "$work/slurm/sweep.sbatch" || fail "array line"
  grep -q '^#SBATCH --time=00:10:00$' "$work/slurm/sweep.sbatch" || fail "extra #SBATCH line"
  # Without a task id the array script refuses to run.
  if env -u SLURM_ARRAY_TASK_ID bash "$work/slurm/sweep.sbatch" > /dev/null 2>&1; then fail "ran without SLURM_ARRAY_TASK_ID"; fi
  for i in $(seq 14 -1 0); do  # any order
    SLURM_ARRAY_TASK_ID=$i bash "$work/slurm/sweep.sbatch" > "$work/task_$i.log" 2>&1 || { cat "$work/task_$i.log"; fail "task $i"; }
  done
  bash "$work/slurm/merge.sbatch" > "$work/merge.log" 2>&1 || { cat "$work/merge.log"; fail "merge"; }
  same "$work/slurm/summary.csv" "Slurm array tasks by hand + merge"
  # submit.sh: the array first, then the merge depending on it (a stand-in sbatch).
  mkdir -p "$work/bin"
  printf '#!/bin/bash\necho "$*" >> "%s/sbatch.calls"\necho "4242;cluster"\n' "$work" > "$work/bin/sbatch"
  chmod +x "$work/bin/sbatch"
  PATH="$work/bin:$PATH" bash "$work/slurm/submit.sh" > "$work/submit.log" 2>&1 || { cat "$work/submit.log"; fail "submit.sh"; }
  sed -n 1p "$work/sbatch.calls" | grep -q -- "--parsable $work/slurm/sweep.sbatch" || { cat "$work/sbatch.calls"; fail "first sbatch call"; }
  sed -n 2p "$work/sbatch.calls" | grep -q -- "--dependency=afterany:4242 $work/slurm/merge.sbatch" || { cat "$work/sbatch.calls"; fail "merge dependency"; }
  # A merge with a case missing says so and exits 3.
  rm "$work/slurm/case_0007/DONE"
  set +e; bash "$work/slurm/merge.sbatch" > "$work/merge2.log" 2>&1; rc=$?; set -e
  [ $rc = 3 ] && grep -q "1 missing" "$work/merge2.log" || { cat "$work/merge2.log"; fail "merge with a missing case"; }
  grep -q '^case_0007,0,0.5,,,,$' "$work/slurm/summary.csv" || { cat "$work/slurm/summary.csv"; fail "missing case row"; }
  ;;
errors)
  printf '<cosim_sweep version="1">\n  <base file="%s"/>\n  <parameters>\n    <parameter name="a" path="activation/@scael" values="1"/>\n  </parameters>\n  <outputs><output name="F" file="reactions_zmax.csv" column="Fz"/></outputs>\n</cosim_sweep>\n' \
    "$src/examples/sweep/active_block.xml" > "$work/bad.xml"
  set +e; "$exe" sweep "$work/bad.xml" --out "$work/out" > "$work/bad.log" 2>&1; rc=$?; set -e
  [ $rc = 1 ] || { cat "$work/bad.log"; fail "exit $rc for a bad path, expected 1"; }
  grep -q "bad.xml:4: <parameter name='a'>: path 'activation/@scael': <cosim_problem/activation> (line .* of .*active_block.xml) has no attribute 'scael'" "$work/bad.log" ||
    { cat "$work/bad.log"; fail "message"; }
  printf '<cosim_sweep version="1">\n  <base file="%s"/>\n  <parameters>\n    <parameter name="a" path="activation/@scale" from="0" to="1" count="-1"/>\n  </parameters>\n</cosim_sweep>\n' \
    "$src/examples/sweep/active_block.xml" > "$work/bad2.xml"
  set +e; "$exe" sweep "$work/bad2.xml" --out "$work/out" > "$work/bad2.log" 2>&1; rc=$?; set -e
  [ $rc = 1 ] && grep -q "bad2.xml:4: <parameter> attribute 'count': expected an integer >= 1, got '-1'" "$work/bad2.log" ||
    { cat "$work/bad2.log"; fail "count message"; }
  set +e; "$exe" sweep "$sweep" > /dev/null 2>&1; rc=$?; set -e
  [ $rc = 2 ] || fail "no --out: exit $rc, expected 2"
  [ ! -e "$work/out" ] || fail "a bad sweep created its output folder"
  echo "errors: exit 1 with file and line"
  ;;
*) fail "unknown mode $mode" ;;
esac
rm -rf "$work"
exit 0
