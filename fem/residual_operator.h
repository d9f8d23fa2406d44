// The residual-and-tangent operator: the spatial discretisation of a Model
// as the nonlinear solver sees it.
//
// For a displacement u (3 dofs per node, mm) and the inputs of a step
// (StepLoads: time, external force, prescribed values, activation), it gives
// the internal force f_int(u) [N] and the tangent K = d f_int / du [N/mm] of
// the elements plus the force contributors (contact), the consistent mass
// matrix, which dofs are constrained, and the force scale for convergence
// tests. It knows nothing of time integration or Newton iterations.
//
// Distributed runs (a Communicator with several processes): each process
// assembles the elements that touch its nodes; Assemble returns f_int with
// every dof's value from its owner (complete on every process) and K with
// complete rows for the owned dofs only (the linear backend keeps those).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fem/assembler.h"
#include "fem/communicator.h"
#include "fem/force_contributor.h"
#include "fem/model.h"

namespace cosim::fem {

// What the caller may impose on a step besides the model's own curves.
struct StepInputs {
  // Empty, or one per rigid attachment (same order as Model::rigid): the
  // reference-to-current pose at the END of the step (x = X_WB * X, mm);
  // std::nullopt = use the attachment's RigidMotion.
  std::vector<std::optional<Eigen::Isometry3d>> rigid_poses;
  // Empty, or one per mesh region: activation in [0, 1] at the end of the
  // step; NaN = use the model's RegionActivation curves (or 0 if none).
  std::vector<double> region_activation;
};

// Everything a step's equations depend on besides u, at its end time.
struct StepLoads {
  double time = 0.0;                       // [s]
  Eigen::VectorXd f_ext;                   // external force [N], 3 per node
  Eigen::VectorXd u_prescribed;            // prescribed value of constrained dofs [mm], NaN on free dofs
  std::vector<double> region_activation;   // applied activation per region [-]
  std::vector<double> element_activation;  // the same per element
  // The step's start, for rate-dependent materials (fem/assembler.h
  // StepRate): displacement at the start of the step (not owned; null: none)
  // and the step size [s]. Solver::Step sets them.
  const Eigen::VectorXd* u_start = nullptr;
  double dt = 0.0;
};

class ResidualOperator {
 public:
  // comm: nullptr for one process; else not owned, must outlive this.
  explicit ResidualOperator(const Model& model, const Communicator* comm = nullptr);

  // Extra force terms (contact); not owned, must outlive the operator.
  void AddContributor(ForceContributor* c) { contributors_.push_back(c); }
  const std::vector<ForceContributor*>& contributors() const { return contributors_; }

  const Model& model() const { return model_; }
  const Assembler& assembler() const { return assembler_; }
  const Communicator& comm() const { return *comm_; }
  int NumDofs() const { return 3 * model_.mesh.NumNodes(); }
  const std::vector<char>& constrained() const { return constrained_; }
  bool symmetric() const { return symmetric_; }
  // Absolute force scale for residual checks when forces vanish (rigid
  // motions): 1e-3 * (largest shear modulus) * (bounding-box diagonal)^2 [N].
  double force_floor() const { return force_floor_; }
  // Displacement scale for the relative update test when nothing has moved
  // (u = 0, e.g. a step that only holds a pose): 1e-6 * (bounding-box diagonal) [mm].
  double length_floor() const { return length_floor_; }

  // The step's inputs at time t. Throws std::invalid_argument if `inputs`
  // has a non-empty vector of the wrong size, or a non-finite pose.
  StepLoads Loads(double t, const StepInputs& inputs) const;
  // Activation per region at time t (model curves, overrides applied,
  // clamped to [0, 1]).
  std::vector<double> RegionActivation(double t, const StepInputs& inputs) const;
  std::vector<double> ElementActivation(const std::vector<double>& region_activation) const;

  // f_int and, if K is non-null, the tangent (values overwritten; K takes
  // the current pattern). update_contributors: let contributors update their
  // active sets first (this may grow the sparsity pattern: PatternVersion()
  // then changes). Energy in the status is the total stored energy [mJ].
  AssemblyStatus Assemble(const Eigen::VectorXd& u, const StepLoads& loads, bool update_contributors,
                          Eigen::VectorXd* f_int, SparseMatrix* K);
  // Consistent mass matrix with the current pattern [tonne].
  const SparseMatrix& Mass();
  // A zero matrix with the current pattern.
  const SparseMatrix& Pattern() const { return assembler_.Pattern(); }
  int PatternVersion() const { return pattern_version_; }
  // Grows the pattern by node pairs (a checkpoint's Assembler::PatternPairs).
  void ExtendPattern(const std::vector<std::pair<int, int>>& pairs) {
    if (assembler_.ExtendPattern(pairs)) ++pattern_version_;
  }

  // Contributors' lifecycle (see ForceContributor).
  bool Augment(const Eigen::VectorXd& u, double t);
  void Commit();
  void Rollback();

 private:
  const Model& model_;
  Communicator serial_;
  const Communicator* comm_;
  Assembler assembler_;
  std::vector<ForceContributor*> contributors_;
  std::vector<char> constrained_;
  bool symmetric_ = true;  // false if a material has an unsymmetric tangent
  double force_floor_ = 0.0;
  double length_floor_ = 0.0;
  SparseMatrix M_;
  int mass_version_ = -1;
  int pattern_version_ = 0;
};

}  // namespace cosim::fem
