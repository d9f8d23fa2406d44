// Frames and units between a skeleton and an FE model.
//
// A skeleton (cosim::multibody, OpenSim conventions) gives body poses X_GB in
// ground, in metres. An FE model lives in its own frame F (e.g. the frame of
// the segmented images) in millimetres. The registration X_GF maps F to
// ground after scaling model units to metres: p_G = X_GF (s p_F), s =
// metres per model unit (1e-3 for mm).
//
// A bone B that the FE model shows at its pose X_GB_ref (the reference
// coordinates q_ref, where the mesh is stress-free) moves to X_GB. The rigid
// motion that takes the bone's points in F from where they were to where they
// are, M: p_F -> p_F', is
//     M = S^-1 X_GF^-1 X_GB X_GB_ref^-1 X_GF S,   S = scaling by s,
// a rotation R_M = R_GF^T R_A R_GF and a translation in model units, with
// A = X_GB X_GB_ref^-1. This is what fem::RigidAttachment node sets and rigid
// contact surfaces take (StepInputs::rigid_poses, Contact::SetPose).
#pragma once

#include <Eigen/Geometry>

namespace cosim::fem {

constexpr double kMetresPerMillimetre = 1e-3;

// Motion in the model frame [model units] of a bone moving from X_GB_ref to
// X_GB (both ground <- body, metres); X_GF: ground <- model frame after
// scaling by metres_per_unit. Pure.
inline Eigen::Isometry3d ModelFrameMotion(const Eigen::Isometry3d& X_GB, const Eigen::Isometry3d& X_GB_ref,
                                          const Eigen::Isometry3d& X_GF,
                                          double metres_per_unit = kMetresPerMillimetre) {
  const Eigen::Isometry3d A = X_GB * X_GB_ref.inverse();  // in ground [m]
  const Eigen::Isometry3d B = X_GF.inverse() * A * X_GF;  // in F, metres
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  M.linear() = B.linear();
  M.translation() = B.translation() / metres_per_unit;
  return M;
}

}  // namespace cosim::fem
