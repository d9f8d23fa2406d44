// `cosim emg`: EMG processing (emg/ module) from the command line.
//   cosim emg process --config emg.xml
//   cosim emg process --input trial.c3d --channels A,B --type surface --mvc mvc.c3d
//                     --out envelopes.sto --plot envelopes.svg
//   cosim emg channels --input file.c3d
//   cosim emg cycles --input file.c3d --torque TORQUE [--threshold 0.5]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "emg/analog_io.h"
#include "emg/cycles.h"
#include "emg/emg_job.h"
#include "emg/pipeline.h"
#include "emg/svg_plot.h"

namespace cosim::cli {
namespace {

const char* kUsage = R"(usage:
  cosim emg process --config emg.xml
  cosim emg process --input FILE --channels A,B,... [options]
  cosim emg channels --input FILE
  cosim emg cycles --input FILE --torque CHANNEL [--threshold 0.5] [--off-threshold T]
                   [--min-push 0.1] [--min-recovery 0.1] [--absolute]

Input files: .c3d (analog channels), .csv (time + channels, header row), .sto / .mot.

process options:
  --input FILE          trial recording
  --channels A,B,...    channels to process (each becomes one output)
  --combine NAME=A+B+C  an output that is the mean of normalised channels (repeatable),
                        e.g. --combine deltoid=DELT1+DELT2+DELT3
  --type surface|indwelling     type of every channel (default surface)
  --types T1,T2,...     one type per --channels entry
  --mvc FILE[,FILE]     MVC recordings (each channel uses every file containing it)
  --normalise mvc|trial-peak|none   (default: mvc if --mvc is given, else none)
  --band LOW,HIGH       override the band-pass cut-offs [Hz] (preset 20-500 surface,
                        20-600 indwelling, 4th order)
  --envelope HZ         envelope low-pass cut-off [Hz] (default 4)
  --mvc-window S        MVC moving-average window [s] (default 0.5)
  --nyquist error|highpass   cut-off at/above fs/2: error (default) or high-pass only
  --out-rate HZ         resample the envelopes onto a uniform grid (linear interpolation)
  --out FILE.sto        envelopes (OpenSim storage); default envelopes.sto
  --plot FILE.svg       plot of the envelopes

emg.xml:
  <emg>
    <input file="trial.c3d"/>
    <mvc file="mvc.c3d"/>                       (any number)
    <channel name="deltoid" type="surface" sources="DELT1,DELT2,DELT3"/>
    <channel name="supraspinatus" type="indwelling" sources="SUPSP"/>
    <options normalise="mvc" nyquist="error" band_low="20" band_high="500"
             envelope="4" mvc_window="0.5" out_rate="100"/>
    <output sto="envelopes.sto" svg="envelopes.svg"/>
  </emg>
  Relative paths are relative to the XML file. band_low / band_high override the preset.
)";

// --flag value pairs; bare flags get "1". Repeated flags accumulate.
std::multimap<std::string, std::string> ParseFlags(const Args& args, size_t first,
                                                   const std::vector<std::string>& bare) {
  std::multimap<std::string, std::string> f;
  for (size_t i = first; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + a + "'");
    const std::string key = a.substr(2);
    if (std::find(bare.begin(), bare.end(), key) != bare.end()) {
      f.emplace(key, "1");
      continue;
    }
    if (i + 1 >= args.size()) throw std::invalid_argument("option " + a + " needs a value");
    f.emplace(key, args[++i]);
  }
  return f;
}

std::string Get(const std::multimap<std::string, std::string>& f, const std::string& k,
                const std::string& def = "") {
  const auto it = f.find(k);
  return it == f.end() ? def : it->second;
}

using emg::ParseJobNumber;
using emg::SplitList;

emg::EmgJob JobFromFlags(const std::multimap<std::string, std::string>& f) {
  emg::EmgJob j;
  j.input = Get(f, "input");
  if (j.input.empty()) throw std::invalid_argument("missing --input FILE (or --config emg.xml)");
  const auto names = SplitList(Get(f, "channels"));
  const auto types = SplitList(Get(f, "types"));
  const emg::ChannelType type = emg::ParseChannelType(Get(f, "type", "surface"));
  if (!types.empty() && types.size() != names.size())
    throw std::invalid_argument("--types has " + std::to_string(types.size()) + " entries for " +
                                std::to_string(names.size()) + " channels");
  for (size_t i = 0; i < names.size(); ++i)
    j.channels.push_back({names[i], {names[i]}, types.empty() ? type : emg::ParseChannelType(types[i])});
  for (auto [it, end] = f.equal_range("combine"); it != end; ++it) {
    const auto eq = it->second.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--combine '" + it->second + "' (expected NAME=A+B+C)");
    j.channels.push_back({it->second.substr(0, eq), SplitList(it->second.substr(eq + 1), '+'), type});
  }
  if (j.channels.empty()) throw std::invalid_argument("no channels: give --channels A,B or --combine NAME=A+B");
  j.mvc_files = SplitList(Get(f, "mvc"));
  if (f.count("normalise")) {
    j.options.normalisation = emg::ParseNormalisation(Get(f, "normalise"));
    j.normalise_given = true;
  }
  if (f.count("band")) {
    const auto b = SplitList(Get(f, "band"));
    if (b.size() != 2) throw std::invalid_argument("--band LOW,HIGH needs two numbers");
    j.options.band_low_hz = ParseJobNumber(b[0], "--band");
    j.options.band_high_hz = ParseJobNumber(b[1], "--band");
  }
  if (f.count("envelope")) j.options.envelope_cutoff_hz = ParseJobNumber(Get(f, "envelope"), "--envelope");
  if (f.count("mvc-window")) j.options.mvc_window_s = ParseJobNumber(Get(f, "mvc-window"), "--mvc-window");
  if (f.count("nyquist")) j.options.nyquist = emg::ParseNyquist(Get(f, "nyquist"));
  if (f.count("out-rate")) j.out_rate_hz = ParseJobNumber(Get(f, "out-rate"), "--out-rate");
  j.out_sto = Get(f, "out", j.out_sto);
  j.out_svg = Get(f, "plot");
  return j;
}

int RunProcess(emg::EmgJob j) {
  if (!j.normalise_given)
    j.options.normalisation = j.mvc_files.empty() ? emg::Normalisation::kNone : emg::Normalisation::kMvc;
  const mocap::AnalogData trial = emg::ReadAnalogFile(j.input);
  PrintWarnings("emg", trial.warnings);
  std::vector<mocap::AnalogData> mvc;
  for (const auto& f : j.mvc_files) {
    mvc.push_back(emg::ReadAnalogFile(f));
    PrintWarnings("emg", mvc.back().warnings);
  }
  emg::EnvelopeSet env = emg::ProcessEmg(trial, j.input, j.channels, mvc, j.mvc_files, j.options);

  if (j.out_rate_hz > 0) {  // resample onto a uniform grid inside the record
    const auto t = env.Times();
    std::vector<double> grid;
    for (long k = 0;; ++k) {
      const double tk = env.start_s + static_cast<double>(k) / j.out_rate_hz;
      if (tk > t.back() + 1e-12) break;
      grid.push_back(tk);
    }
    for (auto& v : env.values) v = emg::ResampleLinear(v, env.rate_hz, env.start_s, grid);
    env.rate_hz = j.out_rate_hz;
  }

  const char* units = j.options.normalisation == emg::Normalisation::kMvc ? "fraction of MVC"
                      : j.options.normalisation == emg::Normalisation::kTrialPeak ? "fraction of trial peak"
                                                                                  : "input units";
  std::ostringstream desc;
  desc << "EMG envelopes of " << std::filesystem::path(j.input).filename().string() << " (" << units
       << "); band-pass, rectification, low-pass envelope, see emg/README.md";
  emg::WriteEnvelopesSto(j.out_sto, env, desc.str());
  if (!j.out_svg.empty()) {
    std::vector<emg::PlotSeries> series;
    const auto t = env.Times();
    for (size_t c = 0; c < env.names.size(); ++c) series.push_back({env.names[c], t, env.values[c]});
    emg::PlotOptions po;
    po.title = "EMG envelopes: " + std::filesystem::path(j.input).filename().string();
    po.y_label = std::string("envelope [") + units + "]";
    emg::WriteSvgLinePlot(j.out_svg, series, po);
  }
  std::printf("input %s: %d channels at %g Hz, %.3f s\n", j.input.c_str(), trial.NumChannels(), trial.rate_hz,
              trial.samples.empty() ? 0.0 : trial.samples[0].size() / trial.rate_hz);
  for (const auto& c : j.channels) {
    const auto p = emg::OptionsFor(c.type, j.options);
    const bool hp_only = p.band_high_hz >= trial.rate_hz / 2;
    char upper[32] = "";
    if (!hp_only) std::snprintf(upper, sizeof(upper), "-%d", static_cast<int>(p.band_high_hz));
    std::printf("  %-16s %-10s sources %s; %s %g%s Hz, envelope %g Hz\n", c.output.c_str(),
                emg::ToString(c.type).c_str(), emg::JoinNames(c.sources).c_str(),
                hp_only ? "high-pass" : "band-pass", p.band_low_hz, upper, p.envelope_cutoff_hz);
  }
  for (size_t s = 0; s < env.source_names.size(); ++s)
    std::printf("  normaliser %-12s %.6g\n", env.source_names[s].c_str(), env.source_normalisers[s]);
  std::printf("wrote %s%s%s\n", j.out_sto.c_str(), j.out_svg.empty() ? "" : " and ", j.out_svg.c_str());
  return 0;
}

int RunChannels(const std::multimap<std::string, std::string>& f) {
  const std::string in = Get(f, "input");
  if (in.empty()) throw std::invalid_argument("missing --input FILE");
  const auto d = emg::ReadAnalogFile(in);
  PrintWarnings("emg", d.warnings);
  std::printf("%s: %d analog channels at %g Hz, start %g s, %zu samples\n", in.c_str(), d.NumChannels(),
              d.rate_hz, d.start_time_s, d.samples.empty() ? size_t{0} : d.samples[0].size());
  for (int i = 0; i < d.NumChannels(); ++i)
    std::printf("  %-24s %s\n", d.names[i].c_str(), i < static_cast<int>(d.units.size()) ? d.units[i].c_str() : "");
  return 0;
}

int RunCycles(const std::multimap<std::string, std::string>& f) {
  const std::string in = Get(f, "input"), ch = Get(f, "torque");
  if (in.empty() || ch.empty()) throw std::invalid_argument("need --input FILE and --torque CHANNEL");
  const auto d = emg::ReadAnalogFile(in);
  PrintWarnings("emg", d.warnings);
  const int i = d.ChannelIndex(ch);
  if (i < 0)
    throw std::invalid_argument("torque channel '" + ch + "' not found in " + in +
                                "; available channels: " + emg::JoinNames(d.names));
  emg::CycleOptions o;
  if (f.count("threshold")) o.on_threshold_nm = ParseJobNumber(Get(f, "threshold"), "--threshold");
  if (f.count("off-threshold")) o.off_threshold_nm = ParseJobNumber(Get(f, "off-threshold"), "--off-threshold");
  if (f.count("min-push")) o.min_push_s = ParseJobNumber(Get(f, "min-push"), "--min-push");
  if (f.count("min-recovery")) o.min_recovery_s = ParseJobNumber(Get(f, "min-recovery"), "--min-recovery");
  o.use_absolute = f.count("absolute") > 0;
  std::vector<double> t(d.samples[i].size());
  for (size_t k = 0; k < t.size(); ++k) t[k] = d.start_time_s + static_cast<double>(k) / d.rate_hz;
  const auto r = emg::DetectCycles(t, d.samples[i], o);
  std::printf("cycle,push_start_s,push_end_s,cycle_end_s,push_fraction\n");
  for (size_t k = 0; k < r.cycles.size(); ++k) {
    const auto& c = r.cycles[k];
    std::printf("%zu,%.6f,%.6f,%.6f,%.4f\n", k, c.push.start_s, c.push.end_s, c.recovery.end_s, c.PushFraction());
  }
  std::fprintf(stderr, "%zu cycles, %zu pushes (threshold %g N.m)\n", r.cycles.size(), r.pushes.size(),
               o.on_threshold_nm);
  return 0;
}

}  // namespace

int RunEmg(const Args& args) {
  if (args.empty() || args[0] == "help" || WantsHelp(args)) {
    std::printf("%s", kUsage);
    return args.empty() ? 2 : 0;
  }
  const std::string sub = args[0];
  if (sub == "process") {
    const auto f = ParseFlags(args, 1, {});
    if (f.count("config")) return RunProcess(emg::ReadEmgJob(Get(f, "config")));
    return RunProcess(JobFromFlags(f));
  }
  if (sub == "channels") return RunChannels(ParseFlags(args, 1, {}));
  if (sub == "cycles") return RunCycles(ParseFlags(args, 1, {"absolute"}));
  std::fprintf(stderr, "cosim emg: unknown sub-command '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

}  // namespace cosim::cli
