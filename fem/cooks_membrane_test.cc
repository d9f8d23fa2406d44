// 3D Cook's membrane, nearly incompressible neo-Hookean (mu = 80.194 MPa,
// K = 400889.8 MPa, i.e. K/mu = 5e3, nu = 0.4999), clamped at x = 0, a
// uniform dead shear traction on the x = 48 face with a total force of 320 N
// (32 N per mm of thickness, thickness 10 mm).
//
// What it proves: the Tet10 mixed element converges under refinement (the
// differences between successive meshes shrink at better than first order,
// and the finest mesh is within 1 % of the Richardson extrapolation), while
// the plain displacement Tet4 element on the same and finer meshes locks
// (tip displacement below a third of the converged value).
// Reference value: no external published value for this exact 3D set-up was
// available to us, so the converged value is the Richardson extrapolation of
// the Tet10 sequence itself (n = 2, 4, 8 cells per edge; about 3.10 mm when
// this test was written). That proves convergence, not the value.
#include <cmath>

#include <gtest/gtest.h>

#include "fem/mesh_gen.h"
#include "fem/solver.h"

namespace cosim::fem {
namespace {

double TipDisplacement(ElementType type, int n) {
  Mesh mesh = MakeCooksMembrane(n, std::max(1, n / 4), 10.0);
  if (type == ElementType::kTet10) mesh = UpgradeToTet10(mesh);
  Model m;
  m.mesh = mesh;
  Material mat;
  mat.parts = {NeoHookean{80.194}};
  mat.volumetric.K = 400889.8;
  m.materials = {mat};
  m.region_material = {0};
  m.curves.push_back(LoadCurve{"ramp", {0.0, 1.0}, {0.0, 1.0}});
  m.fixed = {{"xmin", {true, true, true}}};
  const double area = 16.0 * 10.0;
  m.surface_loads = {{"xmax", Eigen::Vector3d(0, 320.0 / area, 0), 0.0, 0}};
  SolverOptions options;
  options.step.dt = 0.1;
  options.step.dt_max = 0.25;
  Solver solver(m, options);
  State st = State::Zero(m);
  const RunResult r = solver.Run(&st);
  EXPECT_TRUE(r.completed) << r.reason;
  // Total applied force balances the clamp reaction.
  EXPECT_NEAR(solver.ReactionOn("xmin", st).force.y(), -320.0, 1e-6 * 320.0);
  int tip = -1;
  for (int i = 0; i < m.mesh.NumNodes(); ++i)
    if ((m.mesh.nodes[i] - Eigen::Vector3d(48, 60, 10)).norm() < 1e-9) tip = i;
  EXPECT_GE(tip, 0);
  return st.u(3 * tip + 1);
}

TEST(CooksMembraneTest, Tet10ConvergesAndTet4Locks) {
  const double d2 = TipDisplacement(ElementType::kTet10, 2);
  const double d4 = TipDisplacement(ElementType::kTet10, 4);
  const double d8 = TipDisplacement(ElementType::kTet10, 8);
  // Observed order from three meshes and Richardson extrapolation.
  const double ratio = (d4 - d2) / (d8 - d4);
  ASSERT_GT(ratio, 2.0) << d2 << " " << d4 << " " << d8;  // better than first order
  const double order = std::log2(ratio);
  const double extrapolated = d8 + (d8 - d4) / (std::pow(2.0, order) - 1);
  EXPECT_NEAR(d8 / extrapolated, 1.0, 0.01);
  // Plain Tet4 locks on the same and on twice finer meshes.
  EXPECT_LT(TipDisplacement(ElementType::kTet4, 8), extrapolated / 3);
  EXPECT_LT(TipDisplacement(ElementType::kTet4, 16), extrapolated / 3);
}

}  // namespace
}  // namespace cosim::fem
