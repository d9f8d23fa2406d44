// Time integration of M a + f_int(u) = f_ext: quasi-static (no inertia) or
// implicit Newmark.
//
// Newmark with parameters beta, gamma over a step of size dt from
// (u_n, v_n, a_n): a(u) = c0 (u - u_n) - c1 v_n - c2 a_n with c0 = 1/(beta dt^2),
// c1 = 1/(beta dt), c2 = 1/(2 beta) - 1; the effective residual is
// R(u) = f_ext - f_int(u) - M a(u) and the effective tangent K + c0 M; on
// convergence v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1}).
// Units: mm, s, N, tonne.
#pragma once

#include <Eigen/Core>

#include "fem/model.h"
#include "fem/solver_options.h"

namespace cosim::fem {

class TimeIntegrator {
 public:
  TimeIntegrator(Analysis analysis, const NewmarkParameters& p) : dynamic_(analysis == Analysis::kDynamic), p_(p) {}

  bool dynamic() const { return dynamic_; }
  // Starts a step of size dt [s] from `start` (kept by reference: it must
  // outlive the step).
  void Begin(const State& start, double dt);
  double dt() const { return dt_; }
  // Displacement at the start of the step [mm].
  const Eigen::VectorXd& StartDisplacement() const { return start_->u; }
  // Factor of the mass matrix in the effective tangent (0 when static) [1/s^2].
  double MassFactor() const { return c0_; }
  // Acceleration at the end of the step for end displacement u [mm/s^2].
  Eigen::VectorXd Acceleration(const Eigen::VectorXd& u) const;
  // Writes the converged end state (u, and v, a when dynamic) and its time.
  void Commit(const Eigen::VectorXd& u, double time, State* state) const;

 private:
  bool dynamic_;
  NewmarkParameters p_;
  const State* start_ = nullptr;
  double dt_ = 0, c0_ = 0, c1_ = 0, c2_ = 0;
};

}  // namespace cosim::fem
