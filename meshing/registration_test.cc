// Registration building blocks against exact answers: sphere fits, the
// similarity (Umeyama) fit, weighted and with the scale rule, point-surface
// distances and the inside test on a sphere, and the attachment motion
// X_bone(q) X_bone(q_ref)^-1 expressed in the FE frame (mm) through the
// ground <- FE map (m).
#include "meshing/registration.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fem/contact.h"
#include "meshing/skeleton_registration.h"

namespace cosim::meshing {
namespace {

Eigen::Isometry3d Pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = t;
  return X;
}

TEST(RegistrationTest, SphereFitRecoversCentreAndRadius) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d c(-180, 20, 1290);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d d(u(rng), u(rng), std::abs(u(rng)));  // a cap only, like a humeral head
    pts.push_back(c + 24.0 * d.normalized());
  }
  const Sphere s = FitSphere(pts);
  EXPECT_NEAR((s.centre - c).norm(), 0.0, 1e-8);
  EXPECT_NEAR(s.radius, 24.0, 1e-8);
  EXPECT_LT(s.rms, 1e-8);
}

TEST(RegistrationTest, HumeralHeadOfASphereOnAStick) {
  // A sphere surface (the "head") centred 300 mm above the origin: the head fit finds it.
  const fem::TriSurface ball = fem::MakeSphereSurface({0, 0, 300}, 22.0, 3);
  const Sphere s = FitHumeralHead(ball, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  EXPECT_NEAR((s.centre - Eigen::Vector3d(0, 0, 300)).norm(), 0.0, 0.05);
  EXPECT_NEAR(s.radius, 22.0, 0.1);
  const fem::TriSurface tiny = fem::MakeSphereSurface({0, 0, 300}, 5.0, 3);
  EXPECT_THROW(FitHumeralHead(tiny, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()), std::runtime_error);
}

TEST(RegistrationTest, SimilarityFitIsExactForExactData) {
  const Eigen::Isometry3d X = Pose(0.8, {1, -2, 0.5}, {0.1, 0.2, -0.3});
  const double scale = 1.04;
  std::vector<Eigen::Vector3d> src = {{0, 0, 0}, {30, 0, 0}, {0, 40, 0}, {0, 0, 50}, {12, 7, -3}}, dst;
  for (const auto& p : src) dst.push_back(scale * (X.linear() * p) + X.translation());
  const Similarity S = FitSimilarity(src, dst, true);
  EXPECT_NEAR(S.s, scale, 1e-12);
  EXPECT_LT((S.R - X.linear()).norm(), 1e-12);
  for (size_t i = 0; i < src.size(); ++i) {
    EXPECT_LT((S.Apply(src[i]) - dst[i]).norm(), 1e-10);
    EXPECT_LT((S.Inverse(dst[i]) - src[i]).norm(), 1e-10);
  }
  const Similarity rigid = FitSimilarity(src, dst, false);
  EXPECT_EQ(rigid.s, 1.0);
  EXPECT_LT((rigid.R - X.linear()).norm(), 1e-9);  // rotation still recovered
  EXPECT_THROW(FitSimilarity({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, true),
               std::invalid_argument);
}

TEST(RegistrationTest, WeightedFitFollowsTheHeavyPointsAndTheScaleRule) {
  const Eigen::Isometry3d X = Pose(0.5, {0.3, 1, -0.2}, {0.01, -0.02, 0.03});
  std::vector<Eigen::Vector3d> src = {{0, 0, 0}, {0.03, 0, 0}, {0, 0.04, 0}, {0, 0, 0.05}, {0.012, 0.007, -0.003}}, dst;
  for (const auto& p : src) dst.push_back(X * p);
  // Exact data: any positive weights give the exact pose.
  const Similarity S = FitSimilarity(src, dst, false, {10, 1, 3, 0.5, 2});
  for (size_t i = 0; i < src.size(); ++i) EXPECT_LT((S.Apply(src[i]) - dst[i]).norm(), 1e-12);
  // One point moved by 10 mm: with weight 1e-6 on it, the others still fit exactly (to 1e-6 of the move).
  std::vector<Eigen::Vector3d> moved = dst;
  moved[4] += Eigen::Vector3d(0.01, 0, 0);
  const Similarity W = FitSimilarity(src, moved, false, {1, 1, 1, 1, 1e-6});
  for (size_t i = 0; i < 4; ++i) EXPECT_LT((W.Apply(src[i]) - dst[i]).norm(), 1e-7);
  EXPECT_THROW(FitSimilarity(src, dst, false, {1, 1, 1, 1, 0}), std::invalid_argument);
  // Scale rule (FitBone): a 5 % scale that removes the residuals is taken; a 30 % one is not (implausible).
  for (double scale : {1.05, 1.30}) {
    std::vector<Eigen::Vector3d> scaled;
    for (const auto& p : src) scaled.push_back(X * (scale * p));
    const BoneRegistration b = FitBone("bone", "body", src, scaled, {10, 10, 1, 1, 1}, true);
    if (scale < 1.1) {
      EXPECT_NEAR(b.S.s, scale, 1e-12);
      EXPECT_LT(b.rms_mm, 1e-9);
    } else {
      EXPECT_EQ(b.S.s, 1.0) << b.scale_decision;
      EXPECT_NE(b.scale_decision.find("implausible"), std::string::npos) << b.scale_decision;
      EXPECT_NEAR(b.fitted_scale, scale, 1e-12);
    }
  }
}

TEST(RegistrationTest, PointSurfaceDistanceAndInsideTestOnASphere) {
  // Icosphere of radius 20 (inscribed polyhedron): a point at radius 20 + d is d
  // (plus at most the chord sag) from it; the centre and points within 19 are inside.
  const fem::TriSurface s = fem::MakeSphereSurface({1, 2, 3}, 20.0, 4);
  double sag = 0;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d c = (s.vertices[t[0]] + s.vertices[t[1]] + s.vertices[t[2]]) / 3.0;
    sag = std::max(sag, 20.0 - (c - Eigen::Vector3d(1, 2, 3)).norm());
  }
  std::vector<Eigen::Vector3d> pts;
  for (double d : {0.0, 1.0, 5.0, -3.0}) pts.push_back(Eigen::Vector3d(1, 2, 3) + (20.0 + d) * Eigen::Vector3d(0.48, -0.6, 0.64));
  const std::vector<double> dist = PointSurfaceDistances(pts, s);
  const double want[] = {0.0, 1.0, 5.0, 3.0};
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR(dist[i], want[i], sag + 1e-9) << i;
  EXPECT_TRUE(InsideClosedSurface(s, {1, 2, 3}));
  EXPECT_TRUE(InsideClosedSurface(s, pts[3]));
  EXPECT_FALSE(InsideClosedSurface(s, pts[1]));
  EXPECT_FALSE(InsideClosedSurface(s, {100, 2, 3}));
}

TEST(RegistrationTest, AttachmentMotionIsTheBoneMotionInFeMillimetres) {
  const Eigen::Isometry3d X_GF = Pose(0.3, {0, 0, 1}, {0.05, 1.2, -0.1});  // ground <- FE frame (after mm->m)
  const Eigen::Isometry3d X_ref = Pose(0.4, {1, 1, 0}, {0.02, 1.3, 0.15});
  const Eigen::Isometry3d X_q = Pose(1.2, {0, 1, 1}, {0.0, 1.25, 0.2});
  const Eigen::Isometry3d M = AttachmentMotion(X_q, X_ref, X_GF);
  // A point fixed on the bone, given in the FE frame [mm] at q_ref:
  const Eigen::Vector3d x_ref(-180.0, 25.0, 1290.0);
  const Eigen::Vector3d g_ref = X_GF * (x_ref * kMetresPerMm);
  const Eigen::Vector3d p_B = X_ref.inverse() * g_ref;   // body-fixed [m]
  const Eigen::Vector3d g_q = X_q * p_B;                 // where the bone carries it [m]
  const Eigen::Vector3d x_q = X_GF.inverse() * g_q / kMetresPerMm;
  EXPECT_LT((M * x_ref - x_q).norm(), 1e-9);
  // Identity at q = q_ref; rigid (orthonormal rotation).
  EXPECT_LT((AttachmentMotion(X_ref, X_ref, X_GF).matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  EXPECT_LT((M.linear() * M.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

}  // namespace
}  // namespace cosim::meshing
