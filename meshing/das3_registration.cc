#include "meshing/das3_registration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "meshing/model_geometry.h"
#include "meshing/registration.h"

namespace cosim::meshing {
namespace {

std::string Mm(double v) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << v;
  return os.str();
}

// Joint centres of a body [m, body frame]: where the joint to its parent
// attaches (X_BM) and where the joint to a child attaches (X_PF).
bool ProximalCentre(const multibody::Model& m, const std::string& body, Eigen::Vector3d* p) {
  for (const auto& j : m.joints)
    if (j.child_body == body) {
      *p = j.X_BM.translation();
      return true;
    }
  return false;
}
bool DistalCentre(const multibody::Model& m, const std::string& body, Eigen::Vector3d* p) {
  for (const auto& j : m.joints)
    if (j.parent_body == body) {
      *p = j.X_PF.translation();
      return true;
    }
  return false;
}

Landmark* Find(std::vector<Landmark>& l, const std::string& name) {
  for (auto& x : l)
    if (x.name == name) return &x;
  return nullptr;
}

bool Matches(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') return name.rfind(pattern.substr(0, pattern.size() - 1), 0) == 0;
  return pattern == name;
}

}  // namespace

const Das3Bone* Das3Registration::Bone(const std::string& name) const {
  for (const auto& b : bones)
    if (b.bone == name) return &b;
  return nullptr;
}

Das3Registration RegisterDas3(const ModelConfig& c, const SkeletonRegistration& reg,
                              const std::map<std::string, fem::TriSurface>& bp3d) {
  Das3Registration r;
  if (c.das3.empty()) return r;
  try {
    r.model = multibody::ReadModel(c.das3, false);
  } catch (const std::exception& e) {
    throw std::runtime_error("DAS3 model '" + c.das3 + "': " + e.what());
  }
  const AnatomicalAxes axes{c.das3_superior, c.das3_posterior, c.das3_lateral};
  std::map<std::string, fem::TriSurface> surf;
  std::map<std::string, std::string> body_of;
  for (const BoneConfig& bc : c.das3_bones) {
    if (r.model.BodyIndex(bc.body) < 0)
      throw std::runtime_error("DAS3 bone '" + bc.name + "': body '" + bc.body + "' is not in " + c.das3);
    std::string log;
    surf[bc.name] = LoadSurface(bc.surface, "das3_" + bc.name, &log);
    body_of[bc.name] = bc.body;
  }
  // Joint centres from the DAS3 joints [mm].
  std::map<std::string, std::map<std::string, Eigen::Vector3d>> joint;  // bone -> landmark -> p
  auto centre = [&](const std::string& bone, const std::string& name, bool proximal) {
    if (!body_of.count(bone)) return;
    Eigen::Vector3d p;
    if (proximal ? ProximalCentre(r.model, body_of[bone], &p) : DistalCentre(r.model, body_of[bone], &p))
      joint[bone][name] = p / kMetresPerMm;
  };
  centre("clavicle", "SC", true);
  centre("clavicle", "AC", false);
  centre("scapula", "AC", true);
  centre("scapula", "GH", false);
  centre("humerus", "GH", true);
  centre("humerus", "ELB", false);
  // Landmarks per bone: the rules, with the model's joint centres in place of
  // the rule-based ones (a joint centre more than 10 mm from its bone surface
  // is not used; the note says so).
  std::map<std::string, std::vector<Landmark>> lms;
  std::map<std::string, std::vector<std::string>> notes;
  auto use_joint = [&](const std::string& bone, const std::string& name) {
    Landmark* l = Find(lms[bone], name);
    if (!l || !joint[bone].count(name)) return;
    const Eigen::Vector3d p = joint[bone][name];
    const double off = PointSurfaceDistances({p}, surf[bone]).front();
    const double to_rule = (p - l->p_F).norm();
    // A joint centre far (over 25 mm) from where the landmark rule puts it
    // means the model's frame offset does not match its mesh.
    if (to_rule > 25.0) {
      notes[bone].push_back(name + ": the DAS3 joint centre is " + Mm(to_rule) + " mm from the rule's point (" +
                            Mm(off) + " mm from the " + bone +
                            " surface): its frame offset does not match the mesh; the rule is used (" + l->rule + ")");
      return;
    }
    notes[bone].push_back(name + ": DAS3 joint centre (" + Mm(to_rule) + " mm from the rule: " + l->rule + ")");
    l->p_F = p;
    l->rule = "DAS3 joint centre";
    l->joint_centre = true;
  };
  Sphere head;
  head.radius = 22.0;
  if (surf.count("humerus")) {
    lms["humerus"] = HumerusLandmarks(surf["humerus"], axes, &head);
    use_joint("humerus", "GH");
    // The model's elbow joint (no rule finds it on the surface; the ISB EJC
    // rule, the epicondyle midpoint, is a different point).
    if (joint["humerus"].count("ELB"))
      lms["humerus"].push_back({"ELB", "das3_humerus", joint["humerus"]["ELB"], "DAS3 elbow joint centre", true});
  }
  if (surf.count("clavicle")) {
    lms["clavicle"] = ClavicleLandmarks(surf["clavicle"], axes, nullptr);
    use_joint("clavicle", "SC");
    use_joint("clavicle", "AC");
  }
  if (surf.count("scapula")) {
    if (!joint["scapula"].count("AC") || !joint["scapula"].count("GH"))
      throw std::runtime_error("DAS3 model '" + c.das3 + "': no AC / GH joint on body '" + body_of["scapula"] + "'");
    lms["scapula"] = ScapulaLandmarks(surf["scapula"], axes, joint["scapula"]["AC"], joint["scapula"]["GH"], head.radius);
    Find(lms["scapula"], "AC")->rule = "DAS3 joint centre";
    use_joint("scapula", "GH");
  }
  std::map<std::string, std::string> role_body;
  for (const BoneConfig& b : c.bones) role_body[b.name] = b.body;
  const std::map<std::string, std::vector<std::string>> per_bone = {
      {"clavicle", {"SC", "CLAV_SC", "CLAV_AC", "AC"}},
      {"scapula", {"AC", "Acrom", "SCAP_AA", "SCAP_TS", "SCAP_IA", "GH"}},
      {"humerus", {"GH", "EPICl", "EPICm", "ELB"}}};
  for (const BoneConfig& bc : c.das3_bones) {
    auto pb = per_bone.find(bc.name);
    if (pb == per_bone.end()) continue;
    Das3Bone db;
    db.bone = bc.name;
    db.body = bc.body;
    db.surface = surf[bc.name];
    db.notes = notes[bc.name];
    std::vector<Eigen::Vector3d> src, dst;
    std::vector<double> w;
    std::vector<const Landmark*> used;
    for (const std::string& n : pb->second) {
      const Landmark* l = Find(lms[bc.name], n);
      Eigen::Vector3d target;
      if (!l || !BodyLandmark(reg.model, reg.Bone(bc.name).body, n, role_body, &target)) continue;
      src.push_back(l->p_F * kMetresPerMm);
      dst.push_back(target);
      w.push_back(l->joint_centre ? kJointCentreWeight : 1.0);
      used.push_back(l);
    }
    const std::string wu_body = reg.Bone(bc.name).body;
    db.fit = FitBone(bc.name, wu_body, src, dst, w, bc.fit_scale);
    for (size_t i = 0; i < src.size(); ++i) {
      LandmarkResidual res;
      res.landmark = used[i]->name;
      res.bone = bc.name;
      res.p_F = used[i]->p_F;
      res.rule = used[i]->rule;
      res.joint_centre = used[i]->joint_centre;
      res.fit_mm = (db.fit.S.Apply(src[i]) - dst[i]).norm() / kMetresPerMm;
      db.residuals.push_back(res);
    }
    // Surface distances in the Wu body frame [mm].
    auto it = bp3d.find(bc.name);
    if (it != bp3d.end()) {
      const BoneRegistration& br = reg.Bone(bc.name);
      fem::TriSurface a = it->second, d = db.surface;
      for (auto& v : a.vertices) v = br.S.Apply(c.R_GF * v * kMetresPerMm) / kMetresPerMm;
      for (auto& v : d.vertices) v = db.fit.S.Apply(v * kMetresPerMm) / kMetresPerMm;
      std::vector<double> dist = PointSurfaceDistances(a.vertices, d);
      const std::vector<double> back = PointSurfaceDistances(d.vertices, a);
      dist.insert(dist.end(), back.begin(), back.end());
      std::sort(dist.begin(), dist.end());
      double sum = 0;
      for (double x : dist) sum += x;
      db.mean_mm = sum / dist.size();
      db.p95_mm = dist[static_cast<size_t>(0.95 * (dist.size() - 1))];
      db.max_mm = dist.back();
    }
    r.bones.push_back(db);
  }
  return r;
}

std::vector<FePath> Das3PathsInFe(const Das3Registration& das3, const SkeletonRegistration& reg,
                                  const ModelConfig& c, const MuscleConfig& m) {
  std::vector<FePath> out;
  std::vector<std::string> names;
  for (const auto& pp : das3.model.path_points)
    for (const std::string& pat : m.das3_paths)
      if (Matches(pat, pp.muscle) && std::find(names.begin(), names.end(), pp.muscle) == names.end())
        names.push_back(pp.muscle);
  for (const std::string& name : names) {
    FePath path;
    path.name = name;
    std::vector<bool> on_origin;
    for (const auto& pp : das3.model.path_points) {
      if (pp.muscle != name) continue;
      const Das3Bone* db = nullptr;
      for (const auto& b : das3.bones)
        if (b.body == pp.body) db = &b;
      if (!db) continue;
      const Eigen::Vector3d p_W = db->fit.S.Apply(pp.location);
      path.points.push_back(reg.Bone(db->bone).BodyToFe(p_W, c.R_GF));
      path.bones.push_back(db->bone);
      on_origin.push_back(std::find(m.origin_bones.begin(), m.origin_bones.end(), db->bone) != m.origin_bones.end());
    }
    if (path.points.size() < 2) continue;
    if (!on_origin.front() && on_origin.back()) {
      std::reverse(path.points.begin(), path.points.end());
      std::reverse(path.bones.begin(), path.bones.end());
    }
    out.push_back(path);
  }
  return out;
}

}  // namespace cosim::meshing
