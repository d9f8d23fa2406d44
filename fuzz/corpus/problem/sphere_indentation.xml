<?xml version="1.0"?>
<!-- A rigid sphere (radius 10 mm) pressed 0.4 mm into a nearly incompressible
     neo-Hookean block (mu = 0.1 MPa, K = 100 MPa), quarter model with symmetry
     planes x = 0 and y = 0, base z = 0 clamped in z. Frictionless penalty
     contact with augmented-Lagrangian passes.
     Hertz (incompressible, E = 3 mu): F_full = 16/9 E sqrt(R) d^1.5, so the
     quarter model carries F = 4/9 E sqrt(R) d^1.5 = 0.0954 N at d = 0.4 mm
     (the block is only 10 mm deep, so expect a few % more).
     Run:  build/cosim run examples/contact/sphere_indentation.xml --out out/indent -->
<cosim_problem version="1" title="rigid sphere indenting a block">
  <generate type="box" nx="6" ny="6" nz="4" lx="6" ly="6" lz="10"/>
  <element formulation="tet10"/>
  <materials>
    <material name="gel" density="1e-9">
      <neo_hookean mu="0.1"/>
      <volumetric K="100" form="log"/>
    </material>
  </materials>
  <load_curves>
    <curve name="ramp" interpolation="linear">0,0; 1,1</curve>
  </load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="x"/>
    <fixed node_set="ymin" dofs="y"/>
    <fixed node_set="zmin" dofs="z"/>
  </boundary>
  <contact>
    <rigid_surface name="ball" shape="sphere" center="0 0 20" radius="10" levels="4">
      <translation value="0 0 -0.4" curve="ramp"/>
    </rigid_surface>
    <pair name="ball-block" slave="zmax" master_surface="ball" penalty_factor="10"
          augmented="true" tolerance="1e-3"/>
  </contact>
  <step analysis="static" end_time="1" dt="0.25" dt_min="1e-3" dt_max="0.25" max_iterations="30"/>
  <output every="1" fields="displacement,J,stress,von_mises,contact_pressure,region"/>
  <reactions node_set="zmin" point="0 0 0"/>
</cosim_problem>
