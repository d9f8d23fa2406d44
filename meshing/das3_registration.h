// The DAS3 cross-check of the registration (Chadwick et al. 2014, IEEE TBME
// 61(7):1947; AbdnBiomechEng/arm-model): the DAS3 bones, in their own body
// frames, are brought into the Wu segment frames by their own joint centres
// (from the DAS3 model's joints: SC, AC, GH, elbow) with kJointCentreWeight,
// plus the same landmark rules as the BodyParts3D bones (meshing/registration.h)
// for the Wu skin-marker landmarks, which fix the rotation about the line of
// two joint centres. Then, in each Wu body frame, the surface distance between
// the registered BodyParts3D bone and its DAS3 counterpart measures how well
// two independent bone sets agree after registration; and the DAS3 muscle
// paths come into the FE frame for the attachment and line-of-action checks.
//
// Frames and units: DAS3 bodies and the Wu bodies in metres; FE frame in mm;
// distances reported in mm.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fem/tri_surface.h"
#include "meshing/model_config.h"
#include "meshing/skeleton_registration.h"
#include "multibody/model.h"

namespace cosim::meshing {

struct Das3Bone {
  std::string bone, body;                 // model XML bone name, DAS3 body
  BoneRegistration fit;                   // Wu body [m] <- DAS3 body [m]: p_W = fit.S.Apply(p_D)
  std::vector<LandmarkResidual> residuals;  // per landmark; p_F: the DAS3 point [mm, DAS3 body frame]
  fem::TriSurface surface;                // DAS3 bone [mm, DAS3 body frame]
  // Surface distance BodyParts3D <-> DAS3 in the Wu body frame (both
  // directions pooled, every vertex of each to the other's triangles) [mm].
  double mean_mm = 0, p95_mm = 0, max_mm = 0;
  std::vector<std::string> notes;         // joint centres used or replaced, and why
};

struct Das3Registration {
  multibody::Model model;
  std::vector<Das3Bone> bones;
  const Das3Bone* Bone(const std::string& name) const;  // nullptr if absent
};

// Throws std::runtime_error naming the file, body or landmark when the DAS3
// model or a bone surface cannot be used. bp3d_bones: the BodyParts3D bone
// surfaces in the FE frame [mm] (for the surface distances).
Das3Registration RegisterDas3(const ModelConfig& config, const SkeletonRegistration& reg,
                              const std::map<std::string, fem::TriSurface>& bp3d_bones);

// The DAS3 paths of a muscle (its das3_paths; "prefix*" matches by prefix) in
// the FE frame [mm], each ordered origin -> insertion, through the DAS3 -> Wu
// fit of the body each point is on and the Wu -> FE registration of that
// bone. Points on bodies without a registered DAS3 bone are skipped.
std::vector<FePath> Das3PathsInFe(const Das3Registration& das3, const SkeletonRegistration& reg,
                                  const ModelConfig& config, const MuscleConfig& muscle);

}  // namespace cosim::meshing
