// `cosim ik`: marker-based inverse kinematics (multibody/ module).
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "cli/trial_options.h"
#include "mocap/sto.h"
#include "multibody/ik.h"
#include "multibody/trial.h"

namespace cosim::cli {
namespace {

const char* kIkUsage = R"(usage:
  cosim ik --model M.osim|M.urdf --markers trial.trc|trial.c3d --out q.mot [options]

options:
  --setup ik_setup.xml    OpenSim InverseKinematicsTool setup: marker weights (IKMarkerTask),
                          accuracy, time_range
  --start T0 --end T1     time range [s] (overrides the setup's time_range)
  --errors FILE           per-frame marker errors (.sto or .csv); default <out>_errors.sto
  --accuracy A            assembler accuracy (default 1e-5, or the setup's)
  --weight NAME=W         marker weight (repeatable; 0 excludes the marker)
  --rotate AX,AY,AZ       rotate the lab frame into the model frame, body-fixed X-Y-Z [deg]
                          (e.g. 90,0,0 ... for a Z-up lab and a Y-up model; -90,0,0)
  --no-clamp              do not restrict clamped coordinates to their ranges
  --lowpass HZ            zero-phase Butterworth low-pass of the marker trajectories
                          before IK (e.g. 6; off by default; needs uniform sampling)
  --map TRIAL=MODEL       use trial marker TRIAL as model marker MODEL (repeatable)
Output: OpenSim .mot (rotational coordinates in degrees, translations in metres).
)";

double ParseNumber(const std::string& flag, const std::string& v) { return ParseFiniteNumber(flag, v); }

void WriteErrorsCsv(const std::string& path, const multibody::IkResult& r) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot write");
  std::fprintf(f, "time_s,rms_error_m,max_error_m,max_error_marker,markers_observed,constraint_error_m\n");
  for (size_t i = 0; i < r.time.size(); ++i)
    std::fprintf(f, "%.9g,%.9g,%.9g,%s,%d,%.9g\n", r.time[i], r.rms_error[i], r.max_error[i],
                 r.max_error_marker[i].c_str(), r.markers_observed[i], r.constraint_error[i]);
  std::fclose(f);
}

}  // namespace

int IkCommand(const Args& args) {
  if (WantsHelp(args)) {
    std::printf("%s", kIkUsage);
    return 0;
  }
  std::string model_path, markers_path, out_path, setup_path, errors_path;
  multibody::IkOptions opt;
  bool have_start = false, have_end = false, have_acc = false;
  double start = 0, end = 0, acc = 0, lowpass = 0;
  std::vector<std::pair<std::string, double>> weights;
  TrialOptions trial_opt;
  bool no_clamp = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--model") model_path = value();
    else if (a == "--markers") markers_path = value();
    else if (a == "--out") out_path = value();
    else if (a == "--setup") setup_path = value();
    else if (a == "--errors") errors_path = value();
    else if (a == "--start") { start = ParseNumber(a, value()); have_start = true; }
    else if (a == "--end") { end = ParseNumber(a, value()); have_end = true; }
    else if (a == "--accuracy") { acc = ParseNumber(a, value()); have_acc = true; }
    else if (a == "--no-clamp") no_clamp = true;
    else if (a == "--lowpass") {
      lowpass = ParseNumber(a, value());
      if (!(lowpass > 0)) throw std::invalid_argument("--lowpass: cut-off must be > 0 Hz");
    }
    else if (a == "--weight") {
      const std::string v = value();
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--weight expects NAME=W, got '" + v + "'");
      weights.emplace_back(v.substr(0, eq), ParseNumber("--weight", v.substr(eq + 1)));
    } else if (a == "--map" || a == "--rotate") {
      trial_opt.Parse(a, value());
    } else {
      std::fprintf(stderr, "cosim ik: unknown argument '%s'\n%s", a.c_str(), kIkUsage);
      return 2;
    }
  }
  if (model_path.empty() || markers_path.empty() || out_path.empty()) {
    std::fprintf(stderr, "cosim ik: --model, --markers and --out are required\n%s", kIkUsage);
    return 2;
  }
  if (!setup_path.empty()) opt = multibody::ReadIkSetup(setup_path);
  if (have_start) opt.start_time = start;
  if (have_end) opt.end_time = end;
  if (have_acc) opt.accuracy = acc;
  if (no_clamp) opt.restrict_clamped_to_range = false;
  if (lowpass > 0) opt.marker_lowpass_hz = lowpass;
  for (const auto& [n, w] : weights) opt.marker_weights[n] = w;
  if (opt.start_time > opt.end_time) throw std::invalid_argument("--start is after --end");

  multibody::SkeletonSystem sys(multibody::ReadModel(model_path));
  mocap::MarkerTrajectories trial = multibody::LoadMarkerTrial(markers_path);
  PrintWarnings("ik", trial.warnings);
  trial_opt.Apply(&trial);
  multibody::StripLabelPrefixes(trial, sys.model());
  const auto common = multibody::CommonMarkers(trial, sys.model());
  std::printf("model %s: %d coordinates, %zu markers; trial %s: %d frames, %d markers, %zu in common\n",
              model_path.c_str(), sys.NumCoordinates(), sys.model().markers.size(), markers_path.c_str(),
              trial.NumFrames(), trial.NumMarkers(), common.size());
  const multibody::IkResult r = multibody::SolveIk(sys, trial, opt);
  mocap::WriteSto(out_path, r.CoordinatesTable());
  if (errors_path.empty()) {
    const auto dot = out_path.find_last_of('.');
    errors_path = (dot == std::string::npos ? out_path : out_path.substr(0, dot)) + "_errors.sto";
  }
  if (errors_path.size() > 4 && errors_path.substr(errors_path.size() - 4) == ".csv")
    WriteErrorsCsv(errors_path, r);
  else
    mocap::WriteSto(errors_path, r.ErrorsTable());
  double mean = 0, worst = 0;
  for (size_t i = 0; i < r.rms_error.size(); ++i) {
    mean += r.rms_error[i] / r.rms_error.size();
    worst = std::max(worst, r.max_error[i]);
  }
  std::printf("solved %zu frames with %zu markers: mean RMS marker error %.2f mm, max %.2f mm\n",
              r.time.size(), r.markers.size(), mean * 1e3, worst * 1e3);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("wrote %s and %s\n", out_path.c_str(), errors_path.c_str());
  return 0;
}

}  // namespace cosim::cli
