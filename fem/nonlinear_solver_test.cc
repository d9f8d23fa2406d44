// The nonlinear methods (Newton, modified Newton, BFGS), the predictors and
// the convergence tests give the same answers as full Newton, and those
// answers are the closed forms; quasi-Newton factorises less often.
#include "fem/nonlinear_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "fem/contact.h"
#include "fem/mesh_gen.h"
#include "fem/reference_solutions.h"
#include "fem/solver.h"
#include "fem/test_models.h"

namespace cosim::fem {
namespace {

using test_models::MakeModel;
using test_models::NeoHookeanMaterial;

// Unit cube, Tet10, nearly incompressible (K/mu = 1e3), stretched to 1.5
// along x in 10 steps with symmetry planes: homogeneous uniaxial tension.
Model UniaxialBlock(double stretch) {
  Model model = MakeModel(UpgradeToTet10(MakeBox(3, 3, 3, 1.0, 1.0, 1.0)), NeoHookeanMaterial(1.0, 1e3));
  model.fixed = {{"xmin", {true, false, false}}, {"ymin", {false, true, false}}, {"zmin", {false, false, true}}};
  model.prescribed = {{"xmax", 0, stretch - 1.0, 0, {}}};
  return model;
}

struct Outcome {
  RunResult run;
  double force = 0;
  Eigen::VectorXd u;
};

Outcome RunWith(const Model& model, SolverOptions o, double dt) {
  o.step.dt = o.step.dt_max = dt;
  Solver solver(model, o);
  State state = State::Zero(model);
  Outcome out;
  out.run = solver.Run(&state);
  out.force = solver.ReactionOn("xmax", state).force.x();
  out.u = state.u;
  return out;
}

class MethodTest : public ::testing::TestWithParam<std::tuple<NonlinearMethod, Predictor>> {};

TEST_P(MethodTest, UniaxialTensionMatchesClosedFormAndNewton) {
  const auto [method, predictor] = GetParam();
  const double l = 1.5, mu = 1.0, K = 1e3;
  const Model model = UniaxialBlock(l);
  const Outcome newton = RunWith(model, SolverOptions{}, 0.1);
  ASSERT_TRUE(newton.run.completed) << newton.run.reason;
  SolverOptions o;
  o.newton.method = method;
  o.newton.predictor = predictor;
  const Outcome r = RunWith(model, o, 0.1);
  ASSERT_TRUE(r.run.completed) << r.run.reason;
  const reference::UniaxialNeoHookean cf = reference::SolveUniaxialNeoHookean(mu, K, l);
  const double closed = cf.sigma11 * cf.t * cf.t;  // current area of the unit square face
  EXPECT_NEAR(r.force / closed, 1.0, 1e-6);
  EXPECT_NEAR(r.force / newton.force, 1.0, 1e-7);
  EXPECT_LT((r.u - newton.u).lpNorm<Eigen::Infinity>(), 1e-7);
  if (method != NonlinearMethod::kNewton) {
    EXPECT_LT(r.run.factorizations, newton.run.factorizations / 3)
        << Name(method) << " factorised " << r.run.factorizations << " times, Newton "
        << newton.run.factorizations;
  } else {
    EXPECT_EQ(r.run.factorizations, r.run.iterations);  // one per Newton iteration
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, MethodTest,
    ::testing::Combine(::testing::Values(NonlinearMethod::kNewton, NonlinearMethod::kModifiedNewton,
                                         NonlinearMethod::kBfgs),
                       ::testing::Values(Predictor::kTangent, Predictor::kExtrapolate, Predictor::kQuadratic)),
    [](const auto& info) {
      std::string n = std::string(Name(std::get<0>(info.param))) + "_" + Name(std::get<1>(info.param));
      for (char& c : n)
        if (c == '-') c = '_';
      return n;
    });

// A rigid-body rotation of 90 degrees (attachment) is reproduced exactly by
// BFGS with the extrapolating predictor, as by Newton.
TEST(QuasiNewton, AttachedEndRotationIsExactRigidMotion) {
  Model model = MakeModel(UpgradeToTet10(MakeBox(2, 2, 4, 1.0, 1.0, 2.0)), NeoHookeanMaterial(1.0, 1e3));
  RigidAttachment bone;
  bone.name = "bone";
  bone.node_set = "zmin";
  bone.motion.center = Eigen::Vector3d(0.5, 0.5, 0.0);
  bone.motion.axis = Eigen::Vector3d::UnitX();
  bone.motion.angle_scale = M_PI / 2;
  bone.motion.angle_curve = 0;
  model.rigid = {bone};
  SolverOptions o;
  o.newton.method = NonlinearMethod::kBfgs;
  o.newton.predictor = Predictor::kExtrapolate;
  o.step.dt = o.step.dt_max = 0.05;
  Solver solver(model, o);
  State state = State::Zero(model);
  const RunResult r = solver.Run(&state);
  ASSERT_TRUE(r.completed) << r.reason;
  const Eigen::Isometry3d X_WB = RigidPoseAt(bone.motion, model, 1.0);
  double err = 0;
  for (int n = 0; n < model.mesh.NumNodes(); ++n)
    err = std::max(err, (model.mesh.nodes[n] + state.u.segment<3>(3 * n) - X_WB * model.mesh.nodes[n]).norm());
  EXPECT_LT(err, 1e-7);
}

// A body held by one attachment that accelerates uniformly (x = a t^2 / 2, steps of
// varying size): the exact solution is that rigid translation. The quadratic predictor
// reproduces a parabola exactly, so from the third step on its first iterate is the
// answer (residual at round-off, no iteration); the linear one is O(dt^2) off and iterates.
// Neither needs the full-Newton fallback: what the extrapolated attachment misses is imposed
// through the tangent (setting it outright sheared the elements at the attachment, and
// BFGS from there inverted one).
TEST(Predictors, QuadraticIsExactUnderUniformAcceleration) {
  Model model = MakeModel(UpgradeToTet10(MakeBox(2, 2, 4, 1.0, 1.0, 2.0)), NeoHookeanMaterial(1.0, 1e3));
  RigidAttachment bone;
  bone.name = "bone";
  bone.node_set = "zmin";
  model.rigid = {bone};
  auto run = [&](Predictor p) {
    SolverOptions o;
    o.newton.method = NonlinearMethod::kBfgs;
    o.newton.predictor = p;
    o.newton.tol = {1e-6, 1e-6, 0.0};  // as the co-simulation's (1e-5), a little tighter
    Solver solver(model, o);
    State state = State::Zero(model);
    std::vector<StepReport> reps;
    for (double dt : {0.1, 0.1, 0.05, 0.1, 0.2, 0.15}) {
      StepInputs in;
      const double t = state.time + dt;
      in.rigid_poses = {Eigen::Isometry3d(Eigen::Translation3d(0.3 * t * t, -0.2 * t * t, 0.5 * t * t))};
      reps.push_back(solver.Step(&state, dt, in));
      EXPECT_TRUE(reps.back().converged) << reps.back().reason;
    }
    double err = 0;
    const Eigen::Vector3d x(0.3, -0.2, 0.5);
    for (int n = 0; n < model.mesh.NumNodes(); ++n)
      err = std::max(err, (state.u.segment<3>(3 * n) - x * state.time * state.time).norm());
    EXPECT_LT(err, 1e-6 * 0.5 * 0.49) << Name(p);  // the tolerance of the last step's motion
    return reps;
  };
  const std::vector<StepReport> quad = run(Predictor::kQuadratic), lin = run(Predictor::kExtrapolate);
  for (size_t k = 2; k < quad.size(); ++k) {
    ASSERT_FALSE(quad[k].residual_history.empty());
    EXPECT_LT(quad[k].residual_history.front(), 1e-10) << "step " << k;
    EXPECT_EQ(quad[k].iterations, 0) << "step " << k;
    EXPECT_FALSE(quad[k].newton_fallback) << "step " << k;
    EXPECT_FALSE(lin[k].newton_fallback) << "step " << k;
    EXPECT_GT(lin[k].iterations, 0) << "step " << k;  // O(dt^2) off: it has to iterate
  }
}

// Implicit dynamics: BFGS gives the same trajectory as Newton (the step load
// on an elastic bar of fem/solver_test.cc).
TEST(QuasiNewton, DynamicStepLoadTrajectoryMatchesNewton) {
  const double L = 10.0, mu = 1.0, rho = 1e-9;
  Model model = MakeModel(UpgradeToTet10(MakeBox(1, 1, 10, 1.0, 1.0, L)),
                          NeoHookeanMaterial(mu, 2.0 / 3.0 * mu, rho));
  model.fixed = {{"zmin", {false, false, true}}, {"xmin", {true, false, false}}, {"ymin", {false, true, false}}};
  model.surface_loads = {{"zmax", Eigen::Vector3d(0, 0, 2e-4), 0.0, -1}};
  const double T = 4 * L / std::sqrt(2 * mu / rho);
  auto run = [&](NonlinearMethod m) {
    SolverOptions o;
    o.analysis = Analysis::kDynamic;
    o.newton.method = m;
    o.step.end_time = 0.3 * T;
    o.step.dt = o.step.dt_max = T / 200;
    Solver solver(model, o);
    State state = State::Zero(model);
    std::vector<double> tip;
    const int node = model.mesh.node_sets.at("zmax").front();
    const RunResult r = solver.Run(&state, [&](const State& s, const StepReport&) { tip.push_back(s.u(3 * node + 2)); });
    EXPECT_TRUE(r.completed) << r.reason;
    return std::make_pair(tip, r.factorizations);
  };
  const auto [newton, fn] = run(NonlinearMethod::kNewton);
  const auto [bfgs, fb] = run(NonlinearMethod::kBfgs);
  ASSERT_EQ(newton.size(), bfgs.size());
  double peak = 0, diff = 0;
  for (size_t k = 0; k < newton.size(); ++k) {
    peak = std::max(peak, std::abs(newton[k]));
    diff = std::max(diff, std::abs(newton[k] - bfgs[k]));
  }
  EXPECT_LT(diff, 1e-6 * peak);
  EXPECT_LT(fb, fn);  // dt constant: one factorisation serves many steps
}

// Frictionless contact (augmented Lagrangian, rigid plane) under BFGS: same
// contact force and displacements as Newton.
TEST(QuasiNewton, ContactProblemMatchesNewton) {
  auto run = [](NonlinearMethod m) {
    Model model = MakeModel(MakeBox(3, 3, 2, 2.0, 2.0, 1.0), NeoHookeanMaterial(1.0, 10.0));
    model.fixed = {{"zmax", {true, true, false}}};
    model.prescribed = {{"zmax", 2, -0.1, 0, {}}};
    Contact contact(model);
    const int s = contact.AddRigidSurface(MakePlaneSurface({1, 1, 0}, {0, 0, 1}, 3.0, 2));
    ContactPairParams p;
    p.name = "floor";
    p.slave_facet_set = "zmin";
    p.master_rigid = s;
    p.augmented = true;
    p.tolerance = 1e-6;
    contact.AddPair(p);
    SolverOptions o;
    o.newton.method = m;
    o.step.dt = o.step.dt_max = 0.25;
    Solver solver(model, o);
    solver.AddContributor(&contact);
    State state = State::Zero(model);
    const RunResult r = solver.Run(&state);
    EXPECT_TRUE(r.completed) << r.reason;
    return std::make_pair(contact.PairReports()[0].force, state.u);
  };
  const auto [fn, un] = run(NonlinearMethod::kNewton);
  const auto [fb, ub] = run(NonlinearMethod::kBfgs);
  EXPECT_GT(std::abs(fn.z()), 1e-3);
  EXPECT_LT((fn - fb).norm(), 1e-6 * fn.norm());
  EXPECT_LT((un - ub).lpNorm<Eigen::Infinity>(), 1e-7);
}

// FEBio-style energy criterion alone: the answer within its tolerance, in
// no more iterations than the default residual + displacement test.
TEST(Convergence, EnergyCriterionAloneGivesTheAnswer) {
  const Model model = UniaxialBlock(1.3);
  const Outcome ref = RunWith(model, SolverOptions{}, 0.1);
  SolverOptions o;
  o.newton.tol.residual_tol = 0;
  o.newton.tol.displacement_tol = 0;
  o.newton.tol.energy_tol = 1e-10;
  const Outcome e = RunWith(model, o, 0.1);
  ASSERT_TRUE(e.run.completed) << e.run.reason;
  EXPECT_NEAR(e.force / ref.force, 1.0, 1e-6);
  EXPECT_LE(e.run.iterations, ref.run.iterations);
}

TEST(SolverOptionsTest, OutOfRangeValuesAreRefusedByName) {
  auto refused = [](auto edit, const std::string& field) {
    SolverOptions o;
    edit(o);
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused([](SolverOptions& o) { o.step.cutback = 1.0; }, "cutback"));
  EXPECT_TRUE(refused([](SolverOptions& o) { o.step.cutback = 0.0; }, "cutback"));
  EXPECT_TRUE(refused([](SolverOptions& o) { o.step.growth = 0.5; }, "growth"));
  EXPECT_TRUE(refused([](SolverOptions& o) { o.step.dt = std::nan(""); }, "dt"));
  EXPECT_TRUE(refused([](SolverOptions& o) { o.newton.tol.residual_tol = 0; }, "residual_tol and energy_tol"));
  EXPECT_TRUE(refused([](SolverOptions& o) { o.newton.max_condition = 1; }, "max_condition"));
  EXPECT_TRUE(refused([](SolverOptions& o) { o.linear.ordering = "nd"; }, "ordering"));
  EXPECT_TRUE(refused([](SolverOptions& o) { o.newmark.gamma = 0.4; }, "gamma"));
  // And the solver refuses them at construction, unknown backends too.
  const Model model = UniaxialBlock(1.1);
  SolverOptions o;
  o.step.cutback = 1.5;
  EXPECT_THROW(Solver(model, o), std::invalid_argument);
  SolverOptions b;
  b.linear.backend = "no-such-solver";
  try {
    Solver s(model, b);
    ADD_FAILURE() << "unknown backend accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cholmod"), std::string::npos) << e.what();  // lists the known ones
  }
}

TEST(StepInputsTest, WrongSizesAndNonFinitePosesAreErrors) {
  Model model = UniaxialBlock(1.1);
  RigidAttachment a;
  a.name = "end";
  a.node_set = "xmax";
  model.prescribed.clear();
  model.rigid = {a};
  Solver solver(model);
  State state = State::Zero(model);
  StepInputs two_poses;
  two_poses.rigid_poses = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  EXPECT_THROW(solver.Step(&state, 0.1, two_poses), std::invalid_argument);
  StepInputs act;
  act.region_activation = {0.5, 0.5};  // the mesh has one region
  EXPECT_THROW(solver.Step(&state, 0.1, act), std::invalid_argument);
  StepInputs nan_pose;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().x() = std::nan("");
  nan_pose.rigid_poses = {X};
  EXPECT_THROW(solver.Step(&state, 0.1, nan_pose), std::invalid_argument);
  EXPECT_EQ(state.time, 0.0);  // untouched
  EXPECT_THROW(solver.ReactionOn("no-such-set", state), std::invalid_argument);
}

// The applied inputs are recorded in the state (co-simulation outputs read
// them instead of re-deriving activation from the model's curves).
TEST(StepInputsTest, AppliedActivationIsRecordedInTheState) {
  const Model model = UniaxialBlock(1.1);
  Solver solver(model);
  State state = State::Zero(model);
  StepInputs in;
  in.region_activation = {0.37};
  const StepReport rep = solver.Step(&state, 0.1, in);
  ASSERT_TRUE(rep.converged) << rep.reason;
  ASSERT_EQ(state.region_activation.size(), 1u);
  EXPECT_DOUBLE_EQ(state.region_activation[0], 0.37);
  EXPECT_DOUBLE_EQ(solver.AppliedElementActivation(state)[0], 0.37);
  EXPECT_DOUBLE_EQ(solver.ElementActivation(state.time, {})[0], 0.0);  // the model's own curves
}

}  // namespace
}  // namespace cosim::fem
