#include "fem/material.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include <Eigen/LU>

#include "fem/material_internal.h"

namespace cosim::fem {

double Volumetric::U(double J) const {
  switch (form) {
    case Form::kLogSquared: { const double l = std::log(J); return 0.5 * K * l * l; }
    case Form::kQuadratic: return 0.5 * K * (J - 1) * (J - 1);
    case Form::kSimo1985: return 0.25 * K * (J * J - 1 - 2 * std::log(J));
  }
  return 0;
}
double Volumetric::dU(double J) const {
  switch (form) {
    case Form::kLogSquared: return K * std::log(J) / J;
    case Form::kQuadratic: return K * (J - 1);
    case Form::kSimo1985: return 0.5 * K * (J - 1 / J);
  }
  return 0;
}
double Volumetric::d2U(double J) const {
  switch (form) {
    case Form::kLogSquared: return K * (1 - std::log(J)) / (J * J);
    case Form::kQuadratic: return K;
    case Form::kSimo1985: return 0.5 * K * (1 + 1 / (J * J));
  }
  return 0;
}

Vec6 ToVoigt(const Mat3& S) {
  Vec6 v;
  v << S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(1, 2), S(0, 2);
  return v;
}
Mat3 FromVoigt(const Vec6& s) {
  Mat3 S;
  S << s(0), s(3), s(5), s(3), s(1), s(4), s(5), s(4), s(2);
  return S;
}

namespace internal {

Mat6 SymOdot(const Mat3& A, const Mat3& B) {
  Mat6 M;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {
      const int i = kVoigtI[a], j = kVoigtJ[a], k = kVoigtI[b], l = kVoigtJ[b];
      M(a, b) = 0.5 * (A(i, k) * B(j, l) + A(i, l) * B(j, k));
    }
  return M;
}
Mat6 Outer(const Mat3& A, const Mat3& B) { return ToVoigt(A) * ToVoigt(B).transpose(); }

PointKinematics MakeKinematics(const Mat3& F) {
  if (!F.allFinite()) {
    std::ostringstream os;
    os << "fem/material.cc: non-finite deformation gradient F = [" << F.row(0) << "; "
       << F.row(1) << "; " << F.row(2) << "]";
    throw std::domain_error(os.str());
  }
  PointKinematics k;
  k.J = F.determinant();
  if (!(k.J > 0))
    throw std::domain_error("fem/material.cc: det F = " + std::to_string(k.J) +
                            " <= 0 (inverted material point)");
  k.C = F.transpose() * F;
  k.Ci = k.C.inverse();
  k.j23 = std::pow(k.J, -2.0 / 3.0);
  k.Cbar = k.j23 * k.C;
  return k;
}

IsochoricResponse Project(const PointKinematics& k, const Fictitious& f) {
  // Voigt tensor components; a double contraction over a symmetric index pair
  // weights the shear entries by 2.
  Vec6 w;
  w << 1, 1, 1, 2, 2, 2;
  Mat6 II = Mat6::Zero();
  II.diagonal() << 1, 1, 1, 0.5, 0.5, 0.5;
  const Mat6 P = II - Outer(k.Ci, k.C) / 3.0;
  const double tr = k.j23 * (f.Sbar.array() * k.C.array()).sum();  // (J^-2/3 Sbar) : C
  IsochoricResponse r;
  r.W = f.W;
  r.S = k.j23 * f.Sbar - tr / 3.0 * k.Ci;
  const Mat6 Pw = P * w.asDiagonal();
  r.CC = k.j23 * k.j23 * (Pw * f.CCbar * Pw.transpose()) +
         2.0 / 3.0 * tr * (SymOdot(k.Ci, k.Ci) - Outer(k.Ci, k.Ci) / 3.0) -
         2.0 / 3.0 * (Outer(k.Ci, r.S) + Outer(r.S, k.Ci));
  return r;
}

}  // namespace internal

namespace {

using internal::Fictitious;
using internal::Outer;
using internal::PointKinematics;

// Neo-Hookean, uncoupled, closed form: W = mu/2 (J^-2/3 I1 - 3).
// S = mu J^-2/3 (I - I1/3 C^-1)
// CC = 2 dS/dC = mu J^-2/3 [ -2/3 (I (x) Ci + Ci (x) I) + 2/9 I1 Ci (x) Ci
//                            + 2/3 I1 (Ci odot Ci) ]
IsochoricResponse EvaluateNeoHookean(const NeoHookean& p, const PointKinematics& k) {
  const double I1 = k.C.trace();
  const Mat3 I = Mat3::Identity();
  IsochoricResponse r;
  r.W = 0.5 * p.mu * (k.j23 * I1 - 3);
  r.S = p.mu * k.j23 * (I - I1 / 3 * k.Ci);
  r.CC = p.mu * k.j23 *
         (-2.0 / 3.0 * (Outer(I, k.Ci) + Outer(k.Ci, I)) + 2.0 / 9.0 * I1 * Outer(k.Ci, k.Ci) +
          2.0 / 3.0 * I1 * internal::SymOdot(k.Ci, k.Ci));
  return r;
}

// Energy W(I1_bar, I2_bar) with first and second partial derivatives.
struct InvariantEnergy {
  double W = 0, W1 = 0, W2 = 0, W11 = 0, W22 = 0, W12 = 0;
};

// Sbar = 2 [(W1 + I1 W2) I - W2 Cbar],  Y := I1 I - Cbar = dI2/dCbar,
// CCbar = 4 [W11 I(x)I + W22 Y(x)Y + W12 (I(x)Y + Y(x)I) + W2 (I(x)I - II)].
Fictitious IsotropicFictitious(const InvariantEnergy& e, const Mat3& Cbar) {
  const Mat3 I = Mat3::Identity();
  const double I1 = Cbar.trace();
  const Mat3 Y = I1 * I - Cbar;
  Mat6 II = Mat6::Zero();
  II.diagonal() << 1, 1, 1, 0.5, 0.5, 0.5;
  Fictitious f;
  f.W = e.W;
  f.Sbar = 2 * ((e.W1 + I1 * e.W2) * I - e.W2 * Cbar);
  f.CCbar = 4 * (e.W11 * Outer(I, I) + e.W22 * Outer(Y, Y) + e.W12 * (Outer(I, Y) + Outer(Y, I)) +
                 e.W2 * (Outer(I, I) - II));
  return f;
}

Fictitious MooneyRivlinFictitious(const MooneyRivlin& p, const PointKinematics& k) {
  const double I1 = k.Cbar.trace();
  const double I2 = 0.5 * (I1 * I1 - (k.Cbar * k.Cbar).trace());
  InvariantEnergy e;
  e.W = p.c1 * (I1 - 3) + p.c2 * (I2 - 3);
  e.W1 = p.c1;
  e.W2 = p.c2;
  return IsotropicFictitious(e, k.Cbar);
}

Fictitious YeohFictitious(const Yeoh& p, const PointKinematics& k) {
  const double d = k.Cbar.trace() - 3;
  InvariantEnergy e;
  e.W = d * (p.c10 + d * (p.c20 + d * p.c30));
  e.W1 = p.c10 + d * (2 * p.c20 + 3 * d * p.c30);
  e.W11 = 2 * p.c20 + 6 * d * p.c30;
  return IsotropicFictitious(e, k.Cbar);
}

Fictitious VerondaWestmannFictitious(const VerondaWestmann& p, const PointKinematics& k) {
  const double I1 = k.Cbar.trace();
  const double I2 = 0.5 * (I1 * I1 - (k.Cbar * k.Cbar).trace());
  const double x = p.c2 * (I1 - 3);
  InvariantEnergy e;
  e.W = p.c1 * std::expm1(x) - 0.5 * p.c1 * p.c2 * (I2 - 3);
  e.W1 = p.c1 * p.c2 * std::exp(x);
  e.W11 = p.c2 * e.W1;
  e.W2 = -0.5 * p.c1 * p.c2;
  return IsotropicFictitious(e, k.Cbar);
}

// FEBio "neo-Hookean", on the full C (see material.h).
IsochoricResponse EvaluateCoupledNeoHookean(const CoupledNeoHookean& p, const PointKinematics& k) {
  const double lnJ = std::log(k.J);
  IsochoricResponse r;
  r.W = p.mu * (0.5 * (k.C.trace() - 3) - lnJ) + 0.5 * p.lambda * lnJ * lnJ;
  r.S = p.mu * (Mat3::Identity() - k.Ci) + p.lambda * lnJ * k.Ci;
  r.CC = p.lambda * Outer(k.Ci, k.Ci) + 2 * (p.mu - p.lambda * lnJ) * internal::SymOdot(k.Ci, k.Ci);
  return r;
}

// St Venant-Kirchhoff (FEBio "isotropic elastic"), on the full C.
IsochoricResponse EvaluateStVenantKirchhoff(const StVenantKirchhoff& p, const PointKinematics& k) {
  const Mat3 I = Mat3::Identity();
  const Mat3 E = 0.5 * (k.C - I);
  const double trE = E.trace();
  IsochoricResponse r;
  r.W = 0.5 * p.lambda * trE * trE + p.mu * (E.array() * E.array()).sum();
  r.S = p.lambda * trE * I + 2 * p.mu * E;
  r.CC = p.lambda * Outer(I, I) + 2 * p.mu * internal::SymOdot(I, I);
  return r;
}

// Unit fiber direction or zero.
Vec3 UnitFiber(const Vec3& a0) {
  const double n = a0.norm();
  if (n == 0) return Vec3::Zero();
  if (!std::isfinite(n)) {
    std::ostringstream os;
    os << "fem/material.cc: non-finite fiber direction a0 = [" << a0.transpose() << "]";
    throw std::domain_error(os.str());
  }
  return a0 / n;
}

// HGO, with E = I4_bar - 1 > 0 and x = k2 E^2:
//   W = k1/2 E^2 expm1(x)/x,  W4 = k1 E exp(x),  W44 = k1 exp(x) (1 + 2x),
//   Sbar = 2 W4 A0, CCbar = 4 W44 A0 (x) A0.
Fictitious HgoFictitious(const HgoFiber& p, const PointKinematics& k, const Vec3& a0_in) {
  const Vec3 a0 = UnitFiber(a0_in);
  if (a0.squaredNorm() == 0) return {};
  const double E = a0.dot(k.Cbar * a0) - 1;
  if (!(E > 0)) return {};  // tension only
  const double x = p.k2 * E * E;
  const double ex = std::exp(x);
  const double phi = x == 0 ? 1.0 : std::expm1(x) / x;
  const Mat3 A0 = a0 * a0.transpose();
  Fictitious f;
  f.W = 0.5 * p.k1 * E * E * phi;
  f.Sbar = 2 * p.k1 * E * ex * A0;
  f.CCbar = 4 * p.k1 * ex * (1 + 2 * x) * Outer(A0, A0);
  return f;
}

// exp(-x) Ei(x) for x > 0 (Ei: exponential integral), finite for every x:
// beyond x = 700, where Ei overflows, its asymptotic series (1/x) sum k!/x^k,
// whose terms fall below 1e-17 of the sum long before they would grow.
double ScaledEi(double x) {
  if (x < 700) return std::expint(x) * std::exp(-x);
  double term = 1 / x, sum = term;
  for (int k = 1; k < 40 && term > 1e-17 * sum; ++k) {
    term *= k / x;
    sum += term;
  }
  return sum;
}

// Gauss-Legendre nodes / weights on [-1, 1] (Newton on P_16).
struct GaussLegendre16 {
  double x[16], w[16];
  GaussLegendre16() {
    constexpr int n = 16;
    for (int i = 0; i < n; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int j = 2; j <= n; ++j) {
          const double p2 = ((2 * j - 1) * z * p1 - (j - 1) * p0) / j;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};

// Toe energy of the exp-linear fiber without its factor c3:
//   integral_1^lam expm1(c4 (s - 1))/s ds = exp(-c4) (Ei(c4 lam) - Ei(c4)) - ln lam.
// For c4 (lam - 1) <= 1 the closed form cancels (every term ~1/c4, the sum
// ~c4 (lam - 1)^2 / 2), so there it is integrated by 16-point Gauss-Legendre
// (the integrand is smooth there); above, the closed form with ScaledEi:
// exp(-c4) Ei(c4 lam) = exp(c4 (lam - 1)) ScaledEi(c4 lam). Measured against a
// 40-digit quadrature for c4 in [0.01, 400], lam in [1 + 1e-8, 3]: relative
// error below 1e-14 in both branches.
double ExpLinearToe(double c4, double lam) {
  const double d = lam - 1;
  if (!(d > 0)) return 0;
  if (c4 * d <= 1) {
    static const GaussLegendre16 gl;
    double sum = 0;
    for (int i = 0; i < 16; ++i) {
      const double s = 1 + 0.5 * d * (gl.x[i] + 1);
      sum += gl.w[i] * std::expm1(c4 * (s - 1)) / s;
    }
    return 0.5 * d * sum;
  }
  return std::exp(c4 * d) * ScaledEi(c4 * lam) - ScaledEi(c4) - std::log(lam);
}

// Exp-linear fiber as a function of I4_bar = lbar^2: with sn = lbar W'(lbar)
// and cn = lbar sn' - 2 sn (FEBio's names),
//   W4 = sn / (2 I4),  W44 = cn / (4 I4^2),  Sbar = 2 W4 A0,  CCbar = 4 W44 A0 (x) A0.
Fictitious ExpLinearFictitious(const ExpLinearFiber& p, const PointKinematics& k, const Vec3& a0_in) {
  const Vec3 a0 = UnitFiber(a0_in);
  if (a0.squaredNorm() == 0) return {};
  const double I4 = a0.dot(k.Cbar * a0);
  if (!(I4 >= 1)) return {};  // tension only; FEBio evaluates from lbar >= 1 on
  const double lam = std::sqrt(I4), lm = p.lam_max;
  const double c3 = p.c3 == 0 ? p.c5 / p.c4 * std::exp(-p.c4 * (lm - 1)) : p.c3;
  double sn, cn, W;
  if (lam < lm) {
    const double em1 = std::expm1(p.c4 * (lam - 1));
    sn = c3 * em1;
    cn = c3 * (p.c4 * lam * (em1 + 1) - 2 * em1);
    W = c3 * ExpLinearToe(p.c4, lam);
  } else {
    const double c6 = c3 * std::expm1(p.c4 * (lm - 1)) - p.c5 * lm;
    sn = p.c5 * lam + c6;
    cn = -p.c5 * lam - 2 * c6;
    W = c3 * ExpLinearToe(p.c4, lm) + p.c5 * (lam - lm) + c6 * std::log(lam / lm);
  }
  const Mat3 A0 = a0 * a0.transpose();
  Fictitious f;
  f.W = W;
  f.Sbar = sn / I4 * A0;
  f.CCbar = cn / (I4 * I4) * Outer(A0, A0);
  return f;
}

IsochoricResponse EvaluateActive(const ActiveFiber& p, const PointKinematics& k,
                                 const MaterialPointInput& in) {
  if (!std::isfinite(in.activation))
    throw std::domain_error("fem/material.cc: ActiveFiber: non-finite activation " +
                            std::to_string(in.activation));
  const Vec3 a0 = UnitFiber(in.a0);
  if (a0.squaredNorm() == 0 || !(in.activation > 0)) return {};
  const double lam2 = a0.dot(k.C * a0);
  const double lam = std::sqrt(lam2);
  double T = p.law.StressFromActivation(in.activation, lam);
  double dT = p.law.dStressFromActivationDLambda(in.activation, lam);
  if (p.force_velocity.enabled && in.dt > 0 && in.fiber_stretch_start > 0) {
    const double rate = (lam - in.fiber_stretch_start) / in.dt;
    const double f = p.force_velocity.Factor(rate);
    dT = dT * f + T * p.force_velocity.dFactor(rate) / in.dt;
    T *= f;
  }
  const Mat3 A0 = a0 * a0.transpose();
  const double g = T / lam2;                        // S = g A0 (Kirchhoff)
  const double dg = (dT / lam2 - 2 * T / (lam2 * lam)) / lam;  // 2 dg/dC = dg A0
  IsochoricResponse r;
  if (p.measure == ActiveFiber::Measure::kKirchhoff) {
    r.S = g * A0;
    r.CC = dg * Outer(A0, A0);
  } else if (p.measure == ActiveFiber::Measure::kCauchy) {
    r.S = k.J * g * A0;
    r.CC = k.J * (dg * Outer(A0, A0) + g * Outer(A0, k.Ci));
  } else {  // kKirchhoffDeviatoric: S = g A0 - T/3 C^-1, 2 dT/dC = T'/lambda A0
    r.S = g * A0 - T / 3 * k.Ci;
    r.CC = dg * Outer(A0, A0) - dT / (3 * lam) * Outer(k.Ci, A0) +
           2.0 / 3.0 * T * internal::SymOdot(k.Ci, k.Ci);
  }
  return r;
}

const char* PartName(const IsochoricPart& part) {
  static constexpr const char* kNames[] = {"NeoHookean",      "MooneyRivlin",  "Yeoh",
                                           "Ogden",           "HgoFiber",      "ActiveFiber",
                                           "VerondaWestmann", "ExpLinearFiber",
                                           "CoupledNeoHookean", "StVenantKirchhoff"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == std::variant_size_v<IsochoricPart>);
  return kNames[part.index()];
}

void CheckFinite(const IsochoricPart& part, const PointKinematics& k, double W, const Mat3& S,
                 const Mat6& CC) {
  if (!std::isfinite(W) || !S.allFinite() || !CC.allFinite())
    throw std::domain_error(std::string("fem/material.cc: ") + PartName(part) +
                            " gives a non-finite response at det F = " + std::to_string(k.J) +
                            " (parameters or deformation out of range)");
}

// Parts written as energies of C_bar (MR, Yeoh, Ogden, HGO) add their
// fictitious response into *fict (the projection is linear, so the sum is
// projected once); the others (NH closed form, active) add their response
// into *direct.
void AccumulatePart(const IsochoricPart& part, const PointKinematics& k,
                    const MaterialPointInput& in, Fictitious* fict, IsochoricResponse* direct,
                    bool* any_fict) {
  auto add_fict = [&](const Fictitious& f) {
    CheckFinite(part, k, f.W, f.Sbar, f.CCbar);
    fict->W += f.W;
    fict->Sbar += f.Sbar;
    fict->CCbar += f.CCbar;
    *any_fict = true;
  };
  auto add_direct = [&](const IsochoricResponse& r) {
    CheckFinite(part, k, r.W, r.S, r.CC);
    direct->W += r.W;
    direct->S += r.S;
    direct->CC += r.CC;
  };
  std::visit(
      [&](const auto& p) {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, NeoHookean>) add_direct(EvaluateNeoHookean(p, k));
        else if constexpr (std::is_same_v<T, MooneyRivlin>) add_fict(MooneyRivlinFictitious(p, k));
        else if constexpr (std::is_same_v<T, Yeoh>) add_fict(YeohFictitious(p, k));
        else if constexpr (std::is_same_v<T, Ogden>) add_fict(internal::OgdenFictitious(p, k.Cbar));
        else if constexpr (std::is_same_v<T, HgoFiber>) {
          if (in.a0.squaredNorm() > 0) add_fict(HgoFictitious(p, k, in.a0));
        } else if constexpr (std::is_same_v<T, VerondaWestmann>) {
          add_fict(VerondaWestmannFictitious(p, k));
        } else if constexpr (std::is_same_v<T, ExpLinearFiber>) {
          if (in.a0.squaredNorm() > 0) add_fict(ExpLinearFictitious(p, k, in.a0));
        } else if constexpr (std::is_same_v<T, CoupledNeoHookean>) {
          add_direct(EvaluateCoupledNeoHookean(p, k));
        } else if constexpr (std::is_same_v<T, StVenantKirchhoff>) {
          add_direct(EvaluateStVenantKirchhoff(p, k));
        } else {
          static_assert(std::is_same_v<T, ActiveFiber>);
          add_direct(EvaluateActive(p, k, in));
        }
      },
      part);
}

IsochoricResponse Finish(const PointKinematics& k, const Fictitious& fict,
                         IsochoricResponse direct, bool any_fict) {
  if (!any_fict) return direct;
  const IsochoricResponse r = internal::Project(k, fict);
  direct.W += r.W;
  direct.S += r.S;
  direct.CC += r.CC;
  return direct;
}

}  // namespace

bool IsCoupled(const IsochoricPart& part) {
  return std::holds_alternative<CoupledNeoHookean>(part) || std::holds_alternative<StVenantKirchhoff>(part);
}

bool HasCoupledParts(const Material& m) {
  for (const IsochoricPart& p : m.parts)
    if (IsCoupled(p)) return true;
  return false;
}

bool IsRateDependent(const Material& m) {
  for (const IsochoricPart& p : m.parts)
    if (const auto* a = std::get_if<ActiveFiber>(&p); a && a->force_velocity.enabled) return true;
  return false;
}

Lame LameFromYoungPoisson(double E, double v) {
  if (!std::isfinite(E) || !(E > 0) || !std::isfinite(v) || !(v > -1 && v < 0.5))
    throw std::invalid_argument("fem/material.cc: Young's modulus E = " + std::to_string(E) +
                                " and Poisson's ratio v = " + std::to_string(v) +
                                " need E > 0 and -1 < v < 0.5");
  return {0.5 * E / (1 + v), v * E / ((1 + v) * (1 - 2 * v))};
}

PartKind KindOf(const IsochoricPart& part) {
  if (std::holds_alternative<HgoFiber>(part) || std::holds_alternative<ExpLinearFiber>(part))
    return PartKind::kPassiveFiber;
  if (std::holds_alternative<ActiveFiber>(part)) return PartKind::kActiveFiber;
  return PartKind::kIsotropic;
}

bool Selects(PartSelection selection, PartKind kind) {
  switch (selection) {
    case PartSelection::kAll: return true;
    case PartSelection::kIsotropicMatrix: return kind == PartKind::kIsotropic;
    case PartSelection::kPassiveFibers: return kind == PartKind::kPassiveFiber;
    case PartSelection::kActiveFibers: return kind == PartKind::kActiveFiber;
    case PartSelection::kFibers: return kind != PartKind::kIsotropic;
  }
  return false;
}

IsochoricResponse Evaluate(const IsochoricPart& part, const MaterialPointInput& in) {
  const PointKinematics k = internal::MakeKinematics(in.F);
  Fictitious fict;
  IsochoricResponse direct;
  bool any_fict = false;
  AccumulatePart(part, k, in, &fict, &direct, &any_fict);
  return Finish(k, fict, direct, any_fict);
}

IsochoricResponse EvaluateIsochoric(const Material& m, const MaterialPointInput& in,
                                    PartSelection selection) {
  const PointKinematics k = internal::MakeKinematics(in.F);
  Fictitious fict;
  IsochoricResponse direct;
  bool any_fict = false;
  for (const auto& part : m.parts) {
    if (Selects(selection, KindOf(part))) AccumulatePart(part, k, in, &fict, &direct, &any_fict);
  }
  return Finish(k, fict, direct, any_fict);
}

IsochoricResponse EvaluateIsochoric(const Material& m, const MaterialPointInput& in) {
  return EvaluateIsochoric(m, in, PartSelection::kAll);
}

void ValidateMaterial(const Material& m) {
  auto fail = [&](size_t part, const std::string& field, double v) {
    std::ostringstream os;
    os << "fem/material.cc: material '" << m.name << "'";
    if (part != size_t(-1)) os << " part " << part << " (" << PartName(m.parts[part]) << ")";
    os << ": " << field << " = " << v << " is invalid";
    throw std::invalid_argument(os.str());
  };
  auto finite = [&](size_t part, const char* field, double v) {
    if (!std::isfinite(v)) fail(part, field, v);
  };
  bool any_isotropic = false;
  for (size_t i = 0; i < m.parts.size(); ++i) {
    const IsochoricPart& part = m.parts[i];
    if (const auto* p = std::get_if<NeoHookean>(&part)) {
      finite(i, "mu", p->mu);
    } else if (const auto* p = std::get_if<MooneyRivlin>(&part)) {
      finite(i, "c1", p->c1);
      finite(i, "c2", p->c2);
    } else if (const auto* p = std::get_if<Yeoh>(&part)) {
      finite(i, "c10", p->c10);
      finite(i, "c20", p->c20);
      finite(i, "c30", p->c30);
    } else if (const auto* p = std::get_if<Ogden>(&part)) {
      if (p->mu.empty() || p->mu.size() != p->alpha.size())
        fail(i, "number of mu / alpha terms", double(p->mu.size()));
      for (size_t t = 0; t < p->mu.size(); ++t) {
        finite(i, ("mu[" + std::to_string(t) + "]").c_str(), p->mu[t]);
        if (!std::isfinite(p->alpha[t]) || p->alpha[t] == 0)
          fail(i, "alpha[" + std::to_string(t) + "]", p->alpha[t]);
      }
    } else if (const auto* p = std::get_if<HgoFiber>(&part)) {
      if (!std::isfinite(p->k1) || p->k1 < 0) fail(i, "k1", p->k1);
      finite(i, "k2", p->k2);
    } else if (const auto* p = std::get_if<VerondaWestmann>(&part)) {
      if (!std::isfinite(p->c1) || !(p->c1 > 0)) fail(i, "c1", p->c1);
      if (!std::isfinite(p->c2) || !(p->c2 > 0)) fail(i, "c2", p->c2);
    } else if (const auto* p = std::get_if<ExpLinearFiber>(&part)) {
      if (!std::isfinite(p->c3) || p->c3 < 0) fail(i, "c3", p->c3);
      if (!std::isfinite(p->c4) || p->c4 < 0 || (p->c3 == 0 && p->c4 == 0)) fail(i, "c4 (> 0 when c3 = 0)", p->c4);
      if (!std::isfinite(p->c5) || p->c5 < 0) fail(i, "c5", p->c5);
      if (!std::isfinite(p->lam_max) || p->lam_max < 1) fail(i, "lam_max", p->lam_max);
    } else if (IsCoupled(part)) {
      const auto* nh = std::get_if<CoupledNeoHookean>(&part);
      const auto* svk = std::get_if<StVenantKirchhoff>(&part);
      const double mu = nh ? nh->mu : svk->mu, lambda = nh ? nh->lambda : svk->lambda;
      if (!std::isfinite(mu) || !(mu > 0)) fail(i, "mu", mu);
      if (!std::isfinite(lambda) || !(lambda + 2 * mu / 3 > 0))
        fail(i, "lambda (bulk modulus lambda + 2 mu/3 > 0)", lambda);
    } else if (const auto* p = std::get_if<ActiveFiber>(&part)) {
      try {
        p->law.Validate();
        if (p->force_velocity.enabled) p->force_velocity.Validate();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("fem/material.cc: material '" + m.name + "' part " +
                                    std::to_string(i) + ": " + e.what());
      }
    }
    any_isotropic = any_isotropic || KindOf(part) == PartKind::kIsotropic;
  }
  if (any_isotropic && !(InitialShearModulus(m) > 0))
    fail(size_t(-1), "initial shear modulus", InitialShearModulus(m));
  if (!std::isfinite(m.volumetric.K) || m.volumetric.K < 0)
    fail(size_t(-1), "bulk modulus K", m.volumetric.K);
  if (!std::isfinite(m.density) || m.density < 0) fail(size_t(-1), "density", m.density);
}

double InitialShearModulus(const IsochoricPart& part) {
  return std::visit(
      [](const auto& p) -> double {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, NeoHookean>) return p.mu;
        else if constexpr (std::is_same_v<T, MooneyRivlin>) return 2 * (p.c1 + p.c2);
        else if constexpr (std::is_same_v<T, Yeoh>) return 2 * p.c10;
        else if constexpr (std::is_same_v<T, Ogden>) {
          double s = 0;
          for (size_t i = 0; i < p.mu.size() && i < p.alpha.size(); ++i) s += p.mu[i] * p.alpha[i];
          return 0.5 * s;
        } else if constexpr (std::is_same_v<T, VerondaWestmann>) return p.c1 * p.c2;
        else if constexpr (std::is_same_v<T, CoupledNeoHookean> || std::is_same_v<T, StVenantKirchhoff>)
          return p.mu;
        else return 0.0;  // fibers
      },
      part);
}

double InitialShearModulus(const Material& m) {
  double mu0 = 0;
  for (const auto& part : m.parts) mu0 += InitialShearModulus(part);
  return mu0;
}

// ---------------------------------------------------------------------------
// Presets (study Table 1).

namespace {

Material WithBulk(Material m) {
  m.volumetric.K = kPresetBulkToShear * InitialShearModulus(m);
  m.volumetric.form = Volumetric::Form::kSimo1985;
  return m;
}

HgoFiber StudyFiber() { return HgoFiber{0.17763, -0.16091}; }

}  // namespace

Material MusclePreset(double tau_max, OgdenConvention table1_reading) {
  if (!std::isfinite(tau_max) || tau_max < 0)
    throw std::invalid_argument("fem/material.cc: MusclePreset tau_max = " +
                                std::to_string(tau_max) + " MPa (must be finite, >= 0)");
  Material m;
  m.name = "muscle";
  m.parts.push_back(FromOgdenConvention(table1_reading, {0.01522, 0.03846, 0.0376, -2e-5}, {2, -2, 4, -4}));
  m.parts.push_back(StudyFiber());
  ActiveFiber act;
  act.law.tau_max = tau_max;
  m.parts.push_back(act);
  m.density = 1.06e-9;
  return WithBulk(m);
}

Material TendonPreset(OgdenConvention table1_reading) {
  Material m;
  m.name = "tendon";
  m.parts.push_back(FromOgdenConvention(table1_reading, {0.1522, 0.3846, 0.376, -2e-3}, {2, -2, 4, -4}));
  m.parts.push_back(StudyFiber());
  m.density = 1.12e-9;
  return WithBulk(m);
}

Material AponeurosisPreset() {
  Material m;
  m.name = "aponeurosis";
  // 30, 80, 800 N/cm^2; 1 N/cm^2 = 0.01 MPa.
  m.parts.push_back(Yeoh{0.30, 0.80, 8.0});
  m.density = 1.12e-9;
  return WithBulk(m);
}

}  // namespace cosim::fem
