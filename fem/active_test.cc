// Tests of the scalar Guccione-Waldman-McCulloch active stress law against the
// derived facts for the study's parameter set (REFERENCE section 2; values
// quoted to 2-3 significant digits, so tolerances are half a unit of the last
// quoted digit) and its derivative against central finite differences.
#include "fem/active.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace cosim::fem {
namespace {

GwmActive StudyLaw() {
  GwmActive g;  // defaults are the study's Table 1 values
  g.tau_max = 1.0;
  return g;
}

TEST(GwmActiveTest, DefaultsAreTheStudyTable1Values) {
  const GwmActive g;
  EXPECT_EQ(g.ca_max, 15.0);
  EXPECT_EQ(g.n, 8.0);
  EXPECT_EQ(g.b, 1.6);
  EXPECT_EQ(g.L, 3.0);
  EXPECT_EQ(g.l0, 1.59);
}

TEST(GwmActiveTest, FullActivationLengthDependenceMatchesReference) {
  const GwmActive g = StudyLaw();
  // lambda L = l0 exactly at lambda = 0.53: no tension, and none below.
  EXPECT_EQ(g.StressFromActivation(1.0, 0.53), 0.0);
  EXPECT_EQ(g.StressFromActivation(1.0, 0.4), 0.0);
  EXPECT_NEAR(g.StressFromActivation(1.0, 0.6), 0.025, 0.0005);
  EXPECT_NEAR(g.StressFromActivation(1.0, 0.7), 0.72, 0.005);
  EXPECT_NEAR(g.StressFromActivation(1.0, 0.8), 0.98, 0.005);
  for (double lam = 0.9; lam <= 1.6; lam += 0.05)
    EXPECT_GE(g.StressFromActivation(1.0, lam), 0.998) << "lambda " << lam;
}

TEST(GwmActiveTest, ExcitationDependenceAtReferenceLengthMatchesReference) {
  const GwmActive g = StudyLaw();
  EXPECT_NEAR(g.Ca50(1.0), 5.13, 0.005);
  EXPECT_NEAR(g.StressFromActivation(0.25, 1.0), 0.075, 0.0005);
  EXPECT_NEAR(g.StressFromActivation(0.30, 1.0), 0.26, 0.005);
  EXPECT_NEAR(g.StressFromActivation(0.50, 1.0), 0.95, 0.005);
  EXPECT_EQ(g.StressFromActivation(0.0, 1.0), 0.0);
  // Definition of Ca50: half of tau_max at Ca = Ca50.
  EXPECT_NEAR(g.ActiveStress(g.Ca50(1.1), 1.1), 0.5, 1e-14);
}

TEST(GwmActiveTest, ScalesLinearlyWithTauMax) {
  GwmActive g = StudyLaw();
  const double t1 = g.StressFromActivation(0.4, 0.95);
  g.tau_max = 0.3;
  EXPECT_NEAR(g.StressFromActivation(0.4, 0.95), 0.3 * t1, 1e-15);
}

TEST(GwmActiveTest, DerivativeMatchesCentralFiniteDifference) {
  const GwmActive g = StudyLaw();
  for (double a : {0.1, 0.25, 0.5, 1.0}) {
    for (double lam = 0.54; lam < 1.6; lam += 0.037) {
      const double h = 1e-6;
      const double fd =
          (g.StressFromActivation(a, lam + h) - g.StressFromActivation(a, lam - h)) / (2 * h);
      const double d = g.dStressFromActivationDLambda(a, lam);
      EXPECT_NEAR(d, fd, 1e-7 * std::max(1.0, std::abs(d))) << "a " << a << " lambda " << lam;
    }
  }
  // C1 at the overlap threshold (n = 8 > 2): derivative vanishes there.
  EXPECT_EQ(g.dStressFromActivationDLambda(1.0, 0.53), 0.0);
  EXPECT_LT(g.dStressFromActivationDLambda(1.0, 0.53 + 1e-6), 1e-12);
}

TEST(GwmActiveTest, FiniteForExtremeStretch) {
  const GwmActive g = StudyLaw();
  EXPECT_DOUBLE_EQ(g.StressFromActivation(1.0, 500.0), 1.0);
  EXPECT_EQ(g.dStressFromActivationDLambda(1.0, 500.0), 0.0);
  EXPECT_TRUE(std::isfinite(g.dStressFromActivationDLambda(1e-3, 60.0)));
}

TEST(GwmActiveTest, ValidateNamesTheBadField) {
  GwmActive g = StudyLaw();
  g.n = -1;
  try {
    g.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GwmActive.n"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// Hill's force-velocity factor

TEST(HillForceVelocityTest, ShorteningBranchIsHillsHyperbola) {
  HillForceVelocity h;  // v_max 10 /s, k = 0.25, e = 1.5
  EXPECT_EQ(h.Factor(0.0), 1.0);
  EXPECT_EQ(h.Factor(-10.0), 0.0);   // at the maximal shortening rate
  EXPECT_EQ(h.Factor(-25.0), 0.0);   // beyond it
  EXPECT_EQ(h.dFactor(-25.0), 0.0);
  // Hill (1938): (F + a)(v + b) = (F0 + a) b with a = k F0, b = k v_max, v = -r.
  for (double v : {0.5, 1.0, 2.5, 5.0, 7.5, 9.9}) {
    const double F = h.Factor(-v);
    EXPECT_NEAR((F + 0.25) * (v + 2.5), 1.25 * 2.5, 1e-14) << v;
  }
  EXPECT_NEAR(h.Factor(-5.0), 1.0 / 6.0, 1e-15);  // (1 - 1/2) / (1 + 2)
}

TEST(HillForceVelocityTest, LengtheningRisesToTheEccentricPlateauAndIsC1AtZero) {
  HillForceVelocity h;
  const double slope0 = (1 + 1 / h.curvature) / h.v_max;  // 0.5 s
  EXPECT_NEAR(h.dFactor(0.0), slope0, 1e-15);
  EXPECT_NEAR(h.dFactor(1e-12), slope0, 1e-10);  // |f''| ~ 10 s^2 near 0
  EXPECT_NEAR(h.dFactor(-1e-12), slope0, 1e-10);
  EXPECT_NEAR(h.Factor(1e7), h.eccentric_max, 1e-6);
  // s = (1 + 1/k) / (e - 1) = 10: f(x = 0.5) = 1.5 - 0.5 / 6.
  EXPECT_NEAR(h.Factor(5.0), 1.5 - 0.5 / 6.0, 1e-15);
  double prev = -1;
  for (double r = -12; r <= 40; r += 0.25) {  // monotone non-decreasing, within [0, e]
    const double f = h.Factor(r);
    EXPECT_GE(f, prev) << r;
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, h.eccentric_max);
    prev = f;
  }
}

TEST(HillForceVelocityTest, DerivativeMatchesCentralFiniteDifference) {
  HillForceVelocity h;
  h.v_max = 6.0;
  h.curvature = 0.3;
  h.eccentric_max = 1.8;
  for (double r : {-5.9, -4.0, -1.0, -0.01, 0.01, 0.5, 3.0, 20.0}) {
    const double d = 1e-6;
    const double fd = (h.Factor(r + d) - h.Factor(r - d)) / (2 * d);
    EXPECT_NEAR(h.dFactor(r), fd, 1e-8 * std::max(1.0, std::abs(fd))) << r;
  }
}

TEST(HillForceVelocityTest, ValidateNamesTheBadField) {
  const auto message = [](HillForceVelocity h) {
    try {
      h.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  HillForceVelocity h;
  EXPECT_NO_THROW(h.Validate());
  h.v_max = 0;
  EXPECT_NE(message(h).find("v_max"), std::string::npos);
  h = HillForceVelocity{};
  h.curvature = std::nan("");
  EXPECT_NE(message(h).find("curvature"), std::string::npos);
  h = HillForceVelocity{};
  h.eccentric_max = 1.0;
  EXPECT_NE(message(h).find("eccentric_max"), std::string::npos);
}

}  // namespace
}  // namespace cosim::fem
