#include "fem/solver_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cosim::fem {

namespace {
void Require(bool ok, const char* field, double value, const char* range) {
  if (ok) return;
  std::ostringstream s;
  s << "solver options: " << field << " = " << value << " is out of range (" << range << ")";
  throw std::invalid_argument(s.str());
}
bool Finite(double v) { return std::isfinite(v); }
}  // namespace

void SolverOptions::Validate() const {
  const StepControl& c = step;
  Require(Finite(c.end_time) && c.end_time > 0, "end_time [s]", c.end_time, "> 0");
  Require(Finite(c.dt) && c.dt > 0, "dt [s]", c.dt, "> 0");
  Require(Finite(c.dt_min) && c.dt_min > 0, "dt_min [s]", c.dt_min, "> 0");
  Require(Finite(c.dt_max) && c.dt_max >= c.dt_min, "dt_max [s]", c.dt_max, ">= dt_min");
  Require(c.easy_iterations >= 0, "easy_iterations", c.easy_iterations, ">= 0");
  Require(Finite(c.growth) && c.growth >= 1, "growth", c.growth, ">= 1");
  // cutback >= 1 would retry a failing step forever at the same size.
  Require(Finite(c.cutback) && c.cutback > 0 && c.cutback < 1, "cutback", c.cutback, "0 < cutback < 1");
  for (double t : c.must_points) Require(Finite(t), "must point [s]", t, "finite");
  const NewtonOptions& n = newton;
  Require(n.max_iterations >= 1, "max_iterations", n.max_iterations, ">= 1");
  Require(Finite(n.tol.residual_tol) && n.tol.residual_tol >= 0, "residual_tol", n.tol.residual_tol, ">= 0");
  Require(Finite(n.tol.displacement_tol) && n.tol.displacement_tol >= 0, "displacement_tol",
          n.tol.displacement_tol, ">= 0");
  Require(Finite(n.tol.energy_tol) && n.tol.energy_tol >= 0, "energy_tol", n.tol.energy_tol, ">= 0");
  if (!(n.tol.residual_tol > 0 || n.tol.energy_tol > 0))
    throw std::invalid_argument(
        "solver options: residual_tol and energy_tol are both 0: a step could never converge");
  Require(n.max_augmentations >= 0, "max_augmentations", n.max_augmentations, ">= 0");
  Require(n.max_updates >= 0, "max_updates", n.max_updates, ">= 0");
  Require(Finite(n.max_condition) && n.max_condition > 1, "max_condition", n.max_condition, "> 1");
  Require(Finite(n.stall_ratio) && n.stall_ratio > 0 && n.stall_ratio < 1, "stall_ratio",
          n.stall_ratio, "0 < stall_ratio < 1");
  Require(Finite(n.stabilization_time) && n.stabilization_time >= 0, "stabilization", n.stabilization_time,
          ">= 0 [s]");
  Require(Finite(newmark.beta) && newmark.beta > 0, "newmark beta", newmark.beta, "> 0");
  Require(Finite(newmark.gamma) && newmark.gamma >= 0.5, "newmark gamma", newmark.gamma, ">= 0.5");
  Require(linear.max_iterations >= 1, "linear max_iterations", linear.max_iterations, ">= 1");
  Require(Finite(linear.rtol) && linear.rtol > 0 && linear.rtol < 1, "linear rtol", linear.rtol,
          "0 < rtol < 1");
  if (linear.backend.empty()) throw std::invalid_argument("solver options: empty linear backend name");
  if (linear.ordering != "auto" && linear.ordering != "metis" && linear.ordering != "amd")
    throw std::invalid_argument("solver options: ordering '" + linear.ordering +
                                "' is not auto, metis or amd");
}

const char* Name(NonlinearMethod m) {
  switch (m) {
    case NonlinearMethod::kNewton: return "newton";
    case NonlinearMethod::kModifiedNewton: return "modified-newton";
    case NonlinearMethod::kBfgs: return "bfgs";
  }
  return "?";
}

const char* Name(Predictor p) {
  switch (p) {
    case Predictor::kTangent: return "tangent";
    case Predictor::kExtrapolate: return "extrapolate";
    case Predictor::kQuadratic: return "quadratic";
  }
  return "?";
}

NonlinearMethod ParseNonlinearMethod(const std::string& s) {
  if (s == "newton" || s == "full-newton") return NonlinearMethod::kNewton;
  if (s == "modified-newton") return NonlinearMethod::kModifiedNewton;
  if (s == "bfgs") return NonlinearMethod::kBfgs;
  throw std::invalid_argument("nonlinear method '" + s + "' is not newton, modified-newton or bfgs");
}

Predictor ParsePredictor(const std::string& s) {
  if (s == "tangent") return Predictor::kTangent;
  if (s == "extrapolate") return Predictor::kExtrapolate;
  if (s == "quadratic") return Predictor::kQuadratic;
  throw std::invalid_argument("predictor '" + s + "' is not tangent, extrapolate or quadratic");
}

}  // namespace cosim::fem
