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
  bool joint_centre = false;  // weighs kJointCentreWeight in the fit and the IK
};

struct BoneRegistration {
  std::string bone, body;
  Similarity S;        // body [m] <- ground axes [m] of the FE point: p_B = S(1e-3 R_GF p_F)
  double rms_mm = 0;   // RMS of the landmark residuals of S (unweighted) [mm]
  double rigid_rms_mm = 0, scaled_rms_mm = 0;  // of the rigid and the similarity fit [mm]
  double fitted_scale = 1;                     // the similarity fit's scale (used or not)
  std::string scale_decision;                  // why S has its scale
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

// A uniform scale per bone is used only when the bone allows it
// (scale="fit"), it is plausible (|s - 1| <= kMaxScaleChange: adult bone
// lengths differ by about that between subjects) and it lowers the weighted
// RMS of the landmark residuals by at least kMinScaleGain; otherwise rigid.
constexpr double kMaxScaleChange = 0.10;
constexpr double kMinScaleGain = 0.10;

// Per-bone registration of landmarks p (any frame, m) onto body-frame targets
// (m) with weights (kJointCentreWeight for joint centres): rigid, or similarity
// by the rule above. rms: unweighted residual RMS [mm].
BoneRegistration FitBone(const std::string& bone, const std::string& body, const std::vector<Eigen::Vector3d>& p,
                         const std::vector<Eigen::Vector3d>& target, const std::vector<double>& weights,
                         bool allow_scale);

// A landmark of the skeleton in the body frame of `body` [m]: a marker on that
// body, a joint centre (SC, AC, GH: the joints into clavicle, scapula,
// humerus, on either side; ELB: the joint out of the humerus) or EJC (the
// midpoint of the EPICl and EPICm markers, the ISB elbow centre). role_body:
// skeleton body per role ("clavicle", "scapula", "humerus"). False if absent.
bool BodyLandmark(const multibody::Model& model, const std::string& body, const std::string& name,
                  const std::map<std::string, std::string>& role_body, Eigen::Vector3d* p_B);

// bone_surfaces: cleaned source surfaces by bone name [mm]. Throws
// std::runtime_error naming the landmark / bone / coordinate on failure.
SkeletonRegistration RegisterToSkeleton(const ModelConfig& config,
                                        const std::map<std::string, fem::TriSurface>& bone_surfaces);

// A 1D muscle path in the FE frame [mm], ordered origin -> insertion, with the
// bone each point is fixed on.
struct FePath {
  std::string name;
  std::vector<Eigen::Vector3d> points;  // [mm]
  std::vector<std::string> bones;       // model XML bone names
};
FePath WuPathInFe(const SkeletonRegistration& reg, const ModelConfig& config, const MuscleConfig& muscle,
                  const std::string& path);

// A 1D muscle path of the skeleton in the FE frame [mm] (its points through the
// registration of the bodies they are fixed on), ordered origin -> insertion
// (the end on an origin bone first). Empty if the path is not in the model.
std::vector<Eigen::Vector3d> PathInFe(const SkeletonRegistration& reg, const ModelConfig& config,
                                      const MuscleConfig& muscle, const std::string& path);

}  // namespace cosim::meshing
