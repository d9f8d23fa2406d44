// Parallel, deterministic assembly of the global internal force and tangent.
//
// The sparsity pattern (node graph expanded to 3 dofs per node) is built once.
// Elements are greedily coloured so that no two elements of a colour share a
// node; the elements of one colour are processed in parallel (OpenMP) and each
// writes its own entries directly, so the result is bitwise identical for any
// thread count.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fem/element.h"
#include "fem/model.h"

namespace cosim::fem {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct AssemblyStatus {
  bool ok = true;
  int element = -1;  // first failed element (0-based), -1 if ok
  ElementStatus status = ElementStatus::kOk;
  double min_J = 1.0;
  double energy = 0.0;  // total stored energy [mJ]
  std::string message;  // what the material or element said about the failure ("" if none)
};

// The start of a step, for rate-dependent materials (IsRateDependent):
// displacement at the start [mm] (null: none, an isometric state) and the
// step size [s].
struct StepRate {
  const Eigen::VectorXd* u_start = nullptr;
  double dt = 0.0;
};
// The rate a converged state was reached with: its previous displacement
// and step (State::u_prev, dt_prev); none before the first step.
StepRate RateOf(const State& state);

class Assembler {
 public:
  explicit Assembler(const Model& model);

  // A zero matrix with the full (both triangles) pattern.
  const SparseMatrix& Pattern() const { return pattern_; }
  int NumColors() const { return static_cast<int>(colors_.size()); }

  // f_int (3 * nodes) and, if K is non-null, the tangent (same pattern as
  // Pattern(); values overwritten). element_activation: one value per element.
  // rate: the step's start (rate-dependent materials only).
  AssemblyStatus Assemble(const Eigen::VectorXd& u, const std::vector<double>& element_activation,
                          Eigen::VectorXd* f_int, SparseMatrix* K, const StepRate& rate = {}) const;

  // Consistent mass matrix (density per material), same pattern [tonne].
  SparseMatrix Mass() const;

  // Assemble (and Mass) only these elements (sorted, unique); the stored
  // energy counts only those flagged primary (distributed runs: each element
  // is assembled by every process it touches, its energy counted by one).
  void RestrictTo(const std::vector<int>& elements, const std::vector<char>& primary);

  // Fiber per quadrature point of element e (nullptr when the mesh has none).
  const Eigen::Vector3d* ElementFibers(int e) const;

  // Adds node-pair couplings (a, b) and (b, a) to the pattern. Returns true
  // if the pattern grew (matrices obtained from Pattern() must be re-made).
  bool ExtendPattern(const std::vector<std::pair<int, int>>& pairs);

  // Every node pair (a, b), a < b, of the pattern (elements and extensions):
  // ExtendPattern with it rebuilds the same pattern (checkpoints).
  std::vector<std::pair<int, int>> PatternPairs() const;
  // K(3a+i, 3b+j) += block(i, j) for a pair in the pattern (throws otherwise).
  void AddBlock(SparseMatrix* K, int a, int b, const Eigen::Matrix3d& block) const;

  // Element input for element e at displacement u. With a rate and a
  // rate-dependent material, ue_start (room for the element's nodes) takes
  // the start displacements.
  ElementInput MakeInput(int e, const Eigen::VectorXd& u, double activation,
                         Eigen::Vector3d* X, Eigen::Vector3d* ue, const StepRate& rate = {},
                         Eigen::Vector3d* ue_start = nullptr) const;

 private:
  void BuildPattern();
  void BuildColors();

  const Model& model_;
  int npe_;
  std::vector<std::vector<int>> nbr_;  // sorted neighbour nodes of each node
  int nqp_;
  SparseMatrix pattern_;
  std::vector<std::vector<int>> colors_;
  std::vector<int> elements_;   // elements assembled (all by default)
  std::vector<char> primary_;   // per element: energy counted here (empty = all)
  // block_offset_[e * npe * npe + a * npe + b]: offset of node a's rows within
  // the column(s) of node b (3 * position of a in b's neighbour list).
  std::vector<int> block_offset_;
  std::vector<Eigen::Vector3d> qp_fibers_;  // nelem * nqp, empty if no fibers
  std::vector<char> rate_dependent_;        // per material (IsRateDependent)
};

}  // namespace cosim::fem
