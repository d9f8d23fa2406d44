// The co-simulation loop on a simple muscle: a cylinder (tendon - belly -
// tendon, fibres along its axis) between two rigid bodies.
//  * Bone motions given in ground (metres) through a registration reach the
//    FE attachments in millimetres: the attached ends follow them exactly and
//    the end-to-end stretch is the closed form of the prescribed motion.
//  * Activation from a step excitation equals CVODE integrated alone at the
//    same times, and reaches the FE elements of the belly only.
//  * Cut-back sub-steps (with contact and activation dynamics restored on
//    failure) end where small fixed steps end.
//  * The embedding API (poses and activations supplied by the caller)
//    reproduces the function-driven run.
#include "coupling/co_simulation.h"

#include <cstdio>
#include <gtest/gtest.h>

#include <cmath>

#include "fem/frames.h"
#include "fem/mesh_gen.h"

namespace cosim::coupling {
namespace {

constexpr double kLength = 20.0;  // [mm]

// Cylinder r = 2 mm, L = 20 mm along z, Tet10; regions: 0 "belly" (5 < z <
// 15), 1 "tendon"; fibres along z; origin = zmin, insertion = zmax, both
// attached to rigid bodies (attachment 0: origin bone, 1: insertion bone).
fem::Model Spindle(double tau_max) {
  fem::Model m;
  m.mesh = fem::UpgradeToTet10(fem::MakeCylinder(3, 8, 2.0, kLength));
  m.mesh.region_names = {"belly", "tendon"};
  m.mesh.element_region.assign(m.mesh.NumElements(), 1);
  for (int e = 0; e < m.mesh.NumElements(); ++e) {
    double z = 0;
    for (int k = 0; k < 4; ++k) z += m.mesh.nodes[m.mesh.Element(e)[k]].z() / 4;
    if (z > 5 && z < 15) m.mesh.element_region[e] = 0;
  }
  m.mesh.element_fiber.assign(m.mesh.NumElements(), Eigen::Vector3d::UnitZ());
  fem::Material muscle;
  muscle.name = "muscle";
  muscle.parts = {fem::NeoHookean{0.05}, fem::HgoFiber{0.1, 1.0}};
  if (tau_max > 0) {
    fem::ActiveFiber a;
    a.law.tau_max = tau_max;
    muscle.parts.push_back(a);
  }
  muscle.volumetric.K = 50;
  fem::Material tendon;
  tendon.name = "tendon";
  tendon.parts = {fem::NeoHookean{0.5}};
  tendon.volumetric.K = 500;
  m.materials = {muscle, tendon};
  m.region_material = {0, 1};
  m.rigid = {fem::RigidAttachment{"origin", "zmin", {}}, fem::RigidAttachment{"insertion", "zmax", {}}};
  return m;
}

// Model frame -> ground: axes permuted as BodyParts3D -> OpenSim, offset [m].
Eigen::Isometry3d RegistrationGF() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 0, -1, 0, 0, 0, 1, -1, 0, 0;
  X.translation() = Eigen::Vector3d(0.1, -1.3, 0.02);
  return X;
}

Eigen::Vector3d Centroid(const fem::Model& m, const std::string& set, const Eigen::VectorXd& u) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const auto& nodes = m.mesh.node_sets.at(set);
  for (int n : nodes) c += m.mesh.nodes[n] + (u.size() ? u.segment<3>(3 * n).eval() : Eigen::Vector3d::Zero());
  return c / nodes.size();
}

fem::SolverOptions Options() {
  fem::SolverOptions o;
  o.newton.method = fem::NonlinearMethod::kBfgs;
  o.newton.predictor = fem::Predictor::kExtrapolate;
  return o;
}

std::vector<BoneChannel> Bones() { return {{"origin_bone", {0}, {}}, {"insertion_bone", {1}, {}}}; }
std::vector<MuscleChannel> Muscles() { return {{"muscle", {0}}}; }

// Ground poses [m] of the two bones: the origin bone stays; the insertion
// bone moves along the muscle's axis (ground -X for model +z) by d(t) mm and
// turns about that axis by 20 t^2 degrees (a twist).
struct Motion {
  Eigen::Isometry3d X_GF = RegistrationGF();
  Eigen::Isometry3d ref_A = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d ref_B = Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.1, -0.2));
  double twist_deg = 20.0;  // at t = 1
  static double Elongation(double t) { return 6.0 * std::sin(M_PI * t / 2); }  // [mm]
  std::vector<Eigen::Isometry3d> Ground(double t) const {
    const Eigen::Vector3d axis_G = X_GF.linear() * Eigen::Vector3d::UnitZ();  // muscle axis in ground
    Eigen::Isometry3d A = ref_A;
    Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
    // Twist about the muscle axis through the insertion's reference centre.
    const Eigen::Vector3d c_G = X_GF * (1e-3 * Eigen::Vector3d(0, 0, kLength));
    B.translate(c_G + 1e-3 * Elongation(t) * axis_G);
    B.rotate(Eigen::AngleAxisd(twist_deg * M_PI / 180 * t * t, axis_G));
    B.translate(-c_G);
    return {A, B * ref_B};
  }
  std::vector<Eigen::Isometry3d> ModelFrame(double t) const {
    const std::vector<Eigen::Isometry3d> g = Ground(t);
    return {fem::ModelFrameMotion(g[0], ref_A, X_GF), fem::ModelFrameMotion(g[1], ref_B, X_GF)};
  }
};

TEST(CoSimulation, BoneMotionInGroundMovesTheAttachmentsExactly) {
  const fem::Model model = Spindle(0.0);
  fem::Solver solver(model, Options());
  const Motion motion;
  FunctionPoses poses(2, [&](double t) { return motion.ModelFrame(t); });
  CoSimulation loop(&solver, nullptr, Bones(), Muscles(), &poses, nullptr, fem::State::Zero(model));
  const Eigen::Vector3d a0 = Centroid(model, "zmin", {}), b0 = Centroid(model, "zmax", {});
  for (int k = 1; k <= 10; ++k) {
    const double t = 0.1 * k;
    const CoStepReport r = loop.Advance(t);
    ASSERT_TRUE(r.converged) << r.reason;
    const Eigen::VectorXd& u = loop.state().u;
    // Closed form: the end-to-end stretch of the prescribed motion.
    const double stretch = (Centroid(model, "zmax", u) - Centroid(model, "zmin", u)).norm() / (b0 - a0).norm();
    EXPECT_NEAR(stretch, 1.0 + Motion::Elongation(t) / kLength, 1e-12) << t;
    // Every attached node is where the bone put it (ground -> model frame, m -> mm).
    const Eigen::Isometry3d M = fem::ModelFrameMotion(motion.Ground(t)[1], motion.ref_B, motion.X_GF);
    double err = 0;
    for (int n : model.mesh.node_sets.at("zmax"))
      err = std::max(err, (model.mesh.nodes[n] + u.segment<3>(3 * n) - M * model.mesh.nodes[n]).norm());
    EXPECT_LT(err, 1e-12);
    EXPECT_LT(loop.state().u.segment<3>(3 * model.mesh.node_sets.at("zmin")[0]).norm(), 1e-15);
  }
  // The model-frame motion is the conversion of the ground motion: the
  // insertion's translation in mm equals the ground elongation along the axis.
  const Eigen::Isometry3d M = fem::ModelFrameMotion(motion.Ground(1.0)[1], motion.ref_B, motion.X_GF);
  EXPECT_NEAR((M * Eigen::Vector3d(0, 0, kLength) - Eigen::Vector3d(0, 0, kLength)).z(), Motion::Elongation(1.0),
              1e-12);
}

// Thelen first-order dynamics (tau_act = 15 ms) after an excitation step
// u: 0 -> 1 at t_s, from a_min: da/dt = (1 - a) / (tau (0.5 + 1.5 a)), so
// tau [1.5 (a0 - a) - 2 ln((1 - a) / (1 - a0))] = t - t_s; a(t) by bisection.
double ThelenStepActivation(double t, double t_s, double tau, double a0) {
  if (t <= t_s) return a0;
  double lo = a0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.5 * (lo + hi);
    const double ta = tau * (1.5 * (a0 - a) - 2 * std::log((1 - a) / (1 - a0)));
    (ta < t - t_s ? lo : hi) = a;
  }
  return 0.5 * (lo + hi);
}

TEST(CoSimulation, ActivationEqualsCvodeAloneAndDrivesTheBellyOnly) {
  const fem::Model model = Spindle(0.05);
  fem::Solver solver(model, Options());
  MuscleActivation ma;
  ma.name = "muscle";
  auto step = [](double t) { return t < 0.05 ? 0.0 : 1.0; };
  CvodeActivation act(ActivationIntegrator({ma}, {step}, 0.0));
  ActivationIntegrator alone({ma}, {step}, 0.0);
  const Motion motion;
  FunctionPoses poses(2, [&](double) { return motion.ModelFrame(0.0); });  // held at rest: isometric
  CoSimulation loop(&solver, nullptr, Bones(), Muscles(), &poses, &act, fem::State::Zero(model));
  const ThelenActivation th;
  double force_before = 0;
  for (int k = 1; k <= 20; ++k) {
    const double t = 0.01 * k;
    const CoStepReport r = loop.Advance(t);
    ASSERT_TRUE(r.converged) << r.reason;
    alone.Advance(alone.Time(), t);
    const double a = loop.activation()[0];
    EXPECT_NEAR(a, alone.Activation(0), 1e-7) << t;  // CVODE alone (one history, not restarted)
    EXPECT_NEAR(a, ThelenStepActivation(t, 0.05, th.tau_act_s, th.a_min), 1e-6) << t;  // closed form
    const std::vector<double> ea = solver.AppliedElementActivation(loop.state());
    for (int e = 0; e < model.mesh.NumElements(); ++e)
      EXPECT_EQ(ea[e], model.mesh.element_region[e] == 0 ? a : 0.0);
    if (k == 4) force_before = solver.ReactionOn("zmax", loop.state()).force.norm();
  }
  EXPECT_GT(loop.activation()[0], 0.9);
  // Before the excitation the belly barely pulls (a_min); activated, it does.
  EXPECT_LT(force_before, 1e-3);
  EXPECT_GT(solver.ReactionOn("zmax", loop.state()).force.norm(), 0.1);
}

// With few Newton iterations allowed, 0.2 s steps fail and are cut back;
// the end state (a static equilibrium: it does not depend on the path) equals
// that of 0.025 s steps from the start to the solver's tolerance. Contact
// (a rigid plate pressing the belly, augmented Lagrangian) and CVODE are
// both restored after each failed attempt.
TEST(CoSimulation, CutBackSubStepsEndWhereSmallFixedStepsEnd) {
  auto run = [](double dt, int* failures, bool carry = true) {
    const fem::Model model = Spindle(0.05);
    fem::SolverOptions o;  // full Newton, few iterations
    o.newton.max_iterations = 6;
    fem::Solver solver(model, o);
    fem::Contact contact(model);
    // A rigid ball (r = 5 mm) 0.2 mm off the belly, pushed 0.6 mm towards the
    // axis by its own pose channel (a third body): contact from t = 1/3 on.
    const int plate = contact.AddRigidSurface(fem::MakeSphereSurface({7.2, 0, 10}, 5.0, 3));
    fem::ContactPairParams p;
    p.name = "plate";
    p.slave_facet_set = "xmax";
    p.master_rigid = plate;
    p.augmented = false;  // penalty: the end state does not depend on the path
    contact.AddPair(p);
    solver.AddContributor(&contact);
    MuscleActivation ma;
    ma.name = "muscle";
    CvodeActivation act(ActivationIntegrator({ma}, {[](double t) { return std::min(1.0, 2 * t); }}, 0.0));
    Motion motion;
    motion.twist_deg = 0;  // stretched along the axis only
    FunctionPoses poses(3, [&](double t) {
      std::vector<Eigen::Isometry3d> m = motion.ModelFrame(t);
      m.push_back(Eigen::Isometry3d(Eigen::Translation3d(-0.6 * t, 0, 0)));
      return m;
    });
    std::vector<BoneChannel> bones = Bones();
    bones.push_back({"indenter", {}, {plate}});
    CoSimOptions co;
    co.carry_substep = carry;
    CoSimulation loop(&solver, &contact, bones, Muscles(), &poses, &act, fem::State::Zero(model), co);
    *failures = 0;
    for (double t = dt; t < 1.0 + 1e-9; t += dt) {
      const CoStepReport r = loop.Advance(std::min(t, 1.0));
      EXPECT_TRUE(r.converged) << r.reason;
      *failures += r.failed_attempts;
    }
    EXPECT_GT(std::abs(contact.PairReports()[0].force.x()), 1e-3);  // the plate pushes
    return std::make_pair(loop.state().u, loop.activation()[0]);
  };
  int f_big = 0, f_small = 0;
  const auto [u_big, a_big] = run(0.2, &f_big);
  const auto [u_small, a_small] = run(0.025, &f_small);
  EXPECT_GT(f_big, 0);    // the big steps were cut back
  EXPECT_EQ(f_small, 0);  // the small ones were not
  EXPECT_LT((u_big - u_small).lpNorm<Eigen::Infinity>(), 1e-6 * u_small.lpNorm<Eigen::Infinity>());
  EXPECT_NEAR(a_big, a_small, 1e-6);  // CVODE restarted at the sub-step starts, tolerance 1e-8
  // Without carrying the sub-step over, every big step starts whole again:
  // the same end state (the number of failed attempts differs: printed).
  int f_fresh = 0;
  const auto [u_fresh, a_fresh] = run(0.2, &f_fresh, false);
  EXPECT_LT((u_fresh - u_small).lpNorm<Eigen::Infinity>(), 1e-6 * u_small.lpNorm<Eigen::Infinity>());
  EXPECT_NEAR(a_fresh, a_small, 1e-6);
  std::printf("cut-backs with dt = 0.2: %d carrying the sub-step over, %d starting whole\n", f_big, f_fresh);
}

// A failed attempt leaves no trace: the FE state, the contact history
// (augmented-Lagrangian multipliers, active sets) and the activation dynamics
// are restored, so a step that failed once and was cut into two halves ends
// where the two halves taken directly end (to the rounding of the times).
TEST(CoSimulation, AFailedAttemptLeavesNoTrace) {
  struct Run {
    fem::Model model = Spindle(0.05);
    fem::Solver solver{model, fem::SolverOptions{}};  // full Newton: no factorisation kept
    fem::Contact contact{model};
    MuscleActivation ma;
    std::unique_ptr<CvodeActivation> act;
    std::unique_ptr<FunctionPoses> poses;
    std::unique_ptr<CoSimulation> loop;
    int wild_calls = 0;  // poses that invert elements, handed out once
    Run() {
      const int ball = contact.AddRigidSurface(fem::MakeSphereSurface({7.2, 0, 10}, 5.0, 3));
      fem::ContactPairParams p;
      p.name = "ball";
      p.slave_facet_set = "xmax";
      p.master_rigid = ball;
      p.augmented = true;
      contact.AddPair(p);
      solver.AddContributor(&contact);
      ma.name = "muscle";
      act = std::make_unique<CvodeActivation>(
          ActivationIntegrator({ma}, {[](double t) { return std::min(1.0, 2 * t); }}, 0.0));
      poses = std::make_unique<FunctionPoses>(3, [this](double t) {
        Motion motion;
        motion.twist_deg = 0;
        std::vector<Eigen::Isometry3d> m = motion.ModelFrame(t);
        m.push_back(Eigen::Isometry3d(Eigen::Translation3d(-1.2 * t, 0, 0)));
        if (wild_calls > 0) {
          --wild_calls;
          m[1] = Eigen::Isometry3d(Eigen::Translation3d(0, 0, -30));  // through the origin
        }
        return m;
      });
      std::vector<BoneChannel> bones = Bones();
      bones.push_back({"ball", {}, {ball}});
      loop = std::make_unique<CoSimulation>(&solver, &contact, bones, Muscles(), poses.get(), act.get(),
                                            fem::State::Zero(model));
    }
  };
  Run a, b;
  for (double t = 0.05; t < 0.6 + 1e-9; t += 0.05) {
    ASSERT_TRUE(a.loop->Advance(t).converged);
    ASSERT_TRUE(b.loop->Advance(t).converged);
  }
  ASSERT_GT(std::abs(a.contact.PairReports()[0].force.x()), 1e-4);  // in contact
  a.wild_calls = 1;
  const CoStepReport ra = a.loop->Advance(0.7);  // fails once, then 0.65 and 0.7
  ASSERT_TRUE(ra.converged) << ra.reason;
  EXPECT_EQ(ra.failed_attempts, 1);
  EXPECT_EQ(ra.substeps, 2);
  ASSERT_TRUE(b.loop->Advance(0.65).converged);
  ASSERT_TRUE(b.loop->Advance(0.7).converged);
  // Equal up to the rounding of the sub-step times (0.6 + 0.1 / 2 is not
  // bitwise the 0.65 reached by adding 0.05 steps).
  const double u_scale = b.loop->state().u.lpNorm<Eigen::Infinity>();
  EXPECT_LT((a.loop->state().u - b.loop->state().u).lpNorm<Eigen::Infinity>(), 1e-12 * u_scale);
  EXPECT_NEAR(a.loop->activation()[0], b.loop->activation()[0], 1e-14);
  const Eigen::Vector3d fa = a.contact.PairReports()[0].force, fb = b.contact.PairReports()[0].force;
  EXPECT_LT((fa - fb).norm(), 1e-12 * fb.norm());
}

// The embedding API: another program hands over bone motions and
// activations at each step end; the result is the function-driven run's.
TEST(CoSimulation, SuppliedPosesAndActivationsReproduceTheDrivenRun) {
  const fem::Model model = Spindle(0.05);
  const Motion motion;
  auto a_of = [](double t) { return std::min(1.0, t); };
  fem::Solver s1(model, Options());
  FunctionPoses fp(2, [&](double t) { return motion.ModelFrame(t); });
  SuppliedActivation sa1(1, 0.0);
  CoSimulation driven(&s1, nullptr, Bones(), Muscles(), &fp, &sa1, fem::State::Zero(model));
  fem::Solver s2(model, Options());
  SuppliedPoses sp(2, 0.0);
  SuppliedActivation sa2(1, 0.0);
  CoSimulation supplied(&s2, nullptr, Bones(), Muscles(), &sp, &sa2, fem::State::Zero(model));
  for (int k = 1; k <= 8; ++k) {
    const double t = 0.125 * k;
    sa1.Set(t, {a_of(t)});
    sp.Set(t, motion.ModelFrame(t));
    sa2.Set(t, {a_of(t)});
    ASSERT_TRUE(driven.Advance(t).converged);
    ASSERT_TRUE(supplied.Advance(t).converged);
  }
  EXPECT_LT((driven.state().u - supplied.state().u).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_THROW(sp.Set(0.5, motion.ModelFrame(0.5)), std::invalid_argument);  // time going back
  EXPECT_THROW(sa2.Set(2.0, {1.5}), std::invalid_argument);                  // activation > 1
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.linear() *= 2;
  EXPECT_THROW(sp.Set(2.0, {bad, bad}), std::invalid_argument);
}

TEST(CoSimulation, BadChannelsAreRefusedByName) {
  const fem::Model model = Spindle(0.0);
  fem::Solver solver(model, Options());
  try {
    CoSimulation loop(&solver, nullptr, {{"humerus", {7}, {}}}, {}, nullptr, nullptr, fem::State::Zero(model));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("humerus"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CoSimulation(&solver, nullptr, {{"a", {0}, {}}, {"b", {0}, {}}}, {}, nullptr, nullptr,
                            fem::State::Zero(model)),
               std::invalid_argument);  // one attachment, two bones
  EXPECT_THROW(CoSimulation(&solver, nullptr, Bones(), {{"m", {9}}}, nullptr, nullptr, fem::State::Zero(model)),
               std::invalid_argument);
}

}  // namespace
}  // namespace cosim::coupling
