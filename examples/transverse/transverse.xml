<?xml version="1.0"?>
<!-- Transverse loading after Siebert et al. (REFERENCE.md section 1 (b)), default mesh.
     Units: mm, MPa, N, s.  Run:  cosim experiment run examples/transverse/transverse.xml --out out/tr -->
<cosim_experiment type="transverse">
  <spindle length="100" tendon_length="8" belly_radius="20" tendon_radius="18"
           n_cross="3" n_tendon="1" n_belly="12"/>
  <muscle calibrate_force="410.7"/>
  <indenter radius="10" penalty_factor="10" penetration_tol="0.02" indent_step="1"/>
  <loads percent="6 12 18 24"/>
  <activation dt="0.001" ramp="0.03" gamma="0.7" settle_tol="1e-4" hold_max="0.5"/>
</cosim_experiment>
