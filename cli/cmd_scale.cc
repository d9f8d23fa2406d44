// `cosim scale`: measurement-based scaling and marker placement (multibody/ module).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "cli/trial_options.h"
#include "multibody/scale.h"
#include "multibody/trial.h"

namespace cosim::cli {
namespace {

const char* kScaleUsage = R"(usage:
  cosim scale --model M.osim --static static.trc|static.c3d --out scaled.osim [options]

options:
  --setup scale_setup.xml   OpenSim ScaleTool setup: MeasurementSet (marker pairs, bodies,
                            axes), time range, MarkerPlacer IK weights
  --measure NAME:A-B,C-D:body1,body2
                            a measurement (repeatable): marker pairs and the bodies it scales
                            (all axes). Without --setup/--measure: one automatic measurement
                            per body from all pairs of its markers present in the trial.
  --start T0 --end T1       static-trial time range [s] (default: whole trial)
  --report FILE             scale report (default <out>.report.txt)
  --rotate AX,AY,AZ         lab -> model rotation, body-fixed X-Y-Z [deg]
  --no-placement            do not move the model markers
  --map TRIAL=MODEL         use trial marker TRIAL as model marker MODEL (repeatable)
)";

double Number(const std::string& flag, const std::string& v) { return ParseFiniteNumber(flag, v); }

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(s);
  while (std::getline(is, cur, sep))
    if (!cur.empty()) out.push_back(cur);
  return out;
}

multibody::Measurement ParseMeasure(const std::string& v) {
  const auto parts = Split(v, ':');
  if (parts.size() != 3) throw std::invalid_argument("--measure expects NAME:A-B,C-D:body1,body2, got '" + v + "'");
  multibody::Measurement m;
  m.name = parts[0];
  for (const std::string& p : Split(parts[1], ',')) {
    const auto d = p.find('-');
    if (d == std::string::npos || d == 0 || d + 1 >= p.size())
      throw std::invalid_argument("--measure: marker pair must be A-B, got '" + p + "'");
    m.marker_pairs.emplace_back(p.substr(0, d), p.substr(d + 1));
  }
  for (const std::string& b : Split(parts[2], ',')) m.bodies.push_back({b, {0, 1, 2}});
  if (m.marker_pairs.empty() || m.bodies.empty()) throw std::invalid_argument("--measure: empty pairs or bodies in '" + v + "'");
  return m;
}

}  // namespace

int ScaleCommand(const Args& args) {
  if (WantsHelp(args)) {
    std::printf("%s", kScaleUsage);
    return 0;
  }
  std::string model_path, static_path, out_path, setup_path, report_path;
  std::vector<multibody::Measurement> measures;
  TrialOptions trial_opt;
  bool have_start = false, have_end = false, no_place = false;
  double start = 0, end = 0;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--model") model_path = value();
    else if (a == "--static") static_path = value();
    else if (a == "--out") out_path = value();
    else if (a == "--setup") setup_path = value();
    else if (a == "--report") report_path = value();
    else if (a == "--measure") measures.push_back(ParseMeasure(value()));
    else if (a == "--start") { start = Number(a, value()); have_start = true; }
    else if (a == "--end") { end = Number(a, value()); have_end = true; }
    else if (a == "--no-placement") no_place = true;
    else if (a == "--map" || a == "--rotate") trial_opt.Parse(a, value());
    else {
      std::fprintf(stderr, "cosim scale: unknown argument '%s'\n%s", a.c_str(), kScaleUsage);
      return 2;
    }
  }
  if (model_path.empty() || static_path.empty() || out_path.empty()) {
    std::fprintf(stderr, "cosim scale: --model, --static and --out are required\n%s", kScaleUsage);
    return 2;
  }
  multibody::ScaleOptions opt;
  if (!setup_path.empty()) opt = multibody::ReadScaleSetup(setup_path);
  for (const auto& m : measures) opt.measurements.push_back(m);
  if (have_start) opt.start_time = start;
  if (have_end) opt.end_time = end;
  if (no_place) opt.place_markers = false;
  const multibody::Model model = multibody::ReadModel(model_path);
  mocap::MarkerTrajectories trial = multibody::LoadMarkerTrial(static_path);
  PrintWarnings("scale", trial.warnings);
  trial_opt.Apply(&trial);
  multibody::StripLabelPrefixes(trial, model);
  const multibody::ScaleResult r = multibody::ScaleModel(model, trial, opt);
  multibody::WriteOsim(r.model, out_path);
  if (report_path.empty()) report_path = out_path + ".report.txt";
  std::ofstream rep(report_path);
  if (!rep) throw std::runtime_error(report_path + ": cannot write report");
  rep << r.ReportText();
  std::printf("%s", r.ReportText().c_str());
  std::printf("wrote %s and %s\n", out_path.c_str(), report_path.c_str());
  return 0;
}

}  // namespace cosim::cli
