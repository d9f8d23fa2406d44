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
  <!-- DAS3 (Chadwick et al. 2014): its bones for the registration check and its muscle paths for the
       attachments and the line-of-action check. DAS3 body frames: +Y superior, +X lateral, +Z posterior
       (the ISB/OpenSim axes turned 90 deg about Y; e.g. its elbow centre in the humerus is the Wu one with
       x and z exchanged). -->
  <das3 file="das3/das4_v4.osim" superior="0 1 0" posterior="0 0 1" lateral="1 0 0">
    <bone name="scapula" body="scapula_r" file="das3/rscapula.vtp" units="m"/>
    <bone name="humerus" body="humerus_r" file="das3/rhumerus.vtp" units="m"/>
    <bone name="clavicle" body="clavicle_r" file="das3/rclavicle.vtp" units="m"/>
  </das3>
  <!-- Muscle-bone and muscle-muscle gap at q_ref, and the distance within which a muscle surface
       counts as touching a bone (attachments, contact facets). -->
  <gaps gap="0.5" contact_distance="2.0"/>
  <!-- Table 1 prints Ogden mu and alpha without naming the convention. Read classically, the tendon
       and muscle matrices lose strong ellipticity beyond a uniaxial stretch of 1.356 along the fibre
       (fem/MATERIALS.md); the FEBio reading (mu_classic = c_i / m_i) stays elliptic over 0.4-1.6,
       which the rotator cuff tendons reach during a cycle. -->
  <materials ogden_convention="febio"/>

  <bone name="scapula" body="scapula" file="surfaces/scapula_r.obj" units="mm"/>
  <bone name="humerus" body="humerus" file="surfaces/humerus_r.obj" units="mm"/>
  <bone name="clavicle" body="clavicle" file="surfaces/clavicle_r.obj" units="mm"/>

  <!-- tendon_length [mm]: the tendon region, measured from the insertion along the FE line of action.
       What the two 1D models in models/shoulder give (tendon slack lengths read from the shipped
       .osim files; quality.txt lists them per MTU): Wu et al. 2016 (J Biomech 49:3626) SUPSP 24.8,
       INFSP 33.7, SUBSC 7.5, DELT1/2/3 31.3/46.7/97.5 mm; DAS3 (Chadwick et al. 2014) force-weighted
       means supra 35.9 (17-52), infra 64.4 (35-107), subscap 58.2 (10-79), deltoid 64.9-73.7 (35-88)
       mm. A 1D tendon slack length lumps the free tendon and the aponeurosis, so it is an upper
       bound of the free tendon that this region stands for. Used: the Wu value for supraspinatus and
       infraspinatus; for the subscapularis 15 mm (ASSUMPTION: Wu's 7.5 mm does not span its
       insertion on the lesser tuberosity in these surfaces); for the deltoid 20 mm (ASSUMPTION:
       its external tendon on the deltoid tuberosity is short; the 1D values are mostly aponeurosis).
       published_volume [cm^3]: deltoid 15.2 % of the upper-limb muscle volume, i.e. 217-673 cm^3
       (Holzbaur et al. 2007, J Biomech 40:742; mean of the range quoted); subscapularis 76-106 cm^3
       (Jun et al. 2019, Clin Shoulder Elb 22:3). No published volume is given here for supraspinatus and
       infraspinatus (none at hand that could be cited exactly). -->
  <!-- origin_tissue="aponeurosis" (deltoid): the element layer on its origin along the clavicle,
       acromion and scapular spine is aponeurosis (Table 1's Yeoh law), a tendinous origin.
       ASSUMPTION, made for the mechanics: the rigid origin concentrates strain in the elements at
       its edge, and in muscle tissue those pass the k2 < 0 fibre law's stress peak (stretch 1.66)
       and rupture one element alone (the box lift and the 100 % activation sweep stopped there).
       The rotator cuff muscles arise fleshy from their fossae (default origin_tissue="fleshy"). -->
  <muscle name="deltoid" origin="clavicle scapula" insertion="humerus" paths="DELT1 DELT2 DELT3" das3_paths="delt_clav* delt_scap*"
          tendon_length="20" tendon_source="assumption: short external tendon on the deltoid tuberosity"
          origin_tissue="aponeurosis"
          attachment_radius="30" published_volume="445" published_source="Holzbaur et al. 2007 (217-673 cm^3)">
    <part file="surfaces/deltoid_clavicular_r.obj"/>
    <part file="surfaces/deltoid_acromial_r.obj"/>
    <part file="surfaces/deltoid_spinal_r.obj"/>
  </muscle>
  <muscle name="supraspinatus" origin="scapula" insertion="humerus" paths="SUPSP" das3_paths="supra_*"
          tendon_length="24.8" tendon_source="Wu et al. 2016 model file, SUPSP tendon slack length"
          attachment_radius="35">
    <part file="surfaces/supraspinatus_r.obj"/>
  </muscle>
  <muscle name="infraspinatus" origin="scapula" insertion="humerus" paths="INFSP" das3_paths="infra_*"
          tendon_length="33.7" tendon_source="Wu et al. 2016 model file, INFSP tendon slack length"
          attachment_radius="45">
    <part file="surfaces/infraspinatus_r.obj"/>
  </muscle>
  <muscle name="subscapularis" origin="scapula" insertion="humerus" paths="SUBSC" das3_paths="subscap*"
          tendon_length="15" tendon_source="assumption: Wu SUBSC 7.5 mm does not span the lesser tuberosity insertion"
          attachment_radius="45" published_volume="91" published_source="Jun et al. 2019 (76-106 cm^3)">
    <part file="surfaces/subscapularis_r.obj"/>
  </muscle>
  <!-- Teres minor is optional: uncomment to add it as a fifth MTU.
  <muscle name="teres_minor" origin="scapula" insertion="humerus" paths="TMIN" tendon_length="15"
          tendon_source="stated" attachment_radius="30">
    <part file="surfaces/teres_minor_r.obj"/>
  </muscle> -->
  <!-- The supraspinatus and infraspinatus tendons fuse before their insertions on the greater
       tuberosity (Clark & Harryman 1992, J Bone Joint Surg Am 74:713, about 15 mm proximal to the
       insertion); the study models the fusion zone as isotropic tendon. Here: the tendon elements of
       either with a corner within `distance` [mm] of the other. -->
  <fusion name="supraspinatus_infraspinatus_fusion" muscles="supraspinatus infraspinatus" distance="4"/>

  <!-- Resolutions. Both have curved Tet10 boundaries (mid-edge nodes on the smooth surface), so
       long edges do not cut into the bones; coarse: <= 20,000 dofs for tests; default: finer near the
       insertions (tendon_fraction: at least 3 elements through the tendon thickness). -->
  <resolution name="coarse" curved="true" voxel="1.0" smoothing="1.0" muscle_edge="11" bone_edge="6"
              radius_edge="1.8" min_dihedral="10" remesh_iterations="8"
              closing="1.5" opening="2.0" thickness_fraction="1.2" min_edge="5" contact_edge="10" gap="1.0"/>
  <resolution name="default" curved="true" voxel="0.7" smoothing="0.8" muscle_edge="8" bone_edge="3.5"
              radius_edge="1.6" min_dihedral="10" remesh_iterations="10"
              closing="1.0" opening="0.7" thickness_fraction="0.8" min_edge="2.5" contact_edge="6"
              tendon_fraction="0.3" tendon_min_edge="1.0" tendon_margin="15"/>

  <notice>Geometry derived from BodyParts3D, (c) The Database Center for Life Science licensed under CC Attribution-Share Alike 2.1 Japan. Derived meshes are shared alike (CC BY-SA 2.1 JP).</notice>
  <notice>Skeleton: Wu et al. (2016) shoulder model (pyomeca/biobuddy, MIT). DAS3 paths: Chadwick et al. (2014) IEEE TBME 61(7):1947-56 (AbdnBiomechEng/arm-model, MIT).</notice>
</cosim_model>
