// Simbody side of SkeletonSystem, for the multibody library's own .cc files only
// (compiled as C++17; see CMakeLists.txt). Not part of the public API.
#pragma once

#include <memory>
#include <vector>

#include <Simbody.h>

#include "multibody/system.h"

namespace cosim::multibody {

struct SystemInternals {
  struct CoordRef {
    const Coordinate* info;
    SimTK::MobilizedBodyIndex mobod;
    int q;  // index within that mobilizer's q's
  };
  std::unique_ptr<SimTK::MultibodySystem> system;
  // The handle: the system adopts the subsystem itself but not this handle object, which
  // was leaked when it was a raw `new` (LeakSanitizer, 8 bytes per SkeletonSystem).
  // Declared after `system`, so it is destroyed first.
  std::unique_ptr<SimTK::SimbodyMatterSubsystem> matter;
  std::vector<SimTK::MobilizedBodyIndex> body_mobod;  // per Model::bodies entry
  std::vector<CoordRef> coords;
  SimTK::State default_state;  // default coordinates, realized to Position
  SimTK::State scratch;        // used by SkeletonSystem::BodyPoses / MarkerPositions

  // Sets all coordinates and realizes Position.
  void SetCoordinates(SimTK::State& s, const Eigen::VectorXd& q) const;
  Eigen::VectorXd GetCoordinates(const SimTK::State& s) const;
  Eigen::Isometry3d BodyPose(const SimTK::State& s, int body) const;        // X_GB [m]
  Eigen::Vector3d MarkerPosition(const SimTK::State& s, const Marker& m,
                                 const Model& model) const;                 // [m]
};

SimTK::Vec3 ToVec3(const Eigen::Vector3d& v);

}  // namespace cosim::multibody
