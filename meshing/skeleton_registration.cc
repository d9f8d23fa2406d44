#include "meshing/skeleton_registration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "multibody/ik.h"

namespace cosim::meshing {

const BoneRegistration& SkeletonRegistration::Bone(const std::string& name) const {
  for (const auto& b : bones)
    if (b.bone == name) return b;
  throw std::out_of_range("registration: no bone '" + name + "'");
}

BoneRegistration FitBone(const std::string& bone, const std::string& body, const std::vector<Eigen::Vector3d>& src,
                         const std::vector<Eigen::Vector3d>& dst, const std::vector<double>& w, bool allow_scale) {
  auto rms = [&](const Similarity& S, bool weighted) {
    double sum = 0, W = 0;
    for (size_t i = 0; i < src.size(); ++i) {
      const double wi = weighted ? w[i] : 1.0;
      sum += wi * (S.Apply(src[i]) - dst[i]).squaredNorm();
      W += wi;
    }
    return std::sqrt(sum / W) / kMetresPerMm;
  };
  BoneRegistration br;
  br.bone = bone;
  br.body = body;
  const Similarity rigid = FitSimilarity(src, dst, false, w);
  const Similarity scaled = FitSimilarity(src, dst, true, w);
  br.rigid_rms_mm = rms(rigid, false);
  br.scaled_rms_mm = rms(scaled, false);
  br.fitted_scale = scaled.s;
  const double gain = 1.0 - rms(scaled, true) / std::max(rms(rigid, true), 1e-12);
  std::ostringstream why;
  why.setf(std::ios::fixed);
  why.precision(3);
  if (!allow_scale) {
    br.S = rigid;
    why << "rigid (scale=\"rigid\")";
  } else if (std::abs(scaled.s - 1.0) > kMaxScaleChange) {
    br.S = rigid;
    why << "rigid: the fitted scale " << scaled.s << " is implausible (more than " << 100 * kMaxScaleChange
        << " % from 1)";
  } else if (gain < kMinScaleGain) {
    br.S = rigid;
    why << "rigid: scale " << scaled.s << " lowers the weighted RMS by only " << 100 * gain << " %";
  } else {
    br.S = scaled;
    why << "scaled " << scaled.s << " (weighted RMS " << 100 * gain << " % lower than rigid)";
  }
  br.scale_decision = why.str();
  br.rms_mm = rms(br.S, false);
  return br;
}

namespace {

const multibody::Joint* JointToChild(const multibody::Model& m, const std::string& child) {
  for (const auto& j : m.joints)
    if (j.child_body == child) return &j;
  return nullptr;
}

}  // namespace

// Landmark position in a body frame [m]: a model marker on that body, or a
// joint centre (SC, AC, GH) from the joints between clavicle, scapula, humerus.
bool BodyLandmark(const multibody::Model& m, const std::string& body, const std::string& name,
                  const std::map<std::string, std::string>& bone_of_body_role, Eigen::Vector3d* p) {
  // Joint centres: the child joint frame origin (X_BM) in the child, the parent offset (X_PF) in the parent.
  static const std::map<std::string, std::string> kChildRole = {{"SC", "clavicle"}, {"AC", "scapula"}, {"GH", "humerus"}};
  if (name == "ELB") {  // the model's elbow joint centre: the joint whose parent is the humerus
    const std::string hum = bone_of_body_role.at("humerus");
    if (body != hum) return false;
    for (const auto& j : m.joints)
      if (j.parent_body == hum) {
        *p = j.X_PF.translation();
        return true;
      }
    return false;
  }
  if (name == "EJC") {  // ISB elbow centre: the midpoint of the epicondyle markers (their skin offsets cancel)
    const int l = m.MarkerIndex("EPICl"), r = m.MarkerIndex("EPICm");
    if (l < 0 || r < 0 || m.markers[l].body != body || m.markers[r].body != body) return false;
    *p = 0.5 * (m.markers[l].location + m.markers[r].location);
    return true;
  }
  auto it = kChildRole.find(name);
  if (it == kChildRole.end()) {
    const int mi = m.MarkerIndex(name);
    if (mi >= 0) {
      if (m.markers[mi].body != body) return false;
      *p = m.markers[mi].location;
      return true;
    }
    return false;
  }
  const std::string child_body = bone_of_body_role.at(it->second);
  const multibody::Joint* j = JointToChild(m, child_body);
  if (!j) return false;
  if (body == j->child_body) {
    *p = j->X_BM.translation();
    return true;
  }
  if (body == j->parent_body) {
    *p = j->X_PF.translation();
    return true;
  }
  return false;
}


SkeletonRegistration RegisterToSkeleton(const ModelConfig& c, const std::map<std::string, fem::TriSurface>& bones) {
  SkeletonRegistration r;
  r.model = multibody::ReadModel(c.skeleton, false);
  for (const char* role : {"clavicle", "scapula", "humerus"})
    if (!bones.count(role))
      throw std::runtime_error(c.source + ": registration needs bones named clavicle, scapula and humerus (missing '" +
                               std::string(role) + "')");
  std::map<std::string, std::string> body_of;  // role -> skeleton body
  for (const BoneConfig& b : c.bones) {
    if (r.model.BodyIndex(b.body) < 0)
      throw std::runtime_error(c.source + ": bone '" + b.name + "': body '" + b.body + "' is not in " + c.skeleton);
    body_of[b.name] = b.body;
  }
  AnatomicalAxes axes{c.superior, c.posterior, c.lateral};
  const std::vector<Landmark> lms =
      FindShoulderLandmarks(bones.at("clavicle"), bones.at("scapula"), bones.at("humerus"), axes);
  auto lm = [&](const std::string& bone, const std::string& n) -> const Landmark& {
    for (const auto& l : lms)
      if (l.name == n && l.bone == bones.at(bone).name) return l;
    throw std::runtime_error("registration: landmark '" + n + "' of bone '" + bone + "' was not found");
  };
  const std::map<std::string, std::vector<std::string>> per_bone = {
      {"clavicle", {"SC", "CLAV_SC", "CLAV_AC", "AC"}},
      {"scapula", {"AC", "Acrom", "SCAP_AA", "SCAP_TS", "SCAP_IA", "GH"}},
      {"humerus", {"GH", "EPICl", "EPICm", "EJC"}}};
  for (const BoneConfig& bc : c.bones) {
    auto pb = per_bone.find(bc.name);
    if (pb == per_bone.end()) continue;
    std::vector<Eigen::Vector3d> src, dst;
    std::vector<double> w;
    std::vector<std::string> names;
    for (const std::string& n : pb->second) {
      Eigen::Vector3d p_B;
      if (!BodyLandmark(r.model, bc.body, n, body_of, &p_B))
        throw std::runtime_error("registration of bone '" + bc.name + "': landmark '" + n + "' is not a marker or joint "
                                 "centre of body '" + bc.body + "' in " + c.skeleton);
      src.push_back(c.R_GF * lm(bc.name, n).p_F * kMetresPerMm);
      dst.push_back(p_B);
      w.push_back(lm(bc.name, n).joint_centre ? kJointCentreWeight : 1.0);
      names.push_back(n);
    }
    BoneRegistration br = FitBone(bc.name, bc.body, src, dst, w, bc.fit_scale);
    for (size_t i = 0; i < src.size(); ++i) {
      LandmarkResidual res;
      res.landmark = names[i];
      res.bone = bc.name;
      res.p_F = lm(bc.name, names[i]).p_F;
      res.rule = lm(bc.name, names[i]).rule;
      res.joint_centre = lm(bc.name, names[i]).joint_centre;
      res.fit_mm = (br.S.Apply(src[i]) - dst[i]).norm() / kMetresPerMm;
      r.residuals.push_back(res);
    }
    r.bones.push_back(br);
  }
  // q_ref: IK with the joint centres as extra markers.
  multibody::Model ikm = r.model;
  std::vector<std::string> observed_names;
  std::vector<Eigen::Vector3d> observed_F;
  for (const auto& res : r.residuals) {
    const std::string mname = "lm_" + res.bone + "_" + res.landmark;
    Eigen::Vector3d p_B;
    BodyLandmark(r.model, body_of.at(res.bone), res.landmark, body_of, &p_B);
    multibody::Marker mk;
    mk.name = mname;
    mk.body = body_of.at(res.bone);
    mk.location = p_B;
    mk.fixed = true;
    ikm.markers.push_back(mk);
    observed_names.push_back(mname);
    observed_F.push_back(res.p_F);
  }
  std::vector<std::string> coord_names = ikm.CoordinateNames();
  if (!c.ik_free.empty()) {
    for (const std::string& f : c.ik_free)
      if (!ikm.FindCoordinate(f)) throw std::runtime_error(c.source + ": free coordinate '" + f + "' is not in " + c.skeleton);
    for (const std::string& n : coord_names)
      if (std::find(c.ik_free.begin(), c.ik_free.end(), n) == c.ik_free.end()) ikm.FindCoordinate(n)->locked = true;
  }
  r.system = std::make_shared<multibody::SkeletonSystem>(ikm);
  // X_GF translation: FE SC centre onto the default SC centre.
  const Eigen::VectorXd q0 = r.system->DefaultCoordinates();
  const std::vector<Eigen::Vector3d> m0 = r.system->MarkerPositions(q0);
  const int sc_marker = ikm.MarkerIndex("lm_clavicle_SC");
  r.X_GF.linear() = c.R_GF;
  r.X_GF.translation() = m0[sc_marker] - c.R_GF * lm("clavicle", "SC").p_F * kMetresPerMm;
  std::vector<Eigen::Vector3d> observed_G;
  for (const auto& p : observed_F) observed_G.push_back(r.X_GF * (p * kMetresPerMm));
  multibody::IkOptions opt;
  for (const auto& mk : r.model.markers) opt.marker_weights[mk.name] = 0.0;  // only the landmarks
  for (size_t i = 0; i < observed_names.size(); ++i)
    opt.marker_weights[observed_names[i]] = r.residuals[i].joint_centre ? kJointCentreWeight : 1.0;
  opt.accuracy = 1e-9;
  multibody::InverseKinematics ik(*r.system, observed_names, opt);
  r.q_ref = ik.SolveFrame(0.0, observed_G);
  r.coordinate_names = r.system->coordinate_names();
  const std::vector<Eigen::Vector3d> mq = r.system->MarkerPositions(r.q_ref);
  double sum = 0;
  for (size_t i = 0; i < observed_names.size(); ++i) {
    const int mi = ikm.MarkerIndex(observed_names[i]);
    r.residuals[i].ik_mm = (mq[mi] - observed_G[i]).norm() / kMetresPerMm;
    sum += r.residuals[i].ik_mm * r.residuals[i].ik_mm;
  }
  r.ik_rms_mm = std::sqrt(sum / observed_names.size());
  const std::vector<Eigen::Isometry3d> poses = r.system->BodyPoses(r.q_ref);
  for (auto& b : r.bones) b.X_GB_ref = poses[ikm.BodyIndex(b.body)];
  r.model = ikm;
  return r;
}

FePath WuPathInFe(const SkeletonRegistration& reg, const ModelConfig& c, const MuscleConfig& m,
                  const std::string& path) {
  FePath out;
  out.name = path;
  std::vector<bool> on_origin;
  for (const auto& pp : reg.model.path_points) {
    if (pp.muscle != path) continue;
    const BoneConfig* bone = nullptr;
    for (const auto& b : c.bones)
      if (b.body == pp.body) bone = &b;
    if (!bone) continue;  // a point on a body without a registered bone
    out.points.push_back(reg.Bone(bone->name).BodyToFe(pp.location, c.R_GF));
    out.bones.push_back(bone->name);
    on_origin.push_back(std::find(m.origin_bones.begin(), m.origin_bones.end(), bone->name) != m.origin_bones.end());
  }
  if (!out.points.empty() && !on_origin.front() && on_origin.back()) {
    std::reverse(out.points.begin(), out.points.end());
    std::reverse(out.bones.begin(), out.bones.end());
  }
  return out;
}

std::vector<Eigen::Vector3d> PathInFe(const SkeletonRegistration& reg, const ModelConfig& c, const MuscleConfig& m,
                                      const std::string& path) {
  return WuPathInFe(reg, c, m, path).points;
}

}  // namespace cosim::meshing
