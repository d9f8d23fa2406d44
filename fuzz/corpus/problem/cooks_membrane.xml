<?xml version="1.0"?>
<!-- 3D Cook's membrane, nearly incompressible neo-Hookean (Tet10, mean dilatation).
     Geometry: the trapezoid (0,0), (48,44), (48,60), (0,44) mm extruded to a
     thickness of 10 mm (fem/mesh_gen.h MakeCooksMembrane, 8 x 8 x 2 cells).
     Material: mu = 80.194 MPa, K = 400889.8 MPa (E = 240.565 MPa, nu = 0.4999).
     Clamped at x = 0 (all dofs); the face x = 48 (16 mm x 10 mm = 160 mm^2)
     carries a dead shear traction of 1/16 MPa along +y: total force 10 N,
     ramped linearly over 4 steps. The quantity usually reported is the
     vertical displacement of the top corner (48, 60).
     Run:  build/cosim run examples/cooks_membrane.xml --out out/cooks -->
<cosim_problem version="1" title="Cook's membrane">
  <generate type="cooks_membrane" n="8" nz="2" thickness="10">
    <node_set name="tip" box="48 60 0 48 60 10"/>
  </generate>
  <element formulation="tet10"/>
  <materials>
    <material name="nh" density="1e-9">
      <neo_hookean mu="80.194"/>
      <volumetric K="400889.8" form="log"/>
    </material>
  </materials>
  <load_curves>
    <curve name="ramp">0,0; 1,1</curve>
  </load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="xyz"/>
    <surface_load facet_set="xmax" traction="0 0.0625 0" curve="ramp"/>
  </boundary>
  <step analysis="static" end_time="1" dt="0.25" dt_min="1e-3" dt_max="0.25"/>
  <output every="1" fields="displacement,J,stress,von_mises"/>
  <reactions node_set="xmin" point="0 0 0"/>
</cosim_problem>
