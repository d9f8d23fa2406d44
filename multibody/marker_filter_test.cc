// Zero-phase Butterworth low-pass of marker trajectories: amplitude response against the
// closed form of the bilinear-transform Butterworth, zero phase, exact trends at the edges,
// gaps, errors.
#include <gtest/gtest.h>

#include <cmath>

#include "multibody/marker_filter.h"
#include "multibody/model.h"

namespace cosim::multibody {
namespace {

// Amplitude and phase of the component at frequency f of x[i0..i1) (least squares on sin, cos).
void FitSinusoid(const std::vector<double>& x, double fs, double f, int i0, int i1, double& amp, double& phase) {
  double ss = 0, cc = 0, sc = 0, xs = 0, xc = 0;
  for (int i = i0; i < i1; ++i) {
    const double s = std::sin(2 * M_PI * f * i / fs), c = std::cos(2 * M_PI * f * i / fs);
    ss += s * s;
    cc += c * c;
    sc += s * c;
    xs += x[i] * s;
    xc += x[i] * c;
  }
  const double det = ss * cc - sc * sc;
  const double a = (xs * cc - xc * sc) / det, b = (xc * ss - xs * sc) / det;  // x ~ a sin + b cos
  amp = std::hypot(a, b);
  phase = std::atan2(b, a);
}

// Forward-backward 2nd-order digital Butterworth (bilinear, pre-warped):
// |H|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^4).
TEST(MarkerFilter, AmplitudeResponseIsTheForwardBackwardButterworthAndPhaseIsZero) {
  const double fs = 100.0, fc = 6.0;
  for (double f : {0.5, 2.0, 6.0, 10.0, 20.0}) {
    std::vector<double> x(4000);
    for (int i = 0; i < 4000; ++i) x[i] = std::sin(2 * M_PI * f * i / fs);
    LowPassZeroPhase(x, fs, fc);
    double amp, phase;
    FitSinusoid(x, fs, f, 500, 3500, amp, phase);  // away from the edges
    const double r = std::tan(M_PI * f / fs) / std::tan(M_PI * fc / fs);
    const double expected = 1.0 / (1.0 + std::pow(r, 4));
    EXPECT_NEAR(amp, expected, 1e-6) << f << " Hz";
    if (expected > 1e-3) {
      EXPECT_NEAR(phase, 0.0, 1e-6) << f << " Hz";
    }
  }
}

TEST(MarkerFilter, ConstantAndLinearTrendsPassUnchangedUpToTheEdges) {
  std::vector<double> c(50, 0.7), x(50);
  for (int i = 0; i < 50; ++i) x[i] = 0.3 - 0.02 * i;  // range 0.98
  const std::vector<double> ref = x;
  LowPassZeroPhase(c, 100.0, 6.0);
  LowPassZeroPhase(x, 100.0, 6.0);
  for (int i = 0; i < 50; ++i) {
    EXPECT_NEAR(c[i], 0.7, 1e-14) << i;
    EXPECT_NEAR(x[i], ref[i], 1e-6) << i;  // start-up transient decayed over the padding
  }
}

// Missing samples stay missing; interior gaps are bridged for the filtering, so a slow
// sinusoid with single-sample drop-outs every 10 samples and a 5-sample gap filters to the
// gap-free result (within the bridge's error); leading and trailing NaN are left out.
TEST(MarkerFilter, GapsStayMissingAndDoNotDisturbTheFilteredSignal) {
  const int n = 300;
  std::vector<double> full(n), x(n);
  for (int i = 0; i < n; ++i) full[i] = x[i] = std::sin(2 * M_PI * 1.0 * i / 100.0);  // 1 Hz at 100 Hz
  for (int i = 3; i < n; i += 10) x[i] = NAN;
  for (int i = 150; i < 155; ++i) x[i] = NAN;
  x[0] = x[1] = x[n - 1] = NAN;
  LowPassZeroPhase(full, 100.0, 6.0);
  LowPassZeroPhase(x, 100.0, 6.0);
  for (int i = 0; i < n; ++i) {
    if (i % 10 == 3 || (i >= 150 && i < 155) || i < 2 || i == n - 1) {
      EXPECT_TRUE(std::isnan(x[i])) << i;
    } else if (i > 20 && i < n - 20) {  // away from the (different) edges
      EXPECT_NEAR(x[i], full[i], 2e-3) << i;
    }
  }
  std::vector<double> two = {NAN, 1.0, 3.0, NAN};
  LowPassZeroPhase(two, 100.0, 6.0);
  EXPECT_EQ(two[1], 1.0);
  EXPECT_EQ(two[2], 3.0);
}

TEST(MarkerFilter, TrialFilteringChecksSamplingAndCutoff) {
  mocap::MarkerTrajectories t;
  t.names = {"A"};
  for (int f = 0; f < 10; ++f) {
    t.time_s.push_back(0.01 * f);
    t.positions.push_back({Eigen::Vector3d(1.0, 2.0, 3.0)});
  }
  const mocap::MarkerTrajectories out = LowPassMarkers(t, 6.0);
  EXPECT_NEAR(out.positions[5][0].y(), 2.0, 1e-12);
  EXPECT_THROW(LowPassMarkers(t, 50.0), ModelError);  // = half the rate
  t.time_s[6] = 0.065;
  try {
    LowPassMarkers(t, 6.0);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 6"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::multibody
