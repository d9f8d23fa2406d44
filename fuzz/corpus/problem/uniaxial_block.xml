<?xml version="1.0"?>
<!-- Uniaxial tension of a nearly incompressible neo-Hookean block.
     Octant model of a 20 x 20 x 20 mm block: the 10 x 10 x 10 mm block
     [0,10]^3 with symmetry planes x = 0, y = 0, z = 0; the face x = 10 is
     pulled to x = 15 (stretch 1.5) over 10 steps.
     Closed form (homogeneous, uniaxial stress): F = diag(l, t, t), J = l t^2,
       sigma_xx = mu J^(-5/3) (l^2 - t^2),
       p = K ln(J) / J = mu J^(-5/3) (l^2 - t^2) / 3   (fixes t),
       reaction on xmax = sigma_xx t^2 A0, A0 = 100 mm^2.
     For mu = 1 MPa, K = 1000 MPa, l = 1.5: t = 0.816712 (J = 1.000528),
     sigma_xx = 1.581591 MPa, reaction = 105.4950 N (cosim: 105.4950022 N).
     Run:  build/cosim run examples/uniaxial_block.xml --out out/uniaxial -->
<cosim_problem version="1" title="uniaxial neo-Hookean block">
  <generate type="box" nx="2" ny="2" nz="2" lx="10" ly="10" lz="10"/>
  <element formulation="tet10"/>
  <materials>
    <material name="rubber" density="1e-9">
      <neo_hookean mu="1.0"/>
      <volumetric K="1000" form="log"/>
    </material>
  </materials>
  <regions>
    <region name="solid" material="rubber"/>
  </regions>
  <load_curves>
    <curve name="ramp" interpolation="linear">0,0; 1,1</curve>
  </load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="x"/>
    <fixed node_set="ymin" dofs="y"/>
    <fixed node_set="zmin" dofs="z"/>
    <prescribed node_set="xmax" dof="x" scale="5" curve="ramp"/>
  </boundary>
  <step analysis="static" end_time="1" dt="0.1" dt_min="1e-4" dt_max="0.1" max_iterations="25"/>
  <output every="1" fields="displacement,J,stress,von_mises,region"/>
  <reactions node_set="xmax" point="0 0 0"/>
</cosim_problem>
