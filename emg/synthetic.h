// Synthetic shoulder EMG for propulsion trials that have no shoulder EMG.
//
// The excitation pattern of each of the study's six channels over a
// propulsion cycle follows Mulroy et al. (1996), "Electromyographic activity
// of shoulder muscles during wheelchair propulsion", Arch Phys Med Rehabil
// 77:187-193 (timing and amplitudes as summarised in REFERENCE section 5):
//   push muscles (anterior deltoid, supraspinatus, infraspinatus) switch on at
//   78-93 % of the previous cycle, peak in the first 10 % and stop at 17-23 %;
//   supraspinatus peaks at 67 % MVC, with a mean of 27 % MVC (over its
//   activity, which covers nearly the whole cycle);
//   recovery muscles (middle and posterior deltoid, subscapularis,
//   supraspinatus) are active from 17-26 % to 82-91 % with two peaks and a
//   mean of 21-32 % MVC (read here as the mean while active).
// Where the summary gives a range, the middle is used; peak amplitudes other
// than the supraspinatus' are this project's choice, set so that the means
// fall in the published ranges (emg/synthetic_test.cc). Cycle 0 %
// is the push onset.
//
// A pattern becomes a raw-like 2 kHz recording: Gaussian noise, band-limited
// to 20-450 Hz (4th-order Butterworth), scaled to unit RMS and multiplied by
// the pattern value (fraction of MVC); the matching MVC recording is a 1 s
// ramp and a 3 s plateau at 1 (the study's MVC protocol). Processed by the
// EMG pipeline with MVC normalisation, the envelope returns the pattern (to
// the envelope filter's smoothing). The noise comes from a fixed-seed
// mt19937_64 with a Box-Muller transform, so files are the same everywhere.
// THIS IS SYNTHETIC DATA, labelled so in every file it is written to.
#pragma once

#include <string>
#include <vector>

#include "mocap/marker_data.h"

namespace cosim::emg {

// One burst: on, peak and off in % of the cycle (on may be negative: the
// previous cycle), raised-cosine rise and fall, peak value [fraction of MVC].
struct Burst {
  double on_pct = 0, peak_pct = 0, off_pct = 0;
  double peak = 0;
};

struct ChannelPattern {
  std::string channel;  // e.g. "Delt_ant"
  std::vector<Burst> bursts;
  std::string source;   // what the timing and amplitude follow
};

// Delt_ant, Delt_med, Delt_post, Supra, Infra, Subscap.
std::vector<ChannelPattern> Mulroy1996Patterns();

// The pattern's value at a cycle fraction (any real: periodic, 1 = 100 %) [MVC].
double PatternValue(const ChannelPattern& p, double cycle_fraction);
// Mean over one cycle, and over the part of the cycle where it is active [MVC].
double PatternMean(const ChannelPattern& p);
double PatternActiveMean(const ChannelPattern& p);

struct SyntheticEmgOptions {
  double rate_hz = 2000.0;
  double band_low_hz = 20.0, band_high_hz = 450.0;
  unsigned long long seed = 1996;
  double amplitude_v = 1e-3;  // RMS of the signal at 100 % MVC [V]
};

// Raw-like EMG over [t0, t1] [s]: cycle k starts at push_onsets[k] (sorted;
// before the first onset and after the last the cycle length of the nearest
// pair is extended). Channels named after the patterns, in volts.
mocap::AnalogData SynthesizeEmg(const std::vector<ChannelPattern>& patterns,
                                const std::vector<double>& push_onsets, double t0, double t1,
                                const SyntheticEmgOptions& options = {});
// The MVC recording for the same channels (1 s ramp, 3 s plateau at 100 % MVC).
mocap::AnalogData SynthesizeMvc(const std::vector<ChannelPattern>& patterns,
                                const SyntheticEmgOptions& options = {});

// Writes analog data as the CSV ReadAnalogCsv reads (time then one column per
// channel, '#' comment lines first). Throws std::runtime_error if unwritable
// and std::invalid_argument for a non-finite sample (naming channel and row).
void WriteAnalogCsv(const std::string& path, const mocap::AnalogData& data,
                    const std::vector<std::string>& comments = {});

}  // namespace cosim::emg
