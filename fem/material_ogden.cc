// Ogden hyperelasticity as a primary matrix function of C_bar.
//
// With x_a the eigenvalues of C_bar (x_a = lbar_a^2) and Q its eigenvectors,
//   W    = sum_i mu_i/alpha_i sum_a (x_a^(alpha_i/2) - 1)
//   Sbar = 2 dW/dC_bar = Q diag(g(x_a)) Q^T,  g(x) = sum_i mu_i x^(p_i), p_i = alpha_i/2 - 1
//   CCbar = 2 dSbar/dC_bar = 2 Dg(C_bar), the Frechet derivative of the matrix
//   function g (Daleckii-Krein):  Dg(C)[H] = Q (Gamma o (Q^T H Q)) Q^T with the
//   first divided differences Gamma_ab = (g(x_a) - g(x_b))/(x_a - x_b),
//   Gamma_aa = g'(x_a).
// The classic spectral formula divides by (l_a^2 - l_b^2); here each divided
// difference of x^p is written as
//   (x^p - y^p)/(x - y) = y^(p-1) expm1(p t)/expm1(t),  t = ln(x/y),
// which is accurate to rounding for any separation, including t -> 0 (limit
// p y^(p-1)), so the result is smooth through equal stretches. Eigenvector
// ambiguity inside a (nearly) repeated eigenvalue cluster does not matter
// because Gamma is (nearly) constant on it.
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "fem/material_internal.h"

namespace cosim::fem {

namespace {

// (x^p - y^p)/(x - y) for x, y > 0, without cancellation, given
// t = ln(x/y), em1t = expm1(t) and ypm1 = y^(p-1).
double DividedPower(double t, double em1t, double ypm1, double p) {
  if (p == 0) return 0;
  if (t == 0) return p * ypm1;
  return ypm1 * (std::expm1(p * t) / em1t);
}

}  // namespace

namespace internal {

void ValidateOgden(const Ogden& o) {
  if (o.mu.size() != o.alpha.size())
    throw std::invalid_argument("fem/material_ogden.cc: Ogden has " + std::to_string(o.mu.size()) +
                                " mu but " + std::to_string(o.alpha.size()) + " alpha");
  for (size_t i = 0; i < o.alpha.size(); ++i) {
    if (!std::isfinite(o.alpha[i]) || o.alpha[i] == 0)
      throw std::invalid_argument("fem/material_ogden.cc: Ogden alpha[" + std::to_string(i) +
                                  "] = " + std::to_string(o.alpha[i]) + " (must be finite, nonzero)");
    if (!std::isfinite(o.mu[i]))
      throw std::invalid_argument("fem/material_ogden.cc: Ogden mu[" + std::to_string(i) +
                                  "] = " + std::to_string(o.mu[i]) + " (must be finite)");
  }
}

Fictitious OgdenFictitious(const Ogden& o, const Mat3& Cbar) {
  ValidateOgden(o);
  Eigen::SelfAdjointEigenSolver<Mat3> es(Cbar);
  const Vec3 x = es.eigenvalues();
  const Mat3& Q = es.eigenvectors();
  const size_t n = o.mu.size();
  Fictitious f;
  Vec3 g = Vec3::Zero();
  Mat3 gamma = Mat3::Zero();
  double lx[3], t[3][3], em1t[3][3];
  for (int a = 0; a < 3; ++a) lx[a] = std::log(x(a));
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      t[a][b] = lx[a] - lx[b];
      em1t[a][b] = std::expm1(t[a][b]);
    }
  for (size_t i = 0; i < n; ++i) {
    const double mu = o.mu[i], al = o.alpha[i], p = 0.5 * al - 1;
    double xp[3];  // x_a^p
    for (int a = 0; a < 3; ++a) {
      f.W += mu / al * std::expm1(0.5 * al * lx[a]);
      xp[a] = std::exp(p * lx[a]);
      g(a) += mu * xp[a];
      gamma(a, a) += 2 * mu * p * xp[a] / x(a);  // derivative of x^p
    }
    if (p == 0) continue;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        gamma(a, b) += 2 * mu * DividedPower(t[a][b], em1t[a][b], xp[b] / x(b), p);
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < a; ++b) gamma(a, b) = gamma(b, a);
  f.Sbar = Q * g.asDiagonal() * Q.transpose();
  // CCbar_ijkl = sum_ab Gamma_ab Q_ia Q_jb (Q_ka Q_lb + Q_la Q_kb)/2
  for (int A = 0; A < 6; ++A) {
    const int i = internal::kVoigtI[A], j = internal::kVoigtJ[A];
    for (int B = A; B < 6; ++B) {
      const int k = internal::kVoigtI[B], l = internal::kVoigtJ[B];
      double s = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          s += gamma(a, b) * Q(i, a) * Q(j, b) * 0.5 * (Q(k, a) * Q(l, b) + Q(l, a) * Q(k, b));
      f.CCbar(A, B) = s;
      f.CCbar(B, A) = s;
    }
  }
  return f;
}

}  // namespace internal

Ogden FromOgdenConvention(OgdenConvention convention, const std::vector<double>& coefficients,
                          const std::vector<double>& exponents) {
  if (coefficients.empty())
    throw std::invalid_argument("fem/material_ogden.cc: Ogden (" +
                                std::string(ToString(convention)) + ") has no terms");
  Ogden o{coefficients, exponents};
  internal::ValidateOgden(o);
  for (size_t i = 0; i < o.mu.size(); ++i) {
    switch (convention) {
      case OgdenConvention::kClassic: break;
      case OgdenConvention::kAbaqus: o.mu[i] = 2 * coefficients[i] / exponents[i]; break;
      case OgdenConvention::kFebio: o.mu[i] = coefficients[i] / exponents[i]; break;
    }
  }
  return o;
}

std::vector<double> OgdenCoefficients(const Ogden& o, OgdenConvention convention) {
  internal::ValidateOgden(o);
  std::vector<double> c = o.mu;
  for (size_t i = 0; i < c.size(); ++i) {
    switch (convention) {
      case OgdenConvention::kClassic: break;
      case OgdenConvention::kAbaqus: c[i] = 0.5 * o.mu[i] * o.alpha[i]; break;
      case OgdenConvention::kFebio: c[i] = o.mu[i] * o.alpha[i]; break;
    }
  }
  return c;
}

const char* ToString(OgdenConvention convention) {
  switch (convention) {
    case OgdenConvention::kClassic: return "classic";
    case OgdenConvention::kAbaqus: return "abaqus";
    case OgdenConvention::kFebio: return "febio";
  }
  return "?";
}

bool ParseOgdenConvention(const std::string& name, OgdenConvention* out) {
  for (OgdenConvention c : {OgdenConvention::kClassic, OgdenConvention::kAbaqus, OgdenConvention::kFebio})
    if (name == ToString(c)) {
      *out = c;
      return true;
    }
  return false;
}

}  // namespace cosim::fem
