#include "fem/load_curve.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosim::fem {

namespace {

double Lerp(double t, double t0, double v0, double t1, double v1) {
  return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

// The quadratic through (t0, v0), (t1, v1), (t2, v2) at t (Lagrange form).
double Quadratic(double t, double t0, double v0, double t1, double v1, double t2, double v2) {
  return v0 * (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2)) +
         v1 * (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2)) +
         v2 * (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
}

}  // namespace

void LoadCurve::Validate() const {
  const std::string who = "load curve '" + name + "'";
  if (time.empty() || time.size() != value.size())
    throw std::invalid_argument(who + ": needs matching, non-empty time and value lists");
  for (size_t i = 0; i < time.size(); ++i) {
    if (!std::isfinite(time[i]) || !std::isfinite(value[i]))
      throw std::invalid_argument(who + ": point " + std::to_string(i + 1) + " is not finite");
    if (i > 0 && !(time[i] > time[i - 1]))
      throw std::invalid_argument(who + ": times must increase (point " + std::to_string(i + 1) +
                                  ")");
  }
}

double LoadCurve::operator()(double t) const {
  if (time.empty()) return 0.0;
  const size_t N = time.size() - 1;
  if (N == 0) return value[0];
  const double t0 = time.front(), tN = time.back();
  if (t >= t0 && t <= tN) return Inside(t);
  const double D = tN - t0;
  switch (extend) {
    case Extend::kConstant: break;
    case Extend::kExtrapolate:
      switch (interpolation) {
        case Interpolation::kStep:
        case Interpolation::kFebioStep:
        case Interpolation::kFebioSmoothStep: break;
        case Interpolation::kLinear:
        case Interpolation::kSmooth:  // the monotone cubic's end slopes are the end secants
          return t < t0 ? Lerp(t, t0, value[0], time[1], value[1])
                        : Lerp(t, time[N - 1], value[N - 1], tN, value[N]);
        case Interpolation::kFebioSmooth: {
          // FEBio's secant over a thousandth of the curve's span, not the end tangent.
          const double d = 1e-3 * D;
          return t < t0 ? Lerp(t, t0, value[0], t0 + d, Inside(t0 + d))
                        : Lerp(t, tN - d, Inside(tN - d), tN, value[N]);
        }
      }
      break;
    case Extend::kRepeat:
    case Extend::kRepeatOffset: {
      // k periods: after the end t - k D lands in (t0, tN], before the start t + k D in
      // [t0, tN) (k counted negative), as FEBio's shift-until-inside loops. The ceil
      // guess is corrected for rounding.
      double k = t > tN ? std::ceil((t - tN) / D) : -std::ceil((t0 - t) / D);
      if (t > tN) {
        while (t - k * D > tN) ++k;
        while (k > 1 && t - (k - 1) * D <= tN) --k;
      } else {
        while (t - k * D < t0) --k;
        while (k < -1 && t - (k + 1) * D >= t0) ++k;
      }
      const double tr = std::clamp(t - k * D, t0, tN);
      const double offset = extend == Extend::kRepeatOffset ? k * (value[N] - value[0]) : 0.0;
      return Inside(tr) + offset;
    }
  }
  return t < t0 ? value[0] : value[N];
}

double LoadCurve::Inside(double t) const {
  const size_t N = time.size() - 1;
  if (t <= time[0]) return value[0];
  if (t >= time[N]) return value[N];
  // n: the first point with time > t (1 <= n <= N); t lies in [t_n-1, t_n).
  const size_t n = std::upper_bound(time.begin(), time.end(), t) - time.begin();
  const size_t i = n - 1;
  const double ta = time[i], tb = time[n], va = value[i], vb = value[n];
  const double h = tb - ta, s = (t - ta) / h;
  switch (interpolation) {
    case Interpolation::kLinear: return Lerp(t, ta, va, tb, vb);
    case Interpolation::kStep: return va;
    case Interpolation::kFebioStep: return vb;
    case Interpolation::kFebioSmoothStep: return va + (vb - va) * s * s * s * (10 - 15 * s + 6 * s * s);
    case Interpolation::kFebioSmooth: {
      if (N == 1) return Lerp(t, ta, va, tb, vb);
      auto q = [&](size_t j) {  // the quadratic through points j, j+1, j+2
        return Quadratic(t, time[j], value[j], time[j + 1], value[j + 1], time[j + 2], value[j + 2]);
      };
      if (N == 2 || n == 1) return q(0);
      if (n == N) return q(N - 2);
      return Lerp(t, ta, q(i - 1), tb, q(i));
    }
    case Interpolation::kSmooth: {
      // Fritsch-Carlson monotone slopes.
      auto secant = [&](size_t k) { return (value[k + 1] - value[k]) / (time[k + 1] - time[k]); };
      auto slope = [&](size_t k) {
        if (k == 0) return secant(0);
        if (k == N) return secant(k - 1);
        const double a = secant(k - 1), b = secant(k);
        return (a * b <= 0) ? 0.0 : 2 * a * b / (a + b);
      };
      const double m0 = slope(i) * h, m1 = slope(n) * h;
      const double s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * va + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * vb +
             (s3 - s2) * m1;
    }
  }
  return va;
}

}  // namespace cosim::fem
