#!/usr/bin/env bash
# cosim demo: builds (via scripts/setup.sh, which installs what is missing) and
# runs the main jobs on the bundled data, then writes a summary.
#   scripts/demo.sh [OUTDIR]      (default: results/demo)
# 1. FE verification: nearly incompressible uniaxial block vs its closed form,
#    3D Cook's membrane (Tet10 mixed element).
# 2. Inverse kinematics of OpenSim's bone-pin shoulder abduction trial with
#    cosim's Simbody IK, compared coordinate by coordinate with OpenSim's own
#    IK result for the same trial.
# 3. The study's force-length experiment (coarse, calibrated tau_max), with
#    Table 1's Ogden numbers read classically and as FEBio coefficients, after
#    a strong-ellipticity check of both readings (cosim material check).
# 4. The study's transverse-loading experiment (coarse).
# 5. The shoulder trials up to the FE model (skeleton, cycle, EMG), with their reports.
# 6. The co-simulation on the coarse shoulder model: the isometric activation sweep
#    at q_ref, 50 % against 0 %, with the report's comparison.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
out="${1:-$here/results/demo}"
mkdir -p "$out"
if [ ! -x build/cosim ]; then "$here/scripts/setup.sh"; else cmake --build build -j "$(nproc)" >/dev/null; fi
cosim="$here/build/cosim"
summary="$out/summary.txt"
: > "$summary"
say() { printf '%s\n' "$*" | tee -a "$summary"; }

say "cosim demo ($(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores)"
say ""
say "== 1a. Uniaxial stretch 1.5 of a nearly incompressible neo-Hookean block (Tet10, K/mu = 1e3)"
"$cosim" run examples/uniaxial_block.xml --out "$out/uniaxial" --quiet > "$out/uniaxial.log" 2>&1
fx=$(tail -n 1 "$out/uniaxial/reactions_xmax.csv" | awk -F, '{print $2}')
# Closed form: F = diag(l,t,t); lateral stress-free fixes t (bisection); reaction = sigma_xx t^2 A0.
closed=$(awk 'BEGIN{mu=1;K=1000;l=1.5;A0=100;lo=0.5;hi=1.2;
  for(i=0;i<200;i++){t=(lo+hi)/2; J=l*t*t; I1=l*l+2*t*t; s=mu*J^(-5/3)*(t*t-I1/3)+K*log(J)/J;
    if(s>0) hi=t; else lo=t}
  J=l*t*t; I1=l*l+2*t*t; sx=mu*J^(-5/3)*(l*l-I1/3)+K*log(J)/J; printf "%.10g", sx*t*t*A0}')
say "   reaction on the pulled face: cosim $fx N, closed form $closed N"
awk -v a="$fx" -v b="$closed" 'BEGIN{printf "   relative difference %.2e\n", (a-b)/b}' | tee -a "$summary"
say "   fields: $out/uniaxial/uniaxial_block.pvd (open in ParaView)"
say ""
say "== 1b. 3D Cook's membrane, nearly incompressible neo-Hookean (Tet10 mixed element)"
"$cosim" run examples/cooks_membrane.xml --out "$out/cooks" --quiet > "$out/cooks.log" 2>&1
grep -E "^(completed|max \|u\||reaction)" "$out/cooks/summary.txt" 2>/dev/null | sed 's/^/   /' | tee -a "$summary" || true
say "   fields: $out/cooks/cooks_membrane.pvd"
say ""
say "== 2. Marker IK of OpenSim's bone-pin shoulder abduction trial (every 5th frame, 381 frames)"
td=multibody/testdata
mkdir -p "$out/ik"
t0=$(date +%s.%N)
"$cosim" ik --model $td/subject1_abdbonepin.osim --markers $td/abdbonepin_every5th.trc \
  --setup $td/setup_ik_abdbonepin.xml --out "$out/ik/abdbonepin_ik.mot" > "$out/ik.log" 2>&1 || { cat "$out/ik.log"; exit 1; }
t1=$(date +%s.%N)
grep -E "^solved" "$out/ik.log" | sed 's/^/   /' | tee -a "$summary"
awk -v a="$t0" -v b="$t1" 'BEGIN{printf "   wall time %.2f s (model load + IK)\n", b-a}' | tee -a "$summary"
say "   RMS difference to OpenSim's IK result (rotations deg, translations mm):"
awk '
  FNR==1 { inbody=0; file++ }
  /^endheader/ { inbody=1; hdr=1; next }
  inbody && hdr { for(i=1;i<=NF;i++) col[file,i]=$i; ncol[file]=NF; hdr=0; next }
  inbody { row[file]++; for(i=1;i<=NF;i++) val[file,row[file],col[file,i]]=$i }
  END {
    for(i=2;i<=ncol[1];i++){ c=col[1,i]; s=0; n=0;
      for(r=1;r<=row[1]&&r<=row[2];r++){ if(((2,r,c) in val)){ d=val[1,r,c]-val[2,r,c]; s+=d*d; n++ } }
      if(n>0){ rms=sqrt(s/n); if(c ~ /_t[xyz]$/) printf "     %-22s %.3f mm\n", c, rms*1000; else printf "     %-22s %.3f deg\n", c, rms } }
  }' "$out/ik/abdbonepin_ik.mot" $td/std_subject1_abdbonepin_IK_every5th.mot | tee -a "$summary"
say ""
# Experiments: exit 0 = all points converged, 3 = results written but some
# points did not converge (listed in the summary), anything else = failure.
run_experiment() {  # FILE OUTDIR LOG
  local rc=0
  "$cosim" experiment run "$1" --out "$2" > "$3" 2>&1 || rc=$?
  case $rc in
    0) ;;
    3) say "   (some points did not converge; they are listed in $2/summary.txt)" ;;
    *) say "   experiment failed (exit $rc): see $3"; return 1 ;;
  esac
}
say "== 3. Force-length experiment of the study (coarse fusiform quarter model + homogeneous cylinder)"
if run_experiment examples/force_length/spindle_coarse.xml "$out/force_length" "$out/force_length.log"; then
  { grep -v "note:" "$out/force_length.log" | sed -n '1,24p'; grep -E "NOT CONVERGED" "$out/force_length.log" | cut -c1-110;
    grep -E "max \|FE" "$out/force_length.log"; } | sed 's/^/   /' | tee -a "$summary"
fi
say ""
say "   Strong ellipticity of Table 1's muscle under both readings (cosim material check):"
for reading in classic febio; do
  rc=0
  "$cosim" material check --preset muscle --ogden-convention "$reading" > "$out/material_check_$reading.txt" 2>&1 || rc=$?
  if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then say "   material check failed (exit $rc): see $out/material_check_$reading.txt"; fi
  grep -E "^preset|fibre" "$out/material_check_$reading.txt" | sed 's/^/   /' | tee -a "$summary"
done
say "   The same sweep with the FEBio reading (strongly elliptic on those paths):"
if run_experiment examples/force_length/spindle_coarse_febio.xml "$out/force_length_febio" "$out/force_length_febio.log"; then
  { grep -v "note:" "$out/force_length_febio.log" | awk '/^homogeneous/{exit} NR >= 4';
    grep -E "NOT CONVERGED" "$out/force_length_febio.log" | cut -c1-110; } | sed 's/^/   /' | tee -a "$summary"
fi
say ""
say "== 4. Transverse loading of the study (coarse half spindle, rigid cylinder indenter, 6-24 % of F_iso)"
if run_experiment examples/transverse/transverse_coarse.xml "$out/transverse" "$out/transverse.log"; then
  sed -n '/^[0-9]* Tet10/,$p' "$out/transverse.log" | sed 's/^/   /' | tee -a "$summary"
  say "   (the study: about -15 % at 24 %; see examples/README.md for why cosim finds less)"
fi
say ""
say "== 5. The shoulder trials up to the FE model (skeleton, cycle, EMG; cosim trial run --dry-run)"
say "   (a whole FE cycle does not run yet on the coarse model: coupling/TRIAL_FORMAT.md, Status)"
for trial in box_lift propulsion; do
  if "$cosim" trial run examples/$trial/$trial.xml --out "$out/$trial" --dry-run --quiet > "$out/$trial.log" 2>&1; then
    grep -E "cycle|scale '|IK " "$out/$trial/summary.txt" | sed 's/^/   /' | tee -a "$summary"
    # The run's HTML page (EMG, activation, joint angles; no FE outputs in a dry run).
    if "$cosim" trial report "$out/$trial" --no-snapshots >> "$out/$trial.log" 2>&1; then
      say "   report: $out/$trial/report/report.html"
    else
      say "   $trial: report FAILED (see $out/$trial.log)"; exit 1
    fi
  else
    say "   $trial: FAILED (see $out/$trial.log)"; exit 1
  fi
done
say ""
say "== 6. The co-simulation on the coarse shoulder model: the study's isometric activation sweep at q_ref"
say "   (box_lift_fv.xml: Wu skeleton, its reference pose, Hill force-velocity; every muscle ramped to 50 %"
say "   in 0.1 s and held 0.5 s, with muscle-bone and muscle-muscle contact; against the same at 0 %)"
iso_ok=1
for A in 0 0.5; do
  if ! "$cosim" trial run examples/box_lift/box_lift_fv.xml --out "$out/isometric_$A" --isometric "$A" --at-reference \
       --hold 0.5 --quiet > "$out/isometric_$A.log" 2>&1; then
    say "   isometric $A: FAILED (see $out/isometric_$A.log)"; iso_ok=0
  fi
done
if [ "$iso_ok" = 1 ]; then
  head -n 1 "$out/isometric_0.5/summary.txt" | sed 's/^/   /' | tee -a "$summary"
  if "$cosim" trial report "$out/isometric_0.5" --compare "$out/isometric_0" >> "$out/isometric_0.5.log" 2>&1; then
    say "   report with the comparison against 0 % (lines of action, envelopes, stresses): $out/isometric_0.5/report/report.html"
    say "   (the study: up to 5 mm between lines of action at high activation; examples/README.md has the sweep 0-100 %)"
  else
    say "   report FAILED (see $out/isometric_0.5.log)"; exit 1
  fi
else
  exit 1
fi
say ""
say "Results are in $out (summary: $summary)."
