// The surface-rebuilding steps against closed forms: a sphere's inside test,
// signed distance, level-set surface, remeshing and volume correction, the
// surface checks (merging split vertices, genus, open edges), and TetGen's
// meshes and their quality measures.
#include <cmath>

#include <gtest/gtest.h>

#include "fem/contact.h"
#include "fem/mesh_gen.h"
#include "meshing/implicit.h"
#include "meshing/isosurface.h"
#include "meshing/remesh.h"
#include "meshing/surface_check.h"
#include "meshing/tet_mesh.h"

namespace cosim::meshing {
namespace {

const Eigen::Vector3d kC(10.0, -5.0, 1300.0);  // far from the origin, like BodyParts3D
constexpr double kR = 12.0;

Grid SphereField(double h, fem::TriSurface* surf) {
  *surf = fem::MakeSphereSurface(kC, kR, 5);
  Grid g = MakeGrid(kC - Eigen::Vector3d::Constant(kR), kC + Eigen::Vector3d::Constant(kR), h, 4 * h, 0.0f);
  const std::vector<uint8_t> mask = InsideMask(*surf, g);
  int wrong = 0, near = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const double r = (g.Node(i, j, k) - kC).norm();
        if (std::abs(r - kR) < 0.05) {
          ++near;  // on the polyhedron/sphere difference band: either answer is fine
          continue;
        }
        wrong += (mask[g.Index(i, j, k)] != 0) != (r < kR - 0.05);
      }
  EXPECT_EQ(wrong, 0) << "inside test disagrees with |x - c| < r (" << near << " nodes in the band)";
  SignedDistanceFromMask(mask, &g);
  return g;
}

TEST(ImplicitTest, InsideTestAndSignedDistanceOfASphere) {
  fem::TriSurface s;
  const Grid g = SphereField(0.5, &s);
  double worst = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const double exact = (g.Node(i, j, k) - kC).norm() - kR;
        if (std::abs(exact) < 5.0) worst = std::max(worst, std::abs(g.value[g.Index(i, j, k)] - exact));
      }
  // Distance to the voxel boundary: within a node spacing of the exact distance.
  EXPECT_LT(worst, 0.5);
}

TEST(ImplicitTest, LevelSetSurfaceIsClosedGenusZeroWithTheSphereVolume) {
  fem::TriSurface s;
  Grid g = SphereField(0.5, &s);
  GaussianSmooth(&g, 0.5);
  const fem::TriSurface iso = ExtractIsosurface(g, 0.0);
  const SurfaceCheck c = CheckSurface(iso);
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_TRUE(c.pieces[0].Closed());
  EXPECT_EQ(c.pieces[0].genus, 0);
  EXPECT_GT(c.volume, 0);  // outward winding
  const double exact = 4.0 / 3.0 * M_PI * kR * kR * kR;
  EXPECT_NEAR(c.volume / exact, 1.0, 0.02);
  EXPECT_NEAR(LevelVolume(g, 0.0) / exact, 1.0, 0.02);
  EXPECT_TRUE(SelfIntersectingTriangles(iso).empty());
}

TEST(RemeshTest, SphereGetsTheTargetEdgeGoodTrianglesAndKeepsItsVolume) {
  fem::TriSurface s;
  Grid g = SphereField(0.5, &s);
  const fem::TriSurface iso = ExtractIsosurface(g, 0.0);
  RemeshOptions o;
  o.target_edge = 2.0;
  const Projector onto_sphere = [](const Eigen::Vector3d& p) { return Eigen::Vector3d(kC + kR * (p - kC).normalized()); };
  fem::TriSurface r = IsotropicRemesh(iso, o, onto_sphere);
  const TriangleQuality q = MeasureTriangles(r);
  EXPECT_NEAR(q.mean_edge, 2.0, 0.3);
  EXPECT_GT(q.min_angle_deg, 20.0);
  EXPECT_EQ(q.below_10_deg, 0);
  for (const auto& v : r.vertices) EXPECT_NEAR((v - kC).norm(), kR, 1e-9);
  const SurfaceCheck c = CheckSurface(r);
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_TRUE(c.pieces[0].Closed());
  EXPECT_EQ(c.pieces[0].genus, 0);
  EXPECT_TRUE(SelfIntersectingTriangles(r).empty());
  // The inscribed polyhedron loses ~ L^2/(4 R) of radius; the correction restores it.
  const double exact = 4.0 / 3.0 * M_PI * kR * kR * kR;
  EXPECT_LT(fem::EnclosedVolume(r), exact);
  const double offset = CorrectVolume(&r, exact);
  EXPECT_NEAR(fem::EnclosedVolume(r) / exact, 1.0, 1e-6);
  EXPECT_GT(offset, 0.0);
  EXPECT_LT(offset, 0.2);
}

TEST(SurfaceCheckTest, MergesSplitVerticesDropsSliversAndMeasuresGenus) {
  // A sphere written with every triangle's corners duplicated (as seams in OBJ files).
  const fem::TriSurface sphere = fem::MakeSphereSurface({0, 0, 0}, 3.0, 2);
  fem::TriSurface split;
  for (const auto& t : sphere.triangles) {
    const int b = static_cast<int>(split.vertices.size());
    for (int k = 0; k < 3; ++k) split.vertices.push_back(sphere.vertices[t[k]] + Eigen::Vector3d::Constant(1e-6 * k));
    split.triangles.push_back({b, b + 1, b + 2});
  }
  EXPECT_GT(CheckSurface(split).pieces.front().open_edges, 0);
  SurfaceCheck merged;
  fem::TriSurface s = CleanSurface(split, 1e-4, &merged);
  EXPECT_EQ(s.vertices.size(), sphere.vertices.size());
  EXPECT_EQ(merged.merged_vertices, static_cast<int>(split.vertices.size() - sphere.vertices.size()));
  SurfaceCheck c = CheckSurface(s);
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_TRUE(c.pieces[0].Closed());
  EXPECT_EQ(c.pieces[0].genus, 0);
  // A flat zero-volume sliver piece (two triangles back to back) is dropped.
  const int b = static_cast<int>(s.vertices.size());
  s.vertices.insert(s.vertices.end(), {{10, 0, 0}, {11, 0, 0}, {10, 1, 0}});
  s.triangles.push_back({b, b + 1, b + 2});
  s.triangles.push_back({b, b + 2, b + 1});
  EXPECT_EQ(CheckSurface(s).pieces.size(), 2u);
  EXPECT_EQ(CheckSurface(KeepLargePieces(s, 1e-3)).pieces.size(), 1u);
  // A torus has genus 1.
  fem::TriSurface torus;
  const int nu = 16, nv = 8;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      torus.vertices.push_back({(10 + 3 * std::cos(v)) * std::cos(u), (10 + 3 * std::cos(v)) * std::sin(u), 3 * std::sin(v)});
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      torus.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      torus.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  c = CheckSurface(torus);
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_TRUE(c.pieces[0].Closed());
  EXPECT_EQ(c.pieces[0].genus, 1);
  // An open surface is reported as such.
  fem::TriSurface open = torus;
  open.triangles.pop_back();
  EXPECT_EQ(CheckSurface(open).pieces[0].open_edges, 3);
}

TEST(TetMeshTest, QualityMeasuresOfKnownTetrahedra) {
  // Regular tetrahedron: dihedral acos(1/3) = 70.53 deg, circumradius / edge = sqrt(6)/4.
  const Eigen::Vector3d a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1);
  double hi = 0;
  EXPECT_NEAR(MinDihedralDeg(a, b, c, d, &hi), std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(hi, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(RadiusEdgeRatio(a, b, c, d), std::sqrt(6.0) / 4.0, 1e-12);
  // Corner of a cube: dihedral angles 90 (three) and acos(1/sqrt(3)) = 54.74 deg.
  EXPECT_NEAR(MinDihedralDeg({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, &hi), std::acos(1 / std::sqrt(3.0)) * 180 / M_PI,
              1e-9);
  EXPECT_NEAR(hi, 90.0, 1e-9);
}

TEST(TetMeshTest, TetGenMeshesASphereWithinItsBoundsAndSliverRemovalKeepsItValid) {
  fem::TriSurface s = fem::MakeSphereSurface({0, 0, 0}, 10.0, 3);
  s.name = "ball";
  TetMeshOptions o;
  o.radius_edge = 1.5;
  o.min_dihedral_deg = 12;
  fem::Mesh m = Tetrahedralise(s, o);
  fem::ValidateMesh(m, "ball");
  TetQuality q = MeasureTets(m);
  EXPECT_NEAR(q.volume / fem::EnclosedVolume(s), 1.0, 1e-9);  // fills the surface exactly
  EXPECT_GT(q.min_dihedral_deg, 3.0);
  const SliverReport r = RemoveSlivers(&m, 10.0);
  fem::ValidateMesh(m, "ball after sliver removal");
  const TetQuality after = MeasureTets(m);
  EXPECT_GE(after.min_dihedral_deg, q.min_dihedral_deg - 1e-12);
  EXPECT_NEAR(after.volume, q.volume - r.peeled_volume, 1e-6 * q.volume);
  std::printf("ball: %d tets, min dihedral %.2f -> %.2f deg, max radius-edge %.2f, peeled %d, moved %d\n", q.elements,
              q.min_dihedral_deg, after.min_dihedral_deg, q.max_radius_edge, r.peeled, r.smoothed_nodes);
}

TEST(TetMeshTest, SelfIntersectingSurfaceIsRefusedWithItsName) {
  fem::TriSurface s = fem::MakeSphereSurface({0, 0, 0}, 10.0, 2);
  const fem::TriSurface t = fem::MakeSphereSurface({5, 0, 0}, 10.0, 2);
  const int n = static_cast<int>(s.vertices.size());
  s.vertices.insert(s.vertices.end(), t.vertices.begin(), t.vertices.end());
  for (auto tri : t.triangles) s.triangles.push_back({tri[0] + n, tri[1] + n, tri[2] + n});
  s.name = "two_balls";
  EXPECT_FALSE(SelfIntersectingTriangles(s).empty());
  try {
    Tetrahedralise(s, TetMeshOptions{});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("two_balls"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("self-intersecting"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::meshing
