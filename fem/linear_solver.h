// Linear solvers for the Newton systems, behind one small interface.
//
// LinearBackend: Setup(A) takes new matrix values (a direct backend factorises;
// an iterative one updates its operator and preconditioner), Solve(b) solves
// with them, as often as the caller likes (quasi-Newton methods solve many
// right-hand sides with one factorisation). Backends are made by name
// (MakeLinearBackend); "cholmod" is built in, others (the PETSc backend in
// fem/petsc/) register themselves with RegisterLinearBackend, so that
// cosim::fem itself stays Eigen + CHOLMOD only.
//
// LinearSolver, the built-in direct backend: CHOLMOD supernodal LL^T with a
// fill-reducing ordering (CHOLMOD's own choice, or METIS / AMD computed on the
// node graph and expanded to the 3 dofs of each node); the symbolic analysis
// is done once per sparsity pattern and reused. When the matrix is not
// positive definite it falls back to CHOLMOD's LDL^T (checked on a test
// vector), then to Eigen's SparseLU (COLAMD), and reports which path it took;
// when the caller accepts an approximation (SetupHints::approximate_ok) it
// first tries the supernodal LL^T of a diagonally shifted matrix instead
// (10-20 times faster than the simplicial LDL^T on 3D meshes).
// Unsymmetric matrices go to SparseLU directly.
//
// Threads: CHOLMOD 3 (Debian 12) opens OpenMP regions of a fixed 4 threads
// around tiny scatter loops of every supernode; on a 2-core machine those
// regions cost more than they do (1.9 million futex calls in a 40-iteration
// run, a third of the run in system time). LinearSolver runs CHOLMOD with
// OpenMP nesting disabled, so that the factorisation's parallelism is the
// BLAS's (OpenBLAS threads in its dense kernels) and no OpenMP team is
// created inside it; element assembly keeps its own OpenMP team.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fem/solver_options.h"

namespace cosim::fem {

class Communicator;

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Outcome of a Setup or Solve.
struct LinearStatus {
  bool ok = false;
  std::string method;  // path taken: "cholmod-llt", "cholmod-ldlt", "sparse-lu", "cg+gamg", ...
  std::string error;   // why it failed ("" if ok)
  int iterations = 0;  // Krylov iterations (0 for direct solves)
  double residual = 0.0;  // relative residual reached (iterative backends)
};

// What the caller needs of a Setup.
struct SetupHints {
  bool symmetric = true;  // false: the matrix is unsymmetric (LU)
  // The caller only needs an approximation of the inverse (a quasi-Newton
  // method keeps correcting it): an indefinite matrix may be regularised
  // (A + s diag|A|, s = 1e-4 ... 1) instead of factorised exactly by a slow
  // indefinite path.
  bool approximate_ok = false;
};

// Cumulative counters of a backend.
struct LinearStats {
  double analyze_seconds = 0, setup_seconds = 0, solve_seconds = 0;
  int analyses = 0;        // symbolic analyses (one per sparsity pattern)
  int setups = 0;          // numeric factorisations / preconditioner set-ups
  int solves = 0;
  long krylov_iterations = 0;
  double factor_nnz = 0;    // nonzeros of the last factor L (direct)
  double factor_flops = 0;  // flops of the last numeric factorisation (direct)
};

// What a backend may need to know about the system besides its matrix.
struct LinearSystemInfo {
  // Reference node coordinates (3 dofs per node, in node order): rigid-body
  // modes for algebraic multigrid. May be empty.
  std::vector<Eigen::Vector3d> coordinates;
  // 1 for constrained dofs (identity rows in the matrix), 0 for free ones.
  std::vector<char> constrained;
  // Distributed runs: which process owns which nodes. nullptr = one process.
  const Communicator* comm = nullptr;
};

class LinearBackend {
 public:
  virtual ~LinearBackend() = default;
  virtual std::string Name() const = 0;
  virtual bool IsDirect() const = 0;
  // A: full symmetric storage (both triangles) when symmetric. The caller
  // keeps A alive and unchanged until the next Setup (iterative backends
  // use it in Solve).
  virtual LinearStatus Setup(const SparseMatrix& A, const SetupHints& hints) = 0;
  // Solves A x = b with the matrix of the last successful Setup. rtol is the
  // relative residual an iterative backend must reach (direct ones ignore it).
  virtual LinearStatus Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x, double rtol) = 0;
  const LinearStats& stats() const { return stats_; }

 protected:
  LinearStats stats_;
};

using LinearBackendFactory =
    std::function<std::unique_ptr<LinearBackend>(const LinearSolverOptions&, const LinearSystemInfo&)>;
// Makes the backend named options.backend; throws std::invalid_argument
// listing the known names if there is none of that name.
std::unique_ptr<LinearBackend> MakeLinearBackend(const LinearSolverOptions& options,
                                                 const LinearSystemInfo& info);
void RegisterLinearBackend(const std::string& name, LinearBackendFactory factory);
std::vector<std::string> LinearBackendNames();

class LinearSolver : public LinearBackend {
 public:
  enum class Method { kCholesky, kShiftedCholesky, kLdlt, kLu, kFailed };
  enum class Ordering { kAuto, kMetis, kAmd };

  explicit LinearSolver(Ordering ordering = Ordering::kAuto);
  ~LinearSolver() override;
  LinearSolver(const LinearSolver&) = delete;
  LinearSolver& operator=(const LinearSolver&) = delete;

  std::string Name() const override { return "cholmod"; }
  bool IsDirect() const override { return true; }
  LinearStatus Setup(const SparseMatrix& A, const SetupHints& hints) override;
  LinearStatus Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x, double rtol = 0) override;

  // Setup + Solve in one call. Returns the method used (kFailed if every path
  // failed: x is then left unchanged).
  Method Solve(const SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd* x,
               bool symmetric = true);
  Method method() const { return method_; }

  // Seconds spent in the last Setup/Solve pair: symbolic analysis (0 when
  // reused), numeric factorisation, triangular solves.
  double analyze_seconds() const { return analyze_s_; }
  double factor_seconds() const { return factor_s_; }
  double solve_seconds() const { return solve_s_; }
  int analyses() const { return stats_.analyses; }
  static const char* Name(Method m);
  static Ordering ParseOrdering(const std::string& s);  // "auto" | "metis" | "amd"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Ordering ordering_;
  Method method_ = Method::kFailed;
  double analyze_s_ = 0, factor_s_ = 0, solve_s_ = 0;
};

}  // namespace cosim::fem
