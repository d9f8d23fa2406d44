// The FE solver: one object over the parts that do the work.
//
//   ResidualOperator  f_int(u), K(u), loads, constraints  (fem/residual_operator.h)
//   TimeIntegrator    quasi-static or Newmark             (fem/time_integrator.h)
//   NonlinearSolver   Newton / modified Newton / BFGS     (fem/nonlinear_solver.h)
//   LinearBackend     CHOLMOD, or a registered backend    (fem/linear_solver.h)
//   StepController    cut-back and growth over a run      (fem/step_controller.h)
//
// Step(): one time step from `state` to t + dt. On failure it leaves `state`
// unchanged and returns a report that says why (element inverted, residual
// history, linear solver failure). Run(): the whole analysis of
// SolverOptions::step, calling the observer after each converged step (so
// results are written incrementally) and at the end returning a RunResult.
// The model is never copied or changed: another policy is another Solver
// with other SolverOptions over the same Model.
#pragma once

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fem/assembler.h"
#include "fem/force_contributor.h"
#include "fem/linear_solver.h"
#include "fem/model.h"
#include "fem/nonlinear_solver.h"
#include "fem/residual_operator.h"
#include "fem/solver_options.h"
#include "fem/step_controller.h"
#include "fem/time_integrator.h"

namespace cosim::fem {

struct Reaction {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // sum of reactions on the node set [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about `point`, current positions [N mm]
};

class Solver {
 public:
  // Throws std::invalid_argument if the model or the options are invalid
  // (naming the field), or the linear backend is unknown. comm: distributed
  // runs (not owned); nullptr for one process.
  explicit Solver(const Model& model, const SolverOptions& options = {},
                  const Communicator* comm = nullptr);

  // Extra force terms (contact); not owned, must outlive the solver.
  void AddContributor(ForceContributor* c) { op_.AddContributor(c); }

  // Throws std::invalid_argument for wrongly sized or non-finite inputs.
  StepReport Step(State* state, double dt, const StepInputs& inputs = {});

  using Observer = StepObserver;
  // inputs: the inputs of each step at its end time (default: none, the
  // model's own curves and motions).
  // checkpoints: write checkpoints / resume from one (fem/step_controller.h).
  RunResult Run(State* state, const Observer& observer = {}, std::ostream* progress = nullptr,
                const InputsAt& inputs = {}, const RunCheckpointing* checkpoints = nullptr);

  // Reaction (force the constraints exert on the body) on a node set at the
  // last converged state, moment about point p_W [mm] (current positions).
  // Throws std::invalid_argument for an unknown node set.
  Reaction ReactionOn(const std::string& node_set, const State& state,
                      const Eigen::Vector3d& p_W = Eigen::Vector3d::Zero()) const;

  // Element activations the model's curves give at time t (overrides applied).
  std::vector<double> ElementActivation(double t, const StepInputs& inputs) const;
  // The activation applied in `state` (the inputs of the step that produced
  // it; the model's curves at state.time if none were recorded).
  std::vector<double> AppliedElementActivation(const State& state) const;

  const Assembler& assembler() const { return op_.assembler(); }
  const Model& model() const { return op_.model(); }
  const SolverOptions& options() const { return options_; }
  const ResidualOperator& residual_operator() const { return op_; }
  // Checkpoints. A kept factorisation (quasi-Newton reuse across steps) is
  // state a checkpoint does not hold: ForgetFactorization after writing one
  // makes the next step start from a new factorisation, as a resumed run
  // does. The sparsity pattern only grows (contact couplings): a resumed run
  // puts it back with RestorePattern(PatternPairs() of the checkpointed run).
  void ForgetFactorization() { nl_.Invalidate(); }
  std::vector<std::pair<int, int>> PatternPairs() const { return op_.assembler().PatternPairs(); }
  void RestorePattern(const std::vector<std::pair<int, int>>& pairs) { op_.ExtendPattern(pairs); }
  const LinearBackend& linear() const { return nl_.linear(); }
  // Internal force at the last converged state (3 per node) [N].
  const Eigen::VectorXd& internal_force() const { return f_int_; }
  // External force at the last converged state [N].
  const Eigen::VectorXd& external_force() const { return f_ext_; }

 private:
  // M a0 = f_ext(0) - f_int(u0) on the free dofs (dynamic runs).
  bool InitialAcceleration(State* state, std::string* why);

  SolverOptions options_;
  ResidualOperator op_;
  TimeIntegrator ti_;
  NonlinearSolver nl_;
  Eigen::VectorXd f_int_, f_ext_, inertia_;
};

}  // namespace cosim::fem
