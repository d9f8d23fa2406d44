// Steps 1-4 of the model builder: read and check each surface, rebuild it from
// an implicit field (so self-intersections, handles and slivers do not
// matter), resolve muscle-bone interpenetration and muscle-muscle overlap with
// a gap, and remesh it isotropically with the volume kept.
//
// Interpenetration: a muscle's field is
//   f_m(x) = max( phi_m(x) - t_m,                                  (the muscle, grown by t_m)
//                 gap - phi_b(x)            for every bone b,       (outside every bone by gap)
//                 (phi_m(x) - phi_k(x) + gap) / 2 for every other muscle k )  (its side of the
//                                                                     mid-surface, minus gap/2)
// (phi: smoothed signed distances, negative inside). The muscle volume that
// lay inside a bone is given back by growing the muscle elsewhere (t_m >= 0 by
// bisection) so that the MTU keeps its source volume: muscles are pushed out
// of the bones rather than cut.
//
// Units: mm.
#pragma once

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "fem/tri_surface.h"
#include "meshing/implicit.h"
#include "meshing/model_config.h"
#include "meshing/surface_check.h"

namespace cosim::meshing {

struct Structure {
  std::string name;
  bool bone = false;
  std::vector<fem::TriSurface> parts;  // cleaned source surfaces [mm]
  double source_volume = 0;            // sum of the parts' enclosed volumes [mm^3]
  double overlap_volume = 0;           // of the source with bones (muscles) [mm^3]
  double target_volume = 0;            // what the rebuilt surface keeps [mm^3]
  Grid field;                          // smoothed signed distance of the source
  double level = 0;                    // inside: field < level (bones) / growth t_m (muscles)
  std::vector<float> constraint;       // muscles: max of the bone / muscle terms per grid node
  fem::TriSurface iso;                 // level-set surface (marching tetrahedra)
  fem::TriSurface surface;             // remeshed, volume-corrected
  double iso_volume = 0, remeshed_volume = 0, final_volume = 0, volume_offset = 0;
  std::string log;                     // what was read, repaired and measured
};

// Reads, cleans and checks one surface file; drops zero-volume pieces
// (|V| < 1e-3 of the largest). Throws std::runtime_error naming the surface
// and what is wrong (missing file, no triangles, open or non-manifold after
// merging, NaN). *log gets one line per repair.
fem::TriSurface LoadSurface(const SurfaceFile& file, const std::string& name, std::string* log);

// A ball in which a muscle's surface is meshed finer (its tendon, around the
// insertion end of its 1D paths): ResolutionConfig::tendon_fraction.
struct RefinementZone {
  int muscle = -1;                                  // index into ModelConfig::muscles
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // FE frame [mm]
  double radius = 0;                                // [mm]
};

// The implicit fields of every structure (bones first), interpenetration
// resolution and the rebuilt, remeshed surfaces. Deterministic.
// Curved resolutions (res.curved): the volume is kept for the quadratic
// surface through the vertices and the projected edge midpoints (what the
// curved Tet10 boundary interpolates), not for the flat triangles.
std::vector<Structure> BuildSurfaces(const ModelConfig& config, const ResolutionConfig& res, std::ostream* log,
                                     const std::vector<RefinementZone>& zones = {});

// Weight in [0, 1] of the volume-correction offset at p: 0 where a muscle lies
// against a bone at the gap (those vertices keep it), 1 from two voxels further
// out.
double FreeSurfaceWeight(const std::vector<Structure>& all, double gap, const Eigen::Vector3d& p);

// Where a point of muscle `index`'s curved boundary goes: its projection onto
// the level set, moved along the outward field normal by the structure's
// volume_offset times FreeSurfaceWeight (as the vertices were).
Eigen::Vector3d SurfaceTarget(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p);

// Outward unit normal of structure `index`'s field at p (central differences).
Eigen::Vector3d StructureNormal(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p);

// Volume enclosed by the quadratic (6-node) triangles through the vertices of
// s and one point per edge (mid[i][k]: edge from triangle i's corner k to
// k+1) [mm^3]; exact (7-point degree-5 rule on each triangle).
double QuadraticSurfaceVolume(const fem::TriSurface& s, const std::vector<std::array<Eigen::Vector3d, 3>>& mid);

// The muscle field f_m at p (see above); bones: phi_b(p) - level.
double StructureField(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p);

// Thickness of structure `index` at a point p on its surface: twice the depth
// along the inward normal at which the field stops decreasing (the medial
// surface) [mm], at most 2 * max_depth.
double LocalThickness(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p,
                      double max_depth = 20.0);

// Projects p onto the zero level of StructureField (Newton steps along the
// finite-difference gradient).
Eigen::Vector3d ProjectOnto(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p);

}  // namespace cosim::meshing
