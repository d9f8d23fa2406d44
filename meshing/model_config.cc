#include "meshing/model_config.h"

#include <filesystem>
#include <stdexcept>

#include <Eigen/LU>

#include "fem/io/problem_xml.h"

namespace cosim::meshing {

using fem::io::XmlSource;
using tinyxml2::XMLElement;

const ResolutionConfig& ModelConfig::Resolution(const std::string& n) const {
  std::string have;
  for (const auto& r : resolutions) {
    if (r.name == n) return r;
    have += (have.empty() ? "" : ", ") + r.name;
  }
  throw std::invalid_argument(source + ": no resolution '" + n + "' (have: " + have + ")");
}

const BoneConfig* ModelConfig::Bone(const std::string& n) const {
  for (const auto& b : bones)
    if (b.name == n) return &b;
  return nullptr;
}

int ModelConfig::MuscleIndex(const std::string& n) const {
  for (size_t i = 0; i < muscles.size(); ++i)
    if (muscles[i].name == n) return static_cast<int>(i);
  return -1;
}

namespace {

std::vector<std::string> Names(const XmlSource& x, const XMLElement* e, const char* attr) {
  return x.Has(e, attr) ? fem::io::SplitList(x.Str(e, attr)) : std::vector<std::string>{};
}

// True if `p` names a regular file. Never throws: a path the system cannot even look up
// (a name longer than NAME_MAX, a component that is a file) is reported as missing.
bool IsFile(const std::string& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

SurfaceFile Surface(const XmlSource& x, const XMLElement* e, const std::filesystem::path& dir) {
  SurfaceFile s;
  s.path = (dir / x.Str(e, "file")).lexically_normal().string();
  const std::string u = fem::io::Lower(x.Str(e, "units", "mm"));
  if (u == "mm") s.to_mm = 1.0;
  else if (u == "cm") s.to_mm = 10.0;
  else if (u == "m") s.to_mm = 1000.0;
  else x.Fail(e, "attribute 'units': '" + u + "' is not mm, cm or m");
  if (!IsFile(s.path)) x.Fail(e, "attribute 'file': '" + s.path + "' is not an existing file");
  return s;
}

}  // namespace

ModelConfig ReadModelConfig(const std::string& path) {
  if (!IsFile(path)) throw std::invalid_argument(path + ": model file does not exist (or is not a file)");
  XmlSource x(path);
  const XMLElement* root = x.Root();
  if (!root || std::string(root->Name()) != "cosim_model")
    x.Fail(root, "the root element must be <cosim_model>");
  x.CheckAttributes(root, {"version", "name"});
  if (x.Int(root, "version") != 1) x.Fail(root, "attribute 'version': only version 1");
  x.CheckChildren(root, {"frame", "skeleton", "das3", "gaps", "materials", "bone", "muscle", "fusion", "resolution", "notice"});
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  ModelConfig c;
  c.source = path;
  c.name = x.Str(root, "name", "model");
  if (const XMLElement* f = root->FirstChildElement("frame")) {
    x.CheckAttributes(f, {"to_ground", "superior", "posterior", "lateral"});
    if (x.Has(f, "to_ground")) {
      const std::vector<double> r = x.NumList(f, "to_ground");
      if (r.size() != 9) x.Fail(f, "attribute 'to_ground': needs 9 numbers (rotation matrix rows)");
      for (int i = 0; i < 9; ++i) c.R_GF(i / 3, i % 3) = r[i];
      if ((c.R_GF * c.R_GF.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-9 || c.R_GF.determinant() < 0)
        x.Fail(f, "attribute 'to_ground': not a proper rotation");
    }
    c.superior = x.Vec3(f, "superior", c.superior).normalized();
    c.posterior = x.Vec3(f, "posterior", c.posterior).normalized();
    c.lateral = x.Vec3(f, "lateral", c.lateral).normalized();
  }
  const XMLElement* sk = root->FirstChildElement("skeleton");
  if (!sk) x.Fail(root, "needs a <skeleton file=\"...osim\"/>");
  x.CheckAttributes(sk, {"file", "free"});
  c.skeleton = (dir / x.Str(sk, "file")).lexically_normal().string();
  if (!IsFile(c.skeleton)) x.Fail(sk, "attribute 'file': '" + c.skeleton + "' is not an existing file");
  c.ik_free = Names(x, sk, "free");
  if (const XMLElement* d = root->FirstChildElement("das3")) {
    x.CheckAttributes(d, {"file", "superior", "posterior", "lateral"});
    x.CheckChildren(d, {"bone"});
    c.das3 = (dir / x.Str(d, "file")).lexically_normal().string();
    if (!IsFile(c.das3)) x.Fail(d, "attribute 'file': '" + c.das3 + "' is not an existing file");
    c.das3_superior = x.Vec3(d, "superior", c.das3_superior).normalized();
    c.das3_posterior = x.Vec3(d, "posterior", c.das3_posterior).normalized();
    c.das3_lateral = x.Vec3(d, "lateral", c.das3_lateral).normalized();
    for (const XMLElement* b = d->FirstChildElement("bone"); b; b = b->NextSiblingElement("bone")) {
      x.CheckAttributes(b, {"name", "body", "file", "units", "scale"});
      BoneConfig bc;
      bc.name = x.Str(b, "name");
      bc.body = x.Str(b, "body");
      bc.surface = Surface(x, b, dir);
      const std::string sc = fem::io::Lower(x.Str(b, "scale", "fit"));
      if (sc != "fit" && sc != "rigid") x.Fail(b, "attribute 'scale': '" + sc + "' is not fit or rigid");
      bc.fit_scale = sc == "fit";
      c.das3_bones.push_back(bc);
    }
  }
  if (const XMLElement* m = root->FirstChildElement("materials")) {
    x.CheckAttributes(m, {"ogden_convention"});
    c.ogden_convention = x.Str(m, "ogden_convention", c.ogden_convention);
    if (c.ogden_convention != "classic" && c.ogden_convention != "febio" && c.ogden_convention != "abaqus")
      x.Fail(m, "attribute 'ogden_convention' must be classic, febio or abaqus, got '" + c.ogden_convention + "'");
  }
  if (const XMLElement* g = root->FirstChildElement("gaps")) {
    x.CheckAttributes(g, {"gap", "contact_distance"});
    c.gap = x.Num(g, "gap", c.gap);
    c.contact_distance = x.Num(g, "contact_distance", c.contact_distance);
    if (!(c.gap >= 0) || !(c.contact_distance > c.gap)) x.Fail(g, "needs 0 <= gap < contact_distance [mm]");
  }
  for (const XMLElement* b = root->FirstChildElement("bone"); b; b = b->NextSiblingElement("bone")) {
    x.CheckAttributes(b, {"name", "body", "file", "units", "scale"});
    BoneConfig bc;
    bc.name = x.Str(b, "name");
    bc.body = x.Str(b, "body");
    bc.surface = Surface(x, b, dir);
    const std::string s = fem::io::Lower(x.Str(b, "scale", "fit"));
    if (s != "fit" && s != "rigid") x.Fail(b, "attribute 'scale': '" + s + "' is not fit or rigid");
    bc.fit_scale = s == "fit";
    if (c.Bone(bc.name)) x.Fail(b, "bone '" + bc.name + "' defined twice");
    c.bones.push_back(bc);
  }
  for (const XMLElement* m = root->FirstChildElement("muscle"); m; m = m->NextSiblingElement("muscle")) {
    x.CheckAttributes(m, {"name", "origin", "insertion", "paths", "das3_paths", "tendon_length", "tendon_source",
                          "attachment_radius", "insertion_radius", "published_volume", "published_source", "optional",
                          "origin_tissue"});
    x.CheckChildren(m, {"part"});
    MuscleConfig mc;
    mc.name = x.Str(m, "name");
    mc.origin_bones = Names(x, m, "origin");
    mc.insertion_bone = x.Str(m, "insertion");
    for (const auto& b : mc.origin_bones)
      if (!c.Bone(b)) x.Fail(m, "attribute 'origin': bone '" + b + "' is not defined above");
    if (!c.Bone(mc.insertion_bone)) x.Fail(m, "attribute 'insertion': bone '" + mc.insertion_bone + "' is not defined above");
    if (mc.origin_bones.empty()) x.Fail(m, "attribute 'origin': no bone");
    mc.wu_paths = Names(x, m, "paths");
    mc.das3_paths = Names(x, m, "das3_paths");
    if (!mc.das3_paths.empty() && c.das3.empty()) x.Fail(m, "attribute 'das3_paths': no <das3 file=.../> above");
    mc.tendon_length = x.Num(m, "tendon_length", 0.0);
    mc.tendon_source = x.Str(m, "tendon_source", "");
    mc.attachment_radius = x.Num(m, "attachment_radius", mc.attachment_radius);
    mc.insertion_radius = x.Num(m, "insertion_radius", mc.insertion_radius);
    mc.published_volume = x.Num(m, "published_volume", 0.0) * 1000.0;  // cm^3 -> mm^3
    mc.published_source = x.Str(m, "published_source", "");
    mc.optional = x.Bool(m, "optional", false);
    const std::string tissue = x.Str(m, "origin_tissue", "fleshy");
    if (tissue == "aponeurosis") mc.origin_aponeurosis = true;
    else if (tissue != "fleshy") x.Fail(m, "attribute 'origin_tissue': '" + tissue + "' is not fleshy or aponeurosis");
    if (mc.tendon_length < 0) x.Fail(m, "attribute 'tendon_length': negative");
    for (const XMLElement* p = m->FirstChildElement("part"); p; p = p->NextSiblingElement("part")) {
      x.CheckAttributes(p, {"file", "units"});
      mc.parts.push_back(Surface(x, p, dir));
    }
    if (mc.parts.empty()) x.Fail(m, "muscle '" + mc.name + "' has no <part file=.../>");
    if (c.MuscleIndex(mc.name) >= 0) x.Fail(m, "muscle '" + mc.name + "' defined twice");
    c.muscles.push_back(mc);
  }
  for (const XMLElement* f = root->FirstChildElement("fusion"); f; f = f->NextSiblingElement("fusion")) {
    x.CheckAttributes(f, {"name", "muscles", "distance"});
    FusionConfig fc;
    fc.name = x.Str(f, "name");
    fc.muscles = Names(x, f, "muscles");
    fc.distance = x.Num(f, "distance", fc.distance);
    if (fc.muscles.size() != 2) x.Fail(f, "attribute 'muscles': needs exactly two muscles");
    for (const auto& n : fc.muscles)
      if (c.MuscleIndex(n) < 0) x.Fail(f, "attribute 'muscles': '" + n + "' is not a muscle above");
    c.fusions.push_back(fc);
  }
  for (const XMLElement* r = root->FirstChildElement("resolution"); r; r = r->NextSiblingElement("resolution")) {
    x.CheckAttributes(r, {"name", "voxel", "smoothing", "muscle_edge", "bone_edge", "radius_edge", "min_dihedral",
                          "max_volume", "remesh_iterations", "thickness_fraction", "min_edge", "closing", "opening", "sliver_dihedral", "contact_edge", "gap", "curved",
                          "tendon_fraction", "tendon_min_edge", "tendon_margin"});
    ResolutionConfig rc;
    rc.name = x.Str(r, "name");
    rc.voxel = x.Num(r, "voxel", rc.voxel);
    rc.smoothing = x.Num(r, "smoothing", rc.smoothing);
    rc.muscle_edge = x.Num(r, "muscle_edge", rc.muscle_edge);
    rc.bone_edge = x.Num(r, "bone_edge", rc.bone_edge);
    rc.radius_edge = x.Num(r, "radius_edge", rc.radius_edge);
    rc.min_dihedral = x.Num(r, "min_dihedral", rc.min_dihedral);
    rc.max_volume = x.Num(r, "max_volume", rc.max_volume);
    rc.remesh_iterations = x.Int(r, "remesh_iterations", rc.remesh_iterations);
    rc.thickness_fraction = x.Num(r, "thickness_fraction", rc.thickness_fraction);
    rc.min_edge = x.Num(r, "min_edge", rc.min_edge);
    rc.closing = x.Num(r, "closing", rc.closing);
    rc.opening = x.Num(r, "opening", rc.opening);
    rc.sliver_dihedral = x.Num(r, "sliver_dihedral", rc.sliver_dihedral);
    rc.contact_edge = x.Num(r, "contact_edge", rc.contact_edge);
    rc.gap = x.Num(r, "gap", rc.gap);
    rc.curved = x.Bool(r, "curved", rc.curved);
    rc.tendon_fraction = x.Num(r, "tendon_fraction", rc.tendon_fraction);
    rc.tendon_min_edge = x.Num(r, "tendon_min_edge", rc.tendon_min_edge);
    rc.tendon_margin = x.Num(r, "tendon_margin", rc.tendon_margin);
    if (rc.tendon_fraction < 0 || !(rc.tendon_min_edge > 0) || rc.tendon_margin < 0)
      x.Fail(r, "needs tendon_fraction >= 0, tendon_min_edge > 0 and tendon_margin >= 0 [mm]");
    if (!(rc.voxel > 0) || !(rc.muscle_edge > 0) || !(rc.bone_edge > 0) || !(rc.radius_edge >= 1.0))
      x.Fail(r, "needs voxel, muscle_edge, bone_edge > 0 [mm] and radius_edge >= 1");
    c.resolutions.push_back(rc);
  }
  if (c.resolutions.empty()) x.Fail(root, "needs at least one <resolution name=.../>");
  if (c.bones.empty() || c.muscles.empty()) x.Fail(root, "needs <bone> and <muscle> elements");
  for (const XMLElement* n = root->FirstChildElement("notice"); n; n = n->NextSiblingElement("notice"))
    c.notice.push_back(x.Text(n));
  return c;
}

}  // namespace cosim::meshing
