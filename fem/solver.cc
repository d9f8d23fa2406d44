#include "fem/solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosim::fem {

namespace {
const SolverOptions& Validated(const SolverOptions& o) {
  o.Validate();
  return o;
}
}  // namespace

Solver::Solver(const Model& model, const SolverOptions& options, const Communicator* comm)
    : options_(Validated(options)),
      op_(model, comm),
      ti_(options.analysis, options.newmark),
      nl_(&op_, options.newton, options.linear) {}

std::vector<double> Solver::ElementActivation(double t, const StepInputs& inputs) const {
  return op_.ElementActivation(op_.RegionActivation(t, inputs));
}

std::vector<double> Solver::AppliedElementActivation(const State& state) const {
  if (state.region_activation.size() == model().mesh.region_names.size())
    return op_.ElementActivation(state.region_activation);
  return ElementActivation(state.time, {});
}

StepReport Solver::Step(State* state, double dt, const StepInputs& inputs) {
  const double t1 = state->time + dt;
  StepLoads loads = op_.Loads(t1, inputs);
  loads.u_start = &state->u;  // unchanged until the step is committed
  loads.dt = dt;
  ti_.Begin(*state, dt);
  // Predictor.
  Eigen::VectorXd u = state->u;
  const Predictor pred = options_.newton.predictor;
  const bool extrapolate = pred != Predictor::kTangent && state->u_prev.size() == state->u.size() &&
                           state->dt_prev > 0;
  const bool quadratic = extrapolate && pred == Predictor::kQuadratic &&
                         state->u_prev2.size() == state->u.size() && state->dt_prev2 > 0;
  if (quadratic) {
    // Lagrange parabola through (-h1 - h2, u_prev2), (-h1, u_prev), (0, u), evaluated at dt.
    const double h1 = state->dt_prev, h2 = state->dt_prev2;
    const double l0 = (dt + h1) * dt / (h2 * (h1 + h2));
    const double l1 = -(dt + h1 + h2) * dt / (h1 * h2);
    const double l2 = (dt + h1 + h2) * (dt + h1) / ((h1 + h2) * h1);
    u = l2 * state->u + l1 * state->u_prev + l0 * state->u_prev2;
  } else if (extrapolate) {
    u += (dt / state->dt_prev) * (state->u - state->u_prev);
  }
  // The prescribed dofs are extrapolated like the others, and what they miss of their
  // prescribed values is imposed through the tangent in Newton's first iteration (the free
  // dofs next to them follow smoothly). Setting them to their values outright would shear
  // the layer of elements at a moving attachment: in a nearly incompressible body a small
  // mismatch there is a large residual, and a quasi-Newton iterate from it can invert elements.
  // A mismatch at round-off (an exact extrapolation) is no increment to impose.
  if (extrapolate) {
    const std::vector<char>& constrained = op_.constrained();
    const double floor = op_.length_floor();
    for (Eigen::Index i = 0; i < u.size(); ++i)
      if (constrained[i] &&
          std::abs(u(i) - loads.u_prescribed(i)) <= 1e-12 * std::max(std::abs(loads.u_prescribed(i)), floor))
        u(i) = loads.u_prescribed(i);
  }
  Eigen::VectorXd f_int;
  Eigen::VectorXd u_start = u;  // the first iterate, for a full-Newton retry
  StepReport rep = nl_.Solve(loads, ti_, true, &u, &f_int);
  if (!rep.converged && extrapolate && rep.residual_history.empty()) {
    // The extrapolated state could not even be assembled (an element turned
    // inside out): start again from the last converged state.
    const StepReport first = rep;
    u = u_start = state->u;
    rep = nl_.Solve(loads, ti_, true, &u, &f_int);
    rep.assemble_seconds += first.assemble_seconds;
  }
  if (!rep.converged && nl_.quasi_newton() && !rep.residual_history.empty()) {
    // Quasi-Newton stalled: the same step with full Newton before the
    // caller cuts it back, from the same first iterate (an extrapolated one is
    // much nearer the answer than the step's start, which the whole increment
    // of a fast bone motion would distort).
    op_.Rollback();
    const StepReport qn = rep;
    u = std::move(u_start);
    rep = nl_.Solve(loads, ti_, true, &u, &f_int, true);
    rep.assemble_seconds += qn.assemble_seconds;
    rep.factor_seconds += qn.factor_seconds;
    rep.solve_seconds += qn.solve_seconds;
    rep.factorizations += qn.factorizations;
    rep.newton_fallback = true;
    if (!rep.converged) rep.reason = "quasi-Newton (" + qn.reason + "), then full Newton: " + rep.reason;
  }
  if (!rep.converged) {
    op_.Rollback();
    return rep;
  }
  op_.Commit();
  state->u_prev2 = std::move(state->u_prev);
  state->dt_prev2 = state->dt_prev;
  state->u_prev = state->u;
  state->dt_prev = dt;
  ti_.Commit(u, t1, state);
  state->region_activation = loads.region_activation;
  if (ti_.dynamic()) {
    inertia_ = op_.Mass() * state->a;
    op_.comm().GatherOwned(&inertia_);
  }
  f_int_ = std::move(f_int);
  f_ext_ = loads.f_ext;
  return rep;
}

bool Solver::InitialAcceleration(State* state, std::string* why) {
  const std::vector<char>& constrained = op_.constrained();
  const StepLoads loads = op_.Loads(state->time, {});
  Eigen::VectorXd f_int;
  const AssemblyStatus as = op_.assembler().Assemble(state->u, loads.element_activation, &f_int, nullptr,
                                                    RateOf(*state));
  if (!as.ok) {
    *why = "initial state has an inverted element " + std::to_string(as.element + 1);
    return false;
  }
  if (op_.comm().Size() > 1)
    throw std::invalid_argument("dynamic analyses run on one process only (for now)");
  Eigen::VectorXd r = loads.f_ext - f_int;
  SparseMatrix M = op_.Mass();
  for (int c = 0; c < M.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(M, c); it; ++it)
      if (constrained[it.row()] || constrained[c]) it.valueRef() = (it.row() == c) ? 1.0 : 0.0;
  for (int i = 0; i < r.size(); ++i)
    if (constrained[i]) r(i) = 0;
  LinearSolver ls;
  Eigen::VectorXd a0 = Eigen::VectorXd::Zero(r.size());
  if (r.norm() > 0 && ls.Solve(M, r, &a0) == LinearSolver::Method::kFailed) {
    *why = "singular mass matrix (zero density?)";
    return false;
  }
  state->a = a0;
  return true;
}

RunResult Solver::Run(State* state, const Observer& observer, std::ostream* progress,
                      const InputsAt& inputs, const RunCheckpointing* checkpoints) {
  // A resumed run has its velocity and acceleration from the checkpoint.
  if (options_.analysis == Analysis::kDynamic && !(checkpoints && checkpoints->resume)) {
    std::string why;
    if (!InitialAcceleration(state, &why)) {
      RunResult res;
      res.reason = why;
      return res;
    }
  }
  return StepController(options_.step).Run(*this, state, inputs, observer, progress, checkpoints);
}

Reaction Solver::ReactionOn(const std::string& node_set, const State& state,
                            const Eigen::Vector3d& p_W) const {
  Reaction r;
  const auto it = model().mesh.node_sets.find(node_set);
  if (it == model().mesh.node_sets.end())
    throw std::invalid_argument("reaction: node set '" + node_set + "' is not in the mesh");
  if (f_int_.size() == 0) return r;
  for (int n : it->second) {
    Eigen::Vector3d f = f_int_.segment<3>(3 * n) - f_ext_.segment<3>(3 * n);
    if (inertia_.size()) f += inertia_.segment<3>(3 * n);
    const Eigen::Vector3d x = model().mesh.nodes[n] + state.u.segment<3>(3 * n);
    r.force += f;
    r.moment += (x - p_W).cross(f);
  }
  return r;
}

}  // namespace cosim::fem
