// Step "registration" of the model builder: each bone of the model XML into its
// skeleton segment frame (similarity fit of landmarks, meshing/registration.h),
// then the reference coordinates q_ref of the surfaces' pose by marker IK
// (cosim::multibody) on the same landmarks, with the joint centres as extra
// model markers.
//
// Frames and units: landmarks p_F in the FE frame [mm]; body frames and ground
// [m]. X_GF: ground <- FE frame after the mm -> m factor (g = X_GF (1e-3 p_F)),
// its rotation from the model XML, its translation chosen so that the FE SC
// centre sits on the skeleton's default SC centre (the IK then moves the
// thorax only a little).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "meshing/model_config.h"
#include "meshing/registration.h"
#include "multibody/model.h"
#include "multibody/system.h"

namespace cosim::meshing {

struct LandmarkResidual {
  std::string landmark, bone;
  Eigen::Vector3d p_F = Eigen::Vector3d::Zero();  // [mm]
  double fit_mm = 0;  // |S_bone(p) - p_body| of the per-bone similarity fit [mm]
  double ik_mm = 0;   // |model marker(q_ref) - observed| [mm]
  std::string rule;
};

struct BoneRegistration {
  std::string bone, body;
  Similarity S;        // body [m] <- ground axes [m] of the FE point: p_B = S(1e-3 R_GF p_F)
  double rms_mm = 0;
  Eigen::Isometry3d X_GB_ref = Eigen::Isometry3d::Identity();  // pose at q_ref [m]
  // FE frame [mm] <- body frame [m] at q_ref through the registration (not the IK):
  Eigen::Vector3d BodyToFe(const Eigen::Vector3d& p_B, const Eigen::Matrix3d& R_GF) const {
    return R_GF.transpose() * S.Inverse(p_B) / kMetresPerMm;
  }
};

struct SkeletonRegistration {
  std::shared_ptr<multibody::SkeletonSystem> system;
  multibody::Model model;  // the skeleton as read (with the joint-centre markers added)
  Eigen::Isometry3d X_GF = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_ref;   // [rad | m]
  std::vector<std::string> coordinate_names;
  std::vector<BoneRegistration> bones;
  std::vector<LandmarkResidual> residuals;
  double ik_rms_mm = 0;
  const BoneRegistration& Bone(const std::string& name) const;  // throws std::out_of_range
};

// bone_surfaces: cleaned source surfaces by bone name [mm]. Throws
// std::runtime_error naming the landmark / bone / coordinate on failure.
SkeletonRegistration RegisterToSkeleton(const ModelConfig& config,
                                        const std::map<std::string, fem::TriSurface>& bone_surfaces);

// A 1D muscle path of the skeleton in the FE frame [mm] (its points through the
// registration of the bodies they are fixed on), ordered origin -> insertion
// (the end on an origin bone first). Empty if the path is not in the model.
std::vector<Eigen::Vector3d> PathInFe(const SkeletonRegistration& reg, const ModelConfig& config,
                                      const MuscleConfig& muscle, const std::string& path);

}  // namespace cosim::meshing
