<?xml version="1.0"?>
<!-- An isometric muscle block for the example sweeps (examples/sweep/): a 10 x 10 x 20 mm block of
     the study's muscle (Table 1 read as FEBio coefficients, tau_max 0.3 MPa), fibres along z,
     roller ends (symmetry planes x = 0, y = 0, z = 0) so that the deformation is homogeneous.
     0 - 0.5 s: the zmax face is moved by `scale` mm (the stretch); 0.5 - 1 s: the activation is
     ramped to `scale` of <activation>. reactions_zmax.csv: the force on the moving face.
       build/cosim run examples/sweep/active_block.xml --out DIR     (about a second) -->
<cosim_problem version="1" title="isometric muscle block">
  <generate type="box" nx="1" ny="1" nz="2" lx="10" ly="10" lz="20"/>
  <element formulation="tet10"/>
  <materials>
    <material name="muscle" preset="muscle" ogden_convention="febio" tau_max="0.3" density="1.06e-9"/>
  </materials>
  <regions><region name="solid" material="muscle"/></regions>
  <fibers uniform="0 0 1" region="solid"/>
  <load_curves>
    <curve name="stretch" interpolation="linear">0,0; 0.5,1; 1,1</curve>
    <curve name="activate" interpolation="linear">0,0; 0.5,0; 1,1</curve>
  </load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="x"/>
    <fixed node_set="ymin" dofs="y"/>
    <fixed node_set="zmin" dofs="z"/>
    <prescribed node_set="zmax" dof="z" scale="2" curve="stretch"/>
  </boundary>
  <activation region="solid" curve="activate" scale="1"/>
  <step analysis="static" end_time="1" dt="0.1" dt_min="1e-4" dt_max="0.1" max_iterations="25"/>
  <output every="5" vtu="false" times="0.5"/>
  <reactions node_set="zmax" point="0 0 0"/>
</cosim_problem>
