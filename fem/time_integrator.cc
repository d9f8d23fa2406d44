#include "fem/time_integrator.h"

namespace cosim::fem {

void TimeIntegrator::Begin(const State& start, double dt) {
  start_ = &start;
  dt_ = dt;
  c0_ = dynamic_ ? 1.0 / (p_.beta * dt * dt) : 0.0;
  c1_ = dynamic_ ? 1.0 / (p_.beta * dt) : 0.0;
  c2_ = dynamic_ ? 1.0 / (2 * p_.beta) - 1.0 : 0.0;
}

Eigen::VectorXd TimeIntegrator::Acceleration(const Eigen::VectorXd& u) const {
  return c0_ * (u - start_->u) - c1_ * start_->v - c2_ * start_->a;
}

void TimeIntegrator::Commit(const Eigen::VectorXd& u, double time, State* state) const {
  if (dynamic_) {
    const Eigen::VectorXd a1 = Acceleration(u);
    state->v = state->v + dt_ * ((1 - p_.gamma) * state->a + p_.gamma * a1);
    state->a = a1;
  }
  state->u = u;
  state->time = time;
}

}  // namespace cosim::fem
