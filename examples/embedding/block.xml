<?xml version="1.0"?>
<!-- A muscle block between two bones for examples/embedding: origin face zmin, insertion face
     zmax, fibres along z, the study's muscle preset (FEBio reading of Table 1). Units mm. -->
<cosim_problem version="1" title="embedded muscle block">
  <generate type="box" nx="2" ny="2" nz="4" lx="10" ly="10" lz="40"/>
  <element formulation="tet10"/>
  <materials>
    <material name="muscle" preset="muscle" ogden_convention="febio" density="1.06e-9"/>
  </materials>
  <regions><region name="solid" material="muscle"/></regions>
  <fibers uniform="0 0 1" region="solid"/>
  <boundary>
    <rigid name="origin" node_set="zmin"/>
    <rigid name="insertion" node_set="zmax"/>
  </boundary>
  <step analysis="static" end_time="1" dt="0.1" dt_min="1e-4" dt_max="0.1" max_iterations="25"/>
</cosim_problem>
