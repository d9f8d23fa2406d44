// The model-builder input (`cosim model build MODEL.xml`): which surfaces make
// which bones and muscle-tendon units (MTUs), their units, the skeleton they
// are registered to, and the meshing resolutions. Format reference:
// models/shoulder/README.md ("The model XML"). Paths are relative to the XML
// file. Errors: fem::io::ProblemError "<file>:<line>: <element>: <what>".
#pragma once

#include <map>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cosim::meshing {

struct SurfaceFile {
  std::string path;      // resolved
  double to_mm = 1.0;    // units="mm" (1) | "m" (1000) | "cm" (10)
};

struct BoneConfig {
  std::string name;      // e.g. "scapula"
  std::string body;      // skeleton body it belongs to
  SurfaceFile surface;
  bool fit_scale = true;  // similarity (rigid + uniform scale) or rigid only
};

struct MuscleConfig {
  std::string name;                        // MTU, e.g. "deltoid"
  std::vector<SurfaceFile> parts;          // merged into one volume
  std::vector<std::string> origin_bones;   // bone names
  std::string insertion_bone;
  std::vector<std::string> wu_paths;       // 1D muscles of the skeleton (names)
  std::vector<std::string> das3_paths;     // 1D muscles of the DAS3 model (names; "prefix*" matches a prefix)
  double tendon_length = 0;                // [mm] along the line of action, from the insertion
  std::string tendon_source;               // citation
  double attachment_radius = 25;           // [mm] around the 1D path's origin points
  double insertion_radius = 15;            // [mm] around the 1D path's insertion points
  double published_volume = 0;             // [mm^3], 0 = none
  std::string published_source;
  bool optional = false;
  // origin_tissue="aponeurosis": the belly elements touching the origin attachment
  // (any node on it) form an aponeurosis region <name>_aponeurosis with the
  // study's Yeoh aponeurosis material (isotropic, no fibre, no activation):
  // a muscle that arises by tendinous fibres. Default: fleshy.
  bool origin_aponeurosis = false;
};

struct ResolutionConfig {
  std::string name;
  double voxel = 1.0;          // implicit-field grid spacing [mm]
  double smoothing = 1.0;      // Gaussian sigma [mm]
  double muscle_edge = 4.0;    // remeshing target edge [mm]
  double bone_edge = 4.0;      // [mm]
  double radius_edge = 1.5;    // TetGen -q bound
  double min_dihedral = 15.0;  // TetGen -q bound [deg]
  double max_volume = 0.0;     // TetGen -a [mm^3], 0 = none
  int remesh_iterations = 10;
  // Muscle edges at most thickness_fraction x the local thickness, but not below
  // min_edge [mm] (thin sheets are not spanned by long edges).
  double thickness_fraction = 1.0;
  double min_edge = 1.5;
  double closing = 1.5;  // morphological closing radius of the muscle masks [mm], 0 = none
  double gap = 0.0;               // overrides the model's gap for this resolution [mm], 0 = model's
  double contact_edge = 0.0;      // muscle edge cap where it lies against a bone [mm], 0 = none
  double sliver_dihedral = 10.0;  // RemoveSlivers threshold [deg]
  double opening = 0.0;  // morphological opening radius (removes thinner flaps) [mm], 0 = none
  // Curved Tet10: boundary mid-edge nodes on the smooth muscle surface (see
  // meshing::CurveBoundaryEdges), and the volume kept for that curved boundary.
  bool curved = false;
  // Finer sizing near the insertions (the tendons): within tendon_length +
  // tendon_margin [mm] of a 1D path's insertion end the muscle edge is at most
  // tendon_fraction x the local thickness, but not below tendon_min_edge [mm].
  // tendon_fraction 0 = no refinement.
  double tendon_fraction = 0.0;
  double tendon_min_edge = 1.0;
  double tendon_margin = 5.0;
};

struct FusionConfig {
  std::string name;                  // region name
  std::vector<std::string> muscles;  // exactly two MTUs
  double distance = 4.0;             // tendon elements this close to the other MTU [mm]
};

struct ModelConfig {
  std::string source;    // the XML file
  std::string name;
  // FE frame -> OpenSim ground axes (rotation, rows) and anatomical directions in the FE frame.
  Eigen::Matrix3d R_GF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d superior = Eigen::Vector3d::UnitZ(), posterior = Eigen::Vector3d::UnitY(),
                  lateral = -Eigen::Vector3d::UnitX();
  std::string skeleton;                 // .osim (resolved)
  std::vector<std::string> ik_locked;   // coordinates held at their defaults in the q_ref IK
  std::vector<std::string> ik_free;     // the others are held too unless listed here (empty = all free)
  std::string das3;                     // optional DAS3 .osim for checks (resolved, "" = none)
  // DAS3 bones (surfaces in DAS3 body frames, usually metres) and the
  // anatomical directions of the DAS3 body frames.
  std::vector<BoneConfig> das3_bones;
  Eigen::Vector3d das3_superior = Eigen::Vector3d::UnitY(), das3_posterior = Eigen::Vector3d::UnitZ(),
                  das3_lateral = Eigen::Vector3d::UnitX();
  double gap = 0.5;                     // muscle-bone and muscle-muscle gap at q_ref [mm]
  double contact_distance = 1.5;        // attachment / contact facet detection distance [mm]
  std::vector<BoneConfig> bones;
  std::vector<MuscleConfig> muscles;
  std::vector<FusionConfig> fusions;
  std::vector<ResolutionConfig> resolutions;
  std::vector<std::string> notice;      // attribution lines written next to the outputs
  // How the written model reads Table 1's Ogden numbers (<materials ogden_convention=>):
  // classic | febio | abaqus (fem/MATERIALS.md, "Strong ellipticity").
  std::string ogden_convention = "classic";

  const ResolutionConfig& Resolution(const std::string& name) const;  // throws std::invalid_argument
  const BoneConfig* Bone(const std::string& name) const;
  int MuscleIndex(const std::string& name) const;
};

ModelConfig ReadModelConfig(const std::string& path);

}  // namespace cosim::meshing
