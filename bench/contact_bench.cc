// Contact benchmark (timed CLI, prints its figures):
//  1. a strip dragged 90 degrees around a rigid cylinder (large frictionless
//     sliding) at a realistic size: wall time, contact search time, Newton
//     iterations per step, against the same problem without the drum;
//  2. Hertz indentation of a nearly incompressible neo-Hookean block by a
//     rigid sphere on graded Tet10 meshes: force against the closed form.
// Usage: contact_bench [--quick | --hertz | --hertz-diagnose |
//                      --hertz-case n L core core_len level cap penalty quad_level d steps search_radius]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fem/contact.h"
#include "fem/mesh_gen.h"
#include "fem/solver.h"

using namespace cosim::fem;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Model MakeModel(Mesh mesh, double mu, double K) {
  Model m;
  m.mesh = std::move(mesh);
  Material mat;
  mat.name = "nh";
  mat.parts = {NeoHookean{mu}};
  mat.volumetric.K = K;
  mat.density = 1e-9;
  m.materials = {mat};
  m.region_material = {0};
  m.curves.push_back(LoadCurve{"ramp", {0.0, 1.0}, {0.0, 1.0}});
  return m;
}

void Strip(int n_along, int n_width, int n_thick, bool with_contact) {
  const double R = 5.0, w = 2.0, t = 0.5, a = 8.0, b = 1.0, T = 0.3;
  Mesh mesh = MakeBox(n_along, n_width, n_thick, a + b, w, t);
  for (auto& x : mesh.nodes) x.x() -= a;
  Model model = MakeModel(mesh, 1.0, 10.0);
  RigidAttachment end;
  end.name = "end";
  end.node_set = "xmax";
  end.motion.center = Eigen::Vector3d(0, 0, -R);
  end.motion.axis = Eigen::Vector3d::UnitY();
  end.motion.angle_scale = M_PI / 2;
  end.motion.angle_curve = 0;
  model.rigid.push_back(end);
  model.fixed.push_back(FixedBc{"ymin", {false, true, false}});
  const int nx = static_cast<int>(model.mesh.node_sets.at("xmin").size());
  model.nodal_loads.push_back(NodalLoad{"xmin", Eigen::Vector3d(-T / nx, 0, 0), 0});
  SolverOptions options;
  options.step.dt = options.step.dt_max = 0.04;
  Contact contact(model);
  const int s = contact.AddRigidSurface(
      MakeCylinderSurface({0, 1.0, -R}, Eigen::Vector3d::UnitY(), R, 4.0, 384, 8));
  ContactPairParams p;
  p.name = "drum";
  p.slave_facet_set = "zmin";
  p.master_rigid = s;
  contact.AddPair(p);
  Solver solver(model, options);
  if (with_contact) solver.AddContributor(&contact);
  State state = State::Zero(model);
  int steps = 0, iters = 0;
  double assemble = 0, factor = 0, pen = 0;
  const double t0 = Now();
  const RunResult r = solver.Run(&state, [&](const State&, const StepReport& rep) {
    ++steps;
    iters += rep.iterations;
    assemble += rep.assemble_seconds;
    factor += rep.factor_seconds + rep.solve_seconds + rep.analyze_seconds;
    if (with_contact) pen = std::max(pen, contact.PairReports()[0].max_penetration);
  });
  const double wall = Now() - t0;
  std::printf("strip %s: %d nodes, %d dofs, completed %d, %d steps (%d failed attempts), "
              "%.2f Newton iterations/step, wall %.2f s, assembly %.2f s (contact search %.3f s), "
              "linear solver %.2f s",
              with_contact ? "with drum   " : "without drum", model.mesh.NumNodes(),
              3 * model.mesh.NumNodes(), r.completed, steps, r.failed_attempts,
              steps ? double(iters) / steps : 0.0, wall, assemble, contact.search_seconds(), factor);
  if (with_contact)
    std::printf(", max penetration %.3g mm, drum force %.4f N (belt 2 T sin 45 deg = %.4f N)", pen,
                contact.PairReports()[0].force.norm(), 2 * T * std::sin(M_PI / 4));
  std::printf("\n");
}

struct HertzCase {
  int n = 8;              // cells per side of the quarter block
  double L = 12.0;        // block half-width and depth [mm]
  int core = 0;           // uniform cells near the contact (0: L s^2 grading)
  double core_len = 0.0;  // [mm]
  int level = 5;          // icosphere subdivision level
  double cap = 0.0;       // > 0: keep a cap of this half-angle [rad] only
  double penalty = 100.0;
  int quad_level = 0;
  double d = 0.1;         // final indentation [mm]
  int steps = 4;
  double search_radius = 0.0;
};

// Bonded incompressible layer of thickness h (Dimitriadis et al. 2002,
// Biophys J 82:2798, eq. for nu = 0.5, bonded): F / F_Hertz.
double BondedLayerFactor(double a_over_h) {
  const double x = a_over_h;
  return 1 + 1.133 * x + 1.283 * x * x + 0.769 * x * x * x + 0.0975 * x * x * x * x;
}

void Hertz(const HertzCase& c) {
  const double mu = 1.0, K = 1000.0 * mu, R = 10.0;
  const double E = 9 * K * mu / (3 * K + mu), nu = (3 * K - 2 * mu) / (2 * (3 * K + mu));
  const double Estar = E / (1 - nu * nu);
  Mesh mesh = MakeMappedBox(c.n, c.n, c.n, [&](const Eigen::Vector3d& s) {
    return Eigen::Vector3d(GradedCoordinate(s(0), c.n, c.core, c.core_len, c.L),
                           GradedCoordinate(s(1), c.n, c.core, c.core_len, c.L),
                           -GradedCoordinate(1 - s(2), c.n, c.core, c.core_len, c.L));
  });
  mesh = UpgradeToTet10(mesh);
  Model model = MakeModel(mesh, mu, K);
  model.fixed.push_back(FixedBc{"zmin", {true, true, true}});
  model.fixed.push_back(FixedBc{"xmin", {true, false, false}});
  model.fixed.push_back(FixedBc{"ymin", {false, true, false}});
  SolverOptions options;
  options.step.dt = options.step.dt_max = 1.0 / c.steps;
  Contact contact(model);
  RigidSurface sphere = c.cap > 0 ? MakeSphereCapSurface({0, 0, R}, R, {0, 0, -1}, c.cap, c.level)
                                  : MakeSphereSurface({0, 0, R}, R, c.level);
  sphere.motion.translation = Eigen::Vector3d(0, 0, -c.d);
  sphere.motion.translation_curve = {0, 0, 0};
  const int ntri = static_cast<int>(sphere.triangles.size());
  double edge = 0;
  for (const auto& t : sphere.triangles) edge += (sphere.vertices[t[1]] - sphere.vertices[t[0]]).norm();
  edge /= ntri;
  const int s = contact.AddRigidSurface(sphere);
  ContactPairParams p;
  p.name = "hertz";
  p.slave_facet_set = "zmax";
  p.master_rigid = s;
  p.penalty_factor = c.penalty;
  p.quadrature_level = c.quad_level;
  p.search_radius = c.search_radius;
  contact.AddPair(p);
  Solver solver(model, options);
  solver.AddContributor(&contact);
  State state = State::Zero(model);
  const double t0 = Now();
  const double h_first = GradedCoordinate(1.0 / c.n, c.n, c.core, c.core_len, c.L);
  std::printf("hertz n=%d L=%g core %d cells over %g mm (first cell %.3f mm), Tet10 %d nodes; "
              "sphere R=%g level %d%s: %d triangles, mean edge %.3f mm; penalty %g, quadrature "
              "level %d; E*=%.4f MPa (nu %.5f)\n",
              c.n, c.L, c.core, c.core_len, h_first, model.mesh.NumNodes(), R, c.level,
              c.cap > 0 ? " cap" : "", ntri, edge, c.penalty, c.quad_level, Estar, nu);
  const RunResult r = solver.Run(&state, [&](const State& st, const StepReport& rep) {
    const double di = c.d * st.time;
    const double F = 4.0 * std::abs(contact.PairReports()[0].force.z());
    const double FH = 4.0 / 3.0 * Estar * std::sqrt(R) * std::pow(di, 1.5);
    const double a = std::sqrt(R * di);
    const double FL = FH * BondedLayerFactor(a / c.L);
    const std::vector<double> pn = contact.NodalPressure();
    const double pmax = *std::max_element(pn.begin(), pn.end());
    std::printf("  d = %.4f mm: F = %.5f N, Hertz %.5f N, F/F_Hertz %.4f (error %+.2f %%), "
                "bonded-layer Hertz %.5f N, F/F_layer %.4f, a/L = %.3f, %d iterations, max "
                "penetration %.2e mm, max nodal pressure %.4f MPa (Hertz p0 %.4f)\n",
                di, F, FH, F / FH, 100 * (F / FH - 1), FL, F / FL, a / c.L, rep.iterations,
                contact.PairReports()[0].max_penetration, pmax, 1.5 * FH / (M_PI * a * a));
  });
  std::printf("  completed %d, %d steps, %d failed attempts (cut-backs), %d Newton iterations, "
              "wall %.1f s (assembly %.1f s incl. contact, contact search %.2f s, linear solver "
              "%.1f s)\n",
              r.completed, r.steps, r.failed_attempts, r.iterations, Now() - t0, r.assemble_seconds,
              contact.search_seconds(), r.factor_seconds + r.solve_seconds + r.analyze_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  if (argc > 1 && std::strcmp(argv[1], "--hertz-case") == 0) {
    // --hertz-case n L core core_len level cap penalty quad_level d steps search_radius
    if (argc != 13) {
      std::fprintf(stderr, "usage: contact_bench --hertz-case n L core core_len level cap penalty "
                           "quad_level d steps search_radius\n");
      return 2;
    }
    HertzCase c;
    c.n = std::atoi(argv[2]);
    c.L = std::atof(argv[3]);
    c.core = std::atoi(argv[4]);
    c.core_len = std::atof(argv[5]);
    c.level = std::atoi(argv[6]);
    c.cap = std::atof(argv[7]);
    c.penalty = std::atof(argv[8]);
    c.quad_level = std::atoi(argv[9]);
    c.d = std::atof(argv[10]);
    c.steps = std::atoi(argv[11]);
    c.search_radius = std::atof(argv[12]);
    Hertz(c);
    return 0;
  }
  // The refined Hertz case: 40 mm quarter block (a/L <= 0.025), 6 uniform
  // Tet10 cells over the contact zone (1.25 mm) then geometric growth, the
  // sphere tip a level-8 icosphere cap (edge 0.047 mm, mean facet inset
  // e^2 / 8R = 3e-5 mm), slave quadrature level 1.
  HertzCase refined;
  refined.n = 12;
  refined.L = 40.0;
  refined.core = 6;
  refined.core_len = 1.25;
  refined.level = 8;
  refined.cap = 0.3;
  refined.quad_level = 1;
  refined.search_radius = 0.5;
  if (argc > 1 && std::strcmp(argv[1], "--hertz") == 0) {
    Hertz(refined);
    HertzCase finer = refined;  // mesh convergence
    finer.n = 16;
    finer.core = 8;
    Hertz(finer);
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "--hertz-diagnose") == 0) {
    // What made the earlier runs miss Hertz at d = 0.025 mm: the sphere
    // tessellation (level 5, edge 0.38 mm: the flat facets lie e^2 / 8R =
    // 1.8e-3 mm inside the sphere on average), the penalty, the block.
    HertzCase c = refined;
    c.level = 5;
    c.cap = 0;
    Hertz(c);  // coarse full sphere, same block
    c = refined;
    c.level = 7;
    Hertz(c);  // level-7 cap (edge 0.095 mm)
    c.penalty = 1000;
    Hertz(c);  // 10x penalty
    HertzCase old;  // the earlier L = 12 mm, L s^2 graded block, level-5 sphere
    old.n = 8;
    Hertz(old);
    old.level = 7;
    old.cap = 0.3;
    old.search_radius = 0.5;
    Hertz(old);  // same block, fine cap
    return 0;
  }
  if (quick) {
    Strip(36, 2, 2, false);
    Strip(36, 2, 2, true);
    HertzCase c = refined;
    c.n = 8;
    c.core = 4;
    c.d = 0.1;
    c.steps = 2;
    Hertz(c);
    return 0;
  }
  Strip(96, 6, 3, false);
  Strip(96, 6, 3, true);
  Hertz(refined);
  return 0;
}
