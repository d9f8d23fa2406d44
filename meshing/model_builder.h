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
  double loa_angle_deg = -1, loa_origin_mm = -1, loa_insertion_mm = -1;  // vs the Wu path(s)
  double tendon_thickness_mm = 0, tendon_elements_through = 0;
};

struct BuildResult {
  fem::Mesh mesh;                    // Tet10, regions, fibres, node and facet sets
  std::vector<MtuSummary> mtus;
  int dofs = 0;
  double min_dihedral_deg = 0, max_radius_edge = 0;
  double seconds = 0;
  std::vector<std::string> files;    // written, relative to out_dir
};

// Throws std::runtime_error / std::invalid_argument naming the surface, file
// or landmark and what is wrong.
BuildResult BuildModel(const ModelConfig& config, const BuildOptions& options);

}  // namespace cosim::meshing
