// Laplacian fibre flow against exact directions:
//  - a circular cylinder with inflow at z = 0 and outflow at z = L: phi = z / L
//    exactly, fibres = e_z (linear, so Tet4 and Tet10 reproduce it to round-off);
//  - a quarter torus section (rectangular cross-section, r in [r0, r1],
//    z in [-h, h], theta in [0, pi/2]) with inflow on theta = 0 and outflow on
//    theta = pi/2: phi = theta / (pi/2) is harmonic and has zero flux through
//    the curved and flat sides, so the exact fibre is e_theta; the angle error
//    must fall with refinement, faster for Tet10 than for Tet4.
#include "fem/fiber_field.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fem/mesh_gen.h"
#include "fem/shape.h"

namespace cosim::fem {
namespace {

std::vector<int> AllElements(const Mesh& m) {
  std::vector<int> e(m.NumElements());
  for (int i = 0; i < m.NumElements(); ++i) e[i] = i;
  return e;
}

TEST(FiberFieldTest, CylinderGivesAxialFibresExactly) {
  for (bool quadratic : {false, true}) {
    Mesh m = MakeCylinder(4, 6, 5.0, 30.0);
    if (quadratic) m = UpgradeToTet10(m);
    const FiberField f = ComputeFiberField(m, AllElements(m), m.node_sets.at("zmin"), m.node_sets.at("zmax"));
    for (int v = 0; v < m.NumNodes(); ++v) EXPECT_NEAR(f.potential[v], m.nodes[v].z() / 30.0, 1e-10);
    double worst = 0;
    for (const auto& d : f.point_fiber) worst = std::max(worst, (d - Eigen::Vector3d::UnitZ()).norm());
    for (const auto& d : f.element_fiber) worst = std::max(worst, (d - Eigen::Vector3d::UnitZ()).norm());
    EXPECT_LT(worst, 1e-9) << (quadratic ? "Tet10" : "Tet4");
    EXPECT_EQ(f.point_fiber.size(), m.NumElements() * StiffnessRule(m.element_type).size());
    EXPECT_NEAR(f.min_gradient, 1.0 / 30.0, 1e-10);
  }
}

// Quarter torus: s = (s_r, s_theta, s_z) in the unit cube.
constexpr double kR0 = 20.0, kR1 = 30.0, kH = 5.0;
Eigen::Vector3d TorusMap(const Eigen::Vector3d& s) {
  const double r = kR0 + (kR1 - kR0) * s.x(), th = 0.5 * M_PI * s.y(), z = -kH + 2 * kH * s.z();
  return {r * std::cos(th), r * std::sin(th), z};
}
Eigen::Vector3d TorusInverse(const Eigen::Vector3d& p) {
  const double r = std::hypot(p.x(), p.y()), th = std::atan2(p.y(), p.x());
  return {(r - kR0) / (kR1 - kR0), th / (0.5 * M_PI), (p.z() + kH) / (2 * kH)};
}

// Largest angle [deg] between the computed and exact fibres at the
// integration points (and RMS), on an n-refined quarter torus.
struct AngleError {
  double max_deg, rms_deg, h;
};
AngleError TorusError(int n, bool quadratic) {
  Mesh m = MakeMappedBox(n, 4 * n, n, TorusMap);
  if (quadratic) {
    m = UpgradeToTet10(m);
    // Curve the mid-edge nodes onto the mapped geometry.
    static const int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    for (int e = 0; e < m.NumElements(); ++e) {
      const auto el = m.Element(e);
      for (int k = 0; k < 6; ++k)
        m.nodes[el[4 + k]] =
            TorusMap(0.5 * (TorusInverse(m.nodes[el[kEdge[k][0]]]) + TorusInverse(m.nodes[el[kEdge[k][1]]])));
    }
  }
  const FiberField f = ComputeFiberField(m, AllElements(m), m.node_sets.at("ymin"), m.node_sets.at("ymax"));
  const auto& rule = StiffnessRule(m.element_type);
  const int npe = m.NodesPerElem();
  double worst = 0, sum2 = 0;
  std::vector<double> N(npe);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(npe, 3);
  for (int e = 0; e < m.NumElements(); ++e) {
    const auto el = m.Element(e);
    for (size_t q = 0; q < rule.size(); ++q) {
      ShapeFunctions(m.element_type, rule[q].xi, N.data(), &dN);
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int a = 0; a < npe; ++a) x += N[a] * m.nodes[el[a]];
      const Eigen::Vector3d exact = Eigen::Vector3d(-x.y(), x.x(), 0).normalized();
      const Eigen::Vector3d& d = f.point_fiber[e * rule.size() + q];
      const double ang = std::acos(std::clamp(d.dot(exact), -1.0, 1.0)) * 180.0 / M_PI;
      worst = std::max(worst, ang);
      sum2 += ang * ang;
    }
  }
  return {worst, std::sqrt(sum2 / (m.NumElements() * rule.size())), (kR1 - kR0) / n};
}

TEST(FiberFieldTest, CurvedTubeConvergesToTheExactDirection) {
  AngleError lin[3], quad[3];
  for (int i = 0; i < 3; ++i) {
    lin[i] = TorusError(2 << i, false);
    quad[i] = TorusError(2 << i, true);
    std::printf("h = %5.2f mm: Tet4 max %.4f rms %.4f deg, Tet10 max %.5f rms %.5f deg\n", lin[i].h,
                lin[i].max_deg, lin[i].rms_deg, quad[i].max_deg, quad[i].rms_deg);
  }
  for (int i = 0; i + 1 < 3; ++i) {
    // Gradient error: O(h) for Tet4, O(h^2) for Tet10 (RMS rates measured
    // between successive halvings; allow for pre-asymptotic meshes).
    EXPECT_GT(std::log2(lin[i].rms_deg / lin[i + 1].rms_deg), 0.8) << i;
    EXPECT_GT(std::log2(quad[i].rms_deg / quad[i + 1].rms_deg), 1.7) << i;
    EXPECT_LT(quad[i].rms_deg, lin[i].rms_deg);
  }
  EXPECT_LT(quad[2].max_deg, 0.5);
}

TEST(FiberFieldTest, BadSetsAreClearErrors) {
  const Mesh m = MakeCylinder(2, 2, 1.0, 2.0);
  auto msg = [&](const std::vector<int>& in, const std::vector<int>& out) {
    try {
      ComputeFiberField(m, AllElements(m), in, out, "supraspinatus");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg({}, m.node_sets.at("zmax")).find("supraspinatus: the inflow (origin) node set is empty"),
            std::string::npos);
  EXPECT_NE(msg(m.node_sets.at("zmin"), {}).find("outflow"), std::string::npos);
  EXPECT_NE(msg(m.node_sets.at("zmin"), m.node_sets.at("zmin")).find("in both"), std::string::npos);
  EXPECT_NE(msg({0}, {100000}).find("out of range"), std::string::npos);
}

TEST(FiberFieldTest, AssignFibersFillsOnlyTheGivenElements) {
  Mesh m = MakeCylinder(2, 4, 1.0, 4.0);
  std::vector<int> half;
  for (int e = 0; e < m.NumElements(); e += 2) half.push_back(e);
  const FiberField f = ComputeFiberField(m, AllElements(m), m.node_sets.at("zmin"), m.node_sets.at("zmax"));
  FiberField sub;
  for (int e : half) {
    sub.element_fiber.push_back(f.element_fiber[e]);
    sub.point_fiber.push_back(f.point_fiber[e]);
  }
  AssignFibers(sub, half, &m);
  ASSERT_EQ(m.element_fiber.size(), static_cast<size_t>(m.NumElements()));
  EXPECT_NEAR((m.element_fiber[0] - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-9);
  EXPECT_EQ(m.element_fiber[1], Eigen::Vector3d::UnitX());
}

}  // namespace
}  // namespace cosim::fem

namespace cosim::fem {
namespace {

TEST(FiberFieldTest, ElementInsideAnAttachmentTakesItsNeighboursFibre) {
  // Every node of element 0 is an inflow node: grad phi = 0 there, so it takes the
  // mean fibre of the elements sharing a node with it (here close to e_z).
  Mesh m = MakeCylinder(3, 6, 5.0, 30.0);
  std::vector<int> in = m.node_sets.at("zmin");
  for (int v : m.Element(0)) in.push_back(v);
  std::sort(in.begin(), in.end());
  in.erase(std::unique(in.begin(), in.end()), in.end());
  std::vector<int> all(m.NumElements());
  for (int e = 0; e < m.NumElements(); ++e) all[e] = e;
  const FiberField f = ComputeFiberField(m, all, in, m.node_sets.at("zmax"));
  EXPECT_GE(f.filled_elements, 1);
  EXPECT_NEAR(f.element_fiber[0].norm(), 1.0, 1e-12);
  EXPECT_GT(f.element_fiber[0].z(), 0.7);
  for (const auto& d : f.point_fiber) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace cosim::fem
