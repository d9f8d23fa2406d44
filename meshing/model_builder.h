// `cosim model build`: the whole pipeline from segmented surfaces to a cosim
// FE model (steps 1-9 of issue 11; see models/shoulder/README.md):
//   1-4  surfaces: read, check, rebuild, interpenetration, remesh   (model_geometry.h)
//        registration to the skeleton and q_ref                     (skeleton_registration.h)
//   5    TetGen with quality bounds, Tet10 upgrade                  (tet_mesh.h)
//   6    attachment node sets from bone contact near the 1D path ends
//   7    Laplacian fibres per MTU                                   (fem/fiber_field.h)
//   8    regions per MTU: belly, tendon (length from the insertion), fusion zone
//   9    contact facet sets, outputs (VTU/PVD, bone OBJ, problem XML), quality report, PNG
// Units: mm (FE), m (skeleton).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/mesh.h"
#include "meshing/model_config.h"

namespace cosim::meshing {

struct BuildOptions {
  std::string resolution = "default";
  std::string out_dir;
  std::ostream* log = nullptr;  // progress (nullptr: quiet)
  bool render = true;           // write model.png
};

struct MtuSummary {
  std::string name;
  int elements = 0, nodes = 0;                // Tet10
  double source_volume = 0, fe_volume = 0;    // [mm^3]
  double published_volume = 0;                // [mm^3], 0 = none
  double min_dihedral_deg = 0, max_radius_edge = 0;
  double min_bone_distance = 0;               // smallest distance of a node to any bone [mm]
  int origin_nodes = 0, insertion_nodes = 0;
  double tendon_volume = 0;                   // [mm^3]
  double loa_angle_deg = -1, loa_origin_mm = -1, loa_insertion_mm = -1;  // vs the Wu path(s), mean over them
  double das3_angle_deg = -1, das3_origin_mm = -1, das3_insertion_mm = -1;  // vs the DAS3 paths, mean over them
  int das3_paths = 0;
  double tendon_thickness_mm = 0, tendon_elements_through = 0;
  double tendon_length_mm = 0;   // used for the tendon region (model XML)
  std::string tendon_source;
  // The 1D models' tendon slack lengths of the same muscle (from the .osim files).
  std::string wu_tendon_slack;   // e.g. "DELT1 31.3, DELT2 46.7 mm"
  double das3_tendon_slack_mean_mm = 0, das3_tendon_slack_min_mm = 0, das3_tendon_slack_max_mm = 0;  // force-weighted mean
};

// One attachment node set: size, area and distance to the 1D path ends on its bone.
struct AttachmentSummary {
  std::string mtu, name, bone;  // name: the node set, e.g. "deltoid_origin_clavicle"
  int nodes = 0;
  double area_mm2 = 0;          // facets of the MTU boundary with all three corners in the set
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the nodes [mm]
  std::vector<double> wu_mm, das3_mm;                  // per path end on this bone: to the nearest node [mm]
  std::vector<double> wu_centroid_mm, das3_centroid_mm;  // per path end: to the centroid [mm]
  std::string rule;             // contact, or the nearest-node fallback
};

struct BuildResult {
  fem::Mesh mesh;                    // Tet10, regions, fibres, node and facet sets
  std::vector<MtuSummary> mtus;
  std::vector<AttachmentSummary> attachments;
  int dofs = 0;
  double min_dihedral_deg = 0, max_radius_edge = 0;
  double seconds = 0;
  std::vector<std::string> files;    // written, relative to out_dir
};

// Throws std::runtime_error / std::invalid_argument naming the surface, file
// or landmark and what is wrong.
BuildResult BuildModel(const ModelConfig& config, const BuildOptions& options);

}  // namespace cosim::meshing
