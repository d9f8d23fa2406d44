// Load curves: every interpolation and extension mode against values worked
// out by hand from FEBio 4's definitions (FECore/PointCurve.cpp, restated in
// fem/load_curve.h), inside the points, at the points and beyond both ends.
#include "fem/load_curve.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace cosim::fem {
namespace {

using Interp = LoadCurve::Interpolation;
using Extend = LoadCurve::Extend;

LoadCurve Curve(std::vector<double> t, std::vector<double> v, Interp i, Extend e = Extend::kConstant) {
  LoadCurve c{"c", std::move(t), std::move(v), i, e};
  c.Validate();
  return c;
}

constexpr double kTol = 1e-14;

TEST(LoadCurveTest, LinearInsideAndConstantOutside) {
  const LoadCurve c = Curve({0, 1, 3}, {0, 2, 3}, Interp::kLinear);
  EXPECT_NEAR(c(0.25), 0.5, kTol);
  EXPECT_NEAR(c(1), 2, kTol);
  EXPECT_NEAR(c(2), 2.5, kTol);
  EXPECT_EQ(c(-5), 0);
  EXPECT_EQ(c(10), 3);
}

// FEBio STEP takes the value of the first point after t: v_i+1 on [t_i, t_i+1),
// v_0 only at t_0 itself; cosim's own kStep holds the previous value.
TEST(LoadCurveTest, FebioStepTakesTheNextPointsValue) {
  const LoadCurve f = Curve({0, 1, 3}, {0, 2, 5}, Interp::kFebioStep);
  EXPECT_EQ(f(0), 0);
  EXPECT_EQ(f(0.5), 2);
  EXPECT_EQ(f(1), 5);  // an interior point already takes the next value
  EXPECT_EQ(f(2.9), 5);
  EXPECT_EQ(f(3), 5);
  const LoadCurve s = Curve({0, 1, 3}, {0, 2, 5}, Interp::kStep);
  EXPECT_EQ(s(0.5), 0);
  EXPECT_EQ(s(1), 2);
  EXPECT_EQ(s(2.9), 2);
}

// Points (0,0) (1,1) (2,4) (3,3) (4,0). The quadratics through consecutive
// triples: q0 = t^2, q1 = -2t^2 + 9t - 6, q2 = -t^2 + 4t.
//   [0,1): q0;  [1,2): (2-t) q0 + (t-1) q1;  [2,3): (3-t) q1 + (t-2) q2;  [3,4]: q2.
TEST(LoadCurveTest, FebioSmoothBlendsTheQuadraticsThroughConsecutivePoints) {
  const LoadCurve c = Curve({0, 1, 2, 3, 4}, {0, 1, 4, 3, 0}, Interp::kFebioSmooth);
  EXPECT_NEAR(c(0.5), 0.25, kTol);                      // q0(0.5)
  EXPECT_NEAR(c(1.5), 0.5 * 2.25 + 0.5 * 3.0, kTol);    // q0(1.5) = 2.25, q1(1.5) = 3
  EXPECT_NEAR(c(2.25), 0.75 * 4.125 + 0.25 * 3.9375, kTol);  // q1(2.25), q2(2.25)
  EXPECT_NEAR(c(3.5), 1.75, kTol);                      // q2(3.5)
  for (int i = 0; i <= 4; ++i) EXPECT_NEAR(c(i), c.value[i], kTol) << i;
  // It is not the monotone cubic: that one stays within [1, 4] on [1, 2], at
  // 1.5 it is (1 + 4)/2 + (m1 - m2)/8 with m1 = 2*1*3/(1+3) = 1.5, m2 = 0: 2.6875.
  const LoadCurve h = Curve({0, 1, 2, 3, 4}, {0, 1, 4, 3, 0}, Interp::kSmooth);
  EXPECT_NEAR(h(1.5), 2.6875, kTol);
  EXPECT_GT(std::abs(h(1.5) - c(1.5)), 0.05);
}

TEST(LoadCurveTest, FebioSmoothWithTwoOrThreePointsAndQuadraticData) {
  EXPECT_NEAR(Curve({0, 2}, {1, 5}, Interp::kFebioSmooth)(0.5), 2, kTol);  // linear
  const LoadCurve q = Curve({0, 1, 2}, {0, 1, 4}, Interp::kFebioSmooth);   // one quadratic: t^2
  EXPECT_NEAR(q(0.5), 0.25, kTol);
  EXPECT_NEAR(q(1.5), 2.25, kTol);
  // Samples of a quadratic are reproduced exactly on every interval.
  const LoadCurve s = Curve({0, 1, 2, 3, 4.5}, {0, 1, 4, 9, 20.25}, Interp::kFebioSmooth);
  for (double t : {0.3, 1.2, 2.7, 3.1, 4.4}) EXPECT_NEAR(s(t), t * t, 1e-13) << t;
}

TEST(LoadCurveTest, FebioSmoothStep) {
  // v = 1 + 2 s^3 (10 - 15 s + 6 s^2), s = t/2.
  const LoadCurve c = Curve({0, 2}, {1, 3}, Interp::kFebioSmoothStep);
  EXPECT_NEAR(c(1), 2, kTol);                          // s = 1/2: 1 + 2 (1/8)(4)
  EXPECT_NEAR(c(0.5), 1 + 2 * 6.625 / 64, kTol);       // s = 1/4: s^3 = 1/64, 10 - 3.75 + 0.375
  EXPECT_EQ(c(-1), 1);
  EXPECT_EQ(c(3), 3);
}

TEST(LoadCurveTest, ExtrapolateLinearUsesTheEndSegments) {
  const LoadCurve c = Curve({0, 1, 3}, {0, 2, 3}, Interp::kLinear, Extend::kExtrapolate);
  EXPECT_NEAR(c(-1), -2, kTol);
  EXPECT_NEAR(c(5), 4, kTol);  // slope 1/2 after t = 3
  // cosim's monotone cubic ends with the end secants: the same lines.
  const LoadCurve h = Curve({0, 1, 3}, {0, 2, 3}, Interp::kSmooth, Extend::kExtrapolate);
  EXPECT_NEAR(h(-1), -2, kTol);
  EXPECT_NEAR(h(5), 4, kTol);
}

TEST(LoadCurveTest, ExtrapolateStepFormsIsConstant) {
  for (Interp i : {Interp::kStep, Interp::kFebioStep, Interp::kFebioSmoothStep}) {
    const LoadCurve c = Curve({0, 1, 3}, {0, 2, 3}, i, Extend::kExtrapolate);
    EXPECT_EQ(c(-1), 0);
    EXPECT_EQ(c(5), 3);
  }
}

// FEBio extrapolates SMOOTH along the secant over D/1000 (D = 4: d = 0.004):
// before: slope q0(0.004)/0.004 = 0.004; after: v(3.996) = q2(3.996) =
// 3.996 * 0.004 = 0.015984, slope (0 - 0.015984)/0.004 = -3.996.
TEST(LoadCurveTest, ExtrapolateFebioSmoothUsesFebiosSecant) {
  const LoadCurve c = Curve({0, 1, 2, 3, 4}, {0, 1, 4, 3, 0}, Interp::kFebioSmooth, Extend::kExtrapolate);
  EXPECT_NEAR(c(-1), -0.004, kTol);
  EXPECT_NEAR(c(5), -3.996, 1e-12);
}

// Period D = 3 for points (0,0) (1,2) (3,3), linear; after the end t maps into
// (0, 3], before the start into [0, 3); the offset adds k (3 - 0) per period.
TEST(LoadCurveTest, RepeatAndRepeatOffsetBeyondBothEnds) {
  const LoadCurve r = Curve({0, 1, 3}, {0, 2, 3}, Interp::kLinear, Extend::kRepeat);
  const LoadCurve o = Curve({0, 1, 3}, {0, 2, 3}, Interp::kLinear, Extend::kRepeatOffset);
  struct Case { double t, repeat, offset; };
  const Case cases[] = {
      {3.5, 1.0, 4.0},      // 0.5 -> 1, k = 1
      {4.0, 2.0, 5.0},      // 1 -> 2
      {6.0, 3.0, 6.0},      // 3 (the end of the period, not its start) -> 3, k = 1
      {7.5, 2.25, 8.25},    // 1.5 -> 2.25, k = 2
      {-0.5, 2.75, -0.25},  // 2.5 -> 2.75, k = -1
      {-3.0, 0.0, -3.0},    // 0 -> 0, k = -1
      {-4.0, 2.5, -3.5},    // 2 -> 2.5, k = -2
      {3000.5, 1.0, 3001.0},  // k = 1000
  };
  for (const Case& c : cases) {
    EXPECT_NEAR(r(c.t), c.repeat, 1e-12) << c.t;
    EXPECT_NEAR(o(c.t), c.offset, 1e-12) << c.t;
  }
  // REPEAT OFFSET is continuous across the period ends.
  EXPECT_NEAR(o(3 + 1e-9), 3, 1e-8);
  EXPECT_NEAR(o(-1e-9), 0, 1e-8);
}

TEST(LoadCurveTest, RepeatUsesTheInterpolationInsideThePeriod) {
  // FEBio STEP, period 2: t = 2.5 -> 0.5 -> the next point's value.
  const LoadCurve s = Curve({0, 1, 2}, {0, 4, 1}, Interp::kFebioStep, Extend::kRepeat);
  EXPECT_EQ(s(2.5), 4);
  EXPECT_EQ(s(3.5), 1);
  // FEBio SMOOTH (one quadratic through (0,0) (1,1) (2,4): t^2), period 2 with offset 4.
  const LoadCurve q = Curve({0, 1, 2}, {0, 1, 4}, Interp::kFebioSmooth, Extend::kRepeatOffset);
  EXPECT_NEAR(q(2.5), 0.25 + 4, kTol);
  EXPECT_NEAR(q(-0.5), 2.25 - 4, kTol);
}

TEST(LoadCurveTest, OnePointIsConstantInEveryMode) {
  for (Extend e : {Extend::kConstant, Extend::kExtrapolate, Extend::kRepeat, Extend::kRepeatOffset}) {
    const LoadCurve c = Curve({1}, {7}, Interp::kFebioSmooth, e);
    EXPECT_EQ(c(-3), 7);
    EXPECT_EQ(c(1), 7);
    EXPECT_EQ(c(9), 7);
  }
}

TEST(LoadCurveTest, ValidateNamesTheCurveAndPoint) {
  LoadCurve c{"ramp", {0, 1, 1}, {0, 1, 2}};
  try {
    c.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'ramp'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("point 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::fem
