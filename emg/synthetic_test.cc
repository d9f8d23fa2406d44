// The synthetic propulsion EMG: its patterns keep Mulroy et al.'s (1996)
// timing and cycle means, and the study's EMG chain with MVC normalisation
// returns the pattern from the raw-like recording.
#include "emg/synthetic.h"

#include <gtest/gtest.h>

#include <cmath>

#include "emg/pipeline.h"

namespace cosim::emg {
namespace {

const ChannelPattern& Find(const std::vector<ChannelPattern>& ps, const std::string& name) {
  for (const ChannelPattern& p : ps)
    if (p.channel == name) return p;
  throw std::runtime_error("no " + name);
}

TEST(SyntheticEmg, PatternsKeepMulroysTimingAndMeans) {
  const auto ps = Mulroy1996Patterns();
  ASSERT_EQ(ps.size(), 6u);
  // Supraspinatus: peak 67 % MVC in the first 10 % of the cycle, mean 27 % MVC.
  const ChannelPattern& s = Find(ps, "Supra");
  EXPECT_NEAR(PatternValue(s, 0.05), 0.67, 1e-12);
  EXPECT_NEAR(PatternActiveMean(s), 0.27, 0.02);
  // Push muscles: on between 78 and 93 % of the previous cycle, off by 17-23 %.
  for (const char* m : {"Delt_ant", "Infra"}) {
    const ChannelPattern& p = Find(ps, m);
    EXPECT_EQ(PatternValue(p, 0.78), 0.0) << m;
    EXPECT_GT(PatternValue(p, 0.93), 0.0) << m;
    EXPECT_GT(PatternValue(p, 0.17), 0.0) << m;
    EXPECT_EQ(PatternValue(p, 0.23), 0.0) << m;
    double best = 0, at = 0;
    for (int i = 0; i < 1000; ++i)
      if (PatternValue(p, i / 1000.0) > best) best = PatternValue(p, at = i / 1000.0);
    EXPECT_LT(at, 0.10) << m;  // peak in the first 10 %
  }
  // Recovery muscles: silent at 17 %, active by 26 %, silent again by 91 %, active mean 21-32 % MVC.
  for (const char* m : {"Delt_med", "Delt_post", "Subscap"}) {
    const ChannelPattern& p = Find(ps, m);
    EXPECT_EQ(PatternValue(p, 0.17), 0.0) << m;
    EXPECT_GT(PatternValue(p, 0.26), 0.0) << m;
    EXPECT_EQ(PatternValue(p, 0.91), 0.0) << m;
    EXPECT_GE(PatternActiveMean(p), 0.21) << m;
    EXPECT_LE(PatternActiveMean(p), 0.32) << m;
  }
}

TEST(SyntheticEmg, TheStudyChainReturnsThePattern) {
  const auto ps = Mulroy1996Patterns();
  const std::vector<double> onsets = {0.0, 1.0, 2.0, 3.0, 4.0};
  const mocap::AnalogData raw = SynthesizeEmg(ps, onsets, 0.0, 4.0);
  const mocap::AnalogData mvc = SynthesizeMvc(ps);
  std::vector<ChannelSpec> ch;
  for (const ChannelPattern& p : ps) ch.push_back({p.channel, {p.channel}, ChannelType::kSurface});
  const EnvelopeSet env = ProcessEmg(raw, "synthetic", ch, {mvc}, {"mvc"}, ProcessOptions{});
  // Compare over the middle cycles (no filter start-up): the 4 Hz envelope
  // smooths the bursts, so the cycle mean is the measure.
  for (size_t c = 0; c < ps.size(); ++c) {
    double s = 0;
    int n = 0;
    for (size_t i = 0; i < env.values[c].size(); ++i) {
      const double t = env.start_s + i / env.rate_hz;
      if (t >= 1.0 && t < 3.0) {
        s += env.values[c][i];
        ++n;
      }
    }
    EXPECT_NEAR(s / n, PatternMean(ps[c]), 0.05) << ps[c].channel;
  }
  // Deterministic: the same file everywhere.
  EXPECT_EQ(SynthesizeEmg(ps, onsets, 0.0, 1.0).samples[0][123], SynthesizeEmg(ps, onsets, 0.0, 1.0).samples[0][123]);
}

}  // namespace
}  // namespace cosim::emg
