#include "fem/active.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cosim::fem {

namespace {

// q = (ca / ca_max)^n e^(n/2) and dq/dlambda; q = 0 without overlap.
void HillRatio(const GwmActive& g, double ca, double lambda, double* q, double* dq) {
  *q = 0;
  *dq = 0;
  if (!(ca > 0)) return;
  const double x = g.b * (lambda * g.L - g.l0);
  if (!(x > 0)) return;
  const double e = std::expm1(x);
  const double r = std::pow(ca / g.ca_max, g.n);
  *q = r * std::pow(e, 0.5 * g.n);
  // de/dlambda = b L exp(x) = b L (e + 1)
  *dq = r * 0.5 * g.n * std::pow(e, 0.5 * g.n - 1) * g.b * g.L * (e + 1);
}

}  // namespace

double GwmActive::Ca50(double lambda) const {
  const double x = b * (lambda * L - l0);
  if (!(x > 0)) return std::numeric_limits<double>::infinity();
  return ca_max / std::sqrt(std::expm1(x));
}

double GwmActive::ActiveStress(double ca, double lambda) const {
  double q, dq;
  HillRatio(*this, ca, lambda, &q, &dq);
  if (std::isinf(q)) return tau_max;
  return tau_max * q / (1 + q);
}

double GwmActive::dActiveStressDLambda(double ca, double lambda) const {
  double q, dq;
  HillRatio(*this, ca, lambda, &q, &dq);
  if (std::isinf(q) || std::isinf(dq)) return 0;
  return tau_max * dq / ((1 + q) * (1 + q));
}

double HillForceVelocity::Factor(double rate) const {
  const double x = rate / v_max;
  if (x <= -1) return 0.0;
  if (x <= 0) return (1 + x) / (1 - x / curvature);
  const double s = (1 + 1 / curvature) / (eccentric_max - 1);
  return eccentric_max - (eccentric_max - 1) / (1 + s * x);
}

double HillForceVelocity::dFactor(double rate) const {
  const double x = rate / v_max;
  if (x <= -1) return 0.0;
  if (x <= 0) {
    const double d = 1 - x / curvature;
    return (1 + 1 / curvature) / (d * d) / v_max;
  }
  const double s = (1 + 1 / curvature) / (eccentric_max - 1);
  const double d = 1 + s * x;
  return (1 + 1 / curvature) / (d * d) / v_max;
}

void HillForceVelocity::Validate() const {
  auto bad = [](const char* field, double v) {
    throw std::invalid_argument(std::string("fem/active.cc: force_velocity.") + field +
                                " out of range: " + std::to_string(v));
  };
  if (!std::isfinite(v_max) || !(v_max > 0)) bad("v_max (must be > 0)", v_max);
  if (!std::isfinite(curvature) || !(curvature > 0)) bad("curvature (must be > 0)", curvature);
  if (!std::isfinite(eccentric_max) || !(eccentric_max > 1)) bad("eccentric_max (must be > 1)", eccentric_max);
}

void GwmActive::Validate() const {
  auto bad = [](const char* field, double v) {
    throw std::invalid_argument(std::string("fem/active.cc: GwmActive.") + field +
                                " out of range: " + std::to_string(v));
  };
  if (!std::isfinite(tau_max) || tau_max < 0) bad("tau_max", tau_max);
  if (!std::isfinite(ca_max) || ca_max <= 0) bad("ca_max", ca_max);
  if (!std::isfinite(n) || n <= 0) bad("n", n);
  if (!std::isfinite(b)) bad("b", b);
  if (!std::isfinite(L) || L <= 0) bad("L", L);
  if (!std::isfinite(l0)) bad("l0", l0);
}

}  // namespace cosim::fem
