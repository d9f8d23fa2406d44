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
  // Tet10 inversion test: true (default) also requires det(dx/dxi) > 0 at the
  // four vertices, which catches an element folded between its quadrature
  // points; false tests the quadrature points only (as FEBio and LS-DYNA do),
  // for curved coarse meshes whose vertex Jacobians are small to begin with.
  bool tet10_vertex_check = true;

  double Curve(int index, double t) const { return index < 0 ? 1.0 : curves.at(index)(t); }
  // Throws std::invalid_argument naming the field if anything refers to a
  // missing node set, facet set, region, material or curve.
  void Validate() const;
};

// Solution state: a copyable value (everything a run needs to continue).
struct State {
  double time = 0.0;
  Eigen::VectorXd u;  // nodal displacements, 3 per node [mm]
  Eigen::VectorXd v;  // velocities [mm/s] (dynamic)
  Eigen::VectorXd a;  // accelerations [mm/s^2] (dynamic)
  // The previous converged step (displacement predictor): u at time - dt_prev.
  Eigen::VectorXd u_prev;  // empty before the first step [mm]
  double dt_prev = 0.0;    // [s]
  // The one before (quadratic predictor): u at time - dt_prev - dt_prev2.
  Eigen::VectorXd u_prev2;  // empty before the second step [mm]
  double dt_prev2 = 0.0;    // [s]
  // Activation applied per region in the step that produced this state
  // (empty: the model's curves at `time`).
  std::vector<double> region_activation;
  static State Zero(const Model& m);
};

// Pose of a rigid body relative to its reference pose.
Eigen::Isometry3d RigidPoseAt(const RigidMotion& motion, const Model& m, double t);

}  // namespace cosim::fem
