#!/usr/bin/env bash
# cosim and DOLFINx side by side on the same block (bench/README.md): whole-process wall
# time, Newton iterations and the reaction Rz, at equal cores (cosim: 1 or 2 threads;
# DOLFINx: 1 or 2 MPI processes). Needs python3-dolfinx (Debian) and ../shared/peers.
#   bench/peers/side_by_side.sh [N ...]      (default: 10 16 -> 27,783 and 107,811 dofs)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cosim="$here/build/cosim"
peer="${COSIM_PEERS:-$here/../shared/peers}/dolfinx_block.py"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
wall() { local t0 t1; t0=$(date +%s.%N); "$@" > "$work/out.txt" 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
printf "%-6s %-34s %8s %8s %18s\n" N run wall_s iters Rz_N
for n in "${@:-10 16}"; do
  for n1 in $n; do
    sed "s/@N@/$n1/g" "$here/bench/peers/block.xml.in" > "$work/block.xml"
    for threads in 1 2; do
      for method in "newton tangent" "bfgs extrapolate"; do
        set -- $method
        w=$(wall env OMP_NUM_THREADS=$threads "$cosim" run "$work/block.xml" --out "$work/o" --method "$1" --predictor "$2")
        rz=$(awk -F, 'NR>1 {v=$4} END {print v}' "$work/o/reactions_zmax.csv")
        it=$(grep -o "[0-9]* Newton iterations" "$work/out.txt" | head -1 | awk '{print $1}')
        printf "%-6s %-34s %8.2f %8s %18s\n" "$n1" "cosim $1+$2, $threads thread(s)" "$w" "${it:-?}" "$rz"
      done
    done
    py="${COSIM_PEER_PYTHON:-/usr/bin/python3}"   # Debian's python, where python3-dolfinx lives
    if [ -f "$peer" ] && "$py" -c "import dolfinx" 2>/dev/null; then
      sed "s/n, L = 10, 10.0/n, L = $n1, 10.0/" "$peer" > "$work/peer.py"
      for np in 1 2; do
        w=$(wall mpirun -np $np "$py" "$work/peer.py")
        line=$(grep "newton iterations" "$work/out.txt")
        printf "%-6s %-34s %8.2f %8s %18s\n" "$n1" "DOLFINx+MUMPS, $np process(es)" "$w" \
          "$(echo "$line" | awk '{print $5}')" "$(echo "$line" | awk '{print $7}')"
      done
    fi
  done
done
