#include "fem/model.h"

#include <stdexcept>

namespace cosim::fem {

namespace {
void CheckCurve(const Model& m, int c, const std::string& where) {
  if (c < -1 || c >= static_cast<int>(m.curves.size()))
    throw std::invalid_argument(where + ": load curve index " + std::to_string(c) +
                                " does not exist");
}
void CheckNodeSet(const Model& m, const std::string& s, const std::string& where) {
  if (!m.mesh.node_sets.count(s))
    throw std::invalid_argument(where + ": node set '" + s + "' is not in the mesh");
}
}  // namespace

void Model::Validate() const {
  if (materials.empty()) throw std::invalid_argument("model: no materials");
  if (region_material.size() != mesh.region_names.size())
    throw std::invalid_argument("model: " + std::to_string(mesh.region_names.size()) +
                                " regions but " + std::to_string(region_material.size()) +
                                " region-material assignments");
  for (size_t r = 0; r < region_material.size(); ++r)
    if (region_material[r] < 0 || region_material[r] >= static_cast<int>(materials.size()))
      throw std::invalid_argument("model: region '" + mesh.region_names[r] +
                                  "' has no material assigned");
  for (const LoadCurve& c : curves) c.Validate();
  for (const FixedBc& b : fixed) CheckNodeSet(*this, b.node_set, "fixed boundary condition");
  for (const PrescribedBc& b : prescribed) {
    CheckNodeSet(*this, b.node_set, "prescribed displacement");
    CheckCurve(*this, b.curve, "prescribed displacement on '" + b.node_set + "'");
    if (!b.node_values.empty() && b.node_values.size() != mesh.node_sets.at(b.node_set).size())
      throw std::invalid_argument("prescribed displacement on '" + b.node_set + "': " +
                                  std::to_string(b.node_values.size()) + " node values for " +
                                  std::to_string(mesh.node_sets.at(b.node_set).size()) + " nodes");
    if (b.dof < 0 || b.dof > 2)
      throw std::invalid_argument("prescribed displacement on '" + b.node_set + "': dof " +
                                  std::to_string(b.dof) + " is not 0, 1 or 2");
  }
  for (const NodalLoad& l : nodal_loads) {
    CheckNodeSet(*this, l.node_set, "nodal load");
    CheckCurve(*this, l.curve, "nodal load on '" + l.node_set + "'");
  }
  for (const SurfaceLoad& l : surface_loads) {
    if (!mesh.facet_sets.count(l.facet_set))
      throw std::invalid_argument("surface load: facet set '" + l.facet_set +
                                  "' is not in the mesh");
    CheckCurve(*this, l.curve, "surface load on '" + l.facet_set + "'");
  }
  for (const RigidAttachment& r : rigid) {
    CheckNodeSet(*this, r.node_set, "rigid attachment '" + r.name + "'");
    CheckCurve(*this, r.motion.angle_curve, "rigid attachment '" + r.name + "' rotation");
    for (int c : r.motion.translation_curve)
      CheckCurve(*this, c, "rigid attachment '" + r.name + "' translation");
    if (r.motion.angle_scale != 0 && !(r.motion.axis.norm() > 0))
      throw std::invalid_argument("rigid attachment '" + r.name + "': zero rotation axis");
  }
  for (const RegionActivation& a : activations) {
    if (mesh.RegionId(a.region) < 0)
      throw std::invalid_argument("activation: region '" + a.region + "' is not in the mesh");
    CheckCurve(*this, a.curve, "activation of region '" + a.region + "'");
  }
}

State State::Zero(const Model& m) {
  State s;
  const int n = 3 * m.mesh.NumNodes();
  s.u = Eigen::VectorXd::Zero(n);
  s.v = Eigen::VectorXd::Zero(n);
  s.a = Eigen::VectorXd::Zero(n);
  return s;
}

Eigen::Isometry3d RigidPoseAt(const RigidMotion& motion, const Model& m, double t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double angle = motion.angle_scale * m.Curve(motion.angle_curve, t);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (angle != 0) R = Eigen::AngleAxisd(angle, motion.axis.normalized()).toRotationMatrix();
  Eigen::Vector3d tr;
  for (int i = 0; i < 3; ++i) tr(i) = motion.translation(i) * m.Curve(motion.translation_curve[i], t);
  X.linear() = R;
  X.translation() = motion.center - R * motion.center + tr;
  return X;
}

}  // namespace cosim::fem
