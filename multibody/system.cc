#include "multibody/system.h"

#include "multibody/spatial_mobilizer_internal.h"
#include "multibody/system_internal.h"

#include <cmath>
#include <cstdio>

namespace cosim::multibody {
SimTK::Vec3 ToVec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

namespace {

SimTK::Transform ToTransform(const Eigen::Isometry3d& X) {
  SimTK::Mat33 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = X.linear()(r, c);
  return SimTK::Transform(SimTK::Rotation(R, true), ToVec3(X.translation()));
}

Eigen::Isometry3d FromTransform(const SimTK::Transform& X) {
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) E.linear()(r, c) = X.R().asMat33()(r, c);
    E.translation()[r] = X.p()[r];
  }
  return E;
}

// Simbody rejects physically invalid inertias (some published models have them). IK and
// poses do not depend on mass properties, so an invalid inertia is replaced by that of a
// small sphere of the body's mass and reported in `notes`.
SimTK::Body::Rigid MakeBody(const Body& b, std::vector<std::string>& notes) {
  try {
    const SimTK::Inertia Ic(SimTK::Vec3(b.inertia[0], b.inertia[1], b.inertia[2]),
                            SimTK::Vec3(b.inertia[3], b.inertia[4], b.inertia[5]));
    const SimTK::Inertia Io = Ic.shiftFromMassCenter(ToVec3(b.mass_center), b.mass);
    return SimTK::Body::Rigid(SimTK::MassProperties(b.mass, ToVec3(b.mass_center), Io));
  } catch (const std::exception&) {
    std::string vals;
    for (double v : b.inertia) vals += " " + std::to_string(v);
    notes.push_back("invalid inertia of body '" + b.name + "' [" + vals +
                    " ] replaced by a 1 cm sphere's (kinematics unaffected)");
    const SimTK::Inertia Ic = SimTK::Inertia(0.4 * b.mass * 1e-4);
    return SimTK::Body::Rigid(
        SimTK::MassProperties(b.mass, ToVec3(b.mass_center), Ic.shiftFromMassCenter(ToVec3(b.mass_center), b.mass)));
  }
}

}  // namespace

Eigen::Isometry3d SpatialTransformAt(const Joint& j, const std::vector<double>& q) {
  auto value = [&](int k) {
    const TransformAxis& ax = j.spatial[k];
    double x = 0.0;
    for (size_t i = 0; i < j.coordinates.size(); ++i)
      if (j.coordinates[i].name == ax.coordinate) x = q[i];
    return ax.function.Eval(x);
  };
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) R = R * Eigen::AngleAxisd(value(k), j.spatial[k].axis).toRotationMatrix();
  for (int k = 3; k < 6; ++k) p += value(k) * j.spatial[k].axis;
  X.linear() = R;
  X.translation() = p;
  return X;
}

SkeletonSystem::SkeletonSystem(Model model)
    : model_(std::move(model)), internals_(std::make_unique<SystemInternals>()) {
  SystemInternals& in = *internals_;
  in.system = std::make_unique<SimTK::MultibodySystem>();
  in.matter = std::make_unique<SimTK::SimbodyMatterSubsystem>(*in.system);
  SimTK::SimbodyMatterSubsystem* matter_ = in.matter.get();
  std::vector<SimTK::MobilizedBodyIndex>& body_mobod_ = in.body_mobod;
  std::vector<SystemInternals::CoordRef>& coords_ = in.coords;
  const std::string& file = model_.source_path;
  std::vector<std::string> notes;
  body_mobod_.assign(model_.bodies.size(), SimTK::MobilizedBodyIndex());
  for (const Joint& j : model_.joints) {
    const int child = model_.BodyIndex(j.child_body);
    if (child < 0) throw ModelError(file + ": joint '" + j.name + "': unknown child body '" + j.child_body + "'");
    SimTK::MobilizedBody* parent = nullptr;
    if (j.parent_body == "ground") {
      parent = &matter_->updGround();
    } else {
      const int p = model_.BodyIndex(j.parent_body);
      if (p < 0 || !body_mobod_[p].isValid())
        throw ModelError(file + ": joint '" + j.name + "': parent body '" + j.parent_body +
                         "' unknown or not yet built (joints must be parent-first)");
      parent = &matter_->updMobilizedBody(body_mobod_[p]);
    }
    SimTK::Body::Rigid body = MakeBody(model_.bodies[child], notes);
    const SimTK::Transform X_PF = ToTransform(j.X_PF), X_BM = ToTransform(j.X_BM);
    const int nq = static_cast<int>(j.coordinates.size());
    if (j.type == JointType::kScapulothoracic) {
      // As OpenSim's ScapulothoracicJoint: ellipsoid frame rotated pi/2 about z in the
      // thorax so that abduction and elevation are positive; radii swizzled (y, x, z).
      const SimTK::Rotation Rz90(SimTK::Pi / 2, SimTK::ZAxis);
      const SimTK::Transform X_P_ell(X_PF.R() * Rz90, X_PF.p());
      const SimTK::Transform X_I_ell(Rz90, SimTK::Vec3(0));
      const Eigen::Vector3d& r = j.ellipsoid_radii;
      SimTK::MobilizedBody::Ellipsoid ell(*parent, X_P_ell, SimTK::Body::Massless(), X_I_ell,
                                          SimTK::Vec3(r.y(), r.x(), r.z()));
      const SimTK::UnitVec3 dir(-std::sin(j.winging_direction), std::cos(j.winging_direction), 0);
      const SimTK::Transform X_wing(SimTK::Rotation(dir, SimTK::ZAxis),
                                    SimTK::Vec3(j.winging_origin.x(), j.winging_origin.y(), 0));
      SimTK::MobilizedBody::Pin wing(ell, X_wing, SimTK::Body::Massless(), X_wing);
      SimTK::MobilizedBody::Weld weld(wing, SimTK::Transform(), body, X_BM);
      body_mobod_[child] = weld.getMobilizedBodyIndex();
      for (int i = 0; i < 3; ++i) coords_.push_back({&j.coordinates[i], ell.getMobilizedBodyIndex(), i});
      coords_.push_back({&j.coordinates[3], wing.getMobilizedBodyIndex(), 0});
      continue;
    }
    if (j.type == JointType::kWeld || nq == 0) {
      const SimTK::Transform X_FM =
          j.type == JointType::kWeld ? SimTK::Transform() : ToTransform(SpatialTransformAt(j, {}));
      SimTK::MobilizedBody::Weld weld(*parent, X_PF * X_FM, body, X_BM);
      body_mobod_[child] = weld.getMobilizedBodyIndex();
      continue;
    }
    if (nq > 6)
      throw ModelError(file + ": joint '" + j.name + "' has " + std::to_string(nq) + " coordinates (max 6)");
    SimTK::MobilizedBody::Custom mb(*parent, new SpatialTransformMobilizer(*matter_, j), X_PF, body, X_BM);
    body_mobod_[child] = mb.getMobilizedBodyIndex();
    for (int i = 0; i < nq; ++i) coords_.push_back({&j.coordinates[i], mb.getMobilizedBodyIndex(), i});
  }
  for (const PointConstraint& pc : model_.point_constraints) {
    const int b1 = model_.BodyIndex(pc.body_1), b2 = model_.BodyIndex(pc.body_2);
    auto& m1 = b1 < 0 ? matter_->updGround() : matter_->updMobilizedBody(body_mobod_[b1]);
    auto& m2 = b2 < 0 ? matter_->updGround() : matter_->updMobilizedBody(body_mobod_[b2]);
    SimTK::Constraint::Ball(m1, ToVec3(pc.location_1), m2, ToVec3(pc.location_2));
  }
  for (const std::string& n : notes) {
    std::fprintf(stderr, "warning: %s: %s\n", file.c_str(), n.c_str());
    model_.ignored.push_back(n);
  }
  for (const auto& c : coords_) coordinate_names_.push_back(c.info->name);
  in.default_state = in.system->realizeTopology();
  matter_->setUseEulerAngles(in.default_state, true);
  in.system->realizeModel(in.default_state);
  in.SetCoordinates(in.default_state, DefaultCoordinates());
  in.scratch = in.default_state;
}

SkeletonSystem::~SkeletonSystem() = default;

const Coordinate& SkeletonSystem::coordinate(int i) const { return *internals_->coords.at(i).info; }

std::vector<Eigen::Isometry3d> SkeletonSystem::BodyPoses(const Eigen::VectorXd& q) const {
  SystemInternals& in = *internals_;
  in.SetCoordinates(in.scratch, q);
  std::vector<Eigen::Isometry3d> out;
  for (int b = 0; b < static_cast<int>(model_.bodies.size()); ++b) out.push_back(in.BodyPose(in.scratch, b));
  return out;
}

std::vector<Eigen::Vector3d> SkeletonSystem::MarkerPositions(const Eigen::VectorXd& q) const {
  SystemInternals& in = *internals_;
  in.SetCoordinates(in.scratch, q);
  std::vector<Eigen::Vector3d> out;
  for (const Marker& m : model_.markers) out.push_back(in.MarkerPosition(in.scratch, m, model_));
  return out;
}

int SkeletonSystem::CoordinateIndex(const std::string& name) const {
  for (int i = 0; i < NumCoordinates(); ++i)
    if (coordinate_names_[i] == name) return i;
  return -1;
}

Eigen::VectorXd SkeletonSystem::DefaultCoordinates() const {
  Eigen::VectorXd q(NumCoordinates());
  for (int i = 0; i < NumCoordinates(); ++i) q[i] = internals_->coords[i].info->default_value;
  return q;
}

void SystemInternals::SetCoordinates(SimTK::State& s, const Eigen::VectorXd& q) const {
  if (q.size() != static_cast<int>(coords.size()))
    throw std::invalid_argument("SetCoordinates: expected " + std::to_string(coords.size()) +
                                " coordinates, got " + std::to_string(q.size()));
  for (size_t i = 0; i < coords.size(); ++i)
    matter->getMobilizedBody(coords[i].mobod).setOneQ(s, coords[i].q, q[i]);
  system->realize(s, SimTK::Stage::Position);
}

Eigen::VectorXd SystemInternals::GetCoordinates(const SimTK::State& s) const {
  Eigen::VectorXd q(coords.size());
  for (size_t i = 0; i < coords.size(); ++i)
    q[i] = matter->getMobilizedBody(coords[i].mobod).getOneQ(s, coords[i].q);
  return q;
}

Eigen::Isometry3d SystemInternals::BodyPose(const SimTK::State& s, int body) const {
  return FromTransform(matter->getMobilizedBody(body_mobod[body]).getBodyTransform(s));
}

Eigen::Vector3d SystemInternals::MarkerPosition(const SimTK::State& s, const Marker& mk,
                                                const Model& model) const {
  const int b = model.BodyIndex(mk.body);
  if (b < 0) return mk.location;  // on ground
  const SimTK::Vec3 p =
      matter->getMobilizedBody(body_mobod[b]).findStationLocationInGround(s, ToVec3(mk.location));
  return {p[0], p[1], p[2]};
}

}  // namespace cosim::multibody
