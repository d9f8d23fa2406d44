// Contact verification: the tangent against finite differences (rigid and
// deformable masters, across edges and vertices of a coarse triangulation),
// equilibrium of a block pressed on a rigid plane, augmented-Lagrangian
// convergence of the penetration, a rotating rigid plane pushing a block
// (frictionless: force along the current normal), a non-matching patch test,
// a strip dragged around a rigid cylinder, and Hertz indentation.
#include "fem/contact.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fem/contact_geometry.h"
#include "fem/mesh_gen.h"
#include "fem/solver.h"
#include "fem/test_models.h"
#include "fem/tangent_check.h"

namespace cosim::fem {
namespace {

using test_models::MakeModel;
using test_models::NeoHookeanMaterial;

// Two meshes in one (b's node indices shifted, its sets prefixed "b_").
Mesh Merge(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const int off = a.NumNodes();
  for (const auto& x : b.nodes) m.nodes.push_back(x);
  for (int c : b.connectivity) m.connectivity.push_back(c + off);
  for (int r : b.element_region) m.element_region.push_back(r);
  const int eoff = a.NumElements();
  for (const auto& [name, nodes] : b.node_sets) {
    auto& v = m.node_sets["b_" + name];
    for (int n : nodes) v.push_back(n + off);
  }
  for (const auto& [name, facets] : b.facet_sets) {
    auto& v = m.facet_sets["b_" + name];
    for (Facet f : facets) {
      for (int k = 0; k < f.num_nodes; ++k) f.nodes[k] += off;
      if (f.element >= 0) f.element += eoff;
      v.push_back(f);
    }
  }
  return m;
}

// Central differences of f_int against the assembled tangent.
double TangentError(Contact* c, const Eigen::VectorXd& u, int* active) {
  const TangentCheck tc = CheckTangent(c, u, 1.0);
  c->Commit();
  *active = c->PairReports()[0].active_points;
  return tc.RelativeError();
}

TEST(ContactGeometry, ClosestPointFeatures) {
  using namespace contact_detail;
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(ClosestOnTriangle({0.2, 0.2, 1}, a, b, c).feature, Feature::kFace);
  EXPECT_NEAR(ClosestOnTriangle({0.2, 0.2, 1}, a, b, c).dist2, 1.0, 1e-14);
  EXPECT_EQ(ClosestOnTriangle({0.5, -1, 0}, a, b, c).feature, Feature::kEdge01);
  EXPECT_EQ(ClosestOnTriangle({1, 1, 0}, a, b, c).feature, Feature::kEdge12);
  EXPECT_EQ(ClosestOnTriangle({-1, 0.5, 0}, a, b, c).feature, Feature::kEdge20);
  EXPECT_EQ(ClosestOnTriangle({-1, -1, 3}, a, b, c).feature, Feature::kVertex0);
  EXPECT_EQ(ClosestOnTriangle({2, -0.1, 0}, a, b, c).feature, Feature::kVertex1);
  EXPECT_EQ(ClosestOnTriangle({-0.1, 2, 0}, a, b, c).feature, Feature::kVertex2);
  // BVH query equals brute force.
  RigidSurface s = MakeSphereSurface({0, 0, 0}, 1.0, 3);
  std::vector<Aabb> boxes;
  for (const auto& t : s.triangles) {
    Aabb box;
    for (int k : t) box.Grow(s.vertices[k]);
    boxes.push_back(box);
  }
  Bvh bvh;
  bvh.Build(boxes);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.3, 1.3);
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3d p(U(rng), U(rng), U(rng));
    std::vector<int> hits;
    bvh.Query(p, 0.2, &hits);
    std::vector<int> got;
    for (int h : hits)
      if (boxes[h].Dist2(p) <= 0.04) got.push_back(h);
    std::vector<int> want;
    for (size_t i = 0; i < boxes.size(); ++i)
      if (boxes[i].Dist2(p) <= 0.04) want.push_back(static_cast<int>(i));
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
  }
}

// The cap generator (which drops far triangles before subdividing) gives
// exactly the triangles of the full icosphere that lie inside the cap.
TEST(ContactGeometry, SphereCapIsTheCroppedSphere) {
  const Eigen::Vector3d c(1, 2, 3), axis = Eigen::Vector3d(0.2, -0.3, -1).normalized();
  for (double angle : {0.1, 0.4, 1.5}) {
    const RigidSurface cap = MakeSphereCapSurface(c, 2.0, axis, angle, 5);
    const RigidSurface full = MakeSphereSurface(c, 2.0, 5);
    std::vector<Eigen::Vector3d> want, got;
    for (const auto& t : full.triangles) {
      bool in = true;
      for (int k : t) in = in && (full.vertices[k] - c).dot(axis) >= 2.0 * std::cos(angle) * (1 - 1e-12);
      if (in) want.push_back(full.vertices[t[0]] + full.vertices[t[1]] + full.vertices[t[2]]);
    }
    for (const auto& t : cap.triangles) got.push_back(cap.vertices[t[0]] + cap.vertices[t[1]] + cap.vertices[t[2]]);
    auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    };
    std::sort(want.begin(), want.end(), less);
    std::sort(got.begin(), got.end(), less);
    ASSERT_EQ(got.size(), want.size()) << angle;
    EXPECT_GT(got.size(), 10u);
    for (size_t i = 0; i < got.size(); ++i) EXPECT_LT((got[i] - want[i]).norm(), 1e-12);
  }
}

// Curved 6-node master facet: the closest point is the true one (dense
// sampling of the facet), and the gap's gradient and Hessian with respect to
// the slave point and all 6 master nodes (21 variables, including the moving
// projection point and normal) match central differences, for interior,
// edge and corner projections, above and below the facet.
TEST(ContactGeometry, CurvedFacetGapMatchesFiniteDifferences) {
  using namespace contact_detail;
  QuadNodes x = {Eigen::Vector3d(0, 0, 0),      Eigen::Vector3d(1, 0.1, 0.1),
                 Eigen::Vector3d(-0.1, 1, -0.05), Eigen::Vector3d(0.5, -0.05, 0.12),
                 Eigen::Vector3d(0.5, 0.6, 0.1),  Eigen::Vector3d(-0.1, 0.5, -0.1)};
  struct Case {
    Eigen::Vector3d p;
    std::vector<Feature> want;
  };
  const std::vector<Case> cases = {
      {{0.3, 0.3, 0.25}, {Feature::kFace}},
      {{0.25, 0.2, -0.2}, {Feature::kFace}},
      {{0.5, -0.4, 0.1}, {Feature::kEdge01}},
      {{0.7, 0.7, -0.1}, {Feature::kEdge12}},
      {{-0.4, 0.5, 0.1}, {Feature::kEdge20}},
      {{-0.3, -0.3, 0.2}, {Feature::kVertex0}},
      {{1.4, -0.1, 0.3}, {Feature::kVertex1}},
      {{-0.3, 1.4, -0.2}, {Feature::kVertex2}}};
  auto gap = [](const Eigen::Matrix<double, 21, 1>& z, double sign, bool hess, Feature* f) {
    QuadNodes y;
    for (int k = 0; k < 6; ++k) y[k] = z.segment<3>(3 + 3 * k);
    const QuadClosest c = ClosestOnQuadTriangle(z.head<3>(), y);
    if (f) *f = c.feature;
    return QuadFeatureGap(c, z.head<3>(), y, sign, hess);
  };
  for (const Case& cs : cases) {
    Eigen::Matrix<double, 21, 1> z;
    z.head<3>() = cs.p;
    for (int k = 0; k < 6; ++k) z.segment<3>(3 + 3 * k) = x[k];
    const QuadClosest c = ClosestOnQuadTriangle(cs.p, x);
    double brute = 1e300;
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; i + j <= 400; ++j)
        brute = std::min(brute, (QuadPosition(x, i / 400.0, j / 400.0) - cs.p).squaredNorm());
    EXPECT_LE(c.dist2, brute + 1e-12) << cs.p.transpose();
    EXPECT_GT(c.dist2, brute - 1e-4) << cs.p.transpose();
    Feature f;
    const double sign = (cs.p - c.point).dot(QuadNormal(x, c.xi, c.eta)) >= 0 ? 1.0 : -1.0;
    const Jet<21> g = gap(z, sign, true, &f);
    EXPECT_EQ(f, cs.want[0]) << cs.p.transpose();
    const Jet<21> g0 = gap(z, sign, false, nullptr);
    EXPECT_NEAR(g.v, g0.v, 1e-14);
    EXPECT_LT((g.g - g0.g).norm(), 1e-12);
    EXPECT_NEAR(std::abs(g.v), std::sqrt(c.dist2), 1e-13);
    Eigen::Matrix<double, 21, 1> gfd;
    Eigen::Matrix<double, 21, 21> Hfd;
    const double h = 1e-6;
    for (int j = 0; j < 21; ++j) {
      Eigen::Matrix<double, 21, 1> zp = z, zm = z;
      zp(j) += h;
      zm(j) -= h;
      const Jet<21> a = gap(zp, sign, false, nullptr), b = gap(zm, sign, false, nullptr);
      gfd(j) = (a.v - b.v) / (2 * h);
      Hfd.col(j) = (a.g - b.g) / (2 * h);
    }
    const double eg = (gfd - g.g).norm() / g.g.norm(), eh = (Hfd - g.h).norm() / g.h.norm();
    std::printf("curved facet, feature %d: gap %.4f, gradient error %.2e, Hessian error %.2e\n",
                int(f), g.v, eg, eh);
    EXPECT_LT(eg, 1e-8) << cs.p.transpose();
    EXPECT_LT(eh, 1e-6) << cs.p.transpose();
  }
}

// Two curved facets meeting at a curved ridge (shared edge 0 of both): a
// point swept across the ridge, above (convex side, where the wedge between
// the two facets projects onto the edge curve) and below (concave side, two
// interior projections), sees a continuous distance: no jump between
// samples beyond the Lipschitz bound |grad g| = 1.
TEST(ContactGeometry, CurvedFacetDistanceIsContinuousAcrossTheRidge) {
  using namespace contact_detail;
  const Eigen::Vector3d mid(0.5, 0, 0.05);
  const QuadNodes a = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, -1, -0.2),
                       mid, Eigen::Vector3d(0.25, -0.5, -0.05), Eigen::Vector3d(0.75, -0.5, -0.12)};
  const QuadNodes b = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.5, 1, -0.2),
                       mid, Eigen::Vector3d(0.75, 0.5, -0.05), Eigen::Vector3d(0.25, 0.5, -0.12)};
  for (double z : {0.15, -0.04}) {
    int edges = 0;
    double prev = -1, worst = 0;
    const int n = 400;
    const double ds = 1.0 / n;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d p(0.4, -0.5 + k * ds, z);
      const QuadClosest ca = ClosestOnQuadTriangle(p, a), cb = ClosestOnQuadTriangle(p, b);
      const QuadClosest& c = ca.dist2 <= cb.dist2 ? ca : cb;
      if (c.feature == Feature::kEdge01) ++edges;
      const double d = std::sqrt(c.dist2);
      if (prev >= 0) worst = std::max(worst, std::abs(d - prev) / ds);
      prev = d;
    }
    std::printf("ridge sweep z = %g: %d edge projections, max |dg/ds| %.3f\n", z, edges, worst);
    EXPECT_LE(worst, 1.0 + 1e-6) << z;
    if (z > 0) {
      EXPECT_GT(edges, 10);  // the convex wedge is really visited
    }
  }
}

// Slave nodes penetrating a coarse sphere (an icosahedron, level 0) so that
// closest features are faces, edges and vertices: the tangent (including the
// curvature term of edges/vertices) matches finite differences.
TEST(Contact, TangentMatchesFiniteDifferencesRigidCoarseSphere) {
  Model model = MakeModel(MakeBox(2, 2, 1, 2.0, 2.0, 1.0), NeoHookeanMaterial(1.0, 10.0));
  Contact contact(model);
  RigidSurface sphere = MakeSphereSurface({1.1, 0.9, 2.2}, 2.0, 0);
  const int s = contact.AddRigidSurface(sphere);
  ContactPairParams p;
  p.name = "sphere";
  p.slave_facet_set = "zmax";
  p.master_rigid = s;
  p.search_radius = 5.0;
  p.penalty_factor = 3.0;
  contact.AddPair(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.1, 0.1);
  Eigen::VectorXd u(3 * model.mesh.NumNodes());
  for (int i = 0; i < u.size(); ++i) u(i) = U(rng);
  int active = 0;
  const double err = TangentError(&contact, u, &active);
  EXPECT_GT(active, 3);
  EXPECT_LT(err, 1e-6);
}

// Deformable master (large relative sliding, distorted master triangles):
// the 12x12 node-to-segment tangent (Tet4) and the 21x21 tangent against the
// curved 6-node facet (Tet10: random mid-node displacements curve the
// facets) couple slave and master nodes exactly. In the second pass the
// lower block's points outside the upper block's footprint lie below its
// base, so edge and corner projections of the curved facets are active too.
TEST(Contact, TangentMatchesFiniteDifferencesDeformableTwoPass) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    Mesh lower = MakeBox(2, 2, 1, 2.0, 2.0, 1.0);
    Mesh upper = MakeMappedBox(3, 3, 1, [](const Eigen::Vector3d& s) {
      return Eigen::Vector3d(0.1 + 1.7 * s(0), 0.2 + 1.6 * s(1), 0.95 + 0.8 * s(2));
    });
    Mesh mesh = Merge(lower, upper);
    if (type == ElementType::kTet10) mesh = UpgradeToTet10(mesh);
    Model model = MakeModel(mesh, NeoHookeanMaterial(1.0, 10.0));
    Contact contact(model);
    ContactPairParams p;
    p.name = "blocks";
    p.slave_facet_set = "b_zmin";
    p.master_facet_set = "zmax";
    p.two_pass = true;
    contact.AddPair(p);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-0.04, 0.04);
    Eigen::VectorXd u(3 * model.mesh.NumNodes());
    for (int i = 0; i < u.size(); ++i) u(i) = U(rng);
    int active = 0;
    const double err = TangentError(&contact, u, &active);
    std::printf("two-pass tangent, type %d: %d active points, relative error %.2e\n", int(type),
                active, err);
    EXPECT_GT(active, 3) << int(type);
    EXPECT_LT(err, 1e-6) << int(type);
  }
}

// A block pressed onto a rigid plane by a dead pressure on its top face.
// Lateral rigid modes removed by symmetry planes (frictionless contact gives
// no lateral support).
struct PlaneBlock {
  Model model;
  std::unique_ptr<Contact> contact;
  std::unique_ptr<Solver> solver;
  State state;
  double load = 0.0;  // [N]
};

void SetupPlaneBlock(PlaneBlock* b, ElementType type, bool augmented, int max_aug) {
  Mesh mesh = MakeBox(3, 3, 2, 2.0, 2.0, 1.0);
  if (type == ElementType::kTet10) mesh = UpgradeToTet10(mesh);
  b->model = MakeModel(mesh, NeoHookeanMaterial(1.0, 10.0));
  const double pressure = 0.05;  // [MPa]
  b->model.surface_loads.push_back(SurfaceLoad{"zmax", Eigen::Vector3d::Zero(), pressure, 0});
  b->model.fixed.push_back(FixedBc{"xmin", {true, false, false}});
  b->model.fixed.push_back(FixedBc{"ymin", {false, true, false}});
  SolverOptions options;
  options.step.dt = options.step.dt_max = 0.5;
  options.newton.max_augmentations = max_aug;
  b->load = pressure * 4.0;
  b->contact = std::make_unique<Contact>(b->model);
  const int s = b->contact->AddRigidSurface(MakePlaneSurface({1, 1, 0}, {0, 0, 1}, 3.0, 2));
  ContactPairParams p;
  p.name = "floor";
  p.slave_facet_set = "zmin";
  p.master_rigid = s;
  p.augmented = augmented;
  p.tolerance = 1e-7;
  b->contact->AddPair(p);
  b->solver = std::make_unique<Solver>(b->model, options);
  b->solver->AddContributor(b->contact.get());
  b->state = State::Zero(b->model);
}

TEST(Contact, BlockOnRigidPlaneTransmitsTheLoad) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    PlaneBlock b;
    SetupPlaneBlock(&b, type, false, 0);
    const RunResult r = b.solver->Run(&b.state);
    ASSERT_TRUE(r.completed) << r.reason;
    const ContactPairReport rep = b.contact->PairReports()[0];
    EXPECT_NEAR(rep.force.z(), b.load, 1e-6 * b.load) << int(type);
    EXPECT_NEAR(rep.force.x(), 0.0, 1e-9);
    EXPECT_NEAR(rep.normal_force, b.load, 1e-6 * b.load);
    // Uniform pressure p: penalty penetration p / eps, the whole base in contact.
    EXPECT_NEAR(rep.max_penetration, 0.05 / rep.eps, 0.05 * 0.05 / rep.eps) << int(type);
    EXPECT_NEAR(rep.area, 4.0, 1e-9);
    const std::vector<double> pn = b.contact->NodalPressure();
    for (int n : b.model.mesh.node_sets.at("zmin")) EXPECT_NEAR(pn[n], 0.05, 0.003) << n;
  }
}

// A rigid sphere (RigidMotion translation) indents a block clamped at its
// base; non-uniform pressure, so the multipliers converge over several passes.
double SphereIndentPenetration(int max_aug, double tol, int* augmentations, double* force) {
  Model model = MakeModel(MakeBox(4, 4, 2, 2.0, 2.0, 1.0), NeoHookeanMaterial(1.0, 10.0));
  model.fixed.push_back(FixedBc{"zmin", {true, true, true}});
  SolverOptions options;
  options.step.dt = options.step.dt_max = 1.0;
  options.newton.max_augmentations = max_aug;
  Contact contact(model);
  RigidSurface sphere = MakeSphereSurface({1.0, 1.0, 4.0}, 3.0, 3);
  sphere.motion.translation = Eigen::Vector3d(0, 0, -0.1);
  sphere.motion.translation_curve = {0, 0, 0};
  const int s = contact.AddRigidSurface(sphere);
  ContactPairParams p;
  p.name = "indenter";
  p.slave_facet_set = "zmax";
  p.master_rigid = s;
  p.augmented = true;
  p.tolerance = tol;
  contact.AddPair(p);
  Solver solver(model, options);
  solver.AddContributor(&contact);
  State state = State::Zero(model);
  *augmentations = 0;
  const RunResult r = solver.Run(&state, [&](const State&, const StepReport& rep) {
    *augmentations += rep.augmentations;
  });
  EXPECT_TRUE(r.completed) << r.reason;
  // The contact force balances the base reaction.
  const Reaction react = solver.ReactionOn("zmin", state);
  *force = contact.PairReports()[0].force.z();
  EXPECT_NEAR(react.force.z() + *force, 0.0, 1e-6 * std::abs(*force));
  return contact.PairReports()[0].max_penetration;
}

// The co-simulation path: the same indentation driven by SetPose before each
// Step (no RigidMotion) gives the same contact force as the RigidMotion run.
TEST(Contact, PoseOverrideMatchesRigidMotion) {
  auto run = [](bool use_pose) {
    Model model = MakeModel(MakeBox(4, 4, 2, 2.0, 2.0, 1.0), NeoHookeanMaterial(1.0, 10.0));
    model.fixed.push_back(FixedBc{"zmin", {true, true, true}});
    Contact contact(model);
    RigidSurface sphere = MakeSphereSurface({1.0, 1.0, 4.0}, 3.0, 3);
    if (!use_pose) {
      sphere.motion.translation = Eigen::Vector3d(0, 0, -0.1);
      sphere.motion.translation_curve = {0, 0, 0};
    }
    const int s = contact.AddRigidSurface(sphere);
    ContactPairParams p;
    p.name = "indenter";
    p.slave_facet_set = "zmax";
    p.master_rigid = s;
    contact.AddPair(p);
    Solver solver(model);
    solver.AddContributor(&contact);
    State state = State::Zero(model);
    for (int k = 1; k <= 4; ++k) {
      if (use_pose) contact.SetPose(s, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.025 * k)));
      const StepReport rep = solver.Step(&state, 0.25);
      EXPECT_TRUE(rep.converged) << rep.reason;
    }
    return contact.PairReports()[0].force;
  };
  const Eigen::Vector3d f_motion = run(false), f_pose = run(true);
  EXPECT_LT(f_motion.z(), 0.0);
  EXPECT_LT((f_motion - f_pose).norm(), 1e-9 * f_motion.norm());
}

TEST(Contact, TranslatingRigidSphereBalancesBaseReaction) {
  int n = 0;
  double f = 0;
  const double pen = SphereIndentPenetration(0, 1e-9, &n, &f);
  EXPECT_LT(f, 0.0);  // the sphere pushes the block down
  EXPECT_GT(pen, 0.0);
  EXPECT_LT(pen, 0.25 * 0.1);  // well below the indentation
}

// Block on the plane loaded on half its top face only: non-uniform contact
// pressure. The flat faceted pair can close every gap exactly, so Uzawa
// passes drive the penetration down geometrically.
double HalfLoadedBlockPenetration(int max_aug, double tol, int* augmentations) {
  PlaneBlock b;
  SetupPlaneBlock(&b, ElementType::kTet4, true, max_aug);
  auto& top = b.model.mesh.facet_sets["top_half"];
  for (const Facet& f : b.model.mesh.facet_sets.at("zmax")) {
    double xc = 0;
    for (int k = 0; k < 3; ++k) xc += b.model.mesh.nodes[f.nodes[k]].x() / 3;
    if (xc < 1.0) top.push_back(f);
  }
  b.model.surface_loads[0].facet_set = "top_half";
  SolverOptions options;
  options.step.dt = options.step.dt_max = 1.0;
  options.newton.max_augmentations = max_aug;
  // Rebuild contact and solver on the edited model.
  b.contact = std::make_unique<Contact>(b.model);
  const int s = b.contact->AddRigidSurface(MakePlaneSurface({1, 1, 0}, {0, 0, 1}, 3.0, 2));
  ContactPairParams p;
  p.name = "floor";
  p.slave_facet_set = "zmin";
  p.master_rigid = s;
  p.augmented = true;
  p.tolerance = tol;
  b.contact->AddPair(p);
  b.solver = std::make_unique<Solver>(b.model, options);
  b.solver->AddContributor(b.contact.get());
  *augmentations = 0;
  const RunResult r = b.solver->Run(&b.state, [&](const State&, const StepReport& rep) {
    *augmentations += rep.augmentations;
  });
  EXPECT_TRUE(r.completed) << r.reason;
  const ContactPairReport rep = b.contact->PairReports()[0];
  EXPECT_NEAR(rep.force.z(), 0.5 * b.load, 1e-6 * b.load);
  return rep.max_penetration;
}

TEST(Contact, AugmentedLagrangianShrinksPenetration) {
  std::vector<double> pen;
  for (int aug = 0; aug <= 4; ++aug) {
    int n = 0;
    pen.push_back(HalfLoadedBlockPenetration(aug, 1e-12, &n));
    EXPECT_EQ(n, aug);
  }
  for (size_t i = 1; i < pen.size(); ++i) EXPECT_LT(pen[i], 0.5 * pen[i - 1]) << i;
  int n = 0;
  EXPECT_LE(HalfLoadedBlockPenetration(30, 1e-7, &n), 1e-7);
  EXPECT_LT(n, 30);
}

// A rigid plane hinged about the y axis at the block's base rotates (through
// RigidMotion) and pushes the top of a block clamped at its base. Frictionless:
// the contact force is along the plane's current normal; it balances the
// base reaction.
TEST(Contact, RotatingRigidPlanePushesBlock) {
  Model model = MakeModel(MakeBox(3, 3, 3, 1.0, 1.0, 1.0), NeoHookeanMaterial(1.0, 10.0));
  model.fixed.push_back(FixedBc{"zmin", {true, true, true}});
  SolverOptions options;
  options.step.dt = options.step.dt_max = 0.25;
  Contact contact(model);
  RigidSurface plane = MakePlaneSurface({1.0, 0.5, 0.5}, {-1, 0, 0}, 1.0, 3);
  plane.motion.center = Eigen::Vector3d(1.0, 0.5, 0.0);
  plane.motion.axis = Eigen::Vector3d::UnitY();
  plane.motion.angle_scale = -0.1;  // [rad]: the top moves towards -x by 0.1 mm
  plane.motion.angle_curve = 0;
  const int s = contact.AddRigidSurface(plane);
  ContactPairParams p;
  p.name = "paddle";
  p.slave_facet_set = "xmax";
  p.master_rigid = s;
  p.penalty_factor = 30.0;
  contact.AddPair(p);
  Solver solver(model, options);
  solver.AddContributor(&contact);
  State state = State::Zero(model);
  int steps = 0;
  const RunResult r = solver.Run(&state, [&](const State& st, const StepReport& rep) {
    ++steps;
    EXPECT_TRUE(rep.converged);
    const ContactPairReport c = contact.PairReports()[0];
    const Eigen::Vector3d n = Eigen::AngleAxisd(-0.1 * st.time, Eigen::Vector3d::UnitY()) *
                              Eigen::Vector3d(-1, 0, 0);
    EXPECT_GT(c.force.dot(n), 0.0);  // pushes along the plane normal
    EXPECT_LT(c.force.cross(n).norm(), 1e-8 * c.force.norm()) << st.time;
    EXPECT_NEAR(c.force.norm(), c.normal_force, 1e-8 * c.normal_force);
    const Reaction react = solver.ReactionOn("zmin", st);
    EXPECT_LT((react.force + c.force).norm(), 1e-6 * c.force.norm());
    EXPECT_LT(c.max_penetration, 0.02 * 0.1 * st.time);
  });
  ASSERT_TRUE(r.completed) << r.reason;
  EXPECT_EQ(steps, 4);
  // The top corner under the paddle moved by about the paddle's travel.
  int top = -1;
  for (int n = 0; n < model.mesh.NumNodes(); ++n)
    if ((model.mesh.nodes[n] - Eigen::Vector3d(1, 1.0 / 3, 1)).norm() < 1e-9) top = n;
  ASSERT_GE(top, 0);
  EXPECT_NEAR(state.u(3 * top), -std::sin(0.1), 0.01);
}

// Contact patch test: two blocks with non-matching meshes, uniform pressure
// on the top. The exact solution is a homogeneous uniaxial stress: the
// transmitted contact pressure is uniform and equal to the load.
TEST(Contact, NonMatchingPatchTestTransmitsUniformPressure) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    Mesh lower = MakeBox(4, 4, 2, 2.0, 2.0, 1.0);
    Mesh upper = MakeMappedBox(3, 3, 2, [](const Eigen::Vector3d& s) {
      return Eigen::Vector3d(2.0 * s(0), 2.0 * s(1), 1.0 + s(2));
    });
    Mesh mesh = Merge(lower, upper);
    if (type == ElementType::kTet10) mesh = UpgradeToTet10(mesh);
    Model model = MakeModel(mesh, NeoHookeanMaterial(1.0, 10.0));
    const double pressure = 0.05;
    model.surface_loads.push_back(SurfaceLoad{"b_zmax", Eigen::Vector3d::Zero(), pressure, 0});
    model.fixed.push_back(FixedBc{"zmin", {false, false, true}});
    for (const char* set : {"xmin", "b_xmin"}) model.fixed.push_back(FixedBc{set, {true, false, false}});
    for (const char* set : {"ymin", "b_ymin"}) model.fixed.push_back(FixedBc{set, {false, true, false}});
    SolverOptions options;
    options.step.dt = options.step.dt_max = 0.5;
    Contact contact(model);
    ContactPairParams p;
    p.name = "interface";
    p.slave_facet_set = "b_zmin";
    p.master_facet_set = "zmax";
    p.two_pass = true;
    p.penalty_factor = 100.0;
    p.quadrature_level = 1;
    contact.AddPair(p);
    Solver solver(model, options);
    solver.AddContributor(&contact);
    State state = State::Zero(model);
    const RunResult r = solver.Run(&state);
    ASSERT_TRUE(r.completed) << r.reason;
    const ContactPairReport c = contact.PairReports()[0];
    EXPECT_NEAR(c.force.z(), pressure * 4.0, 1e-6 * pressure * 4.0) << int(type);
    const std::vector<double> pn = contact.NodalPressure();
    double lo = 1e300, hi = -1e300;
    for (const char* set : {"zmax", "b_zmin"})
      for (int n : model.mesh.node_sets.at(set)) {
        lo = std::min(lo, pn[n]);
        hi = std::max(hi, pn[n]);
      }
    EXPECT_NEAR(lo, pressure, 0.01 * pressure) << int(type);
    EXPECT_NEAR(hi, pressure, 0.01 * pressure) << int(type);
    // Homogeneous deformation: the top of the lower block moves uniformly.
    double ulo = 1e300, uhi = -1e300;
    std::printf("patch type %d: pressure %g .. %g, ", int(type), lo, hi);
    for (int n : model.mesh.node_sets.at("zmax")) {
      ulo = std::min(ulo, state.u(3 * n + 2));
      uhi = std::max(uhi, state.u(3 * n + 2));
    }
    std::printf("u_z spread %g of %g, ", uhi - ulo, ulo);
    EXPECT_LT(uhi - ulo, 0.01 * std::abs(ulo)) << int(type);
    // Stress in every element of both blocks: uniaxial, nominal stress
    // sigma_zz * lambda_x * lambda_y = -pressure (dead load per reference
    // area), lateral stresses zero. lambda from the free lateral faces.
    auto stretch = [&](const char* set, int dof, double len) {
      double sum = 0;
      for (int n : model.mesh.node_sets.at(set)) sum += state.u(3 * n + dof);
      return 1.0 + sum / model.mesh.node_sets.at(set).size() / len;
    };
    const double lx = stretch("xmax", 0, 2.0), ly = stretch("ymax", 1, 2.0);
    double worst = 0, worst_lateral = 0;
    Eigen::Vector3d X[10], ue[10];
    for (int e = 0; e < model.mesh.NumElements(); ++e) {
      const ElementFields f = ComputeElementFields(solver.assembler().MakeInput(e, state.u, 0.0, X, ue));
      worst = std::max(worst, std::abs(-f.cauchy(2, 2) * lx * ly / pressure - 1.0));
      worst_lateral = std::max({worst_lateral, std::abs(f.cauchy(0, 0)) / pressure,
                                std::abs(f.cauchy(1, 1)) / pressure});
    }
    std::printf("element stress error %.3g %%, lateral %.3g %% of p\n", 100 * worst, 100 * worst_lateral);
    EXPECT_LT(worst, 0.01) << int(type);
    EXPECT_LT(worst_lateral, 0.01) << int(type);
  }
}

// A strip under a dead tension T at its free end is dragged 90 degrees
// around a rigid cylinder by its other end (a rigid attachment rotating about
// the cylinder axis): large frictionless sliding. Every step converges, the
// penetration stays within the penalty tolerance, and the contact force
// balances the tension and the attachment reaction; a frictionless belt
// wrapped over angle theta takes 2 T sin(theta / 2) from the drum.
struct StripResult {
  bool completed = false;
  int steps = 0, iterations = 0, failed = 0;
  double max_penetration = 0, force = 0, expected = 0;
};

StripResult DragStripAroundCylinder(int n_along, int n_width, int n_thick, Contact** out_contact) {
  const double R = 5.0, w = 2.0, t = 0.5, a = 8.0, b = 1.0, T = 0.3;
  Mesh mesh = MakeBox(n_along, n_width, n_thick, a + b, w, t);
  for (auto& x : mesh.nodes) x.x() -= a;  // x in [-a, b]
  Model model = MakeModel(mesh, NeoHookeanMaterial(1.0, 10.0));
  RigidAttachment end;
  end.name = "end";
  end.node_set = "xmax";
  end.motion.center = Eigen::Vector3d(0, 0, -R);
  end.motion.axis = Eigen::Vector3d::UnitY();
  end.motion.angle_scale = M_PI / 2;  // about +y: the end goes down the +x side
  end.motion.angle_curve = 0;
  model.rigid.push_back(end);
  model.fixed.push_back(FixedBc{"ymin", {false, true, false}});
  const int nx = static_cast<int>(model.mesh.node_sets.at("xmin").size());
  model.nodal_loads.push_back(NodalLoad{"xmin", Eigen::Vector3d(-T / nx, 0, 0), 0});
  SolverOptions options;
  options.step.dt = options.step.dt_max = 0.04;
  auto* contact = new Contact(model);
  *out_contact = contact;
  const int s = contact->AddRigidSurface(
      MakeCylinderSurface({0, 1.0, -R}, Eigen::Vector3d::UnitY(), R, 4.0, 96, 2));
  ContactPairParams p;
  p.name = "drum";
  p.slave_facet_set = "zmin";
  p.master_rigid = s;
  contact->AddPair(p);
  Solver solver(model, options);
  solver.AddContributor(contact);
  State state = State::Zero(model);
  StripResult res;
  // The tension ramps up with the rotation (curve 0), full at the end.
  const RunResult r = solver.Run(&state, [&](const State&, const StepReport& rep) {
    ++res.steps;
    res.iterations += rep.iterations;
    const ContactPairReport c = contact->PairReports()[0];
    res.max_penetration = std::max(res.max_penetration, c.max_penetration);
    res.force = c.force.norm();
  });
  res.completed = r.completed;
  res.failed = r.failed_attempts;
  if (r.failed_attempts) std::printf("strip: %d failed attempts, last: %s\n", r.failed_attempts, r.last_failure.reason.c_str());
  res.expected = 2 * T * std::sin(M_PI / 4);
  return res;
}

TEST(Contact, StripDraggedAroundRigidCylinderSlides) {
  Contact* contact = nullptr;
  const StripResult r = DragStripAroundCylinder(36, 2, 2, &contact);
  std::unique_ptr<Contact> owner(contact);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.steps, 25);  // no cut-back
  EXPECT_EQ(r.failed, 0);
  EXPECT_LT(r.max_penetration, 0.01 * 0.5);
  EXPECT_NEAR(r.force, r.expected, 0.05 * r.expected);
  std::printf("strip: %d steps, %d iterations, max penetration %g mm, drum force %g N (belt %g N)\n",
              r.steps, r.iterations, r.max_penetration, r.force, r.expected);
}

// Hertz: a rigid sphere (radius R) indents a nearly incompressible
// neo-Hookean block; quarter model with symmetry planes x = 0 and y = 0, base
// bonded at depth L, sides free. Half-space: F = 4/3 E* sqrt(R) d^1.5,
// E* = E / (1 - nu^2) with E and nu from K and mu.
struct HertzResult {
  bool completed = false;
  std::vector<double> d, force, hertz;  // per step
  int iterations = 0;
};

HertzResult HertzIndentation(int n, int core, double core_len, double L, double R, double d,
                             int sphere_level, int steps) {
  const double mu = 1.0, K = 1000.0 * mu;
  const double E = 9 * K * mu / (3 * K + mu), nu = (3 * K - 2 * mu) / (2 * (3 * K + mu));
  Mesh mesh = MakeMappedBox(n, n, n, [&](const Eigen::Vector3d& s) {
    return Eigen::Vector3d(GradedCoordinate(s(0), n, core, core_len, L),
                           GradedCoordinate(s(1), n, core, core_len, L),
                           -GradedCoordinate(1 - s(2), n, core, core_len, L));
  });
  mesh = UpgradeToTet10(mesh);
  Model model = MakeModel(mesh, NeoHookeanMaterial(mu, K));
  model.fixed.push_back(FixedBc{"zmin", {true, true, true}});
  model.fixed.push_back(FixedBc{"xmin", {true, false, false}});
  model.fixed.push_back(FixedBc{"ymin", {false, true, false}});
  SolverOptions options;
  options.step.dt = options.step.dt_max = 1.0 / steps;
  Contact contact(model);
  // Only the tip of a finely tessellated sphere (facet sagitta << d).
  RigidSurface sphere = MakeSphereCapSurface({0, 0, R}, R, {0, 0, -1}, 0.3, sphere_level);
  sphere.motion.translation = Eigen::Vector3d(0, 0, -d);
  sphere.motion.translation_curve = {0, 0, 0};
  const int s = contact.AddRigidSurface(sphere);
  ContactPairParams p;
  p.name = "hertz";
  p.slave_facet_set = "zmax";
  p.master_rigid = s;
  p.penalty_factor = 100.0;
  p.quadrature_level = 1;
  p.search_radius = 0.5;
  contact.AddPair(p);
  Solver solver(model, options);
  solver.AddContributor(&contact);
  State state = State::Zero(model);
  HertzResult h;
  const RunResult r = solver.Run(&state, [&](const State& st, const StepReport& rep) {
    const double di = d * st.time;
    h.d.push_back(di);
    h.force.push_back(4.0 * std::abs(contact.PairReports()[0].force.z()));  // full body
    h.hertz.push_back(4.0 / 3.0 * E / (1 - nu * nu) * std::sqrt(R) * std::pow(di, 1.5));
    h.iterations += rep.iterations;
  });
  h.completed = r.completed;
  return h;
}

// Coarse, fast version of bench/contact_bench --hertz (refined figures in
// fem/CONTACT.md): 7 Tet10 cells per side, 3 uniform ones over the contact
// zone (1.25 mm), growing to a 40 mm block (a/L <= 0.025, bonded-layer
// stiffening < 3 %); the sphere tip is a level-7 icosphere cap (facet edge
// 0.1 mm: the flat facets' mean inset e^2 / 8R = 1e-4 mm is 0.4 % of the
// smallest d). Force within 5 % of Hertz at every step.
TEST(Contact, HertzSphereIndentation) {
  const HertzResult h = HertzIndentation(7, 3, 1.25, 40.0, 10.0, 0.1, 7, 2);
  ASSERT_TRUE(h.completed);
  ASSERT_EQ(h.force.size(), 2u);
  for (size_t i = 0; i < h.force.size(); ++i) {
    std::printf("hertz: d %g mm, force %g N, closed form %g N, ratio %g\n", h.d[i], h.force[i],
                h.hertz[i], h.force[i] / h.hertz[i]);
    EXPECT_NEAR(h.force[i] / h.hertz[i], 1.0, 0.05) << h.d[i];
  }
}

}  // namespace
}  // namespace cosim::fem
