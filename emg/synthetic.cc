#include "emg/synthetic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>

#include "emg/butterworth.h"

namespace cosim::emg {

namespace {

double BurstValue(const Burst& b, double pct) {
  // Shift pct into [on, on + 100) so a burst starting in the previous cycle works.
  double x = pct;
  while (x < b.on_pct) x += 100;
  while (x >= b.on_pct + 100) x -= 100;
  if (x <= b.on_pct || x >= b.off_pct) return 0.0;
  if (x <= b.peak_pct) return b.peak * 0.5 * (1 - std::cos(M_PI * (x - b.on_pct) / (b.peak_pct - b.on_pct)));
  return b.peak * 0.5 * (1 + std::cos(M_PI * (x - b.peak_pct) / (b.off_pct - b.peak_pct)));
}

// Gaussian noise, band-limited, unit RMS: n samples.
std::vector<double> BandNoise(size_t n, std::mt19937_64* rng, const SyntheticEmgOptions& o) {
  std::vector<double> w(n);
  const double scale = 1.0 / 18446744073709551616.0;  // 2^-64
  for (size_t i = 0; i < n; i += 2) {
    // Box-Muller on two uniform (0, 1] variates from the fully specified mt19937_64.
    const double u1 = (static_cast<double>((*rng)()) + 1.0) * scale;
    const double u2 = static_cast<double>((*rng)()) * scale;
    const double r = std::sqrt(-2 * std::log(u1));
    w[i] = r * std::cos(2 * M_PI * u2);
    if (i + 1 < n) w[i + 1] = r * std::sin(2 * M_PI * u2);
  }
  const Sos sos = ButterworthSos(4, FilterType::kBandPass, {o.band_low_hz, o.band_high_hz}, o.rate_hz);
  std::vector<double> y = SosFilt(sos, w);
  double ss = 0;
  for (double v : y) ss += v * v;
  const double rms = std::sqrt(ss / std::max<size_t>(y.size(), 1));
  for (double& v : y) v /= rms;
  return y;
}

}  // namespace

std::vector<ChannelPattern> Mulroy1996Patterns() {
  const std::string push = "Mulroy et al. 1996: push muscle, on at 85 % of the previous cycle (78-93 %), "
                           "peak at 5 % (first 10 %), off at 20 % (17-23 %)";
  const std::string rec = "Mulroy et al. 1996: recovery muscle, active from 21 % (17-26 %) to 86 % (82-91 %), "
                          "two peaks";
  return {
      {"Delt_ant", {{-15, 5, 20, 0.60}}, push + "; peak 60 % MVC (assumed)"},
      {"Delt_med", {{21, 40, 60, 0.45}, {50, 70, 86, 0.45}}, rec + "; peaks 45 % MVC (assumed, active mean in 21-32 %)"},
      {"Delt_post", {{21, 40, 60, 0.48}, {50, 70, 86, 0.48}}, rec + "; peaks 48 % MVC (assumed, active mean in 21-32 %)"},
      // Supraspinatus: both phases; push peak 67 % MVC and cycle mean 27 % MVC (Mulroy).
      {"Supra", {{-15, 5, 20, 0.67}, {21, 40, 60, 0.40}, {50, 70, 86, 0.40}},
       "Mulroy et al. 1996: push burst (peak 67 % MVC at 5 %) and recovery activity (two peaks), "
       "cycle mean 27 % MVC"},
      {"Infra", {{-15, 5, 20, 0.50}}, push + "; peak 50 % MVC (assumed)"},
      {"Subscap", {{21, 40, 60, 0.42}, {50, 70, 86, 0.42}}, rec + "; peaks 42 % MVC (assumed, active mean in 21-32 %)"},
  };
}

double PatternValue(const ChannelPattern& p, double cycle_fraction) {
  const double pct = 100 * (cycle_fraction - std::floor(cycle_fraction));
  double v = 0;
  for (const Burst& b : p.bursts) v += BurstValue(b, pct);
  return std::clamp(v, 0.0, 1.0);
}

double PatternMean(const ChannelPattern& p) {
  const int n = 10000;
  double s = 0;
  for (int i = 0; i < n; ++i) s += PatternValue(p, (i + 0.5) / n);
  return s / n;
}

double PatternActiveMean(const ChannelPattern& p) {
  const int n = 10000;
  double s = 0;
  int active = 0;
  for (int i = 0; i < n; ++i) {
    const double v = PatternValue(p, (i + 0.5) / n);
    if (v > 0) {
      s += v;
      ++active;
    }
  }
  return active ? s / active : 0.0;
}

mocap::AnalogData SynthesizeEmg(const std::vector<ChannelPattern>& patterns, const std::vector<double>& onsets,
                                double t0, double t1, const SyntheticEmgOptions& o) {
  if (onsets.size() < 2) throw std::invalid_argument("synthetic EMG: need at least two push onsets");
  for (size_t k = 1; k < onsets.size(); ++k)
    if (!(onsets[k] > onsets[k - 1]))
      throw std::invalid_argument("synthetic EMG: push onsets must increase");
  if (!(t1 > t0)) throw std::invalid_argument("synthetic EMG: empty time range");
  // Cycle fraction at time t: piecewise linear through the onsets.
  auto phase = [&](double t) {
    size_t k = std::upper_bound(onsets.begin(), onsets.end(), t) - onsets.begin();
    k = std::clamp<size_t>(k, 1, onsets.size() - 1);
    const double a = onsets[k - 1], b = onsets[k];
    return (k - 1) + (t - a) / (b - a);
  };
  mocap::AnalogData d;
  d.rate_hz = o.rate_hz;
  d.start_time_s = t0;
  const size_t n = static_cast<size_t>(std::floor((t1 - t0) * o.rate_hz)) + 1;
  std::mt19937_64 rng(o.seed);
  for (const ChannelPattern& p : patterns) {
    std::vector<double> x = BandNoise(n, &rng, o);
    for (size_t i = 0; i < n; ++i) x[i] *= o.amplitude_v * PatternValue(p, phase(t0 + i / o.rate_hz));
    d.names.push_back(p.channel);
    d.units.push_back("V");
    d.samples.push_back(std::move(x));
  }
  return d;
}

mocap::AnalogData SynthesizeMvc(const std::vector<ChannelPattern>& patterns, const SyntheticEmgOptions& o) {
  mocap::AnalogData d;
  d.rate_hz = o.rate_hz;
  const double T = 4.0;
  const size_t n = static_cast<size_t>(T * o.rate_hz) + 1;
  std::mt19937_64 rng(o.seed + 1);
  for (const ChannelPattern& p : patterns) {
    std::vector<double> x = BandNoise(n, &rng, o);
    for (size_t i = 0; i < n; ++i) x[i] *= o.amplitude_v * std::min(1.0, (i / o.rate_hz) / 1.0);
    d.names.push_back(p.channel);
    d.units.push_back("V");
    d.samples.push_back(std::move(x));
  }
  return d;
}

void WriteAnalogCsv(const std::string& path, const mocap::AnalogData& d,
                    const std::vector<std::string>& comments) {
  const size_t n = d.samples.empty() ? 0 : d.samples[0].size();
  for (size_t c = 0; c < d.samples.size(); ++c) {
    if (d.samples[c].size() != n)
      throw std::invalid_argument(path + ": channel '" + d.names[c] + "' has " +
                                  std::to_string(d.samples[c].size()) + " samples, expected " + std::to_string(n));
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(d.samples[c][i]))
        throw std::invalid_argument(path + ": channel '" + d.names[c] + "' sample " + std::to_string(i + 1) +
                                    " is not finite");
  }
  const std::string tmp = path + ".part";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot create");
    for (const std::string& c : comments) f << "# " << c << "\n";
    f << "time";
    for (const std::string& name : d.names) f << "," << name;
    f << "\n";
    char buf[32];
    for (size_t i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof buf, "%.6f", d.start_time_s + i / d.rate_hz);
      f << buf;
      for (const auto& ch : d.samples) {
        std::snprintf(buf, sizeof buf, ",%.6g", ch[i]);
        f << buf;
      }
      f << "\n";
    }
    f.close();
    if (!f) throw std::runtime_error(path + ": write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename " + tmp);
}

}  // namespace cosim::emg
