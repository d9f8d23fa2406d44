#!/usr/bin/env bash
# Distributed runs give the serial answer: examples/uniaxial_block.xml (and a
# contact problem) on 1 process with CHOLMOD, then under mpirun with N
# processes (PETSc: MUMPS, and CG + GAMG), comparing the final reaction to a
# relative 1e-8 (the solver tolerances are 1e-8 to 1e-10).
# Usage: mpi_equals_serial.sh COSIM_EXE SOURCE_DIR WORK_DIR NPROCS
# WORK_DIR "tmp": a fresh folder under $TMPDIR (or /tmp), removed when the test passes.
set -euo pipefail
exe=$1 src=$2 work=$3 np=$4
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
remove_work=0
if [ "$work" = tmp ]; then
  work=$(mktemp -d "${TMPDIR:-/tmp}/cosim_mpi_np${np}_XXXXXX")
  remove_work=1
fi
rm -rf "$work" && mkdir -p "$work"
compare() {  # compare the last rows of two reaction CSVs, every column
  awk -F, -v tol=1e-8 'NR==FNR {if ($0 !~ /^#|^time/) a=$0; next} $0 !~ /^#|^time/ {b=$0}
    END {n=split(a, x, ","); split(b, y, ","); bad=0; scale=0;
         for (i=2;i<=n;i++) {v=(x[i]<0?-x[i]:x[i]); if (v>scale) scale=v}
         for (i=1;i<=n;i++) {d=x[i]-y[i]; if (d<0) d=-d; if (d > tol*scale) bad=1}
         if (bad) {print "DIFFER:\n  " a "\n  " b; exit 1} else print "equal: " b}' "$1" "$2"
}
"$exe" run "$src/examples/uniaxial_block.xml" --out "$work/serial" --quiet > "$work/serial.log"
for solver in "" "--linear-solver petsc --krylov cg --preconditioner gamg --linear-rtol 1e-10"; do
  tag=$(echo "np$np $solver" | tr -c 'a-z0-9\n' '_')
  mpirun -np "$np" "$exe" run "$src/examples/uniaxial_block.xml" --out "$work/$tag" --quiet $solver > "$work/$tag.log" 2>&1 ||
    { cat "$work/$tag.log"; exit 1; }
  grep -q "distributed run on $np processes" "$work/$tag.log" || { echo "not distributed:"; cat "$work/$tag.log"; exit 1; }
  compare "$work/serial/reactions_xmax.csv" "$work/$tag/reactions_xmax.csv"
done
# Contact (rigid sphere on a block): the contact force and reaction.
"$exe" run "$src/examples/contact/sphere_indentation.xml" --out "$work/contact_serial" --quiet > /dev/null
mpirun -np "$np" "$exe" run "$src/examples/contact/sphere_indentation.xml" --out "$work/contact_np" --quiet > "$work/contact.log" 2>&1 ||
  { cat "$work/contact.log"; exit 1; }
for f in "$work"/contact_serial/reactions_*.csv; do
  compare "$f" "$work/contact_np/$(basename "$f")"
done
[ "$remove_work" = 1 ] && rm -rf "$work"
exit 0
