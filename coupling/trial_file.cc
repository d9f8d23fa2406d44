#include "coupling/trial_file.h"

#include <filesystem>

#include "fem/io/problem_xml.h"

namespace cosim::coupling {

namespace {

using fem::io::Lower;
using fem::io::SplitList;
using fem::io::XmlSource;
using tinyxml2::XMLElement;

std::string Resolve(const std::string& base, const std::string& p) {
  if (p.empty()) return p;
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base) / path).lexically_normal().string();
}

class Parser {
 public:
  Parser(const XmlSource& x, std::string base) : x_(x), base_(std::move(base)) {}

  TrialSpec Parse() {
    const XMLElement* root = x_.Root();
    if (std::string(root->Name()) != "cosim_trial")
      x_.Fail(root, "the root element must be <cosim_trial> (this is <" + std::string(root->Name()) + ">)");
    x_.CheckAttributes(root, {"version", "name"});
    if (x_.Int(root, "version") != 1) x_.Fail(root, "version must be 1");
    x_.CheckChildren(root, {"model", "skeleton", "bones", "emg", "cycle", "wheel", "step", "output"});
    TrialSpec s;
    s.source = x_.source();
    s.name = x_.Str(root, "name", std::filesystem::path(s.source).stem().string());
    const XMLElement* model = Need(root, "model");
    x_.CheckAttributes(model, {"problem", "frames", "gh_centre", "gh_bone"});
    s.problem = Resolve(base_, x_.Str(model, "problem"));
    s.frames = Resolve(base_, x_.Str(model, "frames"));
    if (x_.Has(model, "gh_centre")) s.gh_centre = x_.Vec3(model, "gh_centre");
    s.gh_bone = x_.Str(model, "gh_bone", s.gh_bone);
    x_.CheckChildren(model, {"force_velocity"});
    if (const XMLElement* fv = model->FirstChildElement("force_velocity")) {
      if (fv->NextSiblingElement("force_velocity")) x_.Fail(fv, "two <force_velocity> elements");
      s.force_velocity = fem::io::ReadForceVelocity(x_, fv);
    }
    ParseSkeleton(Need(root, "skeleton"), &s.skeleton);
    const XMLElement* bones = Need(root, "bones");
    x_.CheckChildren(bones, {"bone"});
    x_.CheckAttributes(bones, {"relative_to"});
    s.reference_body = x_.Str(bones, "relative_to", s.reference_body);
    if (s.reference_body == "ground") s.reference_body.clear();
    for (const XMLElement* b = bones->FirstChildElement("bone"); b; b = b->NextSiblingElement("bone")) {
      x_.CheckAttributes(b, {"name", "body", "attachments", "surfaces"});
      BoneSpec bs;
      bs.name = x_.Str(b, "name");
      bs.body = x_.Str(b, "body", bs.name);
      bs.attachments = SplitList(x_.Str(b, "attachments", ""));
      bs.surfaces = SplitList(x_.Str(b, "surfaces", ""));
      s.bones.push_back(bs);
    }
    if (s.bones.empty()) x_.Fail(bones, "no <bone>");
    ParseEmg(Need(root, "emg"), &s.emg);
    ParseCycle(Need(root, "cycle"), &s.cycle);
    if (s.cycle.source == CycleSpec::Source::kMarker && !s.skeleton.coordinates.empty())
      x_.Fail(Need(root, "cycle"), "source=\"marker\" needs a marker trial (<skeleton markers>), not 'coordinates'");
    if (const XMLElement* w = root->FirstChildElement("wheel")) {
      x_.CheckAttributes(w, {"file", "torque", "threshold"});
      WheelSpec ws;
      ws.file = Resolve(base_, x_.Str(w, "file"));
      ws.torque = x_.Str(w, "torque", ws.torque);
      ws.threshold = x_.Num(w, "threshold", ws.threshold);
      s.wheel = ws;
    }
    // The co-simulation default: BFGS with the extrapolating predictor (smooth bone motion).
    s.solver.newton.method = fem::NonlinearMethod::kBfgs;
    // Convergence for outputs in N and mm: the residual within 1e-5 of the
    // internal force level and the last update within 1e-5 of |u| (FEBio's
    // defaults are looser: displacement 1e-3, energy 1e-2, no residual test).
    s.solver.newton.tol.residual_tol = 1e-5;
    s.solver.newton.tol.displacement_tol = 1e-5;
    s.solver.newton.predictor = fem::Predictor::kExtrapolate;
    if (const XMLElement* st = root->FirstChildElement("step")) ParseStep(st, &s);
    if (const XMLElement* o = root->FirstChildElement("output")) ParseOutput(o, &s.output);
    return s;
  }

 private:
  const XMLElement* Need(const XMLElement* parent, const char* name) const {
    const XMLElement* e = parent->FirstChildElement(name);
    if (!e) x_.Fail(parent, std::string("missing <") + name + ">");
    return e;
  }

  void ParseSkeleton(const XMLElement* e, SkeletonSpec* s) {
    x_.CheckAttributes(e, {"model", "markers", "coordinates", "offset", "rotate", "strip_prefixes", "lock",
                           "lowpass_hz"});
    x_.CheckChildren(e, {"rename", "scale", "cluster", "weight"});
    s->model = Resolve(base_, x_.Str(e, "model"));
    if (x_.Has(e, "markers") == x_.Has(e, "coordinates"))
      x_.Fail(e, "needs either 'markers' (a marker trial: IK) or 'coordinates' (a .mot/.sto of joint coordinates)");
    if (x_.Has(e, "coordinates")) {
      s->coordinates = Resolve(base_, x_.Str(e, "coordinates"));
      s->coordinates_offset = x_.Bool(e, "offset", false);
      // Everything else in <skeleton> is about markers and IK.
      for (const char* a : {"rotate", "strip_prefixes", "lock", "lowpass_hz"})
        if (x_.Has(e, a)) x_.Fail(e, std::string("attribute '") + a + "' is for a marker trial, not with 'coordinates'");
      for (const char* c : {"rename", "scale", "cluster", "weight"})
        if (e->FirstChildElement(c)) x_.Fail(e->FirstChildElement(c), std::string("<") + c + "> is for a marker trial, not with 'coordinates'");
      return;
    }
    if (x_.Has(e, "offset")) x_.Fail(e, "attribute 'offset' goes with 'coordinates'");
    s->markers = Resolve(base_, x_.Str(e, "markers"));
    if (x_.Has(e, "rotate")) {
      const std::vector<double> r = x_.NumList(e, "rotate");
      if (r.size() != 9) x_.Fail(e, "attribute 'rotate': 9 numbers (a rotation matrix, rows) expected");
      s->rotate << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
      if ((s->rotate.transpose() * s->rotate - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
          s->rotate.determinant() < 0)
        x_.Fail(e, "attribute 'rotate' is not a proper rotation matrix");
    }
    s->strip_prefixes = x_.Bool(e, "strip_prefixes", true);
    s->lock = SplitList(x_.Str(e, "lock", ""));
    s->lowpass_hz = x_.Num(e, "lowpass_hz", 0.0);
    if (s->lowpass_hz < 0) x_.Fail(e, "attribute 'lowpass_hz' must be >= 0");
    for (const XMLElement* r = e->FirstChildElement("rename"); r; r = r->NextSiblingElement("rename")) {
      x_.CheckAttributes(r, {"trial", "model"});
      s->rename[x_.Str(r, "trial")] = x_.Str(r, "model");
    }
    for (const XMLElement* w = e->FirstChildElement("weight"); w; w = w->NextSiblingElement("weight")) {
      x_.CheckAttributes(w, {"marker", "value"});
      const double v = x_.Num(w, "value");
      if (v < 0) x_.Fail(w, "a marker weight must be >= 0");
      s->weights[x_.Str(w, "marker")] = v;
    }
    if (const XMLElement* sc = e->FirstChildElement("scale")) {
      x_.CheckAttributes(sc, {"start", "end", "markers"});
      if (x_.Has(sc, "markers")) s->scale_markers = Resolve(base_, x_.Str(sc, "markers"));
      x_.CheckChildren(sc, {"measurement"});
      s->scale = true;
      s->scale_start = x_.Num(sc, "start");
      s->scale_end = x_.Num(sc, "end", s->scale_start);
      if (s->scale_end < s->scale_start) x_.Fail(sc, "end is before start");
      for (const XMLElement* m = sc->FirstChildElement("measurement"); m; m = m->NextSiblingElement("measurement")) {
        x_.CheckAttributes(m, {"name", "pairs", "bodies"});
        multibody::Measurement me;
        me.name = x_.Str(m, "name");
        for (const std::string& p : SplitList(x_.Str(m, "pairs"))) {
          const size_t c = p.find(':');
          if (c == std::string::npos || c == 0 || c + 1 == p.size())
            x_.Fail(m, "attribute 'pairs': '" + p + "' is not MARKER:MARKER");
          me.marker_pairs.emplace_back(p.substr(0, c), p.substr(c + 1));
        }
        for (const std::string& b : SplitList(x_.Str(m, "bodies"))) me.bodies.push_back({b, {0, 1, 2}});
        if (me.marker_pairs.empty() || me.bodies.empty()) x_.Fail(m, "needs pairs and bodies");
        s->measurements.push_back(me);
      }
    }
    for (const XMLElement* c = e->FirstChildElement("cluster"); c; c = c->NextSiblingElement("cluster")) {
      x_.CheckAttributes(c, {"body", "markers", "time", "lock"});
      ClusterSpec cs;
      cs.body = x_.Str(c, "body");
      cs.markers = SplitList(x_.Str(c, "markers"));
      cs.time = x_.Num(c, "time", 0.0);
      cs.lock = SplitList(x_.Str(c, "lock", ""));
      if (cs.markers.empty()) x_.Fail(c, "attribute 'markers' is empty");
      s->clusters.push_back(cs);
    }
  }

  void ParseEmg(const XMLElement* e, EmgSpec* s) {
    x_.CheckAttributes(e, {"file", "mvc", "normalisation", "synthesize"});
    x_.CheckChildren(e, {"muscle", "activation"});
    s->synthesize = Lower(x_.Str(e, "synthesize", ""));
    if (!s->synthesize.empty() && s->synthesize != "mulroy1996")
      x_.Fail(e, "attribute 'synthesize': '" + s->synthesize + "' is not mulroy1996");
    if (s->synthesize.empty() || x_.Has(e, "file")) s->file = Resolve(base_, x_.Str(e, "file"));
    for (const std::string& m : SplitList(x_.Str(e, "mvc", ""))) s->mvc.push_back(Resolve(base_, m));
    const std::string n = Lower(x_.Str(e, "normalisation", "mvc"));
    if (n == "mvc") s->normalisation = emg::Normalisation::kMvc;
    else if (n == "trial_peak" || n == "trial-peak") s->normalisation = emg::Normalisation::kTrialPeak;
    else if (n == "none") s->normalisation = emg::Normalisation::kNone;
    else x_.Fail(e, "attribute 'normalisation': '" + n + "' is not mvc, trial_peak or none");
    if (s->normalisation == emg::Normalisation::kMvc && s->mvc.empty() && Lower(x_.Str(e, "synthesize", "")).empty())
      x_.Fail(e, "normalisation mvc needs attribute 'mvc' (MVC recordings), or use trial_peak");
    for (const XMLElement* m = e->FirstChildElement("muscle"); m; m = m->NextSiblingElement("muscle")) {
      x_.CheckAttributes(m, {"name", "regions", "channels", "type", "paths"});
      MuscleSpec ms;
      ms.name = x_.Str(m, "name");
      ms.paths = SplitList(x_.Str(m, "paths", ""));
      ms.regions = SplitList(x_.Str(m, "regions"));
      ms.channels = SplitList(x_.Str(m, "channels"));
      const std::string t = Lower(x_.Str(m, "type", "surface"));
      if (t == "surface") ms.type = emg::ChannelType::kSurface;
      else if (t == "indwelling" || t == "fine-wire") ms.type = emg::ChannelType::kIndwelling;
      else x_.Fail(m, "attribute 'type': '" + t + "' is not surface or indwelling");
      if (ms.regions.empty() || ms.channels.empty()) x_.Fail(m, "needs regions and channels");
      s->muscles.push_back(ms);
    }
    if (s->muscles.empty()) x_.Fail(e, "no <muscle>");
    if (const XMLElement* a = e->FirstChildElement("activation")) {
      try {
        s->activation = ParseMuscleActivation(*a, x_.source());  // names the file and line itself
      } catch (const std::invalid_argument& ex) {
        throw fem::io::ProblemError(ex.what());
      }
    }
  }

  void ParseCycle(const XMLElement* e, CycleSpec* c) {
    x_.CheckAttributes(e, {"source", "start", "end", "marker", "axis", "index", "positioning"});
    const std::string src = Lower(x_.Str(e, "source", "times"));
    if (src == "times") {
      c->source = CycleSpec::Source::kTimes;
      c->start = x_.Num(e, "start");
      c->end = x_.Num(e, "end");
      if (!(c->end > c->start)) x_.Fail(e, "end must be after start");
    } else if (src == "marker") {
      c->source = CycleSpec::Source::kMarker;
      c->marker = x_.Str(e, "marker");
      const std::string ax = Lower(x_.Str(e, "axis", "y"));
      if (ax != "x" && ax != "y" && ax != "z") x_.Fail(e, "attribute 'axis' must be x, y or z");
      c->axis = ax[0] - 'x';
    } else if (src == "wheel") {
      c->source = CycleSpec::Source::kWheel;
    } else {
      x_.Fail(e, "attribute 'source': '" + src + "' is not times, marker or wheel");
    }
    c->index = x_.Int(e, "index", 0);
    if (c->index < 0) x_.Fail(e, "attribute 'index' must be >= 0");
    c->positioning = x_.Num(e, "positioning", c->positioning);
    if (!(c->positioning > 0)) x_.Fail(e, "attribute 'positioning' must be > 0");
  }

  void ParseStep(const XMLElement* e, TrialSpec* s) {
    x_.CheckAttributes(e, {"dt", "dt_min", "analysis", "method", "predictor", "residual_tol", "displacement_tol", "energy_tol", "max_iterations",
                           "linear_solver", "inversion_check", "stabilization", "easy_iterations"});
    if (x_.Has(e, "inversion_check")) {
      s->inversion_check = Lower(x_.Str(e, "inversion_check"));
      if (s->inversion_check != "vertices" && s->inversion_check != "quadrature")
        x_.Fail(e, "attribute 'inversion_check' must be 'vertices' or 'quadrature', got '" + s->inversion_check + "'");
    }
    if (x_.Has(e, "analysis")) {
      const std::string a = Lower(x_.Str(e, "analysis"));
      if (a == "static") s->solver.analysis = fem::Analysis::kStatic;
      else if (a == "dynamic") s->solver.analysis = fem::Analysis::kDynamic;
      else x_.Fail(e, "attribute 'analysis' must be 'static' or 'dynamic', got '" + a + "'");
    }
    s->dt = x_.Num(e, "dt", s->dt);
    if (!(s->dt > 0)) x_.Fail(e, "attribute 'dt' must be > 0");
    fem::NewtonOptions& n = s->solver.newton;
    try {
      if (x_.Has(e, "method")) n.method = fem::ParseNonlinearMethod(Lower(x_.Str(e, "method")));
      if (x_.Has(e, "predictor")) n.predictor = fem::ParsePredictor(Lower(x_.Str(e, "predictor")));
    } catch (const std::invalid_argument& ex) {
      x_.Fail(e, ex.what());
    }
    n.tol.residual_tol = x_.Num(e, "residual_tol", n.tol.residual_tol);
    n.tol.displacement_tol = x_.Num(e, "displacement_tol", n.tol.displacement_tol);
    n.tol.energy_tol = x_.Num(e, "energy_tol", n.tol.energy_tol);
    n.max_iterations = x_.Int(e, "max_iterations", n.max_iterations);
    n.stabilization_time = x_.Num(e, "stabilization", n.stabilization_time);
    // Cut-back sub-steps double again after one that took at most this many iterations.
    s->solver.step.easy_iterations = x_.Int(e, "easy_iterations", 4);
    s->solver.linear.backend = x_.Str(e, "linear_solver", s->solver.linear.backend);
    s->solver.step.dt_min = x_.Num(e, "dt_min", 1e-6);
    s->solver.step.dt = s->solver.step.dt_max = s->dt;
    try {
      s->solver.Validate();
    } catch (const std::invalid_argument& ex) {
      x_.Fail(e, ex.what());
    }
  }

  void ParseOutput(const XMLElement* e, TrialOutputSpec* o) {
    x_.CheckAttributes(e, {"every", "fields", "sections", "bundles", "checkpoint"});
    o->every = x_.Int(e, "every", o->every);
    if (o->every < 1) x_.Fail(e, "attribute 'every' must be >= 1");
    o->checkpoint = x_.Int(e, "checkpoint", o->checkpoint);
    if (o->checkpoint < 0) x_.Fail(e, "attribute 'checkpoint' must be >= 0 (0: no checkpoints)");
    if (x_.Has(e, "fields")) o->fields = SplitList(x_.Str(e, "fields"));
    o->sections = x_.Int(e, "sections", o->sections);
    o->bundles = x_.Int(e, "bundles", o->bundles);
    if (o->sections < 2 || o->bundles < 1) x_.Fail(e, "need sections >= 2, bundles >= 1");
  }

  const XmlSource& x_;
  std::string base_;
};

}  // namespace

bool GlobMatch(const std::string& p, const std::string& s) {
  size_t pi = 0, si = 0, star = std::string::npos, mark = 0;
  while (si < s.size()) {
    if (pi < p.size() && p[pi] == s[si]) {
      ++pi;
      ++si;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = si;
    } else if (star != std::string::npos) {
      pi = star + 1;
      si = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

TrialSpec ParseTrialFile(const std::string& text, const std::string& source, const std::string& base_dir) {
  const XmlSource x(text, source);
  return Parser(x, base_dir).Parse();
}

TrialSpec ReadTrialFile(const std::string& path) {
  const XmlSource x(path);
  return Parser(x, std::filesystem::path(path).parent_path().string()).Parse();
}

}  // namespace cosim::coupling
