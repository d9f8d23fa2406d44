#include "experiments/experiment_file.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <tinyxml2.h>

namespace cosim::experiments {
namespace {

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  [[noreturn]] void Fail(int line, const std::string& what) const {
    std::ostringstream s;
    s << path_ << ":" << line << ": " << what;
    throw std::runtime_error(s.str());
  }

  // Checks that `e` has only the listed attributes.
  void Allow(const tinyxml2::XMLElement* e, const std::set<std::string>& names) const {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
      if (!names.count(a->Name()))
        Fail(e->GetLineNum(), std::string("<") + e->Name() + ">: unknown attribute '" + a->Name() + "'");
  }

  double Number(const tinyxml2::XMLElement* e, const char* name, const std::string& text) const {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < text.size() && std::isspace(static_cast<unsigned char>(text[used]))) ++used;
    if (text.empty() || used != text.size() || !std::isfinite(v))
      Fail(e->GetLineNum(), std::string("<") + e->Name() + "> " + name + ": not a finite number: '" + text + "'");
    return v;
  }

  void Get(const tinyxml2::XMLElement* e, const char* name, double* out) const {
    if (const char* t = e->Attribute(name)) *out = Number(e, name, t);
  }

  void Get(const tinyxml2::XMLElement* e, const char* name, int* out) const {
    if (const char* t = e->Attribute(name)) {
      const double v = Number(e, name, t);
      if (v != std::floor(v) || std::abs(v) > 1e6)
        Fail(e->GetLineNum(), std::string("<") + e->Name() + "> " + name + ": not an integer: '" + t + "'");
      *out = static_cast<int>(v);
    }
  }

  std::vector<double> List(const tinyxml2::XMLElement* e, const char* name) const {
    std::vector<double> v;
    const char* t = e->Attribute(name);
    if (!t) Fail(e->GetLineNum(), std::string("<") + e->Name() + ">: missing attribute '" + name + "'");
    std::istringstream in(t);
    std::string item;
    while (in >> item) v.push_back(Number(e, name, item));
    if (v.empty()) Fail(e->GetLineNum(), std::string("<") + e->Name() + "> " + name + ": empty list");
    return v;
  }

 private:
  std::string path_;
};

}  // namespace

ExperimentFile ReadExperimentFile(const std::string& path) {
  tinyxml2::XMLDocument doc;
  const Reader r(path);
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    std::ostringstream s;
    s << path << ":" << doc.ErrorLineNum() << ": cannot read experiment file: " << doc.ErrorStr();
    throw std::runtime_error(s.str());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "cosim_experiment")
    r.Fail(root ? root->GetLineNum() : 1, "the root element must be <cosim_experiment>");
  r.Allow(root, {"type"});
  ExperimentFile f;
  f.path = path;
  if (const char* t = root->Attribute("type")) f.type = t;
  if (f.type != "force-length" && f.type != "transverse")
    r.Fail(root->GetLineNum(), "<cosim_experiment> type must be \"force-length\" or \"transverse\", got '" +
                                   f.type + "'");
  const bool fl = f.type == "force-length";
  std::set<std::string> seen;
  for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    if (!seen.insert(name).second) r.Fail(e->GetLineNum(), "<" + name + "> given twice");
    auto only = [&](bool ok) {
      if (!ok) r.Fail(e->GetLineNum(), "<" + name + "> does not apply to a " + f.type + " experiment");
    };
    if (name == "spindle") {
      r.Allow(e, {"length", "tendon_length", "belly_radius", "tendon_radius", "n_cross", "n_tendon", "n_belly"});
      SpindleGeometry& g = f.spindle;
      r.Get(e, "length", &g.length);
      r.Get(e, "tendon_length", &g.tendon_length);
      r.Get(e, "belly_radius", &g.belly_radius);
      r.Get(e, "tendon_radius", &g.tendon_radius);
      r.Get(e, "n_cross", &g.n_cross);
      r.Get(e, "n_tendon", &g.n_tendon);
      r.Get(e, "n_belly", &g.n_belly);
      try {
        g.Validate();
      } catch (const std::exception& x) {
        r.Fail(e->GetLineNum(), x.what());
      }
    } else if (name == "muscle") {
      r.Allow(e, {"tau_max", "calibrate_force", "ogden_convention"});
      if (const char* c = e->Attribute("ogden_convention")) {
        const std::string v = c;
        if (!fem::ParseOgdenConvention(v, &f.table1_reading)) r.Fail(e->GetLineNum(), "<muscle> ogden_convention '" + v + "' is not classic, febio or abaqus");
      }
      if (e->Attribute("tau_max") && e->Attribute("calibrate_force"))
        r.Fail(e->GetLineNum(), "<muscle>: give tau_max or calibrate_force, not both");
      r.Get(e, "tau_max", &f.tau_max);
      r.Get(e, "calibrate_force", &f.calibrate_force);
      if (e->Attribute("tau_max") && !(f.tau_max > 0)) r.Fail(e->GetLineNum(), "<muscle> tau_max must be > 0 [MPa]");
      if (!(f.calibrate_force > 0)) r.Fail(e->GetLineNum(), "<muscle> calibrate_force must be > 0 [N]");
    } else if (name == "stretches") {
      only(fl);
      r.Allow(e, {"from", "to", "step", "values"});
      if (e->Attribute("values")) {
        if (e->Attribute("from") || e->Attribute("to") || e->Attribute("step"))
          r.Fail(e->GetLineNum(), "<stretches>: give values or from/to/step, not both");
        f.stretches = r.List(e, "values");
      } else {
        double from = 0.5, to = 1.5, step = 0.05;
        r.Get(e, "from", &from);
        r.Get(e, "to", &to);
        r.Get(e, "step", &step);
        if (!(from > 0 && to > from && step > 0 && (to - from) / step <= 1000))
          r.Fail(e->GetLineNum(), "<stretches>: need 0 < from < to and 0 < step (at most 1000 points)");
        const int n = static_cast<int>(std::round((to - from) / step));
        for (int i = 0; i <= n; ++i) f.stretches.push_back(from + i * step);
      }
      bool one = false;
      for (double s : f.stretches) {
        if (!(s > 0)) r.Fail(e->GetLineNum(), "<stretches>: stretches must be > 0");
        if (std::abs(s - 1.0) < 1e-12) one = true;
      }
      if (!one) r.Fail(e->GetLineNum(), "<stretches>: must contain 1 (the normalisation)");
    } else if (name == "max_stretch_step") {
      only(fl);
      r.Allow(e, {"value"});
      r.Get(e, "value", &f.max_stretch_step);
      if (!(f.max_stretch_step > 0 && f.max_stretch_step < 1))
        r.Fail(e->GetLineNum(), "<max_stretch_step> value must be in (0, 1)");
    } else if (name == "cylinder") {
      only(fl);
      r.Allow(e, {"radius", "length", "n_cross", "n_axial"});
      f.has_cylinder = true;
      r.Get(e, "radius", &f.cylinder.radius);
      r.Get(e, "length", &f.cylinder.length);
      r.Get(e, "n_cross", &f.cylinder.n_cross);
      r.Get(e, "n_axial", &f.cylinder.n_axial);
      try {
        f.cylinder.Validate();
      } catch (const std::exception& x) {
        r.Fail(e->GetLineNum(), x.what());
      }
    } else if (name == "indenter") {
      only(!fl);
      r.Allow(e, {"radius", "penalty_factor", "penetration_tol", "indent_step"});
      r.Get(e, "radius", &f.indenter_radius);
      r.Get(e, "penalty_factor", &f.penalty_factor);
      r.Get(e, "penetration_tol", &f.penetration_tol);
      r.Get(e, "indent_step", &f.indent_step);
      if (!(f.indenter_radius > 0 && f.penalty_factor > 0 && f.penetration_tol > 0 && f.indent_step > 0))
        r.Fail(e->GetLineNum(), "<indenter>: radius, penalty_factor, penetration_tol, indent_step must be > 0");
    } else if (name == "loads") {
      only(!fl);
      r.Allow(e, {"percent"});
      f.load_fractions.clear();
      for (double p : r.List(e, "percent")) {
        if (!(p > 0 && p < 100)) r.Fail(e->GetLineNum(), "<loads> percent values must be in (0, 100)");
        f.load_fractions.push_back(p / 100.0);
      }
    } else if (name == "activation") {
      r.Allow(e, {"dt", "ramp", "gamma", "settle_tol", "hold_max", "density"});
      DynamicActivation& a = f.activation;
      r.Get(e, "dt", &a.dt);
      r.Get(e, "ramp", &a.ramp);
      r.Get(e, "gamma", &a.gamma);
      r.Get(e, "settle_tol", &a.settle_tol);
      r.Get(e, "hold_max", &a.hold_max);
      r.Get(e, "density", &a.density);
      try {
        a.Validate();
      } catch (const std::exception& x) {
        r.Fail(e->GetLineNum(), x.what());
      }
    } else {
      r.Fail(e->GetLineNum(), "unknown element <" + name + ">");
    }
  }
  return f;
}

}  // namespace cosim::experiments
