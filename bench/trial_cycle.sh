#!/usr/bin/env bash
# Wall time of the co-simulation on a shoulder model (coarse by default; the default resolution
# with examples/box_lift/box_lift_fv_default.xml): a trial run for its
# positioning and the first N cycle steps, then the figures that decide a cycle's cost.
#   bench/trial_cycle.sh [TRIAL.xml] [N] [extra cosim trial run options]
#   bench/trial_cycle.sh examples/box_lift/box_lift.xml 10 --no-contact
# Prints: the positioning time, seconds per 25 ms (or the file's dt) cycle step, FE
# sub-steps, Newton iterations and factorisations per step, the phase breakdown of the
# summary (skeleton, EMG, activation, poses, assembly, factorisation, solves, outputs), and
# the projected time of the whole cycle from the measured steps, and the peak resident memory.
# Figures are of the machine it runs on; nothing is asserted.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
trial="${1:-examples/box_lift/box_lift.xml}"
n="${2:-10}"
shift $(( $# >= 2 ? 2 : $# ))
exe="${COSIM_EXE:-build/cosim}"
[ -x "$exe" ] || { echo "trial_cycle: $exe not built (scripts/setup.sh)" >&2; exit 2; }
out="$(mktemp -d "${TMPDIR:-/tmp}/cosim_trial_cycle_XXXXXX")"
trap 'rm -rf "$out"' EXIT
log="$out/run.log"
start=$(date +%s.%N)
"$exe" trial run "$trial" --out "$out/run" --max-steps "$n" --checkpoint 0 "$@" > "$log" 2>&1 || true
end=$(date +%s.%N)
echo "trial: $trial, first $n cycle steps, options: ${*:-none}; $(nproc) cores, $(uname -n)"
grep -E "^mesh:|^active run|^passive run|^isometric" "$log" || true
awk -v total="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" '
  function secs(s,   a, n, i, v) {  # "1 h 02 min", "3 min 12 s", "4.2 s" -> seconds
    n = split(s, a, " "); v = 0
    for (i = 1; i < n; i += 2) v += a[i] * (a[i+1] == "h" ? 3600 : a[i+1] == "min" ? 60 : 1)
    return v }
  /^step [0-9]+\// {
    split($2, f, "/"); k = f[1]; of = f[2]
    match($0, /substeps [0-9]+/); sub_ += substr($0, RSTART + 9, RLENGTH - 9)
    match($0, /iterations [0-9]+/); it += substr($0, RSTART + 11, RLENGTH - 11)
    match($0, /factorisations [0-9]+/); fa += substr($0, RSTART + 15, RLENGTH - 15)
    match($0, /elapsed .* ETA/); e = secs(substr($0, RSTART + 8, RLENGTH - 12))
    if (k == 1) e1 = e
    last = e; steps = k
  }
  END {
    if (steps < 2) { print "fewer than 2 cycle steps converged: see the log"; exit 1 }
    per = (last - e1) / (steps - 1)
    printf "positioning and the first step: %.1f s; then %.2f s per cycle step (steps 2-%d)\n", e1, per, steps
    printf "per step: %.1f FE sub-steps, %.1f Newton iterations, %.1f factorisations\n", sub_ / steps, it / steps, fa / steps
    printf "projected cycle (%d steps): %.0f s (%.1f min) after positioning; whole process so far %.0f s\n", of, per * of, per * of / 60, total
  }' "$log"
grep -E "^[a-z_]+: (completed|stopped|FAILED)" "$log" | sed 's/^/summary: /'
grep -h "^peak memory" "$out/run/summary.txt" 2>/dev/null | sed 's/^/summary: /' || true
