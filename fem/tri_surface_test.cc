// TriSurface measures against closed forms: a sphere's area and volume
// converge to 4 pi r^2 and 4/3 pi r^3, scaling multiplies them by s^2 and s^3,
// a rigid motion leaves them unchanged, inward winding flips the volume sign.
#include "fem/tri_surface.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fem/contact.h"

namespace cosim::fem {
namespace {

TEST(TriSurfaceTest, SphereAreaAndVolumeApproachClosedForm) {
  const double r = 2.0;
  const TriSurface s = MakeSphereSurface({0.1, -0.3, 0.7}, r, 5);  // 20480 triangles
  // Inscribed polyhedron: both slightly below the sphere's values.
  EXPECT_NEAR(SurfaceArea(s) / (4 * M_PI * r * r), 1.0, 2e-3);
  EXPECT_NEAR(EnclosedVolume(s) / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 3e-3);
  EXPECT_LT(EnclosedVolume(s), 4.0 / 3.0 * M_PI * r * r * r);
}

TEST(TriSurfaceTest, ScaleAndRigidMotion) {
  const TriSurface s = MakeSphereSurface({0, 0, 0}, 1.0, 2);
  const double a = SurfaceArea(s), v = EnclosedVolume(s);
  const TriSurface big = Scaled(s, 1000.0);  // e.g. m -> mm
  EXPECT_NEAR(SurfaceArea(big), a * 1e6, 1e-9 * a * 1e6);
  EXPECT_NEAR(EnclosedVolume(big), v * 1e9, 1e-9 * v * 1e9);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(10, -20, 1300);  // far from the origin, like BodyParts3D
  const TriSurface moved = Transformed(s, X);
  EXPECT_NEAR(EnclosedVolume(moved), v, 1e-12 * 1300);
  EXPECT_NEAR(SurfaceArea(moved), a, 1e-12 * 1300);
  TriSurface inward = s;
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(EnclosedVolume(inward), -v, 1e-14);
}

TEST(TriSurfaceTest, RigidSurfaceIsATriSurfaceWithMotion) {
  TriSurface t = MakePlaneSurface({0, 0, 0}, {0, 0, 1}, 1.0, 2);
  t.name = "plate";
  const RigidSurface r(t);
  EXPECT_EQ(r.name, "plate");
  EXPECT_EQ(r.vertices.size(), t.vertices.size());
  EXPECT_EQ(r.triangles, t.triangles);
  EXPECT_NEAR(SurfaceArea(r), 4.0, 1e-12);
}

}  // namespace
}  // namespace cosim::fem
