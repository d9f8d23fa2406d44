#include "fem/io/problem.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "fem/io/feb_reader.h"
#include "fem/io/problem_mesh.h"
#include "fem/io/problem_xml.h"
#include "fem/io/surface_reader.h"
#include "fem/mesh_gen.h"

namespace cosim::fem::io {

using tinyxml2::XMLElement;

const std::vector<std::string>& KnownOutputFields() {
  static const std::vector<std::string> k = {"displacement", "J", "stress", "von_mises",
                                             "fiber_stretch", "fiber_stress", "fiber_stress_active",
                                             "fiber_stress_passive", "activation", "region", "fiber",
                                             "contact_pressure"};
  return k;
}

namespace {

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

template <class Map>
std::string Keys(const Map& m) {
  std::vector<std::string> k;
  for (const auto& [name, _] : m) k.push_back(name);
  return k.empty() ? "none" : Join(k);
}

bool HasFiberPart(const Material& m) {
  for (const IsochoricPart& p : m.parts)
    if (KindOf(p) != PartKind::kIsotropic) return true;
  return false;
}

class CosimParser {
 public:
  CosimParser(const XmlSource& xml, std::string base_dir)
      : x_(xml), base_dir_(std::move(base_dir)) {}

  Problem Parse() {
    const XMLElement* root = x_.Root();
    if (std::string(root->Name()) != "cosim_problem")
      x_.Fail(root, "the root element must be <cosim_problem> (this is <" +
                        std::string(root->Name()) + ">)");
    x_.CheckAttributes(root, {"version", "title"});
    const int version = x_.Int(root, "version");
    if (version != 1) x_.Fail(root, "version " + std::to_string(version) + " is not supported (1)");
    x_.CheckChildren(root, {"mesh", "generate", "element", "materials", "regions", "fibers",
                            "load_curves", "boundary", "activation", "step", "linear_solver",
                            "output", "reactions", "contact"});
    p_.source = x_.source();
    Model& m = p_.model;

    // Curves first: everything else refers to them by name.
    for (const XMLElement* lc = root->FirstChildElement("load_curves"); lc;
         lc = lc->NextSiblingElement("load_curves"))
      ParseCurves(lc);

    const XMLElement* mesh_e = root->FirstChildElement("mesh");
    const XMLElement* gen_e = root->FirstChildElement("generate");
    if (!!mesh_e == !!gen_e) x_.Fail(root, "needs exactly one of <mesh file=...> or <generate ...>");
    if (mesh_e && mesh_e->NextSiblingElement("mesh")) x_.Fail(mesh_e, "only one <mesh> allowed");
    if (mesh_e) ParseMeshFile(mesh_e);
    else ParseGenerate(gen_e);
    const XMLElement* set_parent = mesh_e ? mesh_e : gen_e;
    ParseSets(set_parent);

    const XMLElement* el = root->FirstChildElement("element");
    std::string formulation = "tet10";
    if (el) {
      x_.CheckAttributes(el, {"formulation", "inversion_check"});
      formulation = Lower(x_.Str(el, "formulation"));
      if (x_.Has(el, "inversion_check")) {
        const std::string c = Lower(x_.Str(el, "inversion_check"));
        if (c == "vertices") m.tet10_vertex_check = true;
        else if (c == "quadrature") m.tet10_vertex_check = false;
        else x_.Fail(el, "attribute 'inversion_check': '" + c + "' is not one of vertices, quadrature");
      }
    }
    if (formulation == "tet10" || formulation == "tet10_mixed") {
      if (m.mesh.element_type == ElementType::kTet4) m.mesh = UpgradeToTet10(m.mesh);
    } else if (formulation == "tet4") {
      if (m.mesh.element_type != ElementType::kTet4)
        x_.Fail(el, "formulation 'tet4' but the mesh has 10-node tetrahedra");
      p_.warnings.push_back(x_.Where(el) +
                            ": tet4 elements lock for nearly incompressible materials "
                            "(use formulation=\"tet10\")");
    } else {
      x_.Fail(el, "attribute 'formulation': '" + formulation +
                      "' is not one of tet10 (= tet10_mixed), tet4");
    }

    const XMLElement* mats = root->FirstChildElement("materials");
    if (!mats) x_.Fail(root, "needs a <materials> section");
    ParseMaterials(mats);
    ParseRegions(root->FirstChildElement("regions"), root);
    ParseFibers(root);
    if (const XMLElement* b = root->FirstChildElement("boundary")) ParseBoundary(b);
    for (const XMLElement* c = root->FirstChildElement("contact"); c;
         c = c->NextSiblingElement("contact"))
      ParseContact(c);
    for (const XMLElement* a = root->FirstChildElement("activation"); a;
         a = a->NextSiblingElement("activation"))
      ParseActivation(a);
    if (const XMLElement* s = root->FirstChildElement("step")) ParseStep(s);
    if (const XMLElement* l = root->FirstChildElement("linear_solver")) ParseLinearSolver(l);
    if (const XMLElement* o = root->FirstChildElement("output")) ParseOutput(o);
    for (const XMLElement* r = root->FirstChildElement("reactions"); r;
         r = r->NextSiblingElement("reactions"))
      ParseReaction(r);
    return std::move(p_);
  }

 private:
  std::string Resolve(const std::string& file) const {
    std::filesystem::path f(file);
    if (f.is_relative() && !base_dir_.empty()) f = std::filesystem::path(base_dir_) / f;
    return f.string();
  }

  void ParseMeshFile(const XMLElement* e) {
    x_.CheckAttributes(e, {"file"});
    const std::string path = Resolve(x_.Str(e, "file"));
    try {
      p_.model.mesh = LoadMeshFile(path);
    } catch (const std::exception& ex) {
      x_.Fail(e, std::string("attribute 'file': cannot read the mesh: ") + ex.what());
    }
  }

  void ParseGenerate(const XMLElement* e) {
    const std::string type = Lower(x_.Str(e, "type"));
    auto positive_int = [&](const char* name, int def) {
      const int v = x_.Int(e, name, def);
      if (v < 1) x_.Fail(e, std::string("attribute '") + name + "': must be >= 1 (got " +
                                std::to_string(v) + ")");
      return v;
    };
    auto positive = [&](const char* name, double def) {
      const double v = x_.Num(e, name, def);
      if (!(v > 0)) x_.Fail(e, std::string("attribute '") + name + "': must be > 0");
      return v;
    };
    if (type == "box") {
      x_.CheckAttributes(e, {"type", "nx", "ny", "nz", "lx", "ly", "lz"});
      p_.model.mesh = MakeBox(positive_int("nx", 1), positive_int("ny", 1), positive_int("nz", 1),
                              positive("lx", 1), positive("ly", 1), positive("lz", 1));
    } else if (type == "cooks_membrane" || type == "cooks") {
      x_.CheckAttributes(e, {"type", "n", "nz", "thickness"});
      p_.model.mesh = MakeCooksMembrane(positive_int("n", 8), positive_int("nz", 1),
                                        positive("thickness", 10));
    } else if (type == "cylinder") {
      x_.CheckAttributes(e, {"type", "n_cross", "n_axial", "radius", "length"});
      p_.model.mesh = MakeCylinder(positive_int("n_cross", 4), positive_int("n_axial", 8),
                                   positive("radius", 1), positive("length", 1));
    } else {
      x_.Fail(e, "attribute 'type': '" + type + "' is not one of box, cooks_membrane, cylinder");
    }
  }

  // <node_set name=".." nodes="0 1 2"/> (0-based) or box="x0 y0 z0 x1 y1 z1" [mm];
  // <facet_set name=".." box="..."/>: boundary facets with all corners in the box;
  // <facet_set name=".." nodes="..."/>: boundary facets whose 3 corners are all listed.
  void ParseSets(const XMLElement* parent) {
    Mesh& mesh = p_.model.mesh;
    x_.CheckChildren(parent, {"node_set", "facet_set"});
    auto box_of = [&](const XMLElement* e) {
      const std::vector<double> b = x_.NumList(e, "box");
      if (b.size() != 6) x_.Fail(e, "attribute 'box': needs 6 numbers x0 y0 z0 x1 y1 z1");
      return b;
    };
    auto inside = [](const std::vector<double>& b, const Eigen::Vector3d& p) {
      const double tol = 1e-9 * (1 + std::abs(b[3] - b[0]) + std::abs(b[4] - b[1]) +
                                 std::abs(b[5] - b[2]));
      for (int i = 0; i < 3; ++i)
        if (p(i) < b[i] - tol || p(i) > b[i + 3] + tol) return false;
      return true;
    };
    for (const XMLElement* e = parent->FirstChildElement("node_set"); e;
         e = e->NextSiblingElement("node_set")) {
      x_.CheckAttributes(e, {"name", "nodes", "box"});
      const std::string name = x_.Str(e, "name");
      std::vector<int> nodes;
      if (x_.Has(e, "nodes") == x_.Has(e, "box"))
        x_.Fail(e, "needs exactly one of 'nodes' (0-based indices) or 'box'");
      if (x_.Has(e, "nodes")) {
        for (const std::string& s : SplitList(x_.Str(e, "nodes"))) {
          const long n = x_.ParseInt(e, "attribute 'nodes'", s);
          if (n < 0 || n >= mesh.NumNodes())
            x_.Fail(e, "attribute 'nodes': node " + s + " is outside [0, " +
                           std::to_string(mesh.NumNodes()) + ")");
          nodes.push_back(static_cast<int>(n));
        }
      } else {
        const std::vector<double> b = box_of(e);
        for (int n = 0; n < mesh.NumNodes(); ++n)
          if (inside(b, mesh.nodes[n])) nodes.push_back(n);
      }
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      if (nodes.empty()) x_.Fail(e, "node set '" + name + "' is empty");
      mesh.node_sets[name] = nodes;
    }
    for (const XMLElement* e = parent->FirstChildElement("facet_set"); e;
         e = e->NextSiblingElement("facet_set")) {
      x_.CheckAttributes(e, {"name", "box", "nodes"});
      const std::string name = x_.Str(e, "name");
      if (x_.Has(e, "nodes") == x_.Has(e, "box"))
        x_.Fail(e, "needs exactly one of 'nodes' (0-based corner nodes) or 'box'");
      std::vector<Facet> facets;
      if (x_.Has(e, "box")) {
        const std::vector<double> b = box_of(e);
        for (const Facet& f : BoundaryFacets(mesh)) {
          bool all = true;
          for (int k = 0; k < 3; ++k) all = all && inside(b, mesh.nodes[f.nodes[k]]);
          if (all) facets.push_back(f);
        }
        if (facets.empty()) x_.Fail(e, "facet set '" + name + "': no boundary facet in the box");
      } else {
        // Boundary facets whose three corner nodes are all listed (as the model
        // builder writes its contact surfaces).
        std::vector<char> listed(mesh.NumNodes(), 0);
        for (const std::string& s : SplitList(x_.Str(e, "nodes"))) {
          const long n = x_.ParseInt(e, "attribute 'nodes'", s);
          if (n < 0 || n >= mesh.NumNodes())
            x_.Fail(e, "attribute 'nodes': node " + s + " is outside [0, " + std::to_string(mesh.NumNodes()) + ")");
          listed[n] = 1;
        }
        for (const Facet& f : BoundaryFacets(mesh))
          if (listed[f.nodes[0]] && listed[f.nodes[1]] && listed[f.nodes[2]]) facets.push_back(f);
        if (facets.empty()) x_.Fail(e, "facet set '" + name + "': no boundary facet has all its corners in 'nodes'");
      }
      mesh.facet_sets[name] = facets;
    }
  }

  void ParseCurves(const XMLElement* lc) {
    x_.CheckAttributes(lc, {});
    x_.CheckChildren(lc, {"curve"});
    for (const XMLElement* c = lc->FirstChildElement("curve"); c;
         c = c->NextSiblingElement("curve")) {
      x_.CheckAttributes(c, {"name", "interpolation"});
      LoadCurve curve;
      curve.name = x_.Str(c, "name");
      if (curve_index_.count(curve.name)) x_.Fail(c, "curve '" + curve.name + "' defined twice");
      const std::string interp = Lower(x_.Str(c, "interpolation", "linear"));
      if (interp == "linear") curve.interpolation = LoadCurve::Interpolation::kLinear;
      else if (interp == "step") curve.interpolation = LoadCurve::Interpolation::kStep;
      else if (interp == "smooth") curve.interpolation = LoadCurve::Interpolation::kSmooth;
      else x_.Fail(c, "attribute 'interpolation': '" + interp + "' is not linear, step or smooth");
      const std::vector<double> v = x_.TextNumList(c);
      if (v.size() < 2 || v.size() % 2)
        x_.Fail(c, "needs (time, value) pairs 't0,v0; t1,v1; ...' (got " +
                       std::to_string(v.size()) + " numbers)");
      for (size_t i = 0; i < v.size(); i += 2) {
        if (!curve.time.empty() && !(v[i] > curve.time.back()))
          x_.Fail(c, "times must increase (point " + std::to_string(i / 2 + 1) + ", t = " +
                         std::to_string(v[i]) + ")");
        curve.time.push_back(v[i]);
        curve.value.push_back(v[i + 1]);
      }
      curve_index_[curve.name] = static_cast<int>(p_.model.curves.size());
      p_.model.curves.push_back(curve);
    }
  }

  int CurveRef(const XMLElement* e, const char* attr = "curve") {
    if (!x_.Has(e, attr)) return -1;
    const std::string name = x_.Str(e, attr);
    const auto it = curve_index_.find(name);
    if (it == curve_index_.end())
      x_.Fail(e, std::string("attribute '") + attr + "': load curve '" + name +
                     "' is not defined (have: " + Keys(curve_index_) + ")");
    return it->second;
  }

  std::string NodeSetRef(const XMLElement* e) {
    const std::string s = x_.Str(e, "node_set");
    if (!p_.model.mesh.node_sets.count(s))
      x_.Fail(e, "attribute 'node_set': node set '" + s + "' is not in the mesh (have: " +
                     Keys(p_.model.mesh.node_sets) + ")");
    return s;
  }

  void ParseMaterials(const XMLElement* mats) {
    x_.CheckAttributes(mats, {});
    x_.CheckChildren(mats, {"material"});
    for (const XMLElement* me = mats->FirstChildElement("material"); me;
         me = me->NextSiblingElement("material")) {
      x_.CheckAttributes(me, {"name", "density", "preset", "tau_max", "ogden_convention"});
      Material mat;
      const std::string name = x_.Str(me, "name");
      if (material_index_.count(name)) x_.Fail(me, "material '" + name + "' defined twice");
      bool has_volumetric = false;
      if (x_.Has(me, "preset")) {
        const std::string preset = Lower(x_.Str(me, "preset"));
        OgdenConvention reading = OgdenConvention::kClassic;
        if (x_.Has(me, "ogden_convention")) {
          const std::string conv = Lower(x_.Str(me, "ogden_convention"));
          if (!ParseOgdenConvention(conv, &reading))
            x_.Fail(me, "attribute 'ogden_convention': '" + conv + "' is not classic, abaqus or febio");
          if (preset == "aponeurosis") x_.Fail(me, "attribute 'ogden_convention' does not apply to the Yeoh aponeurosis preset");
        }
        if (preset == "muscle") mat = MusclePreset(x_.Num(me, "tau_max", 0.3), reading);
        else if (preset == "tendon") mat = TendonPreset(reading);
        else if (preset == "aponeurosis") mat = AponeurosisPreset();
        else x_.Fail(me, "attribute 'preset': '" + preset + "' is not muscle, tendon or aponeurosis");
        has_volumetric = true;
      } else if (x_.Has(me, "tau_max")) {
        x_.Fail(me, "attribute 'tau_max' only applies to preset=\"muscle\"");
      } else if (x_.Has(me, "ogden_convention")) {
        x_.Fail(me, "attribute 'ogden_convention' only applies to preset=\"muscle\" or \"tendon\" (an <ogden> part has its own 'convention')");
      }
      mat.name = name;
      mat.density = x_.Num(me, "density", mat.density);
      if (mat.density < 0) x_.Fail(me, "attribute 'density': must be >= 0");
      x_.CheckChildren(me, {"neo_hookean", "mooney_rivlin", "yeoh", "ogden", "hgo_fiber",
                            "active_fiber", "volumetric", "force_velocity"});
      const XMLElement* fv_elem = nullptr;
      for (const XMLElement* pe = me->FirstChildElement(); pe; pe = pe->NextSiblingElement()) {
        const std::string kind = pe->Name();
        if (kind == "force_velocity") {
          if (fv_elem) x_.Fail(pe, "material '" + name + "' has two <force_velocity> elements");
          fv_elem = pe;
        } else if (kind == "volumetric") {
          x_.CheckAttributes(pe, {"K", "form"});
          mat.volumetric.K = x_.Num(pe, "K");
          if (!(mat.volumetric.K > 0)) x_.Fail(pe, "attribute 'K': bulk modulus must be > 0");
          const std::string form = Lower(x_.Str(pe, "form", "log"));
          if (form == "log" || form == "log_squared") mat.volumetric.form = Volumetric::Form::kLogSquared;
          else if (form == "quadratic") mat.volumetric.form = Volumetric::Form::kQuadratic;
          else if (form == "simo1985" || form == "simo") mat.volumetric.form = Volumetric::Form::kSimo1985;
          else x_.Fail(pe, "attribute 'form': '" + form + "' is not log, quadratic or simo1985");
          has_volumetric = true;
        } else {
          mat.parts.push_back(ParsePart(pe));
        }
      }
      if (mat.parts.empty()) x_.Fail(me, "material '" + name + "' has no isochoric part");
      if (fv_elem) ApplyForceVelocity(fv_elem, name, &mat);
      if (!has_volumetric)
        x_.Fail(me, "material '" + name + "' needs <volumetric K=\"...\"> (bulk modulus, MPa)");
      try {
        ValidateMaterial(mat);
      } catch (const std::exception& ex) {
        x_.Fail(me, ex.what());
      }
      material_index_[name] = static_cast<int>(p_.model.materials.size());
      material_line_[name] = me;
      p_.model.materials.push_back(mat);
    }
    if (p_.model.materials.empty()) x_.Fail(mats, "no <material> defined");
  }

  // <force_velocity v_max="10" curvature="0.25" eccentric_max="1.5"/>: Hill's
  // force-velocity factor on every active fibre part of the material.
  void ApplyForceVelocity(const XMLElement* pe, const std::string& name, Material* mat) {
    const HillForceVelocity fv = ReadForceVelocity(x_, pe);
    int applied = 0;
    for (IsochoricPart& part : mat->parts)
      if (auto* a = std::get_if<ActiveFiber>(&part)) a->force_velocity = fv, ++applied;
    if (applied == 0)
      x_.Fail(pe, "material '" + name + "' has no active fibre part for <force_velocity> to act on");
  }

  IsochoricPart ParsePart(const XMLElement* pe) {
    const std::string kind = pe->Name();
    auto nonneg = [&](const char* a, double def) {
      const double v = x_.Num(pe, a, def);
      if (v < 0) x_.Fail(pe, std::string("attribute '") + a + "': must be >= 0");
      return v;
    };
    if (kind == "neo_hookean") {
      x_.CheckAttributes(pe, {"mu"});
      return NeoHookean{nonneg("mu", 0.0)};
    }
    if (kind == "mooney_rivlin") {
      x_.CheckAttributes(pe, {"c1", "c2"});
      return MooneyRivlin{x_.Num(pe, "c1"), x_.Num(pe, "c2", 0.0)};
    }
    if (kind == "yeoh") {
      x_.CheckAttributes(pe, {"c10", "c20", "c30"});
      return Yeoh{x_.Num(pe, "c10"), x_.Num(pe, "c20", 0.0), x_.Num(pe, "c30", 0.0)};
    }
    if (kind == "ogden") {
      x_.CheckAttributes(pe, {"mu", "alpha", "c", "m", "convention"});
      const std::string conv = Lower(x_.Str(pe, "convention", "classic"));
      OgdenConvention c = OgdenConvention::kClassic;
      if (!ParseOgdenConvention(conv, &c)) x_.Fail(pe, "attribute 'convention': '" + conv + "' is not classic, abaqus or febio");
      const std::vector<double> coef = x_.NumList(pe, "mu");
      const std::vector<double> expo = x_.NumList(pe, "alpha");
      try {
        return FromOgdenConvention(c, coef, expo);
      } catch (const std::exception& ex) {
        x_.Fail(pe, ex.what());
      }
    }
    if (kind == "hgo_fiber") {
      x_.CheckAttributes(pe, {"k1", "k2"});
      return HgoFiber{nonneg("k1", 0.0), x_.Num(pe, "k2")};
    }
    if (kind == "active_fiber") {
      x_.CheckAttributes(pe, {"tau_max", "ca_max", "n", "b", "L", "l0", "measure"});
      ActiveFiber a;
      a.law.tau_max = x_.Num(pe, "tau_max");
      a.law.ca_max = x_.Num(pe, "ca_max", a.law.ca_max);
      a.law.n = x_.Num(pe, "n", a.law.n);
      a.law.b = x_.Num(pe, "b", a.law.b);
      a.law.L = x_.Num(pe, "L", a.law.L);
      a.law.l0 = x_.Num(pe, "l0", a.law.l0);
      const std::string meas = Lower(x_.Str(pe, "measure", "kirchhoff"));
      if (meas == "kirchhoff") a.measure = ActiveFiber::Measure::kKirchhoff;
      else if (meas == "cauchy") a.measure = ActiveFiber::Measure::kCauchy;
      else if (meas == "kirchhoff_deviatoric")
        a.measure = ActiveFiber::Measure::kKirchhoffDeviatoric;
      else
        x_.Fail(pe, "attribute 'measure': '" + meas +
                        "' is not kirchhoff, cauchy or kirchhoff_deviatoric");
      try {
        a.law.Validate();
      } catch (const std::exception& ex) {
        x_.Fail(pe, ex.what());
      }
      return a;
    }
    x_.Fail(pe, "unknown material part");
  }

  void ParseRegions(const XMLElement* regs, const XMLElement* root) {
    Model& m = p_.model;
    m.region_material.assign(m.mesh.region_names.size(), -1);
    if (!regs) {
      if (m.materials.size() != 1)
        x_.Fail(root, "several materials: a <regions> section must assign them to the mesh "
                      "regions (" + Join(m.mesh.region_names) + ")");
      std::fill(m.region_material.begin(), m.region_material.end(), 0);
      return;
    }
    x_.CheckAttributes(regs, {});
    x_.CheckChildren(regs, {"region"});
    for (const XMLElement* r = regs->FirstChildElement("region"); r;
         r = r->NextSiblingElement("region")) {
      x_.CheckAttributes(r, {"name", "material"});
      const std::string name = x_.Str(r, "name");
      const int id = m.mesh.RegionId(name);
      if (id < 0)
        x_.Fail(r, "attribute 'name': region '" + name + "' is not in the mesh (have: " +
                       Join(m.mesh.region_names) + ")");
      const std::string mat = x_.Str(r, "material");
      const auto it = material_index_.find(mat);
      if (it == material_index_.end())
        x_.Fail(r, "attribute 'material': material '" + mat + "' is not defined (have: " +
                       Keys(material_index_) + ")");
      m.region_material[id] = it->second;
    }
    for (size_t r = 0; r < m.region_material.size(); ++r)
      if (m.region_material[r] < 0)
        x_.Fail(regs, "mesh region '" + m.mesh.region_names[r] + "' has no material");
  }

  void ParseFibers(const XMLElement* root) {
    Mesh& mesh = p_.model.mesh;
    const int ne = mesh.NumElements();
    std::vector<Eigen::Vector3d> fib(ne, Eigen::Vector3d::Zero());
    bool any = false, from_mesh = false;
    for (const XMLElement* f = root->FirstChildElement("fibers"); f;
         f = f->NextSiblingElement("fibers")) {
      x_.CheckAttributes(f, {"uniform", "region", "source"});
      if (x_.Has(f, "source")) {
        if (Lower(x_.Str(f, "source")) != "mesh") x_.Fail(f, "attribute 'source': only 'mesh'");
        if (mesh.element_fiber.empty() && mesh.point_fiber.empty())
          x_.Fail(f, "source=\"mesh\" but the mesh has no fiber field");
        from_mesh = true;
        continue;
      }
      Eigen::Vector3d d = x_.Vec3(f, "uniform");
      if (!(d.norm() > 0)) x_.Fail(f, "attribute 'uniform': zero fiber direction");
      d.normalize();
      int region = -1;
      if (x_.Has(f, "region")) {
        region = mesh.RegionId(x_.Str(f, "region"));
        if (region < 0)
          x_.Fail(f, "attribute 'region': region '" + x_.Str(f, "region") +
                         "' is not in the mesh (have: " + Join(mesh.region_names) + ")");
      }
      for (int e = 0; e < ne; ++e)
        if (region < 0 || mesh.element_region[e] == region) fib[e] = d;
      any = true;
    }
    if (from_mesh && any) x_.Fail(root, "<fibers source=\"mesh\"> cannot be mixed with uniform fibers");
    if (from_mesh) return;
    if (!any) {
      // The mesh file may carry fibers; otherwise fiber materials need them.
      if (!mesh.element_fiber.empty() || !mesh.point_fiber.empty()) return;
      for (int e = 0; e < ne; ++e) {
        const Material& mat = p_.model.materials[p_.model.region_material[mesh.element_region[e]]];
        if (HasFiberPart(mat))
          x_.Fail(material_line_.at(mat.name),
                  "material '" + mat.name + "' has fiber parts but no <fibers> are given");
      }
      return;
    }
    for (int e = 0; e < ne; ++e) {
      if (fib[e].norm() > 0) continue;
      const Material& mat = p_.model.materials[p_.model.region_material[mesh.element_region[e]]];
      if (HasFiberPart(mat))
        x_.Fail(material_line_.at(mat.name), "material '" + mat.name + "' (region '" +
                                                 mesh.region_names[mesh.element_region[e]] +
                                                 "') has fiber parts but no fibers are given");
      fib[e] = Eigen::Vector3d::UnitX();  // unused by isotropic materials
    }
    mesh.element_fiber = fib;
    mesh.point_fiber.clear();
  }

  std::array<bool, 3> Dofs(const XMLElement* e, const char* attr) {
    const std::string s = Lower(x_.Str(e, attr, "xyz"));
    std::array<bool, 3> d{false, false, false};
    if (s == "all") return {true, true, true};
    for (char c : s) {
      if (c == 'x') d[0] = true;
      else if (c == 'y') d[1] = true;
      else if (c == 'z') d[2] = true;
      else if (c == ' ' || c == ',') continue;
      else x_.Fail(e, std::string("attribute '") + attr + "': '" + s +
                          "' is not a combination of x, y, z (or 'all')");
    }
    if (!d[0] && !d[1] && !d[2]) x_.Fail(e, std::string("attribute '") + attr + "': no dof given");
    return d;
  }

  void ParseBoundary(const XMLElement* b) {
    Model& m = p_.model;
    x_.CheckAttributes(b, {});
    x_.CheckChildren(b, {"fixed", "prescribed", "nodal_load", "surface_load", "rigid"});
    for (const XMLElement* e = b->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string kind = e->Name();
      if (kind == "fixed") {
        x_.CheckAttributes(e, {"node_set", "dofs"});
        m.fixed.push_back({NodeSetRef(e), Dofs(e, "dofs")});
      } else if (kind == "prescribed") {
        x_.CheckAttributes(e, {"node_set", "dof", "scale", "curve"});
        PrescribedBc p;
        p.node_set = NodeSetRef(e);
        const std::array<bool, 3> d = Dofs(e, "dof");
        if (d[0] + d[1] + d[2] != 1) x_.Fail(e, "attribute 'dof': exactly one of x, y, z");
        p.dof = d[0] ? 0 : d[1] ? 1 : 2;
        p.scale = x_.Num(e, "scale");
        p.curve = CurveRef(e);
        m.prescribed.push_back(p);
      } else if (kind == "nodal_load") {
        x_.CheckAttributes(e, {"node_set", "force", "curve"});
        m.nodal_loads.push_back({NodeSetRef(e), x_.Vec3(e, "force"), CurveRef(e)});
      } else if (kind == "surface_load") {
        x_.CheckAttributes(e, {"facet_set", "traction", "pressure", "curve"});
        SurfaceLoad l;
        l.facet_set = x_.Str(e, "facet_set");
        if (!m.mesh.facet_sets.count(l.facet_set))
          x_.Fail(e, "attribute 'facet_set': facet set '" + l.facet_set +
                         "' is not in the mesh (have: " + Keys(m.mesh.facet_sets) + ")");
        l.traction = x_.Vec3(e, "traction", Eigen::Vector3d::Zero());
        l.pressure = x_.Num(e, "pressure", 0.0);
        l.curve = CurveRef(e);
        m.surface_loads.push_back(l);
      } else if (kind == "rigid") {
        ParseRigid(e);
      }
    }
  }

  void ParseRigid(const XMLElement* e) {
    x_.CheckAttributes(e, {"name", "node_set"});
    x_.CheckChildren(e, {"rotation", "translation"});
    RigidAttachment r;
    r.name = x_.Str(e, "name");
    r.node_set = NodeSetRef(e);
    r.motion = ParseMotion(e);
    p_.model.rigid.push_back(r);
  }

  // <rotation axis center angle_deg|angle_rad curve/> and
  // <translation value curve/> children of a rigid body.
  RigidMotion ParseMotion(const XMLElement* e) {
    RigidMotion motion;
    if (const XMLElement* rot = e->FirstChildElement("rotation")) {
      x_.CheckAttributes(rot, {"axis", "center", "angle_deg", "angle_rad", "curve"});
      motion.axis = x_.Vec3(rot, "axis");
      if (!(motion.axis.norm() > 0)) x_.Fail(rot, "attribute 'axis': zero rotation axis");
      motion.axis.normalize();
      motion.center = x_.Vec3(rot, "center", Eigen::Vector3d::Zero());
      if (x_.Has(rot, "angle_deg") == x_.Has(rot, "angle_rad"))
        x_.Fail(rot, "needs exactly one of angle_deg or angle_rad");
      motion.angle_scale = x_.Has(rot, "angle_deg")
                               ? x_.Num(rot, "angle_deg") * std::numbers::pi / 180.0
                               : x_.Num(rot, "angle_rad");
      motion.angle_curve = CurveRef(rot);
    }
    if (const XMLElement* tr = e->FirstChildElement("translation")) {
      x_.CheckAttributes(tr, {"value", "curve"});
      motion.translation = x_.Vec3(tr, "value");
      const int c = CurveRef(tr);
      motion.translation_curve = {c, c, c};
    }
    return motion;
  }

  std::string FacetSetRef(const XMLElement* e, const char* attr) {
    const std::string name = x_.Str(e, attr);
    if (!p_.model.mesh.facet_sets.count(name))
      x_.Fail(e, std::string("attribute '") + attr + "': facet set '" + name +
                     "' is not in the mesh (have: " + Keys(p_.model.mesh.facet_sets) + ")");
    return name;
  }

  // <contact>
  //   <rigid_surface name file=".stl|.obj|.vtp" | shape="plane|sphere|cylinder" ...>
  //     <rotation/> <translation/>
  //   </rigid_surface>
  //   <pair name slave master_surface|master penalty_factor modulus search_radius
  //         quadrature_level augmented tolerance two_pass/>
  // </contact>
  void ParseContact(const XMLElement* c) {
    x_.CheckAttributes(c, {});
    x_.CheckChildren(c, {"rigid_surface", "pair"});
    for (const XMLElement* e = c->FirstChildElement("rigid_surface"); e;
         e = e->NextSiblingElement("rigid_surface")) {
      x_.CheckAttributes(e, {"name", "file", "shape", "center", "normal", "half_size", "cells",
                             "radius", "levels", "axis", "length", "n_around", "n_along"});
      x_.CheckChildren(e, {"rotation", "translation"});
      RigidSurface surf;
      const std::string name = x_.Str(e, "name");
      for (const RigidSurface& other : p_.rigid_surfaces)
        if (other.name == name) x_.Fail(e, "attribute 'name': rigid surface '" + name + "' defined twice");
      if (x_.Has(e, "file") == x_.Has(e, "shape"))
        x_.Fail(e, "needs exactly one of file=... or shape=plane|sphere|cylinder");
      try {
        if (x_.Has(e, "file")) {
          surf = RigidSurface(ReadSurface(Resolve(x_.Str(e, "file"))));
        } else {
          const std::string shape = Lower(x_.Str(e, "shape"));
          const Eigen::Vector3d center = x_.Vec3(e, "center", Eigen::Vector3d::Zero());
          if (shape == "plane") {
            surf = MakePlaneSurface(center, x_.Vec3(e, "normal"), x_.Num(e, "half_size"),
                                    x_.Int(e, "cells", 4));
          } else if (shape == "sphere") {
            surf = MakeSphereSurface(center, x_.Num(e, "radius"), x_.Int(e, "levels", 3));
          } else if (shape == "cylinder") {
            surf = MakeCylinderSurface(center, x_.Vec3(e, "axis"), x_.Num(e, "radius"),
                                       x_.Num(e, "length"), x_.Int(e, "n_around", 32),
                                       x_.Int(e, "n_along", 4));
          } else {
            x_.Fail(e, "attribute 'shape': '" + shape + "' is not plane, sphere or cylinder");
          }
        }
      } catch (const ProblemError&) {
        throw;
      } catch (const std::exception& ex) {
        x_.Fail(e, std::string("rigid surface '") + name + "': " + ex.what());
      }
      surf.name = name;
      surf.motion = ParseMotion(e);
      p_.rigid_surfaces.push_back(std::move(surf));
    }
    for (const XMLElement* e = c->FirstChildElement("pair"); e; e = e->NextSiblingElement("pair")) {
      x_.CheckAttributes(e, {"name", "slave", "master", "master_surface", "penalty_factor",
                             "modulus", "search_radius", "quadrature_level", "augmented",
                             "tolerance", "two_pass"});
      ContactPairParams cp;
      cp.name = x_.Str(e, "name");
      cp.slave_facet_set = FacetSetRef(e, "slave");
      if (x_.Has(e, "master") == x_.Has(e, "master_surface"))
        x_.Fail(e, "needs exactly one of master=FACET_SET or master_surface=RIGID_SURFACE");
      if (x_.Has(e, "master")) {
        cp.master_facet_set = FacetSetRef(e, "master");
      } else {
        const std::string ms = x_.Str(e, "master_surface");
        for (size_t i = 0; i < p_.rigid_surfaces.size(); ++i)
          if (p_.rigid_surfaces[i].name == ms) cp.master_rigid = static_cast<int>(i);
        if (cp.master_rigid < 0) {
          std::vector<std::string> names;
          for (const RigidSurface& r : p_.rigid_surfaces) names.push_back(r.name);
          x_.Fail(e, "attribute 'master_surface': rigid surface '" + ms +
                         "' is not defined before this pair (have: " + Join(names) + ")");
        }
      }
      cp.penalty_factor = x_.Num(e, "penalty_factor", cp.penalty_factor);
      if (!(cp.penalty_factor > 0)) x_.Fail(e, "attribute 'penalty_factor': must be > 0");
      cp.modulus = x_.Num(e, "modulus", cp.modulus);
      cp.search_radius = x_.Num(e, "search_radius", cp.search_radius);
      cp.quadrature_level = x_.Int(e, "quadrature_level", cp.quadrature_level);
      if (cp.quadrature_level < 0 || cp.quadrature_level > 4)
        x_.Fail(e, "attribute 'quadrature_level': must be 0..4");
      cp.augmented = x_.Bool(e, "augmented", cp.augmented);
      cp.tolerance = x_.Num(e, "tolerance", cp.tolerance);
      cp.two_pass = x_.Bool(e, "two_pass", cp.two_pass);
      p_.contact_pairs.push_back(cp);
    }
  }

  void ParseActivation(const XMLElement* a) {
    x_.CheckAttributes(a, {"region", "curve", "scale"});
    RegionActivation ra;
    ra.region = x_.Str(a, "region");
    if (p_.model.mesh.RegionId(ra.region) < 0)
      x_.Fail(a, "attribute 'region': region '" + ra.region + "' is not in the mesh (have: " +
                     Join(p_.model.mesh.region_names) + ")");
    ra.scale = x_.Num(a, "scale", 1.0);
    ra.curve = CurveRef(a);
    p_.model.activations.push_back(ra);
  }

  void ParseStep(const XMLElement* s) {
    x_.CheckAttributes(s, {"analysis", "end_time", "dt", "dt_min", "dt_max", "max_iterations",
                           "easy_iterations", "growth", "cutback", "residual_tol",
                           "energy_tol", "displacement_tol", "line_search", "newmark_beta",
                           "newmark_gamma", "method", "predictor", "max_updates",
                           "max_condition", "reuse_factorization", "max_augmentations",
                           "stabilization"});
    SolverOptions& o = p_.options;
    StepControl& c = o.step;
    NewtonOptions& n = o.newton;
    const std::string an = Lower(x_.Str(s, "analysis", "static"));
    if (an == "static") o.analysis = Analysis::kStatic;
    else if (an == "dynamic") o.analysis = Analysis::kDynamic;
    else x_.Fail(s, "attribute 'analysis': '" + an + "' is not static or dynamic");
    c.end_time = x_.Num(s, "end_time", c.end_time);
    c.dt = x_.Num(s, "dt", c.dt);
    c.dt_max = x_.Num(s, "dt_max", std::max(c.dt, c.dt_max));
    c.dt_min = x_.Num(s, "dt_min", std::min(c.dt_min, c.dt));
    n.max_iterations = x_.Int(s, "max_iterations", n.max_iterations);
    c.easy_iterations = x_.Int(s, "easy_iterations", c.easy_iterations);
    c.growth = x_.Num(s, "growth", c.growth);
    c.cutback = x_.Num(s, "cutback", c.cutback);
    n.tol.residual_tol = x_.Num(s, "residual_tol", n.tol.residual_tol);
    n.tol.energy_tol = x_.Num(s, "energy_tol", n.tol.energy_tol);
    n.tol.displacement_tol = x_.Num(s, "displacement_tol", n.tol.displacement_tol);
    n.line_search = x_.Bool(s, "line_search", n.line_search);
    n.max_augmentations = x_.Int(s, "max_augmentations", n.max_augmentations);
    n.stabilization_time = x_.Num(s, "stabilization", n.stabilization_time);
    o.newmark.beta = x_.Num(s, "newmark_beta", o.newmark.beta);
    o.newmark.gamma = x_.Num(s, "newmark_gamma", o.newmark.gamma);
    try {
      if (x_.Has(s, "method")) n.method = ParseNonlinearMethod(Lower(x_.Str(s, "method")));
      if (x_.Has(s, "predictor")) n.predictor = ParsePredictor(Lower(x_.Str(s, "predictor")));
    } catch (const std::invalid_argument& e) {
      x_.Fail(s, e.what());
    }
    n.max_updates = x_.Int(s, "max_updates", n.max_updates);
    n.max_condition = x_.Num(s, "max_condition", n.max_condition);
    n.reuse_across_steps = x_.Bool(s, "reuse_factorization", n.reuse_across_steps);
    if (!(c.end_time > 0)) x_.Fail(s, "attribute 'end_time': must be > 0");
    if (!(c.dt > 0)) x_.Fail(s, "attribute 'dt': must be > 0");
    if (!(c.dt_min > 0) || c.dt_min > c.dt_max)
      x_.Fail(s, "need 0 < dt_min <= dt_max (dt_min = " + std::to_string(c.dt_min) +
                     ", dt_max = " + std::to_string(c.dt_max) + ")");
    if (n.max_iterations < 1) x_.Fail(s, "attribute 'max_iterations': must be >= 1");
    if (!(c.cutback > 0 && c.cutback < 1)) x_.Fail(s, "attribute 'cutback': must be in (0, 1)");
    if (!(c.growth >= 1)) x_.Fail(s, "attribute 'growth': must be >= 1");
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      x_.Fail(s, e.what());
    }
  }

  void ParseLinearSolver(const XMLElement* l) {
    x_.CheckAttributes(l, {"backend", "ordering", "krylov", "preconditioner", "rtol",
                           "max_iterations", "inexact_newton", "reuse_preconditioner"});
    LinearSolverOptions& o = p_.options.linear;
    o.backend = Lower(x_.Str(l, "backend", o.backend));
    o.ordering = Lower(x_.Str(l, "ordering", o.ordering));
    o.krylov = Lower(x_.Str(l, "krylov", o.krylov));
    o.preconditioner = Lower(x_.Str(l, "preconditioner", o.preconditioner));
    o.rtol = x_.Num(l, "rtol", o.rtol);
    o.max_iterations = x_.Int(l, "max_iterations", o.max_iterations);
    o.inexact_newton = x_.Bool(l, "inexact_newton", o.inexact_newton);
    o.reuse_preconditioner = x_.Bool(l, "reuse_preconditioner", o.reuse_preconditioner);
    try {
      p_.options.Validate();
    } catch (const std::invalid_argument& e) {
      x_.Fail(l, e.what());
    }
  }

  void ParseOutput(const XMLElement* o) {
    x_.CheckAttributes(o, {"every", "fields", "times", "vtu"});
    p_.output.every = x_.Int(o, "every", 1);
    if (p_.output.every < 1) x_.Fail(o, "attribute 'every': must be >= 1");
    p_.output.vtu = x_.Bool(o, "vtu", true);
    if (x_.Has(o, "fields")) {
      p_.output.fields.clear();
      for (const std::string& f : SplitList(x_.Str(o, "fields"))) {
        const auto& k = KnownOutputFields();
        if (std::find(k.begin(), k.end(), f) == k.end())
          x_.Fail(o, "attribute 'fields': unknown field '" + f + "' (known: " + Join(k) + ")");
        p_.output.fields.push_back(f);
      }
    }
    if (x_.Has(o, "times")) {
      for (double t : x_.NumList(o, "times")) {
        if (!(t > 0)) x_.Fail(o, "attribute 'times': output times must be > 0");
        p_.options.step.must_points.push_back(t);
      }
    }
  }

  void ParseReaction(const XMLElement* r) {
    x_.CheckAttributes(r, {"node_set", "point", "file"});
    ReactionSpec s;
    s.node_set = NodeSetRef(r);
    s.point = x_.Vec3(r, "point", Eigen::Vector3d::Zero());
    s.file = x_.Str(r, "file", "reactions_" + s.node_set + ".csv");
    for (const ReactionSpec& o : p_.reactions)
      if (o.file == s.file) x_.Fail(r, "attribute 'file': '" + s.file + "' is used twice");
    p_.reactions.push_back(s);
  }

  const XmlSource& x_;
  std::string base_dir_;
  Problem p_;
  std::map<std::string, int> curve_index_;
  std::map<std::string, int> material_index_;
  std::map<std::string, const XMLElement*> material_line_;
};

std::string Dir(const std::string& path) {
  return std::filesystem::path(path).parent_path().string();
}

void FinalValidate(Problem& p) {
  try {
    ValidateMesh(p.model.mesh, p.source);
    p.model.Validate();
    const auto& f = p.output.fields;
    if (p.contact_pairs.empty() && std::find(f.begin(), f.end(), "contact_pressure") != f.end())
      throw ProblemError(p.source + ": output field 'contact_pressure' needs a <contact> section");
    // Builds the contact once so that bad surfaces / pairs fail at read time.
    if (!p.contact_pairs.empty()) {
      Contact c(p.model);
      for (const RigidSurface& r : p.rigid_surfaces) c.AddRigidSurface(r);
      for (const ContactPairParams& cp : p.contact_pairs) c.AddPair(cp);
    }
  } catch (const ProblemError&) {
    throw;
  } catch (const std::exception& e) {
    throw ProblemError(p.source + ": " + e.what());
  }
}

}  // namespace

Problem ParseCosimProblem(const std::string& text, const std::string& source,
                          const std::string& base_dir) {
  XmlSource xml(text, source);
  CosimParser parser(xml, base_dir);
  Problem p = parser.Parse();
  FinalValidate(p);
  return p;
}

Problem ReadCosimProblem(const std::string& path) {
  XmlSource xml(path);
  CosimParser parser(xml, Dir(path));
  Problem p = parser.Parse();
  FinalValidate(p);
  return p;
}

Problem ReadProblem(const std::string& path) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  Problem p;
  if (ext == ".xml") return ReadCosimProblem(path);
  if (ext == ".feb") {
    p = ReadFeb(path);
    FinalValidate(p);
    return p;
  }
  throw ProblemError(path + ": unknown problem file type '" + ext +
                     "' (expected .xml cosim problem or .feb FEBio input)");
}

}  // namespace cosim::fem::io
