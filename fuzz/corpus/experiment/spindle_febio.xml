<?xml version="1.0"?>
<!-- Force-length of the fusiform muscle, default mesh, with Table 1's Ogden numbers read in
     the FEBio convention (W = sum c_i/m_i^2 (...), mu0 = 0.0456 MPa for the muscle). Read
     classically (spindle.xml) the matrix is not strongly elliptic below a stretch of ~0.72 in
     plane-strain compression and above ~1.36 in uniaxial tension, and those stretches do not
     converge; read this way it is strongly elliptic there (cosim material check).
     Units: mm, MPa, N, s.  Run:  cosim experiment run examples/force_length/spindle_febio.xml --out out/fl -->
<cosim_experiment type="force-length">
  <spindle length="100" tendon_length="8" belly_radius="20" tendon_radius="18"
           n_cross="3" n_tendon="1" n_belly="12"/>
  <muscle calibrate_force="410.7" ogden_convention="febio"/>
  <stretches from="0.5" to="1.5" step="0.05"/>
  <max_stretch_step value="0.0125"/>
  <cylinder radius="10" length="40" n_cross="3" n_axial="6"/>
  <activation dt="0.001" ramp="0.03" gamma="0.7" settle_tol="1e-4" hold_max="0.5"/>
</cosim_experiment>
