#include "multibody/marker_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "multibody/model.h"

namespace cosim::multibody {
namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;
};

// 2nd-order Butterworth low-pass, bilinear transform with the cut-off pre-warped.
Biquad ButterworthLowPass(double rate_hz, double cutoff_hz) {
  const double k = std::tan(M_PI * cutoff_hz / rate_hz);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  Biquad f;
  f.b0 = k * k * norm;
  f.b1 = 2.0 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2.0 * (k * k - 1.0) * norm;
  f.a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  return f;
}

// One pass (direct form II transposed) over y, started in the steady state for y[0].
void Pass(const Biquad& f, std::vector<double>& y) {
  double z2 = (f.b2 - f.a2) * y[0];
  double z1 = (f.b1 - f.a1) * y[0] + z2;
  for (double& v : y) {
    const double x = v;
    const double out = f.b0 * x + z1;
    z1 = f.b1 * x - f.a1 * out + z2;
    z2 = f.b2 * x - f.a2 * out;
    v = out;
  }
}

// Forward-backward filtering of a run of finite samples, with odd-reflection padding.
void FiltFilt(const Biquad& f, double* x, int n, int pad_wanted) {
  const int pad = std::min(n - 1, pad_wanted);
  std::vector<double> y(n + 2 * pad);
  for (int i = 0; i < pad; ++i) y[i] = 2.0 * x[0] - x[pad - i];              // x[-pad..-1]
  for (int i = 0; i < n; ++i) y[pad + i] = x[i];
  for (int i = 0; i < pad; ++i) y[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];  // x[n..n+pad-1]
  Pass(f, y);
  std::reverse(y.begin(), y.end());
  Pass(f, y);
  std::reverse(y.begin(), y.end());
  for (int i = 0; i < n; ++i) x[i] = y[pad + i];
}

}  // namespace

void LowPassZeroPhase(std::vector<double>& x, double rate_hz, double cutoff_hz) {
  if (!(rate_hz > 0) || !(cutoff_hz > 0) || !(cutoff_hz < 0.5 * rate_hz))
    throw std::invalid_argument("LowPassZeroPhase: need 0 < cut-off (" + std::to_string(cutoff_hz) +
                                " Hz) < rate / 2 (rate " + std::to_string(rate_hz) + " Hz)");
  const Biquad f = ButterworthLowPass(rate_hz, cutoff_hz);
  const int pad = std::max(9, static_cast<int>(std::ceil(3.0 * rate_hz / cutoff_hz)));
  const int n = static_cast<int>(x.size());
  int first = 0, last = n - 1;
  while (first < n && !std::isfinite(x[first])) ++first;
  while (last >= 0 && !std::isfinite(x[last])) --last;
  if (last - first + 1 < 3) return;
  // Bridge interior gaps linearly for the filtering; the bridged samples stay missing.
  std::vector<double> y(x.begin() + first, x.begin() + last + 1);
  std::vector<char> missing(y.size(), 0);
  for (int i = 1; i < static_cast<int>(y.size()); ++i) {
    if (std::isfinite(y[i])) continue;
    int j = i;
    while (!std::isfinite(y[j])) ++j;  // y[last - first] is finite
    for (int k = i; k < j; ++k) {
      y[k] = y[i - 1] + (y[j] - y[i - 1]) * (k - i + 1) / (j - i + 1);
      missing[k] = 1;
    }
    i = j;
  }
  FiltFilt(f, y.data(), static_cast<int>(y.size()), pad);
  for (int i = 0; i < static_cast<int>(y.size()); ++i) x[first + i] = missing[i] ? NAN : y[i];
}

mocap::MarkerTrajectories LowPassMarkers(const mocap::MarkerTrajectories& trial, double cutoff_hz) {
  const int nf = trial.NumFrames();
  double rate = trial.rate_hz;
  if (nf >= 2) {
    const double dt = (trial.time_s[nf - 1] - trial.time_s[0]) / (nf - 1);
    for (int f = 1; f < nf; ++f) {
      const double step = trial.time_s[f] - trial.time_s[f - 1];
      if (!(std::abs(step - dt) <= 0.01 * dt))
        throw ModelError("marker low-pass: time steps are not uniform: frame " + std::to_string(f) + " at t = " +
                         std::to_string(trial.time_s[f]) + " s follows t = " + std::to_string(trial.time_s[f - 1]) +
                         " s (mean step " + std::to_string(dt) + " s)");
    }
    rate = 1.0 / dt;
  }
  if (!(cutoff_hz > 0) || !(cutoff_hz < 0.5 * rate))
    throw ModelError("marker low-pass: cut-off " + std::to_string(cutoff_hz) + " Hz must be above 0 and below " +
                     "half the sampling rate (" + std::to_string(rate) + " Hz)");
  mocap::MarkerTrajectories out = trial;
  std::vector<double> series(nf);
  for (int m = 0; m < trial.NumMarkers(); ++m)
    for (int d = 0; d < 3; ++d) {
      for (int f = 0; f < nf; ++f) series[f] = trial.positions[f][m][d];
      LowPassZeroPhase(series, rate, cutoff_hz);
      for (int f = 0; f < nf; ++f) out.positions[f][m][d] = series[f];
    }
  return out;
}

}  // namespace cosim::multibody
