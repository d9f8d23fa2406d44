// `cosim experiment`: the study's simple-muscle experiments (experiments/ module).
//   cosim experiment force-length --out DIR [--coarse] [--force N | --tau-max MPa]
//   cosim experiment calibrate --force N --area MM2
//   cosim experiment transverse --out DIR [--coarse] [--force N | --tau-max MPa]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "experiments/experiment_file.h"
#include "experiments/force_length.h"
#include "experiments/muscle_geometry.h"
#include "experiments/transverse.h"
#include "mocap/file_output.h"

namespace cosim::cli {
namespace {

const char* kUsage = R"(usage:
  cosim experiment run FILE.xml --out DIR [--force N | --tau-max MPA] [--ogden-convention C]
  cosim experiment force-length --out DIR [--coarse] [--force N | --tau-max MPA]
  cosim experiment calibrate --force N --area MM2
  cosim experiment transverse --out DIR [--coarse] [--force N | --tau-max MPA]
                              [--loads 6,12,18,24]

run: the experiment an experiment file describes (format in experiments/experiment_file.h
  and examples/README.md; examples/force_length/*.xml, examples/transverse/*.xml).

force-length: fusiform muscle (quarter model, symmetry planes x = 0 and y = 0,
  tendon ends clamped) stretched to 0.5 ... 1.5 of its rest length (21 points),
  passive force, then fully activated; active = total - passive, normalised by
  the active force at the rest length. Also the homogeneous cylinder with roller
  ends against the closed form [tau(lambda)/lambda]/tau(1).
  Writes DIR/force_length_spindle.csv/.svg, DIR/force_length_cylinder.csv/.svg,
  DIR/summary.txt.
  Activation is dynamic at each length and settles to the isometric equilibrium
  (see examples/README.md: quasi-statically the calibrated muscle loses stability).
  --tau-max MPA  active stress scale (default: calibrated for --force)
  --force N      calibrate tau_max for this force on the belly cross-section
                 (default 410.7 N, SUPSP of the Wu model)
  --coarse       coarse meshes (fast, for checks)
  --ogden-convention classic|febio|abaqus
                 how Table 1's Ogden numbers (muscle, tendon) are read; default:
                 the experiment file's, else classic. The classic reading is not
                 strongly elliptic in plane-strain compression below 0.727 and in
                 uniaxial tension above 1.356 (`cosim material check`); the febio
                 reading is. For run, force-length and transverse.

Exit status: 0 all points converged; 3 results written but some points did not
  converge (listed in DIR/summary.txt); 1 error; 2 bad usage.

calibrate: tau_max [MPa] = F / A / g(1) with g(1) = tau/tau_max of the study's GWM
  law at full activation and stretch 1 (homogeneous bundle of reference area A).

transverse: transverse loading after Siebert et al. Half spindle (symmetry plane
  x = 0), both ends clamped at the rest length; a rigid cylinder (radius 10 mm,
  axis along x) presses on the belly with 6, 12, 18, 24 % of F_iso (F_iso = the
  fully activated, unloaded muscle); with the load held the muscle is fully
  activated; dF = (F_loaded - F_iso)/F_iso and the indenter lift are reported.
  tau_max: calibrated for --force N (default SUPSP 410.7 N) on the belly section,
  or --tau-max. Writes DIR/transverse.csv, DIR/transverse_dF.svg,
  DIR/transverse_lift.svg, DIR/summary.txt.
  --loads P,...  indenter loads in % of F_iso (default 6,12,18,24)
)";

double ParseNumber(const std::string& opt, const std::string& v) {
  return ParseFiniteNumber("option " + opt, v);
}


struct Options {
  std::string out;
  bool coarse = false;
  double force = -1;
  double tau_max = -1;
  double area = -1;
  std::vector<double> loads;  // transverse: load fractions of F_iso
  std::string file;           // run: the experiment file
  std::optional<fem::OgdenConvention> ogden_convention;  // unset: the file's (default classic)
};

Options Parse(const Args& args, size_t first) {
  Options o;
  for (size_t i = first; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw std::invalid_argument("option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--out") o.out = value();
    else if (a == "--coarse") o.coarse = true;
    else if (a == "--force") o.force = ParseNumber(a, value());
    else if (a == "--tau-max") o.tau_max = ParseNumber(a, value());
    else if (a == "--area") o.area = ParseNumber(a, value());
    else if (a == "--ogden-convention") {
      const std::string& v = value();
      fem::OgdenConvention c = fem::OgdenConvention::kClassic;
      if (!fem::ParseOgdenConvention(v, &c))
        throw std::invalid_argument("option --ogden-convention: '" + v + "' is not classic, febio or abaqus");
      o.ogden_convention = c;
    }
    else if (a == "--loads") {
      std::stringstream list(value());
      std::string item;
      while (std::getline(list, item, ',')) o.loads.push_back(ParseNumber(a, item) / 100.0);
    }
    else if (a.rfind("--", 0) != 0 && o.file.empty()) o.file = a;
    else throw std::invalid_argument("unknown option '" + a + "'");
  }
  return o;
}

std::string Summary(const char* name, const experiments::ForceLengthResult& r) {
  std::ostringstream s;
  s << name << ": " << r.elements << " Tet10 elements, " << r.nodes << " nodes, " << r.dofs
    << " dofs; " << r.points.size() << " stretches, " << r.steps << " steps, " << r.seconds
    << " s wall\n";
  s << "  F_iso (active force at stretch 1) = " << r.f_iso << " N; peak of the active curve at stretch "
    << r.peak_stretch << "\n";
  for (const std::string& n : r.notes) s << "  note: " << n << "\n";
  s << "  stretch  active/F_iso  CEINMS_active  passive/F_iso  CEINMS_passive\n";
  for (const auto& p : r.points) {
    char line[160];
    std::snprintf(line, sizeof line, "  %6.3f  %12.4f  %13.4f  %13.4f  %14.4f\n", p.stretch,
                  p.normalised, experiments::CeinmsActiveForceLength(p.stretch), p.passive_normalised,
                  experiments::CeinmsPassiveForceLength(p.stretch));
    s << line;
  }
  return s.str();
}

std::string Cylinder(const Options& o, const experiments::ExperimentFile& file, double tau_max,
                     const std::vector<double>& stretches) {
  const experiments::CylinderGeometry& cg = file.cylinder;
  const experiments::ForceLengthSetup cs = experiments::CylinderSetup(cg, tau_max, file.table1_reading);
  const experiments::ForceLengthResult cyl = experiments::RunForceLength(cs, stretches);
  experiments::WriteForceLengthCsv(o.out + "/force_length_cylinder.csv", cyl);
  experiments::WriteForceLengthPlot(o.out + "/force_length_cylinder.svg", cyl,
                                    "Force-length, homogeneous cylinder (cosim FE) vs CEINMS Hill curves");
  std::ostringstream s2;
  s2 << Summary("homogeneous cylinder (roller ends)", cyl);
  double worst = 0;
  fem::GwmActive law;
  law.tau_max = tau_max;
  for (const auto& p : cyl.points) {
    const double cf = experiments::CylinderNormalisedActive(law, p.stretch);
    worst = std::max(worst, std::abs(p.normalised - cf));
  }
  s2 << "  max |FE - closed form [tau(l)/l]/tau(1)| = " << worst << "\n";
  std::printf("%s", s2.str().c_str());
  return s2.str();
}

void ApplyConvention(const Options& o, experiments::ExperimentFile* f) {
  if (o.ogden_convention) f->table1_reading = *o.ogden_convention;
}

// A CSV that a long run appends to point by point (removed when the full
// output is written), so an interrupted run keeps the points it finished.
std::ofstream OpenPartial(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  return f;
}

// The experiment the command-line options describe.
experiments::ExperimentFile FromOptions(const Options& o, const char* type) {
  experiments::ExperimentFile f;
  f.type = type;
  if (o.coarse) f.spindle.n_cross = 2, f.spindle.n_belly = 8;
  else f.spindle.n_cross = 3, f.spindle.n_belly = 12;
  f.tau_max = o.tau_max;
  if (o.force > 0) f.calibrate_force = o.force;
  f.has_cylinder = f.type == std::string("force-length");
  if (!o.coarse) f.cylinder.n_cross = 3, f.cylinder.n_axial = 6;
  if (!o.loads.empty()) f.load_fractions = o.loads;
  ApplyConvention(o, &f);
  return f;
}

int ForceLength(const Options& o, const experiments::ExperimentFile& file) {
  if (o.out.empty()) throw std::invalid_argument("force-length needs --out DIR");
  std::filesystem::create_directories(o.out);
  const experiments::SpindleGeometry& g = file.spindle;
  const double area = experiments::SpindleBellyArea(g);
  const double calibrated = experiments::CalibrateTauMax(file.calibrate_force, area);
  const double tau_max = file.tau_max > 0 ? file.tau_max : calibrated;
  std::ostringstream head;
  if (!file.path.empty()) head << "experiment file: " << file.path << "\n";
  head << "spindle: length " << g.length << " mm, tendons " << g.tendon_length << " mm (radius "
       << g.tendon_radius << " mm), belly radius " << g.belly_radius << " mm, belly area " << area
       << " mm^2 (discrete); tau_max = " << tau_max << " MPa";
  if (file.tau_max <= 0) head << " (calibrated for " << file.calibrate_force << " N)";
  head << "\nTable 1 Ogden constants read in the " << fem::ToString(file.table1_reading)
       << " convention (cosim material check --preset muscle --ogden-convention "
       << fem::ToString(file.table1_reading) << ")\n";
  std::printf("%s", head.str().c_str());
  std::fflush(stdout);

  const auto stretches = file.stretches.empty() ? experiments::DefaultStretches() : file.stretches;
  experiments::ForceLengthSetup setup = experiments::SpindleSetup(g, tau_max, file.table1_reading);
  setup.max_stretch_step = file.max_stretch_step;
  setup.activation = file.activation;
  const std::string partial = o.out + "/force_length_spindle.partial.csv";
  std::ofstream partial_log = OpenPartial(partial);
  partial_log << "stretch,passive_N,total_N\n";
  setup.point_log = &partial_log;
  const experiments::ForceLengthResult spindle = experiments::RunForceLength(setup, stretches);
  experiments::WriteForceLengthCsv(o.out + "/force_length_spindle.csv", spindle);
  partial_log.close();
  std::filesystem::remove(partial);  // the full CSV now holds every point
  experiments::WriteForceLengthPlot(o.out + "/force_length_spindle.svg", spindle,
                                    "Force-length, fusiform muscle (cosim FE) vs CEINMS Hill curves");
  const std::string s1 = Summary("spindle", spindle);
  std::printf("%s", s1.c_str());
  std::fflush(stdout);
  std::string s2 = "";
  if (file.has_cylinder) s2 = Cylinder(o, file, tau_max, stretches);
  // Checked and atomic: a full disk is an error (exit 1), not a short summary.
  mocap::WriteFileAtomically(o.out + "/summary.txt", "summary",
                             [&](std::ostream& f) { f << head.str() << s1 << s2; });
  // 3: results written, but some stretches did not converge (listed in summary.txt).
  return spindle.failed_stretches.empty() ? 0 : 3;
}

int Transverse(const Options& o, const experiments::ExperimentFile& file) {
  if (o.out.empty()) throw std::invalid_argument("transverse needs --out DIR");
  std::filesystem::create_directories(o.out);
  experiments::TransverseSetup ts;
  ts.geometry = file.spindle;
  const double area = experiments::SpindleBellyArea(ts.geometry);
  ts.load_fractions = file.load_fractions;
  ts.indenter_radius = file.indenter_radius;
  ts.penalty_factor = file.penalty_factor;
  ts.penetration_tol = file.penetration_tol;
  ts.indent_step = file.indent_step;
  ts.activation = file.activation;
  ts.table1_reading = file.table1_reading;
  ts.tau_max = file.tau_max > 0 ? file.tau_max : experiments::CalibrateTauMax(file.calibrate_force, area);
  std::ostringstream head;
  if (!file.path.empty()) head << "experiment file: " << file.path << "\n";
  head << "transverse loading: half spindle, length " << ts.geometry.length << " mm, belly radius "
       << ts.geometry.belly_radius << " mm, indenter radius " << ts.indenter_radius
       << " mm; tau_max = " << ts.tau_max << " MPa";
  if (file.tau_max <= 0) head << " (calibrated for " << file.calibrate_force << " N on " << area << " mm^2)";
  head << "\nTable 1 Ogden constants read in the " << fem::ToString(file.table1_reading) << " convention\n";
  std::printf("%s", head.str().c_str());
  std::fflush(stdout);
  std::ostringstream progress;
  struct Tee : std::streambuf {
    std::ostringstream* copy;
    int overflow(int c) override {
      if (c != EOF) {
        std::fputc(c, stdout);
        copy->put(static_cast<char>(c));
      }
      return c;
    }
    int sync() override { return std::fflush(stdout); }
  } tee;
  tee.copy = &progress;
  std::ostream out(&tee);
  ts.progress = &out;
  const std::string partial = o.out + "/transverse.partial.csv";
  std::ofstream partial_log = OpenPartial(partial);
  ts.point_log = &partial_log;
  const experiments::TransverseResult r = experiments::RunTransverse(ts);
  experiments::WriteTransverseCsv(o.out + "/transverse.csv", r);
  partial_log.close();
  std::filesystem::remove(partial);  // transverse.csv now holds every point
  experiments::WriteTransversePlots(o.out + "/transverse_dF.svg", o.out + "/transverse_lift.svg", r);
  std::ostringstream s;
  s << r.elements << " Tet10 elements, " << r.nodes << " nodes, " << r.dofs << " dofs; " << r.seconds
    << " s wall\n  F_iso = " << r.f_iso << " N\n";
  s << "  load/F_iso  load_N  indentation_mm  passive_N  F_loaded_N  dF_%   lift_mm\n";
  for (const auto& p : r.points) {
    char line[200];
    std::snprintf(line, sizeof line, "  %9.3f %7.2f %15.3f %10.2f %11.2f %6.2f %9.3f\n", p.load_fraction,
                  p.load, p.indentation, p.passive_force, p.f_loaded, 100 * p.dF, p.lift);
    s << line;
    if (!p.note.empty()) s << "    note: " << p.note << "\n";
  }
  for (const std::string& n : r.notes) s << "  " << n << "\n";
  std::printf("%s", s.str().c_str());
  mocap::WriteFileAtomically(o.out + "/summary.txt", "summary",
                             [&](std::ostream& f) { f << head.str() << progress.str() << s.str(); });
  // 3: results written, but some loads did not converge (listed in summary.txt).
  return r.notes.empty() ? 0 : 3;
}

}  // namespace

int ExperimentCommand(const Args& args) {
  if (args.empty() || WantsHelp(args)) {
    std::printf("%s", kUsage);
    return args.empty() ? 2 : 0;
  }
  const std::string sub = args[0];
  Options o;
  try {
    o = Parse(args, 1);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "cosim experiment %s: %s\n%s", sub.c_str(), e.what(), kUsage);
    return 2;
  }
  if (sub == "force-length") return ForceLength(o, FromOptions(o, "force-length"));
  if (sub == "transverse") return Transverse(o, FromOptions(o, "transverse"));
  if (sub == "run") {
    if (o.file.empty()) {
      std::fprintf(stderr, "cosim experiment run: needs an experiment file\n%s", kUsage);
      return 2;
    }
    experiments::ExperimentFile file;
    try {
      file = experiments::ReadExperimentFile(o.file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cosim experiment run: %s\n", e.what());
      return 2;
    }
    if (o.tau_max > 0) file.tau_max = o.tau_max;
    if (o.force > 0) file.calibrate_force = o.force, file.tau_max = o.tau_max;
    ApplyConvention(o, &file);
    return file.type == "transverse" ? Transverse(o, file) : ForceLength(o, file);
  }
  if (sub == "calibrate") {
    if (o.area <= 0) {
      std::fprintf(stderr, "cosim experiment calibrate: needs --area MM2 (> 0)\n");
      return 2;
    }
    if (o.force <= 0) {
      std::fprintf(stderr, "cosim experiment calibrate: needs --force N (> 0)\n");
      return 2;
    }
    std::printf("tau_max = %.6g MPa (F = %g N, A = %g mm^2)\n",
                experiments::CalibrateTauMax(o.force, o.area), o.force, o.area);
    return 0;
  }
  std::fprintf(stderr, "cosim experiment: unknown sub-command '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

}  // namespace cosim::cli
