#!/usr/bin/env bash
# Kill-and-resume stress run (issue 14): `cosim run` on the contact example (a 3x3x3 block) cut
# into 40 steps,
# a checkpoint every 3, killed with SIGKILL at random moments (uniform in [0.05, MAX] s after
# each start, so also during checkpoint and output writes) and resumed until it finishes;
# then every output is compared byte for byte with an uninterrupted run.
#   tests/kill_resume_stress.sh [KILLS=25] [MAX=2.0]   (MAX: about a third of the uninterrupted run)
# Prints the kills, the resumes that found a checkpoint and the comparison; exit 1 on any
# difference. Not part of ctest (random timing); the deterministic kill tests are
# RunCliTest.KilledRunsResumeToTheUninterruptedResultBitwise and
# TrialCliTest.KilledCoSimulationResumesToTheUninterruptedResultBitwise.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${COSIM_EXE:-$here/build/cosim}"
kills="${1:-25}"
max="${2:-2.0}"
dir="$(mktemp -d "${TMPDIR:-/tmp}/cosim_kill_stress_XXXXXX")"
trap 'rm -rf "$dir"' EXIT
sed -e 's/dt="0.25" dt_min="1e-3" dt_max="0.25"/dt="0.025" dt_min="1e-3" dt_max="0.025"/' \
    -e 's/every="1"/every="3"/' -e 's/nx="6" ny="6" nz="4"/nx="3" ny="3" nz="3"/' \
    "$here/examples/contact/sphere_indentation.xml" > "$dir/p.xml"
grep -q 'dt="0.025"' "$dir/p.xml" || { echo "stress: the example's step line changed" >&2; exit 2; }
cmd=("$exe" run "$dir/p.xml" --checkpoint 3 --threads 2 --quiet)
t0=$(date +%s)
"${cmd[@]}" --out "$dir/ref" > "$dir/ref.log" 2>&1
echo "uninterrupted run: $(( $(date +%s) - t0 )) s"
out="$dir/run"
k=0 resumed=0 fresh=0
"${cmd[@]}" --out "$out" >> "$dir/run.log" 2>&1 &
pid=$!
while :; do
  sleep "$(awk -v m="$max" -v s="$RANDOM" 'BEGIN { srand(s); print 0.05 + rand() * (m - 0.05) }')"
  if ! kill -0 "$pid" 2> /dev/null; then
    wait "$pid" && rc=0 || rc=$?
    [ "$rc" -eq 0 ] || { echo "stress: the run exited $rc (not killed by us)" >&2; cat "$dir/run.log" >&2; exit 1; }
    [ "$k" -ge "$kills" ] && break
    rm -rf "$out"  # finished before enough kills: start the run again
    "${cmd[@]}" --out "$out" >> "$dir/run.log" 2>&1 &
    pid=$!
    continue
  fi
  [ "$k" -ge "$kills" ] && continue  # enough kills: let it finish
  kill -9 "$pid"; wait "$pid" 2> /dev/null || true
  k=$((k + 1))
  if [ -f "$out/checkpoint.bin" ]; then
    resumed=$((resumed + 1)); "${cmd[@]}" --resume "$out" >> "$dir/run.log" 2>&1 &
  else
    fresh=$((fresh + 1)); "${cmd[@]}" --out "$out" >> "$dir/run.log" 2>&1 &
  fi
  pid=$!
done
echo "kills: $k, resumed from a checkpoint $resumed times, restarted fresh $fresh times (killed before the first checkpoint)"
status=0 n=0
for f in "$dir/ref"/*; do
  name=$(basename "$f")
  case "$name" in summary.txt|checkpoint.bin) continue ;; esac
  n=$((n + 1))
  cmp -s "$f" "$out/$name" || { echo "DIFFERS: $name"; status=1; }
done
for f in "$out"/*; do
  name=$(basename "$f")
  [ -e "$dir/ref/$name" ] || [ "$name" = checkpoint.bin ] || { echo "STRAY: $name"; status=1; }
done
[ "$status" -eq 0 ] && echo "all $n outputs byte-identical to the uninterrupted run"
exit "$status"
