// The nonlinear solve of one implicit step: Newton-Raphson, modified Newton
// or BFGS, with line search, the augmented-Lagrangian loop of the force
// contributors, and the convergence test of NewtonOptions.
//
// Equations: R(u) = f_ext - f_int(u) - M a(u) = 0 on the free dofs, the
// constrained dofs at their prescribed values. The Newton matrix is the
// effective tangent K + c0 M (TimeIntegrator) with the constrained rows and
// columns replaced by a multiple of the identity.
//
// Quasi-Newton (after Matthies & Strang 1979, "The solution of nonlinear
// finite element equations", IJNME 14:1613): the factorisation K0 of one
// tangent is kept, across iterations and, by default, across steps. BFGS
// corrects its inverse by rank-two updates,
//   H_k = (I + w_k v_k^T) H_{k-1} (I + v_k w_k^T),
//   d = s du (the step taken), g = R_k - R_{k+1}, w = d / (d.g),
//   v = -sqrt((d.g) / (s d.R_k)) s R_k - g,
// and an update is refused (and the tangent refactorised) when d.g <= 0 or
// its condition estimate sqrt((d.g)/(s d.R_k)) exceeds max_condition. The
// tangent is also refactorised after max_updates updates, when an iteration
// stalls (residual norm above stall_ratio times the previous one for
// modified Newton, above the previous one for BFGS), when the sparsity
// pattern grows (contact) and, in dynamics, when dt changes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/linear_solver.h"
#include "fem/residual_operator.h"
#include "fem/solver_options.h"
#include "fem/time_integrator.h"

namespace cosim::fem {

struct StepReport {
  bool converged = false;
  double time = 0.0;          // end time of the attempted step [s]
  double dt = 0.0;            // [s]
  int iterations = 0;         // Newton iterations (linear solves) of the step
  std::string reason;         // why it failed ("" if converged)
  int element = -1;           // failed element (0-based), -1 if none
  double min_J = 1.0;         // smallest det F seen in the last assembly
  std::vector<double> residual_history;  // free-dof residual norm per iteration [N]
  std::string linear_method;  // last linear solver path
  int augmentations = 0;      // augmented-Lagrangian passes taken
  int factorizations = 0;     // numeric factorisations (preconditioner set-ups) in this step
  int bfgs_updates = 0;       // quasi-Newton updates applied in this step
  bool newton_fallback = false;  // quasi-Newton failed and full Newton solved the step
  long linear_iterations = 0; // Krylov iterations (iterative backends)
  double assemble_seconds = 0, factor_seconds = 0, solve_seconds = 0, analyze_seconds = 0;
  double energy = 0.0;        // stored energy at the end [mJ]
  double stabilization_energy = 0.0;  // energy dissipated by viscous stabilisation in the step [mJ]
  std::vector<double> region_activation;  // activation applied per region at `time`
};

class NonlinearSolver {
 public:
  // op: not owned, must outlive this. Throws std::invalid_argument if the
  // method needs a direct backend and the chosen one is iterative.
  NonlinearSolver(ResidualOperator* op, const NewtonOptions& newton, const LinearSolverOptions& linear);

  // Solves the step ti.Begin() started, to loads.time, from the iterate *u:
  // with tangent_predictor the constrained dofs of *u hold their start
  // values and the prescribed increment is imposed by the first solve; else
  // they already hold loads.u_prescribed. On success *u and *f_int hold the
  // converged displacement and internal force; on failure *u is unspecified
  // and the report says why (the factorisation is then dropped).
  // full_newton: this step with a new factorisation every iteration,
  // whatever the method.
  StepReport Solve(const StepLoads& loads, const TimeIntegrator& ti, bool tangent_predictor,
                   Eigen::VectorXd* u, Eigen::VectorXd* f_int, bool full_newton = false);
  bool quasi_newton() const { return quasi_newton_; }

  // Forget the kept factorisation (the next iteration refactorises).
  void Invalidate() { factor_valid_ = false; }
  const LinearBackend& linear() const { return *linear_; }
  const NewtonOptions& options() const { return opt_; }

 private:
  struct Bfgs {
    std::vector<Eigen::VectorXd> v, w;
    void Clear() {
      v.clear();
      w.clear();
    }
  };
  // Effective tangent with Dirichlet rows/columns; factorises it.
  bool Factorize(const TimeIntegrator& ti, StepReport* rep, std::string* why);
  // x = H b (the factorisation with the BFGS updates).
  bool ApplyInverse(const Eigen::VectorXd& b, Eigen::VectorXd* x, double rtol, StepReport* rep,
                    std::string* why);
  // Matthies-Strang update; false if refused.
  bool Update(double s, const Eigen::VectorXd& du, const Eigen::VectorXd& R0, const Eigen::VectorXd& R1);
  double FreeDot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;

  ResidualOperator* op_;
  NewtonOptions opt_;
  LinearSolverOptions lin_opt_;
  std::unique_ptr<LinearBackend> linear_;
  bool quasi_newton_;
  bool qn_ = false;      // quasi-Newton in the current Solve
  SparseMatrix K_;       // tangent storage (effective, Dirichlet-treated after Factorize)
  // The factorised matrix's coupling of free rows to constrained columns
  // (removed from K_ by the Dirichlet treatment): a prescribed increment dc
  // is imposed with the kept factorisation through rhs -= K_fc dc.
  SparseMatrix K_fc_;
  double diag_ = 1.0;    // value on the constrained diagonal of the factorised matrix
  bool factor_valid_ = false;
  int factor_pattern_ = -1;   // PatternVersion of the factorised matrix
  double factor_c0_ = 0.0;    // mass factor of the factorised matrix
  Bfgs bfgs_;
  // Viscous stabilisation (NewtonOptions::stabilization_time): the damping
  // diagonal D (a lumped shear stiffness of the reference mesh), built once.
  Eigen::VectorXd stab_diag_;
};

}  // namespace cosim::fem
