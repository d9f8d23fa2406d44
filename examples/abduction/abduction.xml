<?xml version="1.0"?>
<!-- Passive glenohumeral abduction, 0 to 90 deg: the Wu skeleton's shoulder_ele prescribed from a
     coordinates file (abduction.mot, no IK), the scapula and clavicle held at q_ref. Run it with
     --passive (no activation; the EMG is synthesised only because a trial needs one). Compares the
     FE MTU lengths with the Wu model's 1D via-point paths of the same muscles at the same
     coordinates (muscle_paths.csv; issue 11's MTU length check):
       build/cosim trial run examples/abduction/abduction.xml --out results/abduction --passive
       /usr/bin/python3 examples/abduction/compare_paths.py results/abduction
     Without the scapula's upward rotation, 90 deg of glenohumeral elevation drives the greater
     tuberosity under the acromion: with contact the supraspinatus is squeezed there, so the
     comparison is also run with no-contact (the muscles may then pass through the bones). -->
<cosim_trial version="1" name="abduction">
  <model problem="../../models/shoulder/coarse/shoulder_coarse.xml"
         frames="../../models/shoulder/coarse/frames.txt" gh_bone="humerus"/>
  <skeleton model="../../models/shoulder/wu/Wu_Shoulder_Model_via_points.osim" coordinates="abduction.mot"/>
  <bones>
    <bone name="scapula" body="scapula" attachments="*_origin_scapula" surfaces="scapula"/>
    <bone name="humerus" body="humerus" attachments="*_insertion" surfaces="humerus"/>
    <bone name="clavicle" body="clavicle" attachments="*_origin_clavicle" surfaces="clavicle"/>
  </bones>
  <emg synthesize="mulroy1996">
    <muscle name="deltoid" regions="deltoid_belly" channels="Delt_ant Delt_med Delt_post" paths="DELT1 DELT2 DELT3"/>
    <muscle name="supraspinatus" regions="supraspinatus_belly" channels="Supra" type="indwelling" paths="SUPSP"/>
    <muscle name="infraspinatus" regions="infraspinatus_belly" channels="Infra" type="indwelling" paths="INFSP"/>
    <muscle name="subscapularis" regions="subscapularis_belly" channels="Subscap" type="indwelling" paths="SUBSC"/>
  </emg>
  <cycle source="times" start="0" end="3.1" positioning="0.1"/>
  <step dt="0.025" method="bfgs" predictor="quadratic" easy_iterations="8" inversion_check="quadrature"/>
  <output every="4" sections="20" bundles="6"/>
</cosim_trial>
