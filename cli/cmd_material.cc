// `cosim material check`: strong ellipticity of materials along standard
// homogeneous deformation paths (fem/ellipticity.h), before any run.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "fem/ellipticity.h"
#include "fem/io/problem.h"
#include "fem/material.h"

namespace cosim::cli {
namespace {

const char* kMaterialUsage = R"(usage:
  cosim material check --preset muscle|tendon|aponeurosis [--ogden-convention C] [--tau-max MPA]
  cosim material check --problem FILE.xml|FILE.feb
    [--from 0.5] [--to 1.5] [--samples 21] [--activation A] [--csv FILE]

Checks strong ellipticity (the Legendre-Hadamard condition m . Q(n) m > 0 for
all unit n, m; Q the acoustic tensor of the material's own stress and tangent)
along four isochoric paths with the fibre along e3: uniaxial and plane-strain
(e2 held) along the fibre, uniaxial and equibiaxial across it. Where a
material is not strongly elliptic a static solution can localise (folds,
creases, shear bands): Newton stalls or an element inverts whatever the step.

  --preset NAME          a Table 1 preset (fem/MATERIALS.md)
  --ogden-convention C   how Table 1's Ogden numbers are read: classic (default),
                         febio or abaqus (muscle and tendon presets)
  --tau-max MPA          muscle preset tau_max (default 0.336; matters with --activation)
  --problem FILE         check every material of a problem file instead
  --from, --to           stretch range (default 0.5 to 1.5)
  --samples N            stretches per path (default 21; boundaries refined to 1e-4)
  --activation A         activation of active fibre parts, 0..1 (default 0)
  --csv FILE             also write material,path,stretch,min_eigenvalue_MPa,n,m rows

Exit status: 0 strongly elliptic everywhere checked, 3 not strongly elliptic
somewhere (ranges printed), 1 error, 2 usage error.
)";

double Number(const std::string& flag, const std::string& v) { return ParseFiniteNumber(flag, v); }

fem::OgdenConvention ParseConvention(const std::string& v) {
  fem::OgdenConvention c = fem::OgdenConvention::kClassic;
  if (fem::ParseOgdenConvention(v, &c)) return c;
  throw std::invalid_argument("--ogden-convention: '" + v + "' is not classic, febio or abaqus");
}

// Non-elliptic stretch ranges of a scan, from its samples and boundaries.
std::vector<std::pair<double, double>> BadRanges(const fem::EllipticityScan& s) {
  std::vector<std::pair<double, double>> out;
  bool bad = !s.points.front().result.elliptic();
  double start = s.points.front().stretch;
  for (double b : s.boundaries) {
    if (bad) out.push_back({start, b});
    bad = !bad;
    start = b;
  }
  if (bad) out.push_back({start, s.points.back().stretch});
  return out;
}

}  // namespace

int MaterialCommand(const Args& args) {
  if (args.empty() || WantsHelp(args)) {
    std::printf("%s", kMaterialUsage);
    return args.empty() ? 2 : 0;
  }
  if (args[0] != "check") {
    std::fprintf(stderr, "cosim material: unknown sub-command '%s'\n%s", args[0].c_str(), kMaterialUsage);
    return 2;
  }
  std::string preset, problem, csv;
  fem::OgdenConvention reading = fem::OgdenConvention::kClassic;
  bool have_reading = false;
  double tau_max = 0.336, from = 0.5, to = 1.5, activation = 0.0;
  int samples = 21;
  try {
    for (size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
        return args[++i];
      };
      if (a == "--preset") preset = value();
      else if (a == "--problem") problem = value();
      else if (a == "--ogden-convention") reading = ParseConvention(value()), have_reading = true;
      else if (a == "--tau-max") tau_max = Number(a, value());
      else if (a == "--from") from = Number(a, value());
      else if (a == "--to") to = Number(a, value());
      else if (a == "--activation") activation = Number(a, value());
      else if (a == "--samples") samples = static_cast<int>(Number(a, value()));
      else if (a == "--csv") csv = value();
      else throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (preset.empty() == problem.empty()) throw std::invalid_argument("give exactly one of --preset and --problem");
    if (!problem.empty() && have_reading)
      throw std::invalid_argument("--ogden-convention applies to --preset (a problem file names its own)");
    if (!(from > 0) || !(to > from)) throw std::invalid_argument("need 0 < --from < --to");
    if (samples < 2) throw std::invalid_argument("--samples must be >= 2");
    if (activation < 0 || activation > 1) throw std::invalid_argument("--activation must be in [0, 1]");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim material: %s\n%s", e.what(), kMaterialUsage);
    return 2;
  }

  std::vector<fem::Material> materials;
  if (!preset.empty()) {
    if (preset == "muscle") materials.push_back(fem::MusclePreset(tau_max, reading));
    else if (preset == "tendon") materials.push_back(fem::TendonPreset(reading));
    else if (preset == "aponeurosis") materials.push_back(fem::AponeurosisPreset());
    else {
      std::fprintf(stderr, "cosim material: --preset '%s' is not muscle, tendon or aponeurosis\n", preset.c_str());
      return 2;
    }
    if (preset == "aponeurosis" && have_reading)
      std::fprintf(stderr, "cosim material: note: --ogden-convention does not apply to the Yeoh aponeurosis\n");
    std::printf("preset %s, Table 1 Ogden read as %s\n", preset.c_str(), fem::ToString(reading));
  } else {
    materials = fem::io::ReadProblem(problem).model.materials;
    std::printf("problem %s: %zu material(s)\n", problem.c_str(), materials.size());
  }
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    if (!out) throw std::runtime_error("cannot write '" + csv + "'");
    out << "material,path,stretch,min_eigenvalue_MPa,n_x,n_y,n_z,m_x,m_y,m_z\n";
    out.precision(10);
  }
  bool all_elliptic = true;
  for (const fem::Material& m : materials) {
    fem::ValidateMaterial(m);
    std::printf("\nmaterial '%s' (activation %g), stretch %g..%g:\n", m.name.c_str(), activation, from, to);
    for (fem::DeformationPath p : fem::AllDeformationPaths()) {
      const fem::EllipticityScan s = fem::ScanEllipticity(m, p, from, to, samples, activation);
      double worst = s.points.front().result.min_eigenvalue, worst_l = s.points.front().stretch;
      for (const auto& pt : s.points) {
        if (pt.result.min_eigenvalue < worst) worst = pt.result.min_eigenvalue, worst_l = pt.stretch;
        if (out.is_open()) {
          const auto& r = pt.result;
          out << m.name << ',' << fem::ToString(p) << ',' << pt.stretch << ',' << r.min_eigenvalue << ','
              << r.n.x() << ',' << r.n.y() << ',' << r.n.z() << ',' << r.m.x() << ',' << r.m.y() << ','
              << r.m.z() << '\n';
        }
      }
      const auto bad = BadRanges(s);
      std::printf("  %-26s ", fem::ToString(p));
      if (bad.empty()) {
        std::printf("strongly elliptic (smallest eigenvalue %.4g MPa at %.3g)\n", worst, worst_l);
        continue;
      }
      all_elliptic = false;
      std::printf("NOT strongly elliptic for stretch");
      for (const auto& r : bad) std::printf(" [%.4f, %.4f]", r.first, r.second);
      std::printf(" (smallest eigenvalue %.4g MPa at %.3g)\n", worst, worst_l);
    }
  }
  if (!csv.empty()) std::printf("\nwrote %s\n", csv.c_str());
  return all_elliptic ? 0 : 3;
}

}  // namespace cosim::cli
