<?xml version="1.0"?>
<!-- box_lift_fv.xml on the default-resolution shoulder model (models/shoulder/default: 28,312
     Tet10, 157,845 dofs, at least 3 elements through every tendon) instead of the coarse one: for
     the mesh-convergence comparison (models/shoulder/README.md) and for studies.
       build/cosim trial run examples/box_lift/box_lift_fv_default.xml --out DIR --isometric 1 --at-reference --hold 0.5 -->
<cosim_trial version="1" name="box_lift">
  <model problem="../../models/shoulder/default/shoulder_default.xml"
         frames="../../models/shoulder/default/frames.txt" gh_bone="humerus">
    <force_velocity v_max="10" curvature="0.25" eccentric_max="1.5"/>
  </model>
  <!-- Vicon lab: X posterior, Y right, Z up -> OpenSim ground X anterior, Y up, Z right. -->
  <skeleton model="../../models/shoulder/wu/Wu_Shoulder_Model_via_points.osim" markers="data/Vicon.c3d"
            rotate="-1 0 0  0 0 1  0 1 0" strip_prefixes="true" lowpass_hz="6">
    <rename trial="Daphnee:ACRO_tip" model="Acrom"/>
    <rename trial="Daphnee:SCAP_RS" model="SCAP_TS"/>
    <scale start="0.1" end="0.4">
      <measurement name="thorax" pairs="STER:T10 XIPH:T10" bodies="thorax"/>
      <measurement name="clavicle" pairs="CLAV_SC:CLAV_AC" bodies="clavicle"/>
      <measurement name="scapula" pairs="SCAP_AA:SCAP_IA SCAP_TS:SCAP_AA SCAP_TS:SCAP_IA" bodies="scapula"/>
      <measurement name="humerus" pairs="Acrom:EPICl Acrom:EPICm" bodies="humerus"/>
      <measurement name="forearm" pairs="EPICl:STYLr EPICm:STYLu" bodies="ulna radius hand_r"/>
    </scale>
  </skeleton>
  <bones>
    <bone name="scapula" body="scapula" attachments="*_origin_scapula" surfaces="scapula"/>
    <bone name="humerus" body="humerus" attachments="*_insertion" surfaces="humerus"/>
    <bone name="clavicle" body="clavicle" attachments="*_origin_clavicle" surfaces="clavicle"/>
  </bones>
  <emg file="data/Vicon.c3d" normalisation="trial_peak">
    <muscle name="deltoid" regions="deltoid_belly" channels="Delt_ant.EMG1 Delt_med.EMG2 Delt_post.EMG3" type="surface"/>
    <muscle name="supraspinatus" regions="supraspinatus_belly" channels="Supra.EMG9" type="indwelling"/>
    <muscle name="infraspinatus" regions="infraspinatus_belly" channels="Infra.EMG10" type="indwelling"/>
    <muscle name="subscapularis" regions="subscapularis_belly" channels="Subscap.EMG11" type="indwelling"/>
    <activation muscle="all" model="thelen" tau_act="0.015" tau_deact="0.05"/>
  </emg>
  <cycle source="times" start="0.6" end="3.1" positioning="0.1"/>
  <!-- The coarse model's curved Tet10 elements start with small vertex Jacobians: inversion is
       tested at the quadrature points (as FEBio and LS-DYNA do); the summary counts elements
       folded at a vertex. -->
  <step dt="0.025" method="bfgs" predictor="quadratic" easy_iterations="8" inversion_check="quadrature"/>
  <output every="2" sections="20" bundles="6"/>
</cosim_trial>
