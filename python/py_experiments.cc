// cosim.experiments: the study's force-length and transverse-loading experiments (as
// `cosim experiment run`), tau_max calibration and the strong-ellipticity material checks
// (as `cosim material check`).
#include "experiments/experiment_file.h"
#include "experiments/force_length.h"
#include "experiments/muscle_geometry.h"
#include "experiments/transverse.h"
#include "fem/ellipticity.h"
#include "fem/io/problem.h"
#include "fem/material.h"
#include "python/py_common.h"

namespace cosim::py {

using namespace pybind11::literals;
using namespace cosim::experiments;

namespace {

ExperimentFile File(pyb::object f) {
  if (pyb::isinstance<pyb::str>(f)) return ReadExperimentFile(f.cast<std::string>());
  return f.cast<ExperimentFile>();
}

double TauMax(const ExperimentFile& f) {
  return f.tau_max > 0 ? f.tau_max : CalibrateTauMax(f.calibrate_force, SpindleBellyArea(f.spindle));
}

fem::OgdenConvention Convention(const std::string& s) {
  fem::OgdenConvention c = fem::OgdenConvention::kClassic;
  if (!fem::ParseOgdenConvention(s, &c))
    throw std::invalid_argument("ogden_convention: '" + s + "' is not classic, febio or abaqus");
  return c;
}

template <class P, class F>
pyb::array_t<double> Column(const std::vector<P>& points, F get) {
  std::vector<double> v;
  for (const P& p : points) v.push_back(get(p));
  return Own(std::move(v));
}

}  // namespace

void BindExperiments(pyb::module_& m) {
  pyb::class_<ExperimentFile>(m, "ExperimentFile", "an experiment file (<cosim_experiment>, examples/README.md)")
      .def_readonly("path", &ExperimentFile::path)
      .def_readonly("type", &ExperimentFile::type)
      .def_readwrite("tau_max", &ExperimentFile::tau_max)
      .def_readwrite("calibrate_force", &ExperimentFile::calibrate_force)
      .def_readwrite("stretches", &ExperimentFile::stretches)
      .def_readwrite("load_fractions", &ExperimentFile::load_fractions)
      .def_readwrite("has_cylinder", &ExperimentFile::has_cylinder)
      .def_property("ogden_convention", [](const ExperimentFile& f) { return std::string(fem::ToString(f.table1_reading)); },
                    [](ExperimentFile& f, const std::string& s) { f.table1_reading = Convention(s); })
      .def_property_readonly("belly_area", [](const ExperimentFile& f) { return SpindleBellyArea(f.spindle); },
                             "the spindle's discrete belly section [mm^2]")
      .def_property_readonly("effective_tau_max", &TauMax, "tau_max, or the calibrated value [MPa]");
  m.def("read_experiment", &ReadExperimentFile, "path"_a);

  pyb::class_<ForceLengthResult>(m, "ForceLengthResult")
      .def_property_readonly("stretch", [](const ForceLengthResult& r) { return Column(r.points, [](auto& p) { return p.stretch; }); })
      .def_property_readonly("passive", [](const ForceLengthResult& r) { return Column(r.points, [](auto& p) { return p.passive; }); }, "[N]")
      .def_property_readonly("total", [](const ForceLengthResult& r) { return Column(r.points, [](auto& p) { return p.total; }); }, "[N]")
      .def_property_readonly("active", [](const ForceLengthResult& r) { return Column(r.points, [](auto& p) { return p.active; }); }, "[N]")
      .def_property_readonly("active_normalised", [](const ForceLengthResult& r) { return Column(r.points, [](auto& p) { return p.normalised; }); })
      .def_property_readonly("passive_normalised", [](const ForceLengthResult& r) { return Column(r.points, [](auto& p) { return p.passive_normalised; }); })
      .def_readonly("f_iso", &ForceLengthResult::f_iso)
      .def_readonly("peak_stretch", &ForceLengthResult::peak_stretch)
      .def_readonly("failed_stretches", &ForceLengthResult::failed_stretches)
      .def_readonly("notes", &ForceLengthResult::notes)
      .def_readonly("dofs", &ForceLengthResult::dofs)
      .def_readonly("seconds", &ForceLengthResult::seconds);
  m.def("force_length", [](pyb::object file, bool cylinder) {
          const ExperimentFile f = File(file);
          const double tau = TauMax(f);
          const std::vector<double> stretches = f.stretches.empty() ? DefaultStretches() : f.stretches;
          pyb::gil_scoped_release release;
          if (cylinder) return RunForceLength(CylinderSetup(f.cylinder, tau, f.table1_reading), stretches);
          ForceLengthSetup s = SpindleSetup(f.spindle, tau, f.table1_reading);
          s.max_stretch_step = f.max_stretch_step;
          s.activation = f.activation;
          return RunForceLength(s, stretches);
        },
        "file"_a, "cylinder"_a = false,
        "the force-length experiment of a file (path or ExperimentFile) as `cosim experiment run`: the spindle, "
        "or with cylinder=True the homogeneous cylinder; forces of the full muscle [N]");

  pyb::class_<TransverseResult>(m, "TransverseResult")
      .def_readonly("f_iso", &TransverseResult::f_iso)
      .def_readonly("notes", &TransverseResult::notes)
      .def_property_readonly("load_fraction", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.load_fraction; }); })
      .def_property_readonly("load", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.load; }); })
      .def_property_readonly("indentation", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.indentation; }); })
      .def_property_readonly("passive_force", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.passive_force; }); })
      .def_property_readonly("f_loaded", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.f_loaded; }); })
      .def_property_readonly("dF", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.dF; }); })
      .def_property_readonly("lift", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.lift; }); })
      .def_property_readonly("contact_force", [](const TransverseResult& r) { return Column(r.points, [](auto& p) { return p.contact_force; }); });
  m.def("transverse", [](pyb::object file) {
          const ExperimentFile f = File(file);
          TransverseSetup ts;
          ts.geometry = f.spindle;
          ts.load_fractions = f.load_fractions;
          ts.indenter_radius = f.indenter_radius;
          ts.penalty_factor = f.penalty_factor;
          ts.penetration_tol = f.penetration_tol;
          ts.indent_step = f.indent_step;
          ts.activation = f.activation;
          ts.table1_reading = f.table1_reading;
          ts.tau_max = TauMax(f);
          pyb::gil_scoped_release release;
          return RunTransverse(ts);
        },
        "file"_a, "the transverse-loading experiment of a file, as `cosim experiment run`");

  m.def("calibrate_tau_max", [](double force, double area) { return CalibrateTauMax(force, area); }, "force"_a,
        "area"_a, "tau_max [MPa] = F / A / g(1) (as `cosim experiment calibrate`)");
  m.def("cylinder_closed_form", [](double tau_max, double stretch) {
          fem::GwmActive law;
          law.tau_max = tau_max;
          return CylinderNormalisedActive(law, stretch);
        },
        "tau_max"_a, "stretch"_a, "[tau(l)/l]/tau(1): the homogeneous cylinder's normalised active force");
  m.def("ceinms_active", &CeinmsActiveForceLength, "stretch"_a);
  m.def("ceinms_passive", &CeinmsPassiveForceLength, "stretch"_a);

  m.def("material_check",
        [](std::optional<std::string> preset, std::optional<std::string> problem, std::string convention,
           double tau_max, double from, double to, int samples, double activation) {
          if (preset.has_value() == problem.has_value())
            throw std::invalid_argument("give exactly one of preset and problem");
          if (!(from > 0) || !(to > from)) throw std::invalid_argument("need 0 < from < to");
          if (samples < 2) throw std::invalid_argument("samples must be >= 2");
          if (activation < 0 || activation > 1) throw std::invalid_argument("activation must be in [0, 1]");
          std::vector<fem::Material> mats;
          const fem::OgdenConvention c = Convention(convention);
          if (preset) {
            if (*preset == "muscle") mats.push_back(fem::MusclePreset(tau_max, c));
            else if (*preset == "tendon") mats.push_back(fem::TendonPreset(c));
            else if (*preset == "aponeurosis") mats.push_back(fem::AponeurosisPreset());
            else throw std::invalid_argument("preset '" + *preset + "' is not muscle, tendon or aponeurosis");
          } else {
            mats = fem::io::ReadProblem(*problem).model.materials;
          }
          pyb::list out;
          for (const fem::Material& mat : mats) {
            fem::ValidateMaterial(mat);
            for (fem::DeformationPath p : fem::AllDeformationPaths()) {
              const fem::EllipticityScan s = fem::ScanEllipticity(mat, p, from, to, samples, activation);
              std::vector<double> l, ev;
              for (const auto& pt : s.points) {
                l.push_back(pt.stretch);
                ev.push_back(pt.result.min_eigenvalue);
              }
              pyb::dict d;
              d["material"] = mat.name;
              d["path"] = fem::ToString(p);
              d["stretch"] = Own(std::move(l));
              d["min_eigenvalue"] = Own(std::move(ev));
              d["boundaries"] = s.boundaries;
              d["elliptic"] = s.elliptic_everywhere();
              out.append(d);
            }
          }
          return out;
        },
        "preset"_a = pyb::none(), "problem"_a = pyb::none(), "ogden_convention"_a = "classic", "tau_max"_a = 0.336,
        "stretch_from"_a = 0.5, "stretch_to"_a = 1.5, "samples"_a = 21, "activation"_a = 0.0,
        "strong ellipticity along the four paths (as `cosim material check`): one dict per material and path "
        "(stretch, min_eigenvalue [MPa], boundaries, elliptic)");
}

}  // namespace cosim::py
