<?xml version="1.0"?>
<!-- Force-length, coarse mesh (about 2 minutes). Units: mm, MPa, N, s.
     Run:  cosim experiment run examples/force_length/spindle_coarse.xml --out out/fl_coarse -->
<cosim_experiment type="force-length">
  <spindle length="100" tendon_length="8" belly_radius="20" tendon_radius="18"
           n_cross="2" n_tendon="1" n_belly="8"/>
  <muscle calibrate_force="410.7"/>
  <stretches from="0.5" to="1.5" step="0.05"/>
  <cylinder radius="10" length="40" n_cross="2" n_axial="4"/>
</cosim_experiment>
