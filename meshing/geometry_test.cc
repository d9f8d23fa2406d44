// The surface-rebuilding steps against closed forms: a sphere's inside test,
// signed distance, level-set surface, remeshing and volume correction, the
// surface checks (merging split vertices, genus, open edges), TetGen's
// meshes and their quality measures, and curved Tet10 boundaries (volume of a
// ball against 4/3 pi r^3 and its convergence against straight Tet10, the
// boundary's distance from the sphere, det J at the quadrature points,
// exactness on straight geometry).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "fem/contact.h"
#include "fem/mesh_gen.h"
#include "fem/shape.h"
#include "meshing/implicit.h"
#include "meshing/model_geometry.h"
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

TEST(CurvedTet10Test, StraightGeometryVolumesAreExactAndRatioIsOne) {
  // A unit-edge corner tetrahedron as Tet10 with straight edges: volume 1/6,
  // det J constant (ratio 1); its boundary as quadratic triangles through the
  // chord midpoints encloses the same 1/6.
  fem::Mesh t4;
  t4.element_type = fem::ElementType::kTet4;
  t4.nodes = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}};
  t4.connectivity = {0, 1, 2, 3};
  t4.element_region = {0};
  t4.region_names = {"t"};
  const fem::Mesh t10 = fem::UpgradeToTet10(t4);
  EXPECT_NEAR(CurvedVolume(t10, 0), 4.0, 1e-12);  // 2 * 3 * 4 / 6
  EXPECT_NEAR(JacobianRatio(t10, 0), 1.0, 1e-12);
  fem::TriSurface s;
  s.vertices = t4.nodes;
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  std::vector<std::array<Eigen::Vector3d, 3>> mid(4);
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) mid[t][k] = 0.5 * (s.vertices[s.triangles[t][k]] + s.vertices[s.triangles[t][(k + 1) % 3]]);
  EXPECT_NEAR(QuadraticSurfaceVolume(s, mid), 4.0, 1e-12);
  // Pushing a mid-edge node through the opposite face inverts the element.
  fem::Mesh bad = t10;
  bad.nodes[t10.Element(0)[4]] = Eigen::Vector3d(1.0, 2.0, 3.0);  // mid of edge 0-1 pulled far off
  EXPECT_LT(JacobianRatio(bad, 0), 0.0);
}

TEST(CurvedTet10Test, CurvedBoundaryOfABallGivesItsVolumeAndBothVolumeFormulasAgree) {
  // TetGen mesh of an icosphere (r = kR), Tet10; straight, its volume is that of
  // the polyhedron (short of 4/3 pi r^3 by the chord sag); with the boundary
  // mid-edge nodes moved onto the exact sphere the error falls by an order of
  // magnitude, and the volume integral of det J equals the surface integral of
  // x.n/3 over the curved boundary (two independent formulas, same geometry).
  const fem::TriSurface ball = fem::MakeSphereSurface(kC, kR, 2);
  TetMeshOptions o;
  o.radius_edge = 2.0;
  o.min_dihedral_deg = 0;
  o.keep_surface = true;
  fem::Mesh m = fem::UpgradeToTet10(Tetrahedralise(ball, o));
  const double exact = 4.0 / 3.0 * M_PI * kR * kR * kR;
  auto volume = [&] {
    double v = 0;
    for (int e = 0; e < m.NumElements(); ++e) v += CurvedVolume(m, e);
    return v;
  };
  const double straight = volume();
  std::vector<int> all(m.NumElements());
  for (int e = 0; e < m.NumElements(); ++e) all[e] = e;
  const CurveReport r = CurveBoundaryEdges(
      &m, all, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(kC + kR * (p - kC).normalized()); }, 0.1);
  EXPECT_EQ(r.edges, r.full + r.partial + r.kept);
  EXPECT_GT(r.full, 0.95 * r.edges);
  const double curved = volume();
  EXPECT_LT(std::abs(curved - exact), 0.1 * std::abs(straight - exact)) << straight << " " << curved << " " << exact;
  for (int e = 0; e < m.NumElements(); ++e) EXPECT_GT(JacobianRatio(m, e), 0.0);
  // The boundary's quadratic triangles: same volume.
  fem::TriSurface s;
  s.vertices = m.nodes;
  std::vector<std::array<Eigen::Vector3d, 3>> mid;
  for (const fem::Facet& f : fem::BoundaryFacets(m)) {
    s.triangles.push_back({f.nodes[0], f.nodes[1], f.nodes[2]});
    mid.push_back({m.nodes[f.nodes[3]], m.nodes[f.nodes[4]], m.nodes[f.nodes[5]]});
  }
  EXPECT_NEAR(QuadraticSurfaceVolume(s, mid), curved, 1e-9 * exact);
}

// det J at the solver's quadrature points of element e, smallest (computed here
// from the shape functions, not with JacobianRatio).
double MinDetJAtQuadraturePoints(const fem::Mesh& m, int e) {
  const int n = m.NodesPerElem();
  std::vector<double> N(n);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(n, 3);
  double lo = 1e300;
  for (const auto& q : fem::StiffnessRule(m.element_type)) {
    fem::ShapeFunctions(m.element_type, q.xi, N.data(), &dN);
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int a = 0; a < n; ++a) J += m.nodes[m.Element(e)[a]] * dN.row(a);
    lo = std::min(lo, J.determinant());
  }
  return lo;
}

// A TetGen ball (boundary: the icosphere of `level`, vertices on the sphere)
// as Tet10, straight and with its boundary mid-edge nodes moved radially onto
// the sphere: volume errors against 4/3 pi r^3 and the largest distance of the
// boundary (6-node triangles, between the nodes) from the sphere.
struct BallConvergence {
  double h = 0;                              // mean boundary edge [mm]
  double straight_error = 0, curved_error = 0;  // |V - 4/3 pi r^3| [mm^3]
  double straight_off = 0, curved_off = 0;   // max | |x - c| - r | over boundary sample points [mm]
  double mid_off = 0;                        // max | |x - c| - r | of the curved boundary mid-edge nodes [mm]
  int bad_qp = 0;                            // curved elements with det J <= 0 at a quadrature point
  double polyhedron_volume = 0, straight_volume = 0;
  CurveReport report;
};

BallConvergence MeshBall(int level) {
  const fem::TriSurface ball = fem::MakeSphereSurface(kC, kR, level);
  TetMeshOptions o;
  o.radius_edge = 2.0;
  o.min_dihedral_deg = 0;
  o.keep_surface = true;
  fem::Mesh m = fem::UpgradeToTet10(Tetrahedralise(ball, o));
  const double exact = 4.0 / 3.0 * M_PI * kR * kR * kR;
  BallConvergence r;
  double sum = 0;
  int edges = 0;
  for (const auto& t : ball.triangles)
    for (int k = 0; k < 3; ++k, ++edges) sum += (ball.vertices[t[k]] - ball.vertices[t[(k + 1) % 3]]).norm();
  r.h = sum / edges;
  r.polyhedron_volume = fem::EnclosedVolume(ball);
  auto volume = [&] {
    double v = 0;
    for (int e = 0; e < m.NumElements(); ++e) v += CurvedVolume(m, e);
    return v;
  };
  // Largest distance from the sphere of the boundary's 6-node triangles at
  // points between the nodes (centroid, the three points (1/2, 1/4, 1/4) and
  // the edge quarter points).
  const std::vector<std::array<double, 3>> samples = {{1.0 / 3, 1.0 / 3, 1.0 / 3}, {0.5, 0.25, 0.25}, {0.25, 0.5, 0.25},
                                                      {0.25, 0.25, 0.5},         {0.75, 0.25, 0},    {0.25, 0.75, 0},
                                                      {0, 0.75, 0.25},           {0, 0.25, 0.75},    {0.25, 0, 0.75},
                                                      {0.75, 0, 0.25}};
  auto boundary_off = [&] {
    double worst = 0;
    for (const fem::Facet& f : fem::BoundaryFacets(m)) {
      const auto& n = f.nodes;  // corners 0-2, mid-edge (0,1), (1,2), (2,0)
      for (const auto& l : samples) {
        const Eigen::Vector3d x = m.nodes[n[0]] * l[0] * (2 * l[0] - 1) + m.nodes[n[1]] * l[1] * (2 * l[1] - 1) +
                                  m.nodes[n[2]] * l[2] * (2 * l[2] - 1) +
                                  4 * (m.nodes[n[3]] * l[0] * l[1] + m.nodes[n[4]] * l[1] * l[2] + m.nodes[n[5]] * l[2] * l[0]);
        worst = std::max(worst, std::abs((x - kC).norm() - kR));
      }
    }
    return worst;
  };
  r.straight_volume = volume();
  r.straight_error = std::abs(r.straight_volume - exact);
  r.straight_off = boundary_off();
  std::vector<int> all(m.NumElements());
  for (int e = 0; e < m.NumElements(); ++e) all[e] = e;
  r.report = CurveBoundaryEdges(
      &m, all, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(kC + kR * (p - kC).normalized()); }, 0.1);
  r.curved_error = std::abs(volume() - exact);
  r.curved_off = boundary_off();
  for (const fem::Facet& f : fem::BoundaryFacets(m))
    for (int k = 3; k < 6; ++k) r.mid_off = std::max(r.mid_off, std::abs((m.nodes[f.nodes[k]] - kC).norm() - kR));
  for (int e = 0; e < m.NumElements(); ++e) r.bad_qp += !(MinDetJAtQuadraturePoints(m, e) > 0);
  return r;
}

TEST(CurvedTet10Test, BallVolumeAndSurfaceConvergeFasterThanStraightTet10) {
  // Halving the edge (icosphere levels 2-4, h/r 0.3 to 0.08): straight Tet10 is the inscribed
  // polyhedron, volume and distance errors O(h^2); with the boundary mid-edge
  // nodes on the sphere the boundary is a quadratic interpolant: distance and
  // volume errors at least O(h^3) (measured: O(h^4) on a sphere, the cubic
  // error term of the arcs being tangential). Every mid-edge node lies on the
  // sphere and every element keeps det J > 0 at its quadrature points. (At
  // level 1, h/r = 0.58, some moves are held back for element validity.)
  std::vector<BallConvergence> runs;
  for (int level = 2; level <= 4; ++level) {
    runs.push_back(MeshBall(level));
    const BallConvergence& r = runs.back();
    std::printf("ball level %d: h %.3f mm, volume error straight %.4g curved %.4g mm^3, distance straight %.4g curved "
                "%.4g mm, mid nodes %.2g mm off; %d/%d mid nodes moved fully\n",
                level, r.h, r.straight_error, r.curved_error, r.straight_off, r.curved_off, r.mid_off, r.report.full,
                r.report.edges);
    // Straight Tet10: exactly the polyhedron's volume (independent: the divergence theorem on the input).
    EXPECT_NEAR(r.straight_volume, r.polyhedron_volume, 1e-9 * r.polyhedron_volume) << level;
    EXPECT_EQ(r.report.full, r.report.edges) << level << ": a mid-edge node was held back";
    EXPECT_LT(r.mid_off, 1e-9 * kR) << level;
    EXPECT_EQ(r.bad_qp, 0) << level;
    EXPECT_LT(r.curved_error, 0.2 * r.straight_error) << level;
    EXPECT_LT(r.curved_off, 0.5 * r.straight_off) << level;
  }
  for (size_t i = 1; i < runs.size(); ++i) {
    const double dh = std::log(runs[i - 1].h / runs[i].h);
    const double straight_rate = std::log(runs[i - 1].straight_error / runs[i].straight_error) / dh;
    const double curved_rate = std::log(runs[i - 1].curved_error / runs[i].curved_error) / dh;
    const double straight_off_rate = std::log(runs[i - 1].straight_off / runs[i].straight_off) / dh;
    const double curved_off_rate = std::log(runs[i - 1].curved_off / runs[i].curved_off) / dh;
    std::printf("rates (level %zu -> %zu): volume straight %.2f curved %.2f; distance straight %.2f curved %.2f\n", i + 1,
                i + 2, straight_rate, curved_rate, straight_off_rate, curved_off_rate);
    EXPECT_NEAR(straight_rate, 2.0, 0.3);
    EXPECT_NEAR(straight_off_rate, 2.0, 0.3);
    EXPECT_GT(curved_rate, 3.0);
    EXPECT_GT(curved_off_rate, 3.0);
  }
}

}  // namespace
}  // namespace cosim::meshing
