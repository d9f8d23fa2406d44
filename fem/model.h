// The FE model (const after build) and its state (a copyable value).
//
// Units: mm, N, MPa, s, tonne. Boundary conditions refer to named node sets
// and facet sets of the mesh. A load curve index of -1 means "constant 1".
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fem/load_curve.h"
#include "fem/material.h"
#include "fem/mesh.h"

namespace cosim::fem {

// u_dof = 0 on every node of the set for each flagged dof (x, y, z).
// A symmetry plane normal to an axis is a FixedBc on that axis.
struct FixedBc {
  std::string node_set;
  std::array<bool, 3> dofs{true, true, true};
};

// u_dof(t) = scale * curve(t) [mm], or, when node_values is given (one value
// per node of the set, in the set's order), node_values[i] * scale * curve(t).
struct PrescribedBc {
  std::string node_set;
  int dof = 0;           // 0 x, 1 y, 2 z
  double scale = 0.0;    // [mm] (or a factor when node_values is used)
  int curve = -1;
  std::vector<double> node_values;
};

// Force on every node of the set: force * curve(t) [N] (dead load).
struct NodalLoad {
  std::string node_set;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  int curve = -1;
};

// Dead surface load on a facet set, per unit reference area:
// traction t0 * curve(t) [MPa], plus a dead pressure along the inward reference
// normal, pressure * curve(t) [MPa].
struct SurfaceLoad {
  std::string facet_set;
  Eigen::Vector3d traction = Eigen::Vector3d::Zero();
  double pressure = 0.0;
  int curve = -1;
};

// Rigid motion of a body: the pose X_WB(t) maps reference points to current
// ones, x = R(t) (X - center) + center + translation(t).
// The rotation is about `axis` (unit) through `center` by angle
// angle_scale * curve(angle_curve) [rad]; the translation is
// translation[i] * curve(translation_curve[i]) [mm].
struct RigidMotion {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angle_scale = 0.0;
  int angle_curve = -1;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::array<int, 3> translation_curve{-1, -1, -1};
};

// A node set glued to a rigid body (a bone): all its nodes follow the body
// pose exactly. The pose is either from `motion` (problem files) or set per
// step by the caller (co-simulation), see StepInputs::rigid_poses.
struct RigidAttachment {
  std::string name;
  std::string node_set;
  RigidMotion motion;
};

// Per-region activation in [0, 1] from a load curve (time-varying input).
struct RegionActivation {
  std::string region;
  double scale = 1.0;
  int curve = -1;
};

enum class Analysis { kStatic, kDynamic };

struct StepControl {
  Analysis analysis = Analysis::kStatic;
  double end_time = 1.0;      // [s]
  double dt = 0.1;            // initial step [s]
  double dt_min = 1e-6;       // [s]
  double dt_max = 0.1;        // [s]
  int max_iterations = 25;    // Newton iterations per step
  int easy_iterations = 6;    // grow dt after a step that needed at most this many
                              // Newton iterations per augmented-Lagrangian pass
  double growth = 1.5;        // dt growth factor after easy steps
  double cutback = 0.5;       // dt factor after a failed step
  double residual_tol = 1e-8; // relative force-residual norm
  double energy_tol = 1e-12;  // relative energy norm |du . R|
  double displacement_tol = 1e-8;  // relative increment norm
  bool line_search = true;
  int max_augmentations = 10;  // augmented-Lagrangian passes per step (contact)
  // Newmark (dynamic): average acceleration by default (unconditionally stable).
  double newmark_beta = 0.25;
  double newmark_gamma = 0.5;
  std::vector<double> must_points;  // times the stepper must land on (outputs)
};

struct Model {
  Mesh mesh;
  std::vector<Material> materials;
  std::vector<int> region_material;  // material index per mesh region id
  std::vector<LoadCurve> curves;
  std::vector<FixedBc> fixed;
  std::vector<PrescribedBc> prescribed;
  std::vector<NodalLoad> nodal_loads;
  std::vector<SurfaceLoad> surface_loads;
  std::vector<RigidAttachment> rigid;
  std::vector<RegionActivation> activations;
  StepControl control;

  double Curve(int index, double t) const { return index < 0 ? 1.0 : curves.at(index)(t); }
  // Throws std::invalid_argument naming the field if anything refers to a
  // missing node set, facet set, region, material or curve.
  void Validate() const;
};

// Solution state: a copyable value.
struct State {
  double time = 0.0;
  Eigen::VectorXd u;  // nodal displacements, 3 per node [mm]
  Eigen::VectorXd v;  // velocities [mm/s] (dynamic)
  Eigen::VectorXd a;  // accelerations [mm/s^2] (dynamic)
  static State Zero(const Model& m);
};

// Pose of a rigid body relative to its reference pose.
Eigen::Isometry3d RigidPoseAt(const RigidMotion& motion, const Model& m, double t);

}  // namespace cosim::fem
