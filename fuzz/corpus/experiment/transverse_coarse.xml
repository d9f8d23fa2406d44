<?xml version="1.0"?>
<!-- Transverse loading, coarse mesh. Units: mm, MPa, N, s.
     Run:  cosim experiment run examples/transverse/transverse_coarse.xml --out out/tr_coarse -->
<cosim_experiment type="transverse">
  <spindle n_cross="2" n_belly="8"/>
  <muscle calibrate_force="410.7"/>
  <loads percent="6 12 18 24"/>
</cosim_experiment>
