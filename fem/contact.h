// Frictionless penalty / augmented-Lagrangian contact for the implicit FE
// solver (a ForceContributor, see fem/force_contributor.h and fem/CONTACT.md).
//
// Formulation: Gauss-point-to-surface. Slave integration points (a 7-point
// rule per slave facet, optionally on sub-triangles) are interpolated with
// the facet's shape functions (Tet10: quadratic, so the forces are the
// consistent nodal loads). The master is a triangle surface: a rigid
// triangle mesh with a pose over time, or a deformable facet set (Tet4
// triangles; Tet10: the curved 6-node facets, with closest-point projection
// on the quadratic surface and master reactions distributed with the
// quadratic shape functions). The gap g of a point is the signed distance to
// the closest feature (face, edge or vertex) of the master; its sign comes from angle-weighted
// pseudo-normals, so g and its gradient are continuous across edges and
// vertices of coarse triangulations. Contact pressure
// p = max(lambda - eps g, 0) [MPa], point force p * w * A along grad g,
// energy w A p^2 / (2 eps). The tangent is the exact second derivative of
// that energy with respect to every dof the gap depends on (slave facet
// nodes, and the master facet's 3 or 6 nodes for deformable masters), including
// the change of the normal / closest point (forward-mode second-order
// differentiation of the closed-form gap of the closest feature).
// See fem/CONTACT.md.
//
// Units: mm, N, MPa.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fem/force_contributor.h"
#include "fem/model.h"
#include "fem/tri_surface.h"

namespace cosim::fem {

// A rigid triangle surface (closed or open): the common TriSurface
// (fem/tri_surface.h) plus its motion. Triangle winding: counter-clockwise
// seen from the side where the deformable body may be (the outward normal of
// a bone). Vertices in the body's reference pose [mm].
struct RigidSurface : TriSurface {
  RigidSurface() = default;
  explicit RigidSurface(TriSurface geometry, RigidMotion m = {})
      : TriSurface(std::move(geometry)), motion(std::move(m)) {}
  RigidMotion motion;  // pose over time (ignored while a pose override is set)
};

// Triangulated analytic shapes for tests and examples (outward normals).
// Plane: square of half-size `half` [mm] centred at `center`, normal `normal`,
// n x n cells (2 triangles each).
RigidSurface MakePlaneSurface(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                              double half, int n);
// Sphere: icosahedron subdivided `levels` times, vertices on the sphere.
RigidSurface MakeSphereSurface(const Eigen::Vector3d& center, double radius, int levels);
// Spherical cap: the triangles of MakeSphereSurface(center, radius, levels)
// whose vertices all lie within `half_angle` [rad] of the direction `axis`
// seen from the centre (an open surface; a fine indenter tip without the
// rest of the sphere).
RigidSurface MakeSphereCapSurface(const Eigen::Vector3d& center, double radius,
                                  const Eigen::Vector3d& axis, double half_angle, int levels);
// Closed-side cylinder (lateral surface only, open ends) along `axis` through
// `center`, n_around x n_along quads, length `length` [mm].
RigidSurface MakeCylinderSurface(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                                 double radius, double length, int n_around, int n_along);

// One contact pair. The slave is always a deformable facet set; the master is
// either a rigid surface (master_rigid >= 0) or a deformable facet set.
struct ContactPairParams {
  std::string name;
  std::string slave_facet_set;
  std::string master_facet_set;   // deformable master ("" when rigid)
  int master_rigid = -1;          // index returned by Contact::AddRigidSurface
  bool two_pass = true;           // deformable-deformable: also master nodes vs slave surface
  // eps = penalty_factor * E / h [N/mm^3] per slave point, E = 9 K mu0 /
  // (3K + mu0) of the slave's material (or `modulus` if > 0) [MPa], h = mean
  // edge of the point's slave facet [mm] (local: graded meshes get a stiffer
  // penalty where they are fine).
  double penalty_factor = 10.0;
  double modulus = 0.0;           // [MPa], 0 = from the slave elements' material
  // Nodes farther than this from the master (either side) are not in contact;
  // 0 = 2 * max(mean slave edge, mean master edge) [mm].
  double search_radius = 0.0;
  // Slave integration: a 7-point rule on each of 4^level sub-triangles of
  // every slave facet (0..4). Higher levels integrate the master's piecewise
  // (linear or quadratic) shape functions better on non-matching meshes; the
  // non-matching Tet10 patch test needs level >= 1 for 1 % (level 0: 2.4 %).
  int quadrature_level = 0;
  // Augmented Lagrangian: passes continue while max penetration > tolerance [mm].
  bool augmented = false;
  double tolerance = 0.0;         // [mm], 0 = 1e-3 * h
};

// Per pair, at the last committed (converged) state.
struct ContactPairReport {
  std::string name;
  double energy = 0.0;            // [mJ]
  double max_penetration = 0.0;   // over the slave integration points [mm] (>= 0)
  double area = 0.0;              // reference area of the active slave points [mm^2]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // total force on the slave body [N]
  double normal_force = 0.0;      // sum of nodal normal force magnitudes [N]
  int active_points = 0;          // slave integration points in contact
  double eps = 0.0;               // nominal penalty (with the mean slave edge) [N/mm^3]
};

class Contact : public ForceContributor {
 public:
  // The model must outlive the Contact (mesh, materials, curves are read).
  explicit Contact(const Model& model);
  ~Contact() override;
  Contact(const Contact&) = delete;
  Contact& operator=(const Contact&) = delete;

  // Returns the surface index. Throws std::invalid_argument on bad indices,
  // non-finite vertices or degenerate triangles (naming surface and triangle).
  int AddRigidSurface(RigidSurface surface);
  // Pose override for the END of the next steps (co-simulation); stays until
  // ClearPose. X_WB maps reference vertices to current ones.
  void SetPose(int surface, const Eigen::Isometry3d& X_WB);
  void ClearPose(int surface);
  // Throws std::invalid_argument naming the pair and the missing set/surface.
  int AddPair(const ContactPairParams& params);

  // ForceContributor
  std::string Name() const override { return "contact"; }
  void Update(const Eigen::VectorXd& u, double t) override;
  std::vector<std::pair<int, int>> Couplings() const override;
  double Assemble(const Eigen::VectorXd& u, double t, Eigen::VectorXd* f_int,
                  BlockSink* K) override;
  bool Augment(const Eigen::VectorXd& u, double t) override;
  void Commit() override;
  void Rollback() override;
  std::vector<double> SaveCommitted() const override;
  void LoadCommitted(const std::vector<double>& saved) override;
  std::string Report() const override;

  std::vector<ContactPairReport> PairReports() const;
  // Contact pressure per mesh node at the last committed state [MPa] (max
  // over pairs/passes; 0 off contact).
  std::vector<double> NodalPressure() const;
  // Seconds spent in Update (broad + narrow phase search), cumulative.
  double search_seconds() const { return search_seconds_; }

  struct Impl;

 private:
  const Model& model_;
  Impl* impl_;
  double search_seconds_ = 0.0;
};

}  // namespace cosim::fem
