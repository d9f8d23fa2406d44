// Extra force terms added to the element assembly inside Newton (contact, in
// the first place). A contributor adds its internal force and tangent blocks;
// it may couple node pairs that share no element, which it announces through
// Couplings() so that the solver can extend the sparsity pattern (the pattern
// only grows; CHOLMOD's symbolic analysis is redone when it does).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace cosim::fem {

// Adds 3x3 blocks into the global tangent: K(3a+i, 3b+j) += block(i, j).
class BlockSink {
 public:
  virtual ~BlockSink() = default;
  virtual void Add(int node_a, int node_b, const Eigen::Matrix3d& block) = 0;
};

class ForceContributor {
 public:
  virtual ~ForceContributor() = default;
  virtual std::string Name() const = 0;
  // Called once per Newton iteration before Assemble, with the current
  // displacements (3 per node) and the end time of the step: update the
  // active set / closest points. May change Couplings().
  virtual void Update(const Eigen::VectorXd& u, double t) = 0;
  // Node pairs whose blocks Assemble may write (both orders are added).
  virtual std::vector<std::pair<int, int>> Couplings() const = 0;
  // Adds the internal force (same sign as element forces: f_int, opposing
  // the motion) and, if K is non-null, its tangent d f_int / du. Returns the
  // stored energy [mJ]. Called possibly several times per iteration (line
  // search) with the active set fixed by the last Update.
  virtual double Assemble(const Eigen::VectorXd& u, double t, Eigen::VectorXd* f_int,
                          BlockSink* K) = 0;
  // After Newton has converged: augmented-Lagrangian update. Return true if
  // the multipliers changed enough that Newton must continue.
  virtual bool Augment(const Eigen::VectorXd& /*u*/, double /*t*/) { return false; }
  // Called after a step is accepted (commit history such as multipliers) or
  // rejected (restore).
  virtual void Commit() {}
  virtual void Rollback() {}
  // The committed history (multipliers, active set, last report) as numbers,
  // and setting it back: a run resumed from a checkpoint continues bitwise.
  // LoadCommitted throws std::invalid_argument if the numbers do not fit.
  virtual std::vector<double> SaveCommitted() const { return {}; }
  virtual void LoadCommitted(const std::vector<double>& /*saved*/) {}
  // A one-line report of the last converged state (energy, penetration, ...).
  virtual std::string Report() const { return {}; }
};

}  // namespace cosim::fem
