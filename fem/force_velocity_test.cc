// Hill's force-velocity factor on the active fibre stress, through the whole
// solver: a nearly incompressible block with its fibres along x, fully
// activated, shortened or lengthened at a constant rate and then held. The
// reaction is compared with the closed form of homogeneous uniaxial stress,
//   sigma_11 = mu J^(-5/3) (l^2 - t^2) + T_gwm(l) f(r) / J,   sigma_22 = 0,
// (uncoupled neo-Hookean matrix, Kirchhoff active stress T a (x) a), with the
// prescribed stretch l, the backward-difference rate r = (l - l_n) / dt and
// the lateral stretch t of the solution; held, the stress relaxes at once to
// the isometric value (f(0) = 1). The written fibre stress output carries the
// same factor (the state's own u_prev and dt_prev).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "fem/ellipticity.h"
#include "fem/mesh_gen.h"
#include "fem/solver.h"
#include "fem/test_models.h"

namespace cosim::fem {
namespace {

struct Row {
  double time, l, l_prev, dt, t_lateral, J, reaction, fiber_active;
};

std::vector<Row> RunBlock(double final_stretch, bool force_velocity, double ramp, double dt) {
  Mesh mesh = UpgradeToTet10(MakeBox(2, 2, 2, 1.0, 1.0, 1.0));
  mesh.element_fiber.assign(mesh.NumElements(), Eigen::Vector3d::UnitX());
  Material mat = test_models::NeoHookeanMaterial(0.05, 500.0);
  ActiveFiber act;
  act.law.tau_max = 0.3;
  act.force_velocity.enabled = force_velocity;
  mat.parts.push_back(act);
  Model model = test_models::MakeModel(mesh, mat);
  model.curves[0] = LoadCurve{"ramp", {0.0, ramp, 2 * ramp}, {0.0, 1.0, 1.0}};
  model.curves.push_back(LoadCurve{"on", {0.0, 1.0}, {1.0, 1.0}});
  model.activations.push_back(RegionActivation{"solid", 1.0, 1});
  model.fixed = {{"xmin", {true, false, false}}, {"ymin", {false, true, false}}, {"zmin", {false, false, true}}};
  model.prescribed = {{"xmax", 0, final_stretch - 1.0, 0, {}}};
  SolverOptions options;
  options.step.end_time = 2 * ramp;
  options.step.dt = options.step.dt_max = dt;
  options.step.growth = 1.0;
  Solver solver(model, options);
  State state = State::Zero(model);
  std::vector<Row> rows;
  const int corner = model.mesh.node_sets.at("ymax").front();
  double l_prev = 1.0;
  const RunResult r = solver.Run(&state, [&](const State& s, const StepReport& rep) {
    Row row;
    row.time = s.time;
    row.l = 1.0 + s.u(3 * model.mesh.node_sets.at("xmax").front());
    row.l_prev = l_prev;
    row.dt = rep.dt;
    row.t_lateral = 1.0 + s.u(3 * corner + 1);
    row.reaction = solver.ReactionOn("xmax", s).force.x();
    Eigen::Vector3d X[10], ue[10], u0[10];
    const std::vector<double> a = solver.AppliedElementActivation(s);
    const ElementFields f = ComputeElementFields(solver.assembler().MakeInput(0, s.u, a[0], X, ue, RateOf(s), u0));
    row.J = f.J;
    row.fiber_active = f.fiber_stress_active;
    rows.push_back(row);
    l_prev = row.l;
  });
  EXPECT_TRUE(r.completed) << r.reason;
  return rows;
}

void ExpectClosedForm(const std::vector<Row>& rows, double ramp, bool force_velocity) {
  ASSERT_GE(rows.size(), 8u);
  HillForceVelocity h;
  h.enabled = true;
  GwmActive law;
  law.tau_max = 0.3;
  for (const Row& w : rows) {
    const double rate = (w.l - w.l_prev) / w.dt;
    const double f = force_velocity ? h.Factor(rate) : 1.0;
    const double T = law.StressFromActivation(1.0, w.l) * f;
    const double J = w.l * w.t_lateral * w.t_lateral;
    const double sigma = 0.05 * std::pow(J, -5.0 / 3.0) * (w.l * w.l - w.t_lateral * w.t_lateral) + T / J;
    EXPECT_NEAR(w.reaction, sigma * w.t_lateral * w.t_lateral, 1e-8) << "t = " << w.time;
    EXPECT_NEAR(w.J, J, 1e-10);
    EXPECT_NEAR(w.fiber_active, T / J, 1e-10) << "t = " << w.time;
    if (w.time > ramp + 1e-12) {
      EXPECT_NEAR(rate, 0.0, 1e-12);
    }
  }
}

TEST(ForceVelocityTest, ShorteningBlockCarriesHillsReducedForceAndRelaxesWhenHeld) {
  const double ramp = 0.02, dt = 0.0025;  // stretch 1 -> 0.9 in 20 ms: r = -5 /s, f = 1/6
  const std::vector<Row> fv = RunBlock(0.9, true, ramp, dt);
  ExpectClosedForm(fv, ramp, true);
  const std::vector<Row> iso = RunBlock(0.9, false, ramp, dt);
  ExpectClosedForm(iso, ramp, false);
  ASSERT_EQ(fv.size(), iso.size());
  // During the ramp the shortening muscle pulls with (1/6 of) its isometric active force.
  const Row& mid_fv = fv[fv.size() / 4];
  const Row& mid_iso = iso[iso.size() / 4];
  ASSERT_LT(mid_fv.time, ramp);
  EXPECT_NEAR(mid_fv.fiber_active * mid_fv.J / (mid_iso.fiber_active * mid_iso.J), 1.0 / 6.0, 1e-12);
  // Held: the same state as without the factor.
  EXPECT_NEAR(fv.back().reaction, iso.back().reaction, 1e-8);
}

TEST(ForceVelocityTest, LengtheningBlockCarriesTheEccentricForce) {
  const double ramp = 0.02, dt = 0.0025;  // 1 -> 1.1: r = +5 /s, f = 1.5 - 0.5/6
  const std::vector<Row> fv = RunBlock(1.1, true, ramp, dt);
  ExpectClosedForm(fv, ramp, true);
  const std::vector<Row> iso = RunBlock(1.1, false, ramp, dt);
  const Row& mid_fv = fv[fv.size() / 4];
  const Row& mid_iso = iso[iso.size() / 4];
  EXPECT_NEAR(mid_fv.fiber_active * mid_fv.J / (mid_iso.fiber_active * mid_iso.J), 1.5 - 0.5 / 6.0, 1e-12);
}

// The GWM plateau is a Kirchhoff stress that does not grow with stretch
// (T' ~ 0): the active part then adds (a.n)^2 [T - 2 T (a.m)^2] to m . Q(n) m,
// as low as -T/8 for shear waves at 60/30 degrees to the fibre, which a soft
// matrix (mu < T/8) cannot make up. The force-velocity factor adds T f'(0)/dt
// to T' in a step: with T' lambda >= 2 T the active part is >= 0 and the
// step's equations are strongly elliptic again (the matrix's mu remains).
TEST(ForceVelocityTest, RestoresStrongEllipticityOfTheStepOnTheActivePlateau) {
  Material m = test_models::NeoHookeanMaterial(0.02, 20.0);
  ActiveFiber act;
  act.law.tau_max = 0.3;
  m.parts.push_back(act);
  MaterialPointInput in;
  in.a0 = Eigen::Vector3d::UnitX();
  in.activation = 1.0;
  const double T = act.law.StressFromActivation(1.0, 1.0);
  const EllipticityResult iso = CheckEllipticity(m, in, 2000);
  EXPECT_LT(iso.min_eigenvalue, 0.02 - 0.9 * T / 8) << "isometric: not strongly elliptic";
  std::get<ActiveFiber>(m.parts[1]).force_velocity.enabled = true;
  in.fiber_stretch_start = 1.0;
  in.dt = 0.025;  // T f'(0) / dt = 20 T
  const EllipticityResult step = CheckEllipticity(m, in, 2000);
  EXPECT_GT(step.min_eigenvalue, 0.0);
  EXPECT_NEAR(step.min_eigenvalue, 0.02, 2e-3);  // the matrix's shear modulus, no active loss
  in.dt = 0.0;  // a static evaluation is isometric again
  EXPECT_NEAR(CheckEllipticity(m, in, 2000).min_eigenvalue, iso.min_eigenvalue, 1e-14);
}

}  // namespace
}  // namespace cosim::fem
