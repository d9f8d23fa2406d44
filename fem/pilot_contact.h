// A rigid contact surface whose translation is an unknown of the FE problem,
// so that it can be load-controlled (an indenter pressed with a given force,
// a bone pushed by a load) or displacement-controlled through ordinary
// boundary conditions.
//
// The translation is carried by a "pilot" node of the mesh that belongs to no
// element (append it to Mesh::nodes; it is a good idea to put it at the
// surface's reference centre, so that ParaView shows it there). The pilot's
// displacement u_p translates the rigid surface: its current vertices are
// X(t) v + u_p, with X(t) the surface's own RigidMotion (or SetPose). Loads
// (NodalLoad), fixed dofs (FixedBc) and prescribed motions (PrescribedBc) on
// the pilot's node set then act on the rigid surface; the reaction on the
// pilot is the contact force.
//
// Implementation: contact depends only on the relative position of the slave
// points and the master, so the wrapped Contact is evaluated with the slave
// displacements u_a - u_p; forces and tangent blocks follow exactly:
//   f_p = -sum_a f_a,  d f_a/d u_p = -sum_b K_ab,  d f_p/d u_b = -sum_a K_ab,
//   d f_p/d u_p = sum_ab K_ab.
// The wrapped Contact must hold only pairs whose master is the piloted rigid
// surface (give it its own Contact object); it is not owned.
//
// While the surface is out of contact, the pilot has no stiffness. A load-
// controlled pilot then needs `stabilization` [N/mm]: a stiffness added to the
// tangent of the pilot's three dofs only (not to its force, so converged
// solutions are exact; Newton converges as a slightly modified Newton). Use
// ~1e-3 of the expected contact stiffness (penalty x contact area).
//
// Units: mm, N.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fem/contact.h"
#include "fem/force_contributor.h"
#include "fem/model.h"

namespace cosim::fem {

class PilotContact : public ForceContributor {
 public:
  // slave_facet_sets: the slave facet sets of the wrapped Contact's pairs
  // (their nodes are coupled to the pilot in the sparsity pattern). Throws
  // std::invalid_argument if the pilot index is out of range, if the pilot
  // belongs to an element, or if a facet set does not exist.
  PilotContact(const Model& model, Contact* contact, int pilot_node,
               const std::vector<std::string>& slave_facet_sets, double stabilization = 0.0);

  std::string Name() const override { return "pilot " + contact_->Name(); }
  void Update(const Eigen::VectorXd& u, double t) override;
  std::vector<std::pair<int, int>> Couplings() const override;
  double Assemble(const Eigen::VectorXd& u, double t, Eigen::VectorXd* f_int, BlockSink* K) override;
  bool Augment(const Eigen::VectorXd& u, double t) override;
  void Commit() override { contact_->Commit(); }
  void Rollback() override { contact_->Rollback(); }
  std::string Report() const override { return contact_->Report(); }

  int pilot_node() const { return pilot_; }
  // Pilot displacement in u (3 per node) [mm].
  Eigen::Vector3d PilotDisplacement(const Eigen::VectorXd& u) const { return u.segment<3>(3 * pilot_); }

 private:
  // u with the pilot's displacement subtracted from every node.
  Eigen::VectorXd Relative(const Eigen::VectorXd& u) const;

  Contact* contact_;
  int pilot_;
  int num_nodes_;
  double stabilization_;
  std::vector<int> slave_nodes_;
};

}  // namespace cosim::fem
