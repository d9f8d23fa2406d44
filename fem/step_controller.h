// Adaptive time stepping: steps a Solver from state->time to end_time,
// landing on every must point, cutting the step back after a failure and
// growing it after easy steps (StepControl). The inputs of each attempted
// step come from a callback evaluated at the step's END time, so a cut-back
// step gets the inputs (bone poses, activations) of its own sub-step time.
//
// Progress (one line per converged step): step number, simulated time and
// its fraction of the run, dt, Newton iterations and factorisations, the
// residual, elapsed wall time and an estimate of the time left.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "fem/nonlinear_solver.h"
#include "fem/solver_options.h"

namespace cosim::fem {

class Solver;
struct State;

struct RunResult {
  bool completed = false;
  double final_time = 0.0;
  int steps = 0;
  int failed_attempts = 0;
  std::string reason;          // why it stopped early
  StepReport last_failure;     // the last failed attempt, if any
  // Totals over all attempts, failed ones included.
  int iterations = 0;
  int factorizations = 0;
  long linear_iterations = 0;
  double assemble_seconds = 0, factor_seconds = 0, solve_seconds = 0, analyze_seconds = 0;
  double wall_seconds = 0;
};

// The inputs of a step ending at time t.
using InputsAt = std::function<StepInputs(double t)>;
// Called after every converged step (results are written incrementally).
using StepObserver = std::function<void(const State&, const StepReport&)>;

// Checkpoints of a run: `save` is called after the observer of every
// `every`-th converged step (not after the last) with the state, the totals so
// far and the step size the controller tries next; it writes a checkpoint and
// should call Solver::ForgetFactorization (a resumed run starts without one).
// A resumed run gives the totals and step size saved there.
struct RunCheckpointing {
  int every = 0;  // 0: no checkpoints
  std::function<void(const State&, const RunResult& totals, double dt_next)> save;
  bool resume = false;
  RunResult resume_totals;
  double resume_dt = 0.0;
};

class StepController {
 public:
  explicit StepController(const StepControl& control) : control_(control) {}
  RunResult Run(Solver& solver, State* state, const InputsAt& inputs, const StepObserver& observer,
                std::ostream* progress, const RunCheckpointing* checkpoints = nullptr) const;

 private:
  StepControl control_;
};

// "1 h 02 min", "3 min 12 s", "4.2 s".
std::string FormatDuration(double seconds);

}  // namespace cosim::fem
