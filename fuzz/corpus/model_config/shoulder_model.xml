<?xml version="1.0"?>
<!-- The shoulder FE model of cosim (right shoulder): BodyParts3D 4.0 bones and muscles,
     registered to the Wu et al. (2016) shoulder model. Build:
       build/cosim model build models/shoulder/shoulder_model.xml --out DIR [--resolution coarse|default]
     Format: models/shoulder/README.md. Lengths in mm unless stated. -->
<cosim_model version="1" name="shoulder_r">
  <!-- BodyParts3D whole-body frame: +x to the subject's left, +y posterior, +z superior [mm].
       OpenSim ground: X anterior, Y up, Z right: X = -y, Y = z, Z = -x (rows below). -->
  <frame to_ground="0 -1 0  0 0 1  -1 0 0" superior="0 0 1" posterior="0 1 0" lateral="-1 0 0"/>
  <!-- Registration target and q_ref IK: free coordinates (the others stay at their defaults;
       the thorax keeps its orientation: the BodyParts3D body stands upright). -->
  <skeleton file="wu/Wu_Shoulder_Model_via_points.osim"
            free="thorax_tx thorax_ty thorax_tz sternoclavicular_r1 sternoclavicular_r2 sternoclavicular_r3
                  Acromioclavicular_r1 Acromioclavicular_r2 Acromioclavicular_r3
                  shoulder_plane shoulder_ele shoulder_rotation"/>
  <das3 file="das3/das4_v4.osim"/>
  <!-- Muscle-bone and muscle-muscle gap at q_ref, and the distance within which a muscle surface
       counts as touching a bone (attachments, contact facets). -->
  <gaps gap="0.5" contact_distance="2.0"/>

  <bone name="scapula" body="scapula" file="surfaces/scapula_r.obj" units="mm"/>
  <bone name="humerus" body="humerus" file="surfaces/humerus_r.obj" units="mm"/>
  <bone name="clavicle" body="clavicle" file="surfaces/clavicle_r.obj" units="mm"/>

  <!-- tendon_length: external tendon length from the insertion along the line of action; the Wu
       model's tendon slack lengths (Wu et al. 2016, J Biomech 49:3626, after Garner & Pandy 2001)
       for the rotator cuff; for the deltoid the force-weighted mean of DELT1-3 would be 62 mm,
       which is mostly aponeurosis in a 1D model; the deltoid's external tendon on the deltoid
       tuberosity is short: 20 mm is used (stated, not measured).
       published_volume [cm^3]: deltoid 15.2 % of the upper-limb muscle volume, i.e. 217-673 cm^3
       (Holzbaur et al. 2007, J Biomech 40:742; mean of the range quoted); subscapularis 76-106 cm^3
       (Jun et al. 2019, Clin Shoulder Elb 22:3). No published volume is given here for supraspinatus and
       infraspinatus (none at hand that could be cited exactly). -->
  <muscle name="deltoid" origin="clavicle scapula" insertion="humerus" paths="DELT1 DELT2 DELT3"
          tendon_length="20" tendon_source="deltoid tuberosity insertion, short external tendon (stated)"
          attachment_radius="30" published_volume="445" published_source="Holzbaur et al. 2007 (217-673 cm^3)">
    <part file="surfaces/deltoid_clavicular_r.obj"/>
    <part file="surfaces/deltoid_acromial_r.obj"/>
    <part file="surfaces/deltoid_spinal_r.obj"/>
  </muscle>
  <muscle name="supraspinatus" origin="scapula" insertion="humerus" paths="SUPSP"
          tendon_length="24.8" tendon_source="Wu et al. 2016 tendon slack length (SUPSP)"
          attachment_radius="35">
    <part file="surfaces/supraspinatus_r.obj"/>
  </muscle>
  <muscle name="infraspinatus" origin="scapula" insertion="humerus" paths="INFSP"
          tendon_length="33.7" tendon_source="Wu et al. 2016 tendon slack length (INFSP)"
          attachment_radius="45">
    <part file="surfaces/infraspinatus_r.obj"/>
  </muscle>
  <muscle name="subscapularis" origin="scapula" insertion="humerus" paths="SUBSC"
          tendon_length="15" tendon_source="Wu et al. 2016 SUBSC tendon slack length is 7.5 mm; 15 mm used so the tendon spans the lesser tuberosity insertion (stated)"
          attachment_radius="45" published_volume="91" published_source="Jun et al. 2019 (76-106 cm^3)">
    <part file="surfaces/subscapularis_r.obj"/>
  </muscle>
  <!-- Teres minor is optional: uncomment to add it as a fifth MTU.
  <muscle name="teres_minor" origin="scapula" insertion="humerus" paths="TMIN" tendon_length="15"
          tendon_source="stated" attachment_radius="30">
    <part file="surfaces/teres_minor_r.obj"/>
  </muscle> -->
  <fusion name="supraspinatus_infraspinatus_fusion" muscles="supraspinatus infraspinatus" distance="4"/>

  <resolution name="coarse" voxel="1.0" smoothing="1.0" muscle_edge="16" bone_edge="6"
              radius_edge="2.0" min_dihedral="0" remesh_iterations="8"
              closing="1.5" opening="2.0" thickness_fraction="1.5" min_edge="5" contact_edge="13" gap="1.5"/>
  <resolution name="default" voxel="0.7" smoothing="0.8" muscle_edge="7" bone_edge="3.5"
              radius_edge="1.6" min_dihedral="0" remesh_iterations="10"
              closing="1.0" opening="0.7" thickness_fraction="0.8" min_edge="2.5" contact_edge="6"/>

  <notice>Geometry derived from BodyParts3D, (c) The Database Center for Life Science licensed under CC Attribution-Share Alike 2.1 Japan. Derived meshes are shared alike (CC BY-SA 2.1 JP).</notice>
  <notice>Skeleton: Wu et al. (2016) shoulder model (pyomeca/biobuddy, MIT). DAS3 paths: Chadwick et al. (2014) IEEE TBME 61(7):1947-56 (AbdnBiomechEng/arm-model, MIT).</notice>
</cosim_model>
