<?xml version="1.0"?>
<!-- Manual wheelchair propulsion, the study's task, on real kinematics: a racing-wheelchair trial
     recorded by Kinetics Toolkit (data/kinematics_racing_full.c3d, Apache-2.0, see data/README.md),
     41 markers at 70 Hz with clusters on the scapula, arm, forearm and glove. One push cycle (from the
     hand's highest point to the next) drives the coarse shoulder FE model. There is no shoulder EMG
     in this recording: cosim synthesises the six channels after Mulroy et al. (1996) in the push
     and recovery phases (emg/synthetic.h; labelled synthetic in excitation.sto), then runs them
     through the study's EMG chain like a real recording.
       build/cosim trial run examples/propulsion/propulsion.xml --out results/propulsion
       build/cosim trial run examples/propulsion/propulsion.xml --out results/propulsion_passive --passive -->
<cosim_trial version="1" name="propulsion">
  <model problem="../../models/shoulder/coarse/shoulder_coarse.xml"
         frames="../../models/shoulder/coarse/frames.txt" gh_bone="humerus"/>
  <!-- Kinetics Toolkit's lab: X anterior, Y up, Z right = OpenSim ground. The sternum marker is seen
       in 21 of 700 frames: the thorax orientation is held (its translation follows the arm chain);
       the bones are driven relative to the thorax anyway. The static trial has none of the
       reconstructed landmarks, so the Wu model is not scaled (the FE anatomy is not either). -->
  <skeleton model="../../models/shoulder/wu/Wu_Shoulder_Model_via_points.osim"
            markers="data/kinematics_racing_full.c3d" lowpass_hz="6"
            lock="thorax_tilt thorax_list thorax_rotation">
    <rename trial="AcromionR" model="Acrom"/>
    <rename trial="LateralEpicondyleR" model="EPICl"/>
    <rename trial="MedialEpicondyleR" model="EPICm"/>
    <rename trial="RadialStyloidR" model="STYLr"/>
    <rename trial="UlnarStyloidR" model="STYLu"/>
    <rename trial="Sternum" model="STER"/>
    <!-- The scapula cluster is placed on the scapula at a frame where it is seen, with the AC joint
         held, then tracks the scapula through the IK. -->
    <cluster body="scapula" markers="ScapulaR1 ScapulaR2 ScapulaR3" time="0.3"
             lock="Acromioclavicular_r1 Acromioclavicular_r2 Acromioclavicular_r3"/>
    <cluster body="humerus" markers="ArmR1 ArmR2 ArmR3" time="0.3"/>
    <cluster body="ulna" markers="ForearmR1 ForearmR2 ForearmR3" time="0.3"/>
  </skeleton>
  <bones>
    <bone name="scapula" body="scapula" attachments="*_origin_scapula" surfaces="scapula"/>
    <bone name="humerus" body="humerus" attachments="*_insertion" surfaces="humerus"/>
    <bone name="clavicle" body="clavicle" attachments="*_origin_clavicle" surfaces="clavicle"/>
  </bones>
  <!-- synthesize: written to <out>/emg/synthetic_emg.csv and synthetic_mvc.csv (2 kHz, raw-like),
       then read back as any recording. -->
  <emg synthesize="mulroy1996">
    <muscle name="deltoid" regions="deltoid_belly" channels="Delt_ant Delt_med Delt_post" type="surface"/>
    <muscle name="supraspinatus" regions="supraspinatus_belly" channels="Supra" type="indwelling"/>
    <muscle name="infraspinatus" regions="infraspinatus_belly" channels="Infra" type="indwelling"/>
    <muscle name="subscapularis" regions="subscapularis_belly" channels="Subscap" type="indwelling"/>
    <activation muscle="all" model="thelen" tau_act="0.015" tau_deact="0.05"/>
  </emg>
  <!-- Cycles between successive maxima of the glove's height (y): the second one. -->
  <cycle source="marker" marker="GloveR3" axis="y" index="1" positioning="0.1"/>
  <!-- The SmartWheel recording (another session and chair) is read and its push cycles reported
       next to the kinematic ones (cycle times and push fraction), not synchronised with them. -->
  <wheel file="data/pushrimkinetics_propulsion.csv" torque="Mz" threshold="1"/>
  <step dt="0.02" method="bfgs" predictor="quadratic" easy_iterations="8" inversion_check="quadrature"/>
  <output every="2" sections="20" bundles="6"/>
</cosim_trial>
