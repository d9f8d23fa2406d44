#include "fem/io/feb_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>

#include "fem/io/logfile.h"
#include "fem/io/problem_xml.h"
#include "fem/io/reader_util.h"

namespace cosim::fem::io {

using tinyxml2::XMLElement;

namespace {

struct FebMaterial {
  Material material;
  bool has_fiber = false;
  Eigen::Vector3d fiber = Eigen::Vector3d::UnitX();
  const XMLElement* at = nullptr;
};

class FebParser {
 public:
  explicit FebParser(const XmlSource& x) : x_(x) {}

  Problem Parse() {
    const XMLElement* root = x_.Root();
    if (std::string(root->Name()) != "febio_spec")
      x_.Fail(root, "the root element must be <febio_spec>");
    const std::string version = x_.Str(root, "version");
    if (version != "4.0" && version != "3.0")
      x_.Fail(root, "febio_spec version '" + version + "' is not supported (4.0; 3.0 read alike)");
    p_.source = x_.source();
    p_.logfile = std::filesystem::path(x_.source()).stem().string() + ".log";

    static const std::set<std::string> unsupported = {
        "Contact", "Rigid", "Constraints", "Initial", "Discrete", "Include", "MeshData",
        "MeshAdaptor", "Parameters", "Geometry"};
    static const std::set<std::string> known = {"Module", "Control", "Globals", "Material",
                                                "Mesh", "MeshDomains", "Boundary", "Loads",
                                                "LoadData", "Output", "Step"};
    for (const XMLElement* s = root->FirstChildElement(); s; s = s->NextSiblingElement()) {
      const std::string n = s->Name();
      if (unsupported.count(n)) {
        // Empty sections are harmless.
        if (!s->FirstChildElement()) continue;
        x_.Fail(s, "section <" + n + "> is not supported by cosim (it changes the physics)" +
                       (n == "Geometry" ? "; convert to febio_spec 4.0 (<Mesh>)" : ""));
      }
      if (!known.count(n)) x_.Fail(s, "unknown section <" + n + ">");
    }
    if (const XMLElement* m = root->FirstChildElement("Module")) {
      const std::string type = x_.Str(m, "type", "solid");
      if (type != "solid") x_.Fail(m, "module type '" + type + "' is not supported (solid only)");
    }
    for (const XMLElement* g = root->FirstChildElement("Globals"); g; g = g->NextSiblingElement("Globals"))
      Warn(g, "<Globals> ignored (constants of other modules)");

    if (const XMLElement* ld = root->FirstChildElement("LoadData")) ParseLoadData(ld);
    const XMLElement* mat = root->FirstChildElement("Material");
    if (!mat) x_.Fail(root, "needs a <Material> section");
    ParseMaterials(mat);
    const XMLElement* mesh = root->FirstChildElement("Mesh");
    if (!mesh) x_.Fail(root, "needs a <Mesh> section");
    ParseMesh(mesh);
    ParseDomains(root->FirstChildElement("MeshDomains"));
    Compact();

    if (const XMLElement* c = root->FirstChildElement("Control")) ParseControl(c);
    if (const XMLElement* b = root->FirstChildElement("Boundary")) ParseBoundary(b);
    if (const XMLElement* l = root->FirstChildElement("Loads")) ParseLoads(l);
    if (const XMLElement* st = root->FirstChildElement("Step")) {
      int n = 0;
      for (const XMLElement* s = st->FirstChildElement(); s; s = s->NextSiblingElement()) {
        if (std::string(s->Name()) != "step") x_.Fail(s, "unknown element in <Step>");
        if (++n > 1) x_.Fail(s, "several analysis steps are not supported (one <step> only)");
        x_.CheckChildren(s, {"Control", "Boundary", "Loads"});
        if (const XMLElement* c = s->FirstChildElement("Control")) ParseControl(c);
        if (const XMLElement* b = s->FirstChildElement("Boundary")) ParseBoundary(b);
        if (const XMLElement* l = s->FirstChildElement("Loads")) ParseLoads(l);
      }
    }
    if (!control_seen_) Warn(root, "no <Control>: using time_steps = 10, step_size = 0.1");
    if (!control_seen_) {
      SetControl(10, 0.1, -1, -1, -1);
      p_.options.newton.method = NonlinearMethod::kBfgs;  // FEBio's default solver
      p_.options.newton.reuse_across_steps = false;
    }
    if (const XMLElement* o = root->FirstChildElement("Output")) ParseOutput(o);
    // Reactions on every prescribed node set (CSV, cosim's own output).
    std::set<std::string> seen;
    for (const PrescribedBc& b : p_.model.prescribed)
      if (seen.insert(b.node_set).second) p_.reactions.push_back({b.node_set, Eigen::Vector3d::Zero(), "reactions_" + b.node_set + ".csv"});
    p_.output.fields = {"displacement", "J", "stress", "von_mises", "fiber_stretch", "fiber_stress", "region"};
    return std::move(p_);
  }

 private:
  void Warn(const XMLElement* at, const std::string& what) {
    p_.warnings.push_back(x_.Where(at) + ": " + what);
  }

  // ------------------------------------------------------------------ LoadData
  void ParseLoadData(const XMLElement* ld) {
    for (const XMLElement* c = ld->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) != "load_controller") x_.Fail(c, "unknown element in <LoadData>");
      const std::string type = x_.Str(c, "type", "loadcurve");
      if (type != "loadcurve")
        x_.Fail(c, "load controller type '" + type + "' is not supported (loadcurve only)");
      const int id = x_.Int(c, "id");
      if (curves_.count(id)) x_.Fail(c, "load controller id " + std::to_string(id) + " defined twice");
      LoadCurve lc;
      lc.name = x_.Str(c, "name", "lc" + std::to_string(id));
      bool have_points = false;
      for (const XMLElement* e = c->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const std::string n = e->Name();
        if (n == "interpolate") {
          // FEBio's enum (FECore/FELoadCurve.cpp), case-insensitive, or its number.
          const std::string v = Lower(x_.Text(e));
          if (v == "linear" || v == "0") lc.interpolation = LoadCurve::Interpolation::kLinear;
          else if (v == "step" || v == "1") lc.interpolation = LoadCurve::Interpolation::kFebioStep;
          else if (v == "smooth" || v == "2") lc.interpolation = LoadCurve::Interpolation::kFebioSmooth;
          else if (v == "smooth step" || v == "smooth-step" || v == "6")
            lc.interpolation = LoadCurve::Interpolation::kFebioSmoothStep;
          else
            x_.Fail(e, "interpolate '" + v + "' is not supported (LINEAR, STEP, SMOOTH, SMOOTH STEP; "
                       "the spline forms CUBIC SPLINE, CONTROL POINTS, APPROXIMATION, C2-SMOOTH are not)");
        } else if (n == "extend") {
          const std::string v = Lower(x_.Text(e));
          if (v == "constant" || v == "0") lc.extend = LoadCurve::Extend::kConstant;
          else if (v == "extrapolate" || v == "1") lc.extend = LoadCurve::Extend::kExtrapolate;
          else if (v == "repeat" || v == "2") lc.extend = LoadCurve::Extend::kRepeat;
          else if (v == "repeat offset" || v == "3") lc.extend = LoadCurve::Extend::kRepeatOffset;
          else x_.Fail(e, "extend '" + v + "' is not CONSTANT, EXTRAPOLATE, REPEAT or REPEAT OFFSET");
        } else if (n == "points") {
          for (const XMLElement* pt = e->FirstChildElement(); pt; pt = pt->NextSiblingElement()) {
            const std::string pn = pt->Name();
            if (pn != "pt" && pn != "point") x_.Fail(pt, "expected <pt>t,v</pt>");
            const std::vector<double> v = x_.TextNumList(pt);
            if (v.size() != 2) x_.Fail(pt, "a point needs 2 numbers 't,v'");
            if (!lc.time.empty() && !(v[0] > lc.time.back()))
              x_.Fail(pt, "times must increase");
            lc.time.push_back(v[0]);
            lc.value.push_back(v[1]);
          }
          have_points = true;
        } else {
          x_.Fail(e, "unknown element in <load_controller>");
        }
      }
      if (!have_points || lc.time.empty()) x_.Fail(c, "load curve without <points>");
      curves_[id] = static_cast<int>(p_.model.curves.size());
      p_.model.curves.push_back(lc);
    }
  }

  int CurveRef(const XMLElement* e) {
    if (!x_.Has(e, "lc")) return -1;
    const int id = x_.Int(e, "lc");
    const auto it = curves_.find(id);
    if (it == curves_.end())
      x_.Fail(e, "attribute 'lc': load controller " + std::to_string(id) + " is not defined");
    return it->second;
  }

  // ------------------------------------------------------------------ Material
  // Parameters of a material element: child name -> element.
  std::map<std::string, const XMLElement*> Params(const XMLElement* m,
                                                  const std::set<std::string>& allowed) {
    std::map<std::string, const XMLElement*> out;
    for (const XMLElement* c = m->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      if (!allowed.count(n)) {
        std::string list;
        for (const std::string& s : allowed) list += (list.empty() ? "" : ", ") + s;
        x_.Fail(c, "parameter <" + n + "> of material type '" + x_.Str(m, "type", "?") +
                       "' is not supported (supported: " + list + ")");
      }
      if (c->FindAttribute("lc")) x_.Fail(c, "time-varying material parameters are not supported");
      out[n] = c;
    }
    return out;
  }
  double P(const std::map<std::string, const XMLElement*>& p, const std::string& n, double def) {
    const auto it = p.find(n);
    return it == p.end() ? def : x_.TextNum(it->second);
  }

  // k adds to the material's bulk modulus; the pressure model is the
  // top-level material's (a mixture's U(J) is the mixture's own).
  void Volumetric(Material& mat, const std::map<std::string, const XMLElement*>& p,
                  const XMLElement* at, bool top = true) {
    const double k = P(p, "k", 0.0);
    if (k < 0) x_.Fail(at, "k must be >= 0");
    mat.volumetric.K += k;
    const auto it = p.find("pressure_model");
    if (it != p.end() && !top) {
      Warn(it->second, "pressure_model of a mixture component ignored (the mixture's applies)");
    } else if (it != p.end()) {
      const std::string v = Lower(x_.Text(it->second));
      if (v == "default" || v == "0") mat.volumetric.form = Volumetric::Form::kLogSquared;
      else if (v == "nike3d" || v == "1" || v == "abaqus (goh)" || v == "3")
        mat.volumetric.form = Volumetric::Form::kSimo1985;
      else if (v == "abaqus" || v == "2") mat.volumetric.form = Volumetric::Form::kQuadratic;
      else x_.Fail(it->second, "pressure_model '" + v + "' is unknown");
    }
  }

  Eigen::Vector3d FiberOf(const XMLElement* m, const std::map<std::string, const XMLElement*>& p) {
    const auto f = p.find("fiber");
    if (f != p.end()) {
      const std::string type = x_.Str(f->second, "type", "vector");
      if (type != "vector")
        x_.Fail(f->second, "fiber type '" + type + "' is not supported (uniform 'vector' only)");
      // The vector as the element's text, or (as FEBio Studio writes it) as the
      // valuator's parameter: <fiber type="vector"><vector>x,y,z</vector></fiber>.
      const XMLElement* vec = f->second;
      if (const XMLElement* c = f->second->FirstChildElement()) {
        if (std::string(c->Name()) != "vector" || c->NextSiblingElement())
          x_.Fail(c, "a vector fiber has one parameter, <vector>x,y,z</vector>");
        vec = c;
      }
      const std::vector<double> v = x_.TextNumList(vec);
      if (v.size() != 3) x_.Fail(vec, "fiber vector needs 3 numbers");
      Eigen::Vector3d a(v[0], v[1], v[2]);
      if (!(a.norm() > 0)) x_.Fail(f->second, "zero fiber vector");
      return a.normalized();
    }
    const double th = P(p, "theta", 0.0) * std::numbers::pi / 180, ph = P(p, "phi", 90.0) * std::numbers::pi / 180;
    (void)m;
    return {std::sin(ph) * std::cos(th), std::sin(ph) * std::sin(th), std::cos(ph)};
  }

  void SetFiber(FebMaterial& fm, const XMLElement* m, const Eigen::Vector3d& a) {
    if (fm.has_fiber && (a - fm.fiber).norm() > 1e-9)
      x_.Fail(m, "two different fiber directions in one material are not supported");
    fm.has_fiber = true;
    fm.fiber = a;
  }

  // Adds the parts of the FEBio material `m` of `type` to `fm` (the coupled laws
  // only at the top level: FEBio mixes them only in a coupled "solid mixture").
  void AddParts(FebMaterial& fm, const XMLElement* m, const std::string& type, bool top) {
    Material& mat = fm.material;
    if (type == "Mooney-Rivlin") {
      const auto p = Params(m, {"c1", "c2", "k", "density", "pressure_model"});
      mat.parts.push_back(MooneyRivlin{P(p, "c1", 0.0), P(p, "c2", 0.0)});
      Volumetric(mat, p, m, top);
      if (top) mat.density = P(p, "density", 1.0);
    } else if (type == "Ogden") {
      const auto p = Params(m, {"c1", "c2", "c3", "c4", "c5", "c6", "m1", "m2", "m3", "m4", "m5",
                                "m6", "k", "density", "pressure_model"});
      std::vector<double> c, e;
      for (int i = 1; i <= 6; ++i) {
        const double ci = P(p, "c" + std::to_string(i), 0.0);
        const double mi = P(p, "m" + std::to_string(i), 1.0);
        if (ci == 0) continue;
        if (mi == 0) x_.Fail(m, "Ogden m" + std::to_string(i) + " = 0 with c" + std::to_string(i) + " != 0");
        c.push_back(ci);
        e.push_back(mi);
      }
      if (c.empty()) x_.Fail(m, "Ogden material without a nonzero c_i");
      try {
        mat.parts.push_back(FromFebio(c, e));
      } catch (const std::exception& ex) {
        x_.Fail(m, ex.what());
      }
      Volumetric(mat, p, m, top);
      if (top) mat.density = P(p, "density", 1.0);
    } else if (type == "incomp neo-Hookean") {
      const auto p = Params(m, {"G", "k", "density", "pressure_model"});
      mat.parts.push_back(NeoHookean{P(p, "G", 0.0)});
      Volumetric(mat, p, m, top);
      if (top) mat.density = P(p, "density", 1.0);
    } else if (type == "Veronda-Westmann") {
      // FEBio FEVerondaWestmann: W = c1 (exp(c2 (I1bar - 3)) - 1) - c1 c2/2 (I2bar - 3) + U(J).
      const auto p = Params(m, {"c1", "c2", "k", "density", "pressure_model"});
      mat.parts.push_back(VerondaWestmann{P(p, "c1", 0.0), P(p, "c2", 0.0)});
      Volumetric(mat, p, m, top);
      if (top) mat.density = P(p, "density", 1.0);
    } else if (type == "trans iso Mooney-Rivlin") {
      // FEBio FETransIsoMooneyRivlin: Mooney-Rivlin c1, c2 + the exp-linear fiber
      // (FEFiberExpLinearUC) c3, c4, c5, lam_max along <fiber> + U(J).
      const auto p = Params(m, {"c1", "c2", "c3", "c4", "c5", "lam_max", "fiber", "active_contraction",
                                "k", "density", "pressure_model"});
      if (const auto ac = p.find("active_contraction"); ac != p.end())
        x_.Fail(ac->second, "the active_contraction of a trans iso Mooney-Rivlin is not supported: FEBio "
                            "scales its stress (not the calcium) by ascl, evaluates it at the deviatoric "
                            "stretch and does not project it (FEActiveFiberContraction), so cosim's "
                            "active_fiber does not represent it; use the cosim XML active_fiber");
      if (!p.count("fiber"))
        x_.Fail(m, "trans iso Mooney-Rivlin needs a <fiber> (FEBio 4 requires it)");
      const double c1 = P(p, "c1", 0.0), c2 = P(p, "c2", 0.0);
      if (c1 != 0 || c2 != 0) mat.parts.push_back(MooneyRivlin{c1, c2});
      SetFiber(fm, m, FiberOf(m, p));
      mat.parts.push_back(ExpLinearFiber{P(p, "c3", 0.0), P(p, "c4", 0.0), P(p, "c5", 0.0), P(p, "lam_max", 1.0)});
      Volumetric(mat, p, m, top);
      if (top) mat.density = P(p, "density", 1.0);
    } else if ((type == "neo-Hookean" || type == "isotropic elastic") && top) {
      // FEBio's coupled laws (FENeoHookean, FEIsotropicElastic) on the full F:
      // no volumetric split (K = 0), so cosim's element is the plain
      // displacement element, as FEBio's for coupled materials.
      const auto p = Params(m, {"E", "v", "density"});
      Lame l;
      try {
        l = LameFromYoungPoisson(P(p, "E", 0.0), P(p, "v", 0.0));
      } catch (const std::exception& ex) {
        x_.Fail(m, type + ": " + ex.what());
      }
      if (type == "neo-Hookean") mat.parts.push_back(CoupledNeoHookean{l.mu, l.lambda});
      else mat.parts.push_back(StVenantKirchhoff{l.mu, l.lambda});
      mat.density = P(p, "density", 1.0);
    } else if (type == "fiber-exp-pow-uncoupled" && !top) {
      const auto p = Params(m, {"ksi", "alpha", "beta", "theta", "phi", "fiber", "k"});
      if (P(p, "beta", 2.0) != 2.0)
        x_.Fail(m, "fiber-exp-pow-uncoupled with beta != 2 is not supported (HGO form needs 2)");
      if (P(p, "k", 0.0) != 0.0) Volumetric(mat, p, m, false);
      SetFiber(fm, m, FiberOf(m, p));
      // FEBio W = ksi/(alpha beta) (exp(alpha (In - 1)^beta) - 1), In > 1; beta = 2.
      mat.parts.push_back(HgoFiber{P(p, "ksi", 0.0), P(p, "alpha", 0.0)});
    } else if (type == "uncoupled solid mixture" && top) {
      // FEBio 4 (FEUncoupledElasticMixture::Init): the mixture's k if > 0,
      // else the sum of the components' k.
      double mixture_k = 0;
      for (const XMLElement* c = m->FirstChildElement(); c; c = c->NextSiblingElement()) {
        const std::string n = c->Name();
        if (n == "solid") {
          AddParts(fm, c, x_.Str(c, "type"), false);
        } else if (n == "k") {
          mixture_k = x_.TextNum(c);
          if (mixture_k < 0) x_.Fail(c, "k must be >= 0");
        } else if (n == "density") {
          mat.density = x_.TextNum(c);
        } else if (n == "pressure_model") {
          Volumetric(mat, {{"pressure_model", c}}, c);
        } else {
          x_.Fail(c, "unknown parameter of the uncoupled solid mixture");
        }
      }
      if (mixture_k > 0) mat.volumetric.K = mixture_k;
    } else {
      x_.Fail(m, "material type '" + type + "' is not supported" +
                     (top ? " (supported: Mooney-Rivlin, Ogden, incomp neo-Hookean, Veronda-Westmann, "
                            "trans iso Mooney-Rivlin, neo-Hookean, isotropic elastic, uncoupled solid mixture)"
                          : " inside a mixture (supported: Mooney-Rivlin, Ogden, incomp "
                            "neo-Hookean, Veronda-Westmann, trans iso Mooney-Rivlin, fiber-exp-pow-uncoupled)"));
    }
  }

  void ParseMaterials(const XMLElement* sec) {
    for (const XMLElement* m = sec->FirstChildElement(); m; m = m->NextSiblingElement()) {
      if (std::string(m->Name()) != "material") x_.Fail(m, "unknown element in <Material>");
      FebMaterial fm;
      fm.at = m;
      fm.material.name = x_.Str(m, "name", "material" + x_.Str(m, "id", "?"));
      fm.material.density = 1.0;
      AddParts(fm, m, x_.Str(m, "type"), true);
      if (!HasCoupledParts(fm.material) && !(fm.material.volumetric.K > 0))
        x_.Fail(m, "material '" + fm.material.name + "' has no bulk modulus k > 0");
      if (fm.material.parts.empty()) x_.Fail(m, "material without an isochoric part");
      try {
        ValidateMaterial(fm.material);
      } catch (const std::exception& ex) {
        x_.Fail(m, ex.what());
      }
      const int index = static_cast<int>(mats_.size());
      mat_by_name_[fm.material.name] = index;
      if (x_.Has(m, "id")) mat_by_id_[x_.Str(m, "id")] = index;
      mats_.push_back(fm);
    }
    if (mats_.empty()) x_.Fail(sec, "no <material>");
  }

  // ---------------------------------------------------------------------- Mesh
  int NodeIndex(const XMLElement* at, long id) {
    const auto it = node_index_.find(id);
    if (it == node_index_.end()) x_.Fail(at, "node " + std::to_string(id) + " is not defined");
    return it->second;
  }

  // Ids from the element text ("1,2,3" or ranges "1:10" / "1:10:2") or from
  // children <n id=..>, <node id=..>, <e id=..>, <elem id=..>.
  std::vector<long> IdList(const XMLElement* e) {
    std::vector<long> ids;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      ids.push_back(x_.Int(c, "id"));
    for (const std::string& tok : SplitList(x_.Text(e))) {
      const size_t colon = tok.find(':');
      if (colon == std::string::npos) {
        ids.push_back(x_.ParseInt(e, "id list", tok));
        continue;
      }
      std::vector<long> r;
      size_t start = 0;
      while (true) {
        const size_t c = tok.find(':', start);
        r.push_back(x_.ParseInt(e, "id range", tok.substr(start, c - start)));
        if (c == std::string::npos) break;
        start = c + 1;
      }
      const long step = r.size() > 2 ? r[2] : 1;
      if (r.size() > 3 || step <= 0 || r[1] < r[0]) x_.Fail(e, "bad id range '" + tok + "'");
      for (long i = r[0]; i <= r[1]; i += step) ids.push_back(i);
    }
    return ids;
  }

  void ParseMesh(const XMLElement* mesh_e) {
    Mesh& mesh = p_.model.mesh;
    int element_nodes = 0;
    for (const XMLElement* s = mesh_e->FirstChildElement(); s; s = s->NextSiblingElement()) {
      const std::string n = s->Name();
      if (n == "Nodes") {
        for (const XMLElement* nd = s->FirstChildElement(); nd; nd = nd->NextSiblingElement()) {
          if (std::string(nd->Name()) != "node") x_.Fail(nd, "expected <node id=..>x,y,z</node>");
          const long id = x_.Int(nd, "id");
          const std::vector<double> v = x_.TextNumList(nd);
          if (v.size() != 3) x_.Fail(nd, "node " + std::to_string(id) + " needs 3 coordinates");
          if (!node_index_.emplace(id, mesh.NumNodes()).second)
            x_.Fail(nd, "node id " + std::to_string(id) + " defined twice");
          mesh.nodes.emplace_back(v[0], v[1], v[2]);
          p_.node_ids.push_back(id);
        }
      } else if (n == "Elements") {
        const std::string type = x_.Str(s, "type");
        int npe = 0;
        if (type == "tet4") npe = 4;
        else if (type == "tet10") npe = 10;
        else
          x_.Fail(s, "element type '" + type + "' is not supported (tet4, tet10); dropping it "
                     "would change the physics");
        if (element_nodes && element_nodes != npe)
          x_.Fail(s, "mixing tet4 and tet10 elements is not supported");
        element_nodes = npe;
        mesh.element_type = npe == 4 ? ElementType::kTet4 : ElementType::kTet10;
        const std::string part = x_.Str(s, "name", "Part" + std::to_string(mesh.region_names.size() + 1));
        const int region = static_cast<int>(mesh.region_names.size());
        mesh.region_names.push_back(part);
        part_at_.push_back(s);
        part_mat_.push_back(x_.Has(s, "mat") ? x_.Str(s, "mat") : std::string());
        for (const XMLElement* el = s->FirstChildElement(); el; el = el->NextSiblingElement()) {
          if (std::string(el->Name()) != "elem") x_.Fail(el, "expected <elem id=..>n1,n2,...</elem>");
          const long id = x_.Int(el, "id");
          if (!elem_index_.emplace(id, static_cast<int>(p_.element_ids.size())).second)
            x_.Fail(el, "element id " + std::to_string(id) + " defined twice");
          const std::vector<long> nodes = IdList(el);
          if (static_cast<int>(nodes.size()) != npe)
            x_.Fail(el, "element " + std::to_string(id) + " of type " + type + " needs " +
                            std::to_string(npe) + " nodes, has " + std::to_string(nodes.size()));
          // FEBio's tet10 order equals cosim's (VTK) order: no permutation.
          for (long nid : nodes) mesh.connectivity.push_back(NodeIndex(el, nid));
          mesh.element_region.push_back(region);
          p_.element_ids.push_back(id);
        }
      } else if (n == "NodeSet") {
        const std::string name = x_.Str(s, "name");
        std::vector<int> nodes;
        for (long id : IdList(s)) nodes.push_back(NodeIndex(s, id));
        std::sort(nodes.begin(), nodes.end());
        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
        mesh.node_sets[name] = nodes;
      } else if (n == "Surface") {
        const std::string name = x_.Str(s, "name");
        std::vector<Facet> facets;
        std::vector<int> nodes;
        for (const XMLElement* f = s->FirstChildElement(); f; f = f->NextSiblingElement()) {
          const std::string ft = f->Name();
          const int nn = ft == "tri3" ? 3 : ft == "tri6" ? 6 : 0;
          if (!nn) x_.Fail(f, "surface facet type '" + ft + "' is not supported (tri3, tri6)");
          const std::vector<long> ids = IdList(f);
          if (static_cast<int>(ids.size()) != nn) x_.Fail(f, ft + " needs " + std::to_string(nn) + " nodes");
          Facet fc;
          fc.num_nodes = nn;
          for (int k = 0; k < nn; ++k) {
            fc.nodes[k] = NodeIndex(f, ids[k]);
            nodes.push_back(fc.nodes[k]);
          }
          facets.push_back(fc);
          facet_at_[name].push_back(f);
        }
        mesh.facet_sets[name] = facets;
        std::sort(nodes.begin(), nodes.end());
        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
        if (!mesh.node_sets.count(name)) mesh.node_sets[name] = nodes;
      } else if (n == "ElementSet") {
        elem_sets_[x_.Str(s, "name")] = IdList(s);
      } else if (n == "Edge" || n == "SurfacePair" || n == "DiscreteSet") {
        Warn(s, "<" + n + "> ignored (used only by unsupported features)");
      } else {
        x_.Fail(s, "unknown element in <Mesh>");
      }
    }
    if (mesh.NumNodes() == 0 || mesh.connectivity.empty()) x_.Fail(mesh_e, "no nodes or elements");
  }

  void ParseDomains(const XMLElement* doms) {
    Mesh& mesh = p_.model.mesh;
    std::vector<int> region_mat(mesh.region_names.size(), -1);
    auto find_mat = [&](const XMLElement* at, const std::string& ref) {
      auto it = mat_by_name_.find(ref);
      if (it != mat_by_name_.end()) return it->second;
      auto jt = mat_by_id_.find(ref);
      if (jt != mat_by_id_.end()) return jt->second;
      x_.Fail(at, "material '" + ref + "' is not defined");
    };
    for (size_t r = 0; r < part_mat_.size(); ++r)
      if (!part_mat_[r].empty()) region_mat[r] = find_mat(part_at_[r], part_mat_[r]);
    if (doms) {
      for (const XMLElement* d = doms->FirstChildElement(); d; d = d->NextSiblingElement()) {
        const std::string n = d->Name();
        if (n != "SolidDomain")
          x_.Fail(d, "domain <" + n + "> is not supported (SolidDomain only)");
        const std::string name = x_.Str(d, "name");
        const int r = mesh.RegionId(name);
        if (r < 0) x_.Fail(d, "SolidDomain '" + name + "' names no <Elements> part");
        region_mat[r] = find_mat(d, x_.Str(d, "mat"));
        if (x_.Has(d, "type") || x_.Has(d, "elem_type") || d->FirstChildElement())
          Warn(d, "domain formulation settings ignored: cosim uses its mean-dilatation element (the plain "
                  "displacement element for coupled materials)");
      }
    }
    // Only the materials in use, in order.
    std::map<int, int> used;
    for (size_t r = 0; r < region_mat.size(); ++r) {
      if (region_mat[r] < 0)
        x_.Fail(part_at_[r], "part '" + mesh.region_names[r] + "' has no material (no SolidDomain)");
      if (!used.count(region_mat[r])) {
        used[region_mat[r]] = static_cast<int>(p_.model.materials.size());
        p_.model.materials.push_back(mats_[region_mat[r]].material);
      }
      p_.model.region_material.push_back(used[region_mat[r]]);
    }
    bool any_fiber = false;
    for (const FebMaterial& m : mats_) any_fiber |= m.has_fiber;
    if (any_fiber) {
      mesh.element_fiber.resize(mesh.NumElements());
      for (int e = 0; e < mesh.NumElements(); ++e)
        mesh.element_fiber[e] = mats_[region_mat[mesh.element_region[e]]].fiber;
    }
  }

  // Drops nodes no element uses (FEBio files may carry rigid-body or spare nodes).
  void Compact() {
    Mesh& mesh = p_.model.mesh;
    std::vector<int> newi(mesh.NumNodes(), -1);
    for (int n : mesh.connectivity) newi[n] = 0;
    int k = 0;
    for (int& v : newi)
      if (v == 0) v = k++;
    if (k == mesh.NumNodes()) {
      AttachFacets();
      return;
    }
    p_.warnings.push_back(x_.source() + ": " + std::to_string(mesh.NumNodes() - k) +
                          " nodes used by no element were dropped");
    std::vector<Eigen::Vector3d> nodes(k);
    std::vector<long> ids(k);
    for (int n = 0; n < mesh.NumNodes(); ++n)
      if (newi[n] >= 0) {
        nodes[newi[n]] = mesh.nodes[n];
        ids[newi[n]] = p_.node_ids[n];
      }
    for (int& n : mesh.connectivity) n = newi[n];
    for (auto& [name, set] : mesh.node_sets) {
      std::vector<int> s;
      for (int n : set)
        if (newi[n] >= 0) s.push_back(newi[n]);
      set = s;
    }
    for (auto& [name, facets] : mesh.facet_sets)
      for (Facet& f : facets)
        for (int q = 0; q < f.num_nodes; ++q) {
          if (newi[f.nodes[q]] < 0)
            x_.Fail(facet_at_[name].front(), "surface '" + name + "' uses a node of no element");
          f.nodes[q] = newi[f.nodes[q]];
        }
    node_index_.clear();
    for (int n = 0; n < k; ++n) node_index_[ids[n]] = n;
    mesh.nodes = nodes;
    p_.node_ids = ids;
    AttachFacets();
  }

  void AttachFacets() {
    Mesh& mesh = p_.model.mesh;
    FaceIndex index(mesh);
    for (auto& [name, facets] : mesh.facet_sets)
      for (size_t i = 0; i < facets.size(); ++i) {
        const bool quad = mesh.element_type == ElementType::kTet10;
        if (quad != (facets[i].num_nodes == 6))
          x_.Fail(facet_at_[name][i], std::string("surface facet has ") +
                                          std::to_string(facets[i].num_nodes) + " nodes for " +
                                          (quad ? "tet10" : "tet4") + " elements");
        if (!index.Attach(facets[i]))
          x_.Fail(facet_at_[name][i], "surface '" + name + "' facet is not a face of any element");
      }
  }

  // ------------------------------------------------------------------- Control
  void SetControl(int steps, double dt, double dtmin, double dtmax, int opt_iter) {
    StepControl& c = p_.options.step;
    c.end_time = steps * dt;
    c.dt = dt;
    c.dt_max = dtmax > 0 ? dtmax : dt;
    c.dt_min = dtmin > 0 ? std::min(dtmin, dt) : (dtmax > 0 ? dt * 1e-3 : dt);
    if (opt_iter > 0) c.easy_iterations = opt_iter;
    // FEBio writes output after every converged step; keep the same times
    // when the step does not need cutting.
  }

  // FEBio's nonlinear solver: BFGS by default, the tangent refactorised at
  // every time step, at most max_ups updates (FECore/FENewtonSolver.cpp).
  // cosim runs the same method with its own (tighter) convergence tests.
  void ParseSolver(const XMLElement* s) {
    NewtonOptions& n = p_.options.newton;
    bool tol_warned = false;
    for (const XMLElement* e = s->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string name = e->Name();
      if (name == "qn_method") {
        const std::string t = Lower(x_.Has(e, "type") ? x_.Str(e, "type") : x_.Text(e));
        if (t == "bfgs" || t == "0") n.method = NonlinearMethod::kBfgs;
        else if (t == "full newton" || t == "newton") n.method = NonlinearMethod::kNewton;
        else {
          n.method = NonlinearMethod::kBfgs;
          Warn(e, "qn_method '" + t + "' is not available: cosim uses BFGS");
        }
        for (const XMLElement* q = e->FirstChildElement(); q; q = q->NextSiblingElement()) {
          const std::string qn = q->Name();
          if (qn == "max_ups") {
            const int v = x_.TextInt(q);
            if (v < 0) x_.Fail(q, "max_ups must be >= 0");
            if (v == 0) n.method = NonlinearMethod::kNewton;  // FEBio: 0 updates = full Newton
            else n.max_updates = v;
          } else if (qn == "cmax") {
            n.max_condition = x_.TextNum(q);
          } else {
            Warn(q, "qn_method <" + qn + "> ignored");
          }
        }
      } else if (name == "max_ups") {
        const int v = x_.TextInt(e);
        if (v < 0) x_.Fail(e, "max_ups must be >= 0");
        if (v == 0) n.method = NonlinearMethod::kNewton;
        else n.max_updates = v;
      } else if (name == "reform_each_time_step") {
        n.reuse_across_steps = x_.TextInt(e) == 0;
      } else if (name == "max_refs" || name == "diverge_reform" || name == "lstol" ||
                 name == "lsmin" || name == "lsiter" || name == "min_residual" ||
                 name == "symmetric_stiffness" || name == "equation_scheme" ||
                 name == "optimize_bw" || name == "logSolve" || name == "arc_length" ||
                 name == "arc_length_scale" || name == "check_zero_diagonal" ||
                 name == "zero_diagonal_tol" || name == "force_partition" || name == "reform_augment" ||
                 name == "equation_order" || name == "linear_solver") {
        Warn(e, "solver <" + name + "> ignored");
      } else if (name == "dtol" || name == "etol" || name == "rtol") {
        if (!tol_warned)
          Warn(e, "solver <dtol>/<etol>/<rtol> replaced by cosim's tolerances (residual and "
                  "displacement 1e-8 relative; tighter than FEBio's defaults)");
        tol_warned = true;
      } else {
        Warn(e, "solver <" + name + "> ignored");
      }
    }
  }

  void ParseControl(const XMLElement* c) {
    control_seen_ = true;
    // FEBio's defaults (also without a <solver> block).
    p_.options.newton.method = NonlinearMethod::kBfgs;
    p_.options.newton.max_updates = 10;
    p_.options.newton.reuse_across_steps = false;
    int steps = 10, opt = -1;
    double dt = 0.1, dtmin = -1, dtmax = -1;
    static const std::set<std::string> ignored = {
        "title", "plot_level", "output_level", "plot_stride", "output_stride", "plot_range",
        "plot_zero_state", "adaptor_re_solve", "print_level", "integration", "max_refs",
        "max_ups", "dtol", "etol", "rtol", "lstol", "min_residual", "qnmethod", "optimize_bw",
        "pressure_stiffness", "symmetric_stiffness", "cmax", "output_file", "restart"};
    for (const XMLElement* e = c->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = e->Name();
      if (n == "analysis") {
        std::string a = Lower(x_.Has(e, "type") ? x_.Str(e, "type") : x_.Text(e));
        if (a == "static") p_.options.analysis = Analysis::kStatic;
        else if (a == "dynamic") {
          p_.options.analysis = Analysis::kDynamic;
          Warn(e, "DYNAMIC: cosim uses Newmark average acceleration (beta 0.25, gamma 0.5)");
        } else x_.Fail(e, "analysis '" + a + "' is not supported (STATIC, DYNAMIC)");
      } else if (n == "time_steps") {
        steps = x_.TextInt(e);
        if (steps < 1) x_.Fail(e, "time_steps must be >= 1");
      } else if (n == "step_size") {
        dt = x_.TextNum(e);
        if (!(dt > 0)) x_.Fail(e, "step_size must be > 0");
      } else if (n == "time_stepper") {
        for (const XMLElement* t = e->FirstChildElement(); t; t = t->NextSiblingElement()) {
          const std::string tn = t->Name();
          if (tn == "dtmin") dtmin = x_.TextNum(t);
          else if (tn == "dtmax") {
            if (t->FindAttribute("lc")) x_.Fail(t, "dtmax with a must-point curve is not supported");
            dtmax = x_.TextNum(t);
          } else if (tn == "opt_iter") opt = x_.TextInt(t);
          else if (tn == "max_retries" || tn == "aggressiveness" || tn == "cutback" || tn == "dtforce")
            Warn(t, "time_stepper <" + tn + "> ignored (cosim's cut-back: dt * 0.5 down to dtmin)");
          else x_.Fail(t, "unknown time_stepper parameter");
        }
        if (dtmax < 0) dtmax = dt;
      } else if (n == "solver") {
        ParseSolver(e);
      } else if (ignored.count(n)) {
        Warn(e, "<" + n + "> ignored");
      } else {
        x_.Fail(e, "unknown <Control> parameter");
      }
    }
    SetControl(steps, dt, dtmin, dtmax, opt);
  }

  // ----------------------------------------------------------------- Boundary
  std::string NodeSet(const XMLElement* e, const char* attr = "node_set") {
    const std::string s = x_.Str(e, attr);
    if (!p_.model.mesh.node_sets.count(s))
      x_.Fail(e, std::string("attribute '") + attr + "': node set '" + s + "' is not defined");
    return s;
  }

  void ParseBoundary(const XMLElement* b) {
    for (const XMLElement* e = b->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (std::string(e->Name()) != "bc")
        x_.Fail(e, "boundary condition <" + std::string(e->Name()) + "> is not supported");
      const std::string type = x_.Str(e, "type");
      if (type == "zero displacement" || type == "fix") {
        FixedBc f;
        f.node_set = NodeSet(e);
        f.dofs = {false, false, false};
        for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
          const std::string n = c->Name();
          if (n == "x_dof") f.dofs[0] = x_.TextInt(c) != 0;
          else if (n == "y_dof") f.dofs[1] = x_.TextInt(c) != 0;
          else if (n == "z_dof") f.dofs[2] = x_.TextInt(c) != 0;
          else if (n == "dofs") {
            for (const std::string& d : SplitList(x_.Text(c))) {
              if (d == "x") f.dofs[0] = true;
              else if (d == "y") f.dofs[1] = true;
              else if (d == "z") f.dofs[2] = true;
              else x_.Fail(c, "dof '" + d + "' is not supported (x, y, z)");
            }
          } else x_.Fail(c, "unknown parameter of a zero displacement bc");
        }
        if (f.dofs[0] || f.dofs[1] || f.dofs[2]) p_.model.fixed.push_back(f);
      } else if (type == "prescribed displacement" || type == "prescribe") {
        PrescribedBc pb;
        pb.node_set = NodeSet(e);
        bool have_dof = false, have_value = false;
        for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
          const std::string n = c->Name();
          if (n == "dof") {
            const std::string d = x_.Text(c);
            if (d == "x") pb.dof = 0;
            else if (d == "y") pb.dof = 1;
            else if (d == "z") pb.dof = 2;
            else x_.Fail(c, "dof '" + d + "' is not supported (x, y, z)");
            have_dof = true;
          } else if (n == "value" || n == "scale") {
            pb.scale = x_.TextNum(c);
            pb.curve = CurveRef(c);
            have_value = true;
          } else if (n == "relative") {
            // Relative to the state at the step start: zero for one step.
            (void)x_.TextInt(c);
          } else x_.Fail(c, "unknown parameter of a prescribed displacement");
        }
        if (!have_dof || !have_value) x_.Fail(e, "prescribed displacement needs <dof> and <value>");
        p_.model.prescribed.push_back(pb);
      } else {
        x_.Fail(e, "bc type '" + type + "' is not supported (zero displacement, prescribed "
                   "displacement)");
      }
    }
  }

  // -------------------------------------------------------------------- Loads
  void ParseLoads(const XMLElement* l) {
    Model& m = p_.model;
    for (const XMLElement* e = l->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = e->Name();
      const std::string type = x_.Str(e, "type", "");
      if (n == "nodal_load") {
        NodalLoad nl;
        nl.node_set = NodeSet(e);
        int dof = -1;
        double scale = 1;
        bool have_value = false;
        for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
          const std::string cn = c->Name();
          if (cn == "value") {
            const std::vector<double> v = x_.TextNumList(c);
            if (v.size() != 3) x_.Fail(c, "nodal force value needs 3 numbers");
            nl.force = Eigen::Vector3d(v[0], v[1], v[2]);
            nl.curve = CurveRef(c);
            have_value = true;
          } else if (cn == "dof") {
            const std::string d = x_.Text(c);
            dof = d == "x" ? 0 : d == "y" ? 1 : d == "z" ? 2 : -2;
            if (dof == -2) x_.Fail(c, "dof '" + d + "' is not supported (x, y, z)");
          } else if (cn == "scale") {
            scale = x_.TextNum(c);
            nl.curve = CurveRef(c);
            have_value = true;
          } else if (cn == "relative") {
            if (x_.TextInt(c) != 0) x_.Fail(c, "relative nodal loads are not supported");
          } else if (cn == "shell_bottom") {
            if (x_.TextInt(c) != 0) x_.Fail(c, "shells are not supported");
          } else x_.Fail(c, "unknown parameter of a nodal load");
        }
        if (dof >= 0) {
          nl.force = Eigen::Vector3d::Zero();
          nl.force(dof) = scale;
        }
        if (!have_value) x_.Fail(e, "nodal load needs <value> (or <dof> + <scale>)");
        m.nodal_loads.push_back(nl);
      } else if (n == "surface_load") {
        SurfaceLoad sl;
        sl.facet_set = x_.Str(e, "surface");
        if (!m.mesh.facet_sets.count(sl.facet_set))
          x_.Fail(e, "attribute 'surface': surface '" + sl.facet_set + "' is not defined");
        if (type == "traction") {
          // FEBio FETractionLoad: the traction times the area of the current
          // surface (linear = 0, the default; no stiffness) or of the reference
          // surface (linear = 1: a dead load, cosim's surface load).
          double scale = 1;
          bool linear = false;
          Eigen::Vector3d t = Eigen::Vector3d::Zero();
          for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
            const std::string cn = c->Name();
            if (cn == "linear") {
              linear = x_.TextInt(c) != 0;
            } else if (cn == "scale") {
              scale = x_.TextNum(c);
              sl.curve = CurveRef(c);
            } else if (cn == "traction") {
              const std::vector<double> v = x_.TextNumList(c);
              if (v.size() != 3) x_.Fail(c, "traction needs 3 numbers");
              t = Eigen::Vector3d(v[0], v[1], v[2]);
              if (c->FindAttribute("lc")) sl.curve = CurveRef(c);
            } else if (cn == "shell_bottom") {
              if (x_.TextInt(c) != 0) x_.Fail(c, "shells are not supported");
            } else x_.Fail(c, "unknown parameter of a traction load");
          }
          if (!linear)
            x_.Fail(e, "traction per current area (linear = 0, FEBio's default) is not supported; with "
                       "<linear>1</linear> the traction acts per reference area (dead load), which cosim "
                       "supports");
          sl.traction = scale * t;
        } else if (type == "pressure") {
          bool linear = false;
          for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
            const std::string cn = c->Name();
            if (cn == "pressure") {
              sl.pressure = x_.TextNum(c);
              sl.curve = CurveRef(c);
            } else if (cn == "linear") {
              linear = x_.TextInt(c) != 0;
            } else if (cn == "symmetric_stiffness") {
              // Only how FEBio symmetrises the follower pressure's stiffness; a
              // dead pressure (the only one read) has none.
              (void)x_.TextInt(c);
            } else if (cn == "shell_bottom") {
              if (x_.TextInt(c) != 0) x_.Fail(c, "shells are not supported");
            } else x_.Fail(c, "unknown parameter of a pressure load");
          }
          if (!linear)
            x_.Fail(e, "follower pressure (linear = 0, FEBio's default) is not supported; with "
                       "<linear>1</linear> the pressure acts on the reference surface (dead "
                       "load), which cosim supports");
        } else {
          x_.Fail(e, "surface load type '" + type + "' is not supported (traction, pressure)");
        }
        m.surface_loads.push_back(sl);
      } else {
        x_.Fail(e, "load <" + n + "> is not supported (nodal_load, surface_load)");
      }
    }
  }

  // ------------------------------------------------------------------- Output
  void ParseOutput(const XMLElement* o) {
    for (const XMLElement* e = o->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = e->Name();
      if (n == "plotfile") {
        Warn(e, "<plotfile> ignored: cosim writes VTU/PVD fields instead of .xplt");
        continue;
      }
      if (n != "logfile") x_.Fail(e, "unknown <Output> element");
      if (x_.Has(e, "file")) p_.logfile = x_.Str(e, "file");
      for (const XMLElement* r = e->FirstChildElement(); r; r = r->NextSiblingElement()) {
        const std::string rn = r->Name();
        LogRecord rec;
        if (rn == "node_data") rec.kind = LogRecord::Kind::kNode;
        else if (rn == "element_data") rec.kind = LogRecord::Kind::kElement;
        else x_.Fail(r, "<" + rn + "> is not supported (node_data, element_data)");
        x_.CheckAttributes(r, {"data", "name", "file", "delim", "format", "node_set", "elem_set", "item"});
        const std::string data = x_.Str(r, "data");
        for (const std::string& v : SplitList(data)) {
          if (!IsKnownLogVariable(rec.kind, v)) {
            std::string list;
            for (const std::string& k : KnownLogVariables(rec.kind)) list += (list.empty() ? "" : ", ") + k;
            x_.Fail(r, "attribute 'data': variable '" + v + "' is not supported (" + list + ")");
          }
          rec.data.push_back(v);
        }
        if (rec.data.empty()) x_.Fail(r, "attribute 'data': no variables");
        rec.name = x_.Str(r, "name", data);
        rec.file = x_.Str(r, "file", "");
        rec.delim = x_.Str(r, "delim", " ");
        if (x_.Has(r, "format")) Warn(r, "attribute 'format' ignored (default line format)");
        std::vector<long> ids = IdList(r);
        if (x_.Has(r, "node_set")) {
          if (rec.kind != LogRecord::Kind::kNode) x_.Fail(r, "node_set on element_data");
          for (int i : p_.model.mesh.node_sets.at(NodeSet(r))) rec.items.push_back(i);
        }
        if (x_.Has(r, "elem_set")) {
          if (rec.kind != LogRecord::Kind::kElement) x_.Fail(r, "elem_set on node_data");
          const auto it = elem_sets_.find(x_.Str(r, "elem_set"));
          if (it == elem_sets_.end()) x_.Fail(r, "element set '" + x_.Str(r, "elem_set") + "' is not defined");
          ids.insert(ids.end(), it->second.begin(), it->second.end());
        }
        for (long id : ids) {
          if (rec.kind == LogRecord::Kind::kNode) {
            const auto it = node_index_.find(id);
            if (it == node_index_.end()) x_.Fail(r, "node " + std::to_string(id) + " is not a mesh node");
            rec.items.push_back(it->second);
          } else {
            const auto it = elem_index_.find(id);
            if (it == elem_index_.end()) x_.Fail(r, "element " + std::to_string(id) + " is not defined");
            rec.items.push_back(it->second);
          }
        }
        p_.log_records.push_back(rec);
      }
    }
  }

  const XmlSource& x_;
  Problem p_;
  bool control_seen_ = false;
  std::map<int, int> curves_;
  std::vector<FebMaterial> mats_;
  std::map<std::string, int> mat_by_name_, mat_by_id_;
  std::map<long, int> node_index_, elem_index_;
  std::vector<const XMLElement*> part_at_;
  std::vector<std::string> part_mat_;
  std::map<std::string, std::vector<const XMLElement*>> facet_at_;
  std::map<std::string, std::vector<long>> elem_sets_;
};

}  // namespace

Problem ParseFeb(const std::string& text, const std::string& source) {
  XmlSource xml(text, source);
  return FebParser(xml).Parse();
}

Problem ReadFeb(const std::string& path) {
  XmlSource xml(path);
  return FebParser(xml).Parse();
}

}  // namespace cosim::fem::io
