// Solver verification against closed-form solutions: nonlinear patch test,
// nearly incompressible uniaxial stretch, rigid rotation of an attached end,
// moment equilibrium in torsion, dynamic amplification of a step load, and
// the failure report for an impossible step.
#include "fem/solver.h"
#include "fem/test_models.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "fem/mesh_gen.h"
#include "fem/reference_solutions.h"

namespace cosim::fem {
namespace {

using test_models::MakeModel;
using test_models::NeoHookeanMaterial;

std::vector<int> BoundaryNodes(const Mesh& mesh) {
  std::vector<int> nodes;
  for (const Facet& f : BoundaryFacets(mesh))
    for (int k = 0; k < f.num_nodes; ++k) nodes.push_back(f.nodes[k]);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

// Nonlinear patch test: a homogeneous deformation x = F X imposed on the
// boundary of a distorted mesh is reproduced exactly in the interior.
TEST(SolverTest, PatchTestReproducesHomogeneousDeformation) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    Mesh mesh = MakeMappedBox(3, 3, 3, [](const Eigen::Vector3d& s) {
      // Distort the interior (boundary faces stay planar).
      const double b = std::sin(M_PI * s(0)) * std::sin(M_PI * s(1)) * std::sin(M_PI * s(2));
      return Eigen::Vector3d(s(0) + 0.08 * b, s(1) - 0.05 * b, s(2) + 0.06 * b);
    });
    if (type == ElementType::kTet10) mesh = UpgradeToTet10(mesh);
    Eigen::Matrix3d F;
    F << 1.3, 0.1, 0.05, -0.05, 0.9, 0.1, 0.02, 0.08, 0.95;
    const std::vector<int> bnodes = BoundaryNodes(mesh);
    mesh.node_sets["boundary"] = bnodes;
    Model model = MakeModel(mesh, NeoHookeanMaterial(1.0, 10.0));
    for (int d = 0; d < 3; ++d) {
      PrescribedBc bc{"boundary", d, 1.0, 0, {}};
      for (int n : bnodes) bc.node_values.push_back(((F - Eigen::Matrix3d::Identity()) * model.mesh.nodes[n])(d));
      model.prescribed.push_back(bc);
    }
    SolverOptions options;
    options.step.dt = options.step.dt_max = 0.25;
    Solver solver(model, options);
    State state = State::Zero(model);
    const RunResult r = solver.Run(&state);
    ASSERT_TRUE(r.completed) << r.reason;
    double err = 0;
    for (int n = 0; n < model.mesh.NumNodes(); ++n)
      err = std::max(err, (state.u.segment<3>(3 * n) - (F - Eigen::Matrix3d::Identity()) * model.mesh.nodes[n]).norm());
    EXPECT_LT(err, 1e-9) << "element type " << int(type);
  }
}

// Homogeneous uniaxial stretch against fem/reference_solutions.h.
TEST(SolverTest, NearlyIncompressibleUniaxialMatchesClosedForm) {
  const double mu = 1.0, K = 1e4, l = 1.5;  // K/mu = 1e4
  Mesh mesh = UpgradeToTet10(MakeBox(2, 2, 2, 1.0, 1.0, 1.0));
  Model model = MakeModel(mesh, NeoHookeanMaterial(mu, K));
  model.fixed = {{"xmin", {true, false, false}}, {"ymin", {false, true, false}}, {"zmin", {false, false, true}}};
  model.prescribed = {{"xmax", 0, l - 1.0, 0, {}}};
  SolverOptions options;
  options.step.dt = options.step.dt_max = 0.1;
  Solver solver(model, options);
  State state = State::Zero(model);
  const RunResult r = solver.Run(&state);
  ASSERT_TRUE(r.completed) << r.reason;
  const reference::UniaxialNeoHookean cf = reference::SolveUniaxialNeoHookean(mu, K, l);
  const Reaction rx = solver.ReactionOn("xmax", state);
  const double force_closed = cf.sigma11 * cf.t * cf.t;  // current area of the unit square
  EXPECT_NEAR(rx.force.x() / force_closed, 1.0, 1e-6);
  EXPECT_NEAR(std::abs(cf.J - 1.0), 0.0, 1e-3);
  // Lateral contraction of the corner node.
  const int corner = model.mesh.node_sets.at("ymax").front();
  EXPECT_NEAR(1.0 + state.u(3 * corner + 1), cf.t, 1e-6);
  // Every element's dilatation equals the closed-form J.
  Eigen::Vector3d X[10], ue[10];
  for (int e = 0; e < model.mesh.NumElements(); ++e) {
    const ElementFields f = ComputeElementFields(solver.assembler().MakeInput(e, state.u, 0.0, X, ue));
    EXPECT_NEAR(f.J, cf.J, 1e-8);
    EXPECT_NEAR(f.cauchy(0, 0), cf.sigma11, 1e-6 * cf.sigma11);
  }
  // The incompressible limit sigma = mu (l^2 - 1/l) is approached to O(mu/K).
  EXPECT_NEAR(cf.sigma11 / (mu * (l * l - 1 / l)), 1.0, 1e-3);
}

// Viscous stabilisation of static steps (NewtonOptions::stabilization_time):
// the damping force (tau_s/dt) D (u - u_n) makes the answer lag the static one
// by O(tau_s) while the load moves (first order: ten times smaller tau_s, ten
// times smaller lag and dissipated energy), and it vanishes once the load is
// held: the state relaxes to the static equilibrium (closed form).
TEST(SolverTest, ViscousStabilizationIsFirstOrderAndRelaxesToEquilibrium) {
  const double mu = 1.0, K = 1e3, l = 1.3;
  Model model = MakeModel(UpgradeToTet10(MakeBox(2, 2, 2, 1.0, 1.0, 1.0)), NeoHookeanMaterial(mu, K));
  model.fixed = {{"xmin", {true, false, false}}, {"ymin", {false, true, false}}, {"zmin", {false, false, true}}};
  model.curves = {LoadCurve{"ramp_hold", {0.0, 1.0, 10.0}, {0.0, 1.0, 1.0}}};
  model.prescribed = {{"xmax", 0, l - 1.0, 0, {}}};
  const reference::UniaxialNeoHookean cf = reference::SolveUniaxialNeoHookean(mu, K, l);
  const double f_static = cf.sigma11 * cf.t * cf.t;
  struct Out {
    double lag_end_of_ramp, dissipated, error_after_hold;
  };
  auto run = [&](double tau) {
    SolverOptions options;
    options.newton.stabilization_time = tau;
    options.newton.tol.residual_tol = 1e-10;
    Solver solver(model, options);
    State state = State::Zero(model);
    Out o{0, 0, 0};
    for (int k = 0; k < 20; ++k) {  // ramp, dt = 0.05
      const StepReport r = solver.Step(&state, 0.05);
      EXPECT_TRUE(r.converged) << r.reason;
      EXPECT_GE(r.stabilization_energy, 0.0);
      if (tau == 0) EXPECT_EQ(r.stabilization_energy, 0.0);
      o.dissipated += r.stabilization_energy;
    }
    EXPECT_NEAR(state.time, 1.0, 1e-12);
    o.lag_end_of_ramp = std::abs(solver.ReactionOn("xmax", state).force.x() / f_static - 1.0);
    for (int k = 0; k < 30; ++k) {  // hold, dt = 0.25
      const StepReport r = solver.Step(&state, 0.25);
      EXPECT_TRUE(r.converged) << r.reason;
    }
    o.error_after_hold = std::abs(solver.ReactionOn("xmax", state).force.x() / f_static - 1.0);
    return o;
  };
  const Out off = run(0.0), a = run(1e-3), b = run(1e-4);
  EXPECT_LT(off.lag_end_of_ramp, 1e-8);
  EXPECT_EQ(off.dissipated, 0.0);
  // The lag and the dissipated energy are first order in tau_s.
  ASSERT_GT(a.lag_end_of_ramp, 1e-6) << "the stabilisation has no effect";
  EXPECT_NEAR(a.lag_end_of_ramp / b.lag_end_of_ramp, 10.0, 1.0);
  ASSERT_GT(a.dissipated, 0.0);
  EXPECT_NEAR(a.dissipated / b.dissipated, 10.0, 1.0);
  // Held, the viscous force decays: the static reaction is recovered.
  EXPECT_LT(a.error_after_hold, 1e-8);
  EXPECT_LT(b.error_after_hold, 1e-8);
}

// A step that holds a pose prescribes round-off (1e-14 mm, as X p - p of an
// identity pose gives): with the relative displacement test on it must still
// converge (|u| ~ 0 made |update| <= tol |u| unreachable; the trial runner's
// isometric run at q_ref failed every step that way).
TEST(SolverTest, RoundOffPrescribedMotionConvergesWithTheDisplacementTest) {
  Model model = MakeModel(UpgradeToTet10(MakeBox(2, 2, 2, 1.0, 1.0, 1.0)), NeoHookeanMaterial(1.0, 1e3));
  model.fixed = {{"xmin", {true, true, true}}};
  model.prescribed = {{"xmax", 0, 1e-14, 0, {}}};
  SolverOptions options;
  options.newton.tol.residual_tol = 1e-5;
  options.newton.tol.displacement_tol = 1e-5;
  Solver solver(model, options);
  State state = State::Zero(model);
  const StepReport r = solver.Step(&state, 1.0);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LT(state.u.norm(), 1e-12);
}

// An end attached to a rigid body rotating by 90 degrees: with the other end
// free the whole block must follow the rigid motion exactly (no stress).
TEST(SolverTest, AttachedEndRotated90DegreesIsExactRigidMotion) {
  Mesh mesh = UpgradeToTet10(MakeBox(2, 2, 4, 1.0, 1.0, 2.0));
  Model model = MakeModel(mesh, NeoHookeanMaterial(1.0, 1e3));
  RigidAttachment bone;
  bone.name = "bone";
  bone.node_set = "zmin";
  bone.motion.center = Eigen::Vector3d(0.5, 0.5, 0.0);
  bone.motion.axis = Eigen::Vector3d::UnitX();
  bone.motion.angle_scale = M_PI / 2;
  bone.motion.angle_curve = 0;
  bone.motion.translation = Eigen::Vector3d(1.0, 2.0, 3.0);
  bone.motion.translation_curve = {0, 0, 0};
  model.rigid = {bone};
  SolverOptions options;
  options.step.dt = options.step.dt_max = 0.1;
  Solver solver(model, options);
  State state = State::Zero(model);
  const RunResult r = solver.Run(&state);
  ASSERT_TRUE(r.completed) << r.reason;
  const Eigen::Isometry3d X_WB = RigidPoseAt(bone.motion, model, 1.0);
  double err = 0;
  for (int n = 0; n < model.mesh.NumNodes(); ++n)
    err = std::max(err, (model.mesh.nodes[n] + state.u.segment<3>(3 * n) - X_WB * model.mesh.nodes[n]).norm());
  EXPECT_LT(err, 1e-8);
  EXPECT_LT(solver.ReactionOn("zmin", state).force.norm(), 1e-8);
}

// Twisting one end by 90 degrees with the other clamped: reactions of the two
// ends are in equilibrium (force and moment sum to zero).
TEST(SolverTest, TorsionReactionsAreInEquilibrium) {
  Mesh mesh = UpgradeToTet10(MakeBox(2, 2, 4, 1.0, 1.0, 3.0));
  Model model = MakeModel(mesh, NeoHookeanMaterial(1.0, 1e3));
  model.fixed = {{"zmin", {true, true, true}}};
  RigidAttachment top;
  top.name = "top";
  top.node_set = "zmax";
  top.motion.center = Eigen::Vector3d(0.5, 0.5, 3.0);
  top.motion.axis = Eigen::Vector3d::UnitZ();
  top.motion.angle_scale = M_PI / 2;
  top.motion.angle_curve = 0;
  model.rigid = {top};
  SolverOptions options;
  options.step.dt = options.step.dt_max = 0.1;
  Solver solver(model, options);
  State state = State::Zero(model);
  const RunResult r = solver.Run(&state);
  ASSERT_TRUE(r.completed) << r.reason;
  const Eigen::Vector3d p(0.5, 0.5, 1.5);
  const Reaction a = solver.ReactionOn("zmin", state, p), b = solver.ReactionOn("zmax", state, p);
  EXPECT_GT(std::abs(b.moment.z()), 1e-2);
  EXPECT_LT((a.force + b.force).norm(), 1e-7 * (1 + b.force.norm()));
  EXPECT_LT((a.moment + b.moment).norm(), 1e-7 * std::abs(b.moment.z()));
}

// A suddenly applied constant end load on an elastic bar: the end displacement
// peaks at twice the static value (d'Alembert wave solution, undamped).
TEST(SolverTest, DynamicStepLoadOvershootsToTwiceStatic) {
  const double L = 10.0, mu = 1.0, rho = 1e-9;
  Mesh mesh = UpgradeToTet10(MakeBox(1, 1, 10, 1.0, 1.0, L));
  Material mat = NeoHookeanMaterial(mu, 2.0 / 3.0 * mu, rho);  // K = 2mu/3: Poisson ratio 0
  Model model = MakeModel(mesh, mat);
  model.fixed = {{"zmin", {false, false, true}}, {"xmin", {true, false, false}}, {"ymin", {false, true, false}}};
  const double E = 2 * mu;  // nu = 0
  const double stress = 1e-4 * E;
  model.surface_loads = {{"zmax", Eigen::Vector3d(0, 0, stress), 0.0, -1}};
  const double c = std::sqrt(E / rho), T = 4 * L / c;  // fundamental period
  SolverOptions options;
  options.analysis = Analysis::kDynamic;
  options.step.end_time = 0.6 * T;
  options.step.dt = options.step.dt_max = T / 400;
  Solver solver(model, options);
  State state = State::Zero(model);
  const int tip = model.mesh.node_sets.at("zmax").front();
  double peak = 0;
  const RunResult r = solver.Run(&state, [&](const State& s, const StepReport&) {
    peak = std::max(peak, s.u(3 * tip + 2));
  });
  ASSERT_TRUE(r.completed) << r.reason;
  const double u_static = stress / E * L;
  EXPECT_NEAR(peak / u_static, 2.0, 0.04);
}

TEST(SolverTest, ImpossibleStepReportsFailureAndKeepsState) {
  Mesh mesh = MakeBox(1, 1, 1, 1.0, 1.0, 1.0);
  Model model = MakeModel(mesh, NeoHookeanMaterial(1.0, 10.0));
  model.fixed = {{"zmin", {true, true, true}}};
  model.prescribed = {{"zmax", 2, -3.0, 0, {}}};  // push the top through the bottom
  SolverOptions options;
  options.step.dt = options.step.dt_max = 1.0;
  options.step.dt_min = 0.3;
  Solver solver(model, options);
  State state = State::Zero(model);
  const RunResult r = solver.Run(&state);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.reason.find("dt_min"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.last_failure.reason.empty());
  EXPECT_TRUE(state.u.allFinite());
}

}  // namespace
}  // namespace cosim::fem
