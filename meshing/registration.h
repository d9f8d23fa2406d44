// Registration of segmented bones (e.g. BodyParts3D) into the segment frames of
// a skeleton model (e.g. the Wu et al. 2016 shoulder model), from landmarks that
// both sides can give, and the pose map that moves FE attachment sets with the
// skeleton.
//
// Frames and units: surfaces and FE meshes in the "FE frame" [mm] (here the
// BodyParts3D whole-body frame); skeleton body frames and ground in metres
// (OpenSim). X_GF (ground <- FE frame) holds the fixed axis permutation and the
// mm -> m factor is applied explicitly (kMetresPerMm).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fem/tri_surface.h"

namespace cosim::meshing {

constexpr double kMetresPerMm = 1e-3;

// Least-squares sphere through points (algebraic fit, then Gauss-Newton on the
// geometric distances). rms: RMS of |p - c| - r [same units].
struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0, rms = 0;
  int points = 0;
};
Sphere FitSphere(const std::vector<Eigen::Vector3d>& points);

// Humeral head: the sphere fitted to the outward-facing vertices of the
// proximal end of a humerus surface (FE frame, mm, +z superior, `medial` the
// unit medial direction), iterated with trimming of points farther than 2 mm
// from the sphere. Throws std::runtime_error when the fit is not a plausible
// head (radius outside 15-35 mm or RMS above 1.5 mm).
Sphere FitHumeralHead(const fem::TriSurface& humerus, const Eigen::Vector3d& superior,
                      const Eigen::Vector3d& medial);

// Similarity X(p) = s R p + t minimising sum |X(src_i) - dst_i|^2 (Umeyama
// 1991, IEEE PAMI 13:376); allow_scale = false fixes s = 1. Needs >= 3
// non-collinear pairs (throws std::invalid_argument otherwise).
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;
  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const { return s * (R * p) + t; }
  Eigen::Vector3d Inverse(const Eigen::Vector3d& q) const { return R.transpose() * (q - t) / s; }
};
Similarity FitSimilarity(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                         bool allow_scale);
// Weighted: minimises sum w_i |X(src_i) - dst_i|^2 (w_i > 0).
Similarity FitSimilarity(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                         bool allow_scale, const std::vector<double>& weights);

// Rigid motion of an attachment set in the FE frame [mm] when the skeleton
// moves its bone from X_GB_ref (pose at q_ref) to X_GB (pose at q), both
// ground <- body [m]: M = F^-1 X_GB X_GB_ref^-1 F with F(x) = X_GF (x * 1e-3)
// mapping FE mm to ground m. Pure; the translation of the result is in mm.
Eigen::Isometry3d AttachmentMotion(const Eigen::Isometry3d& X_GB, const Eigen::Isometry3d& X_GB_ref,
                                   const Eigen::Isometry3d& X_GF);

// A landmark found on a surface, with how it was found.
struct Landmark {
  std::string name;
  std::string bone;
  Eigen::Vector3d p_F = Eigen::Vector3d::Zero();  // FE frame [mm]
  std::string rule;                               // how it was located
  // Joint centres (SC, AC, GH, EJC) are located from articular geometry on
  // both sides; the Wu markers (Acrom, SCAP_*, CLAV_*, EPIC*) are another
  // subject's skin markers. Fits weigh joint centres kJointCentreWeight times more.
  bool joint_centre = false;
};
constexpr double kJointCentreWeight = 10.0;

// Anatomical directions of the FE frame (unit vectors).
struct AnatomicalAxes {
  Eigen::Vector3d superior = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d posterior = Eigen::Vector3d::UnitY();
  Eigen::Vector3d lateral = -Eigen::Vector3d::UnitX();  // right side of the body
};

// Landmark rules per bone (each works on one bone alone, e.g. a DAS3 bone in
// its own body frame, scaled to mm; thresholds in mm). The rule string of each landmark says how it was found.
//   clavicle: SC (joint), CLAV_SC, CLAV_AC, AC (joint; from the facing facets of
//             clavicle and acromion when `scapula` is given, else from the
//             clavicle's lateral facet)
//   scapula:  AC (the given joint centre), Acrom, SCAP_AA, SCAP_TS, SCAP_IA, GH
//             (joint: the head centre projected onto the glenoid axis)
//   humerus:  GH (joint: humeral head sphere), EPICl, EPICm (ends of the
//             widest distal direction), EJC (joint: their midpoint, ISB)
std::vector<Landmark> ClavicleLandmarks(const fem::TriSurface& clavicle, const AnatomicalAxes& axes,
                                        const fem::TriSurface* scapula);
std::vector<Landmark> ScapulaLandmarks(const fem::TriSurface& scapula, const AnatomicalAxes& axes,
                                       const Eigen::Vector3d& ac, const Eigen::Vector3d& head_centre,
                                       double head_radius);
std::vector<Landmark> HumerusLandmarks(const fem::TriSurface& humerus, const AnatomicalAxes& axes,
                                       Sphere* head = nullptr);

// The shoulder landmarks of the three bones in one frame (FE frame, mm): the
// rules above, with the scapula's AC from the clavicle/acromion facets and its
// GH from the humeral head. Throws std::runtime_error naming the landmark and
// bone when it cannot be found.
std::vector<Landmark> FindShoulderLandmarks(const fem::TriSurface& clavicle, const fem::TriSurface& scapula,
                                            const fem::TriSurface& humerus, const AnatomicalAxes& axes);

// Distance from each point to a closed triangle surface (exact point-triangle
// distance, brute force) [units of the inputs].
std::vector<double> PointSurfaceDistances(const std::vector<Eigen::Vector3d>& points, const fem::TriSurface& surface);

// Ray parity (one ray in a fixed skew direction): p inside a closed surface.
bool InsideClosedSurface(const fem::TriSurface& surface, const Eigen::Vector3d& p);

}  // namespace cosim::meshing
