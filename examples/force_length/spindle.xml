<?xml version="1.0"?>
<!-- Force-length of the fusiform muscle (REFERENCE.md section 1 (a)), default mesh.
     Units: mm, MPa, N, s.  Run:  cosim experiment run examples/force_length/spindle.xml --out out/fl -->
<cosim_experiment type="force-length">
  <spindle length="100" tendon_length="8" belly_radius="20" tendon_radius="18"
           n_cross="3" n_tendon="1" n_belly="12"/>
  <muscle calibrate_force="410.7"/>          <!-- Wu model SUPSP; tau_max from the belly section -->
  <stretches from="0.5" to="1.5" step="0.05"/>
  <max_stretch_step value="0.0125"/>
  <cylinder radius="10" length="40" n_cross="3" n_axial="6"/>
  <activation dt="0.001" ramp="0.03" gamma="0.7" settle_tol="1e-4" hold_max="0.5"/>
</cosim_experiment>
