// A Simbody MultibodySystem (SimbodyMatterSubsystem + MobilizedBodies) built from a Model.
//
// Mapping of joints to Simbody mobilizers (following how OpenSim maps them):
//  - CustomJoint (and Pin, Slider, Ball, Universal, Free, URDF joints, which the readers
//    store as SpatialTransforms): one mobilized body per joint with the kinematics of
//    OpenSim's SimTK::MobilizedBody::FunctionBased mapping: rotations about the three
//    (possibly non-orthogonal) axes applied in order, body-fixed, then translations along
//    the three axes in the parent frame F. Implemented as a MobilizedBody::Custom
//    (multibody/spatial_mobilizer_internal.h) that evaluates X_FM and H without heap allocation
//    (FunctionBased gave identical results at 1/2.5 of the speed).
//  - A joint whose transform does not depend on any coordinate: MobilizedBody::Weld.
//  - ScapulothoracicJoint: massless MobilizedBody::Ellipsoid (abduction, elevation,
//    upward rotation as body-fixed X-Y-Z Euler angles) + massless Pin (winging) + Weld
//    to the scapula, as OpenSim builds it.
//  - PointConstraint: SimTK::Constraint::Ball.
// Coordinates are numbered in Model::CoordinateNames() order. Units: SI (m, rad).
// Simbody types stay out of this header (Simbody 3.7 headers are not C++20-clean):
// library code reaches them through multibody/system_internal.h.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "multibody/model.h"

namespace cosim::multibody {

struct SystemInternals;  // Simbody system, matter subsystem, mobilizer maps

class SkeletonSystem {
 public:
  // Throws ModelError if the model cannot be built (e.g. invalid inertia, bad axes).
  explicit SkeletonSystem(Model model);
  ~SkeletonSystem();
  SkeletonSystem(const SkeletonSystem&) = delete;
  SkeletonSystem& operator=(const SkeletonSystem&) = delete;

  const Model& model() const { return model_; }

  int NumCoordinates() const { return static_cast<int>(coordinate_names_.size()); }
  const std::vector<std::string>& coordinate_names() const { return coordinate_names_; }
  const Coordinate& coordinate(int i) const;
  int CoordinateIndex(const std::string& name) const;  // -1 if absent
  Eigen::VectorXd DefaultCoordinates() const;          // [rad | m]

  // Forward kinematics at coordinates q [rad | m]. Not thread-safe (one scratch state).
  // Poses X_GB of every Model::bodies entry in ground [m].
  std::vector<Eigen::Isometry3d> BodyPoses(const Eigen::VectorXd& q) const;
  // Every Model::markers entry in ground [m].
  std::vector<Eigen::Vector3d> MarkerPositions(const Eigen::VectorXd& q) const;

  SystemInternals& internals() const { return *internals_; }

 private:
  Model model_;
  std::vector<std::string> coordinate_names_;
  std::unique_ptr<SystemInternals> internals_;
};

// Transform of a CustomJoint-style SpatialTransform at joint coordinates q (in joint
// coordinate order; missing entries are 0), X_FM [m].
Eigen::Isometry3d SpatialTransformAt(const Joint& j, const std::vector<double>& q);

}  // namespace cosim::multibody
