// Benchmark: nearly incompressible neo-Hookean cylinder (Tet10 mixed element,
// K/mu = 1e3) stretched by 10 % in 2 quasi-static steps (by default), at three mesh sizes.
// Prints per size: dofs, assembly time per Newton iteration, CHOLMOD
// factorisation and solve time per iteration, symbolic analysis (once),
// Newton iterations per step, total time per iteration, and peak resident
// memory. Goal: (assembly + everything else) per iteration <= 2 x the bare
// factorisation of the same matrix.
//
//   build/bench/fem_cylinder_bench            # sizes 3 (default) up to >= 200k dofs
//   build/bench/fem_cylinder_bench 1          # only the smallest (quick check)
//   build/bench/fem_cylinder_bench 3 0.005 1 2   # only the largest, 0.5 % stretch in one step
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fem/mesh_gen.h"
#include "fem/solver.h"

using namespace cosim::fem;

namespace {

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

void RunSize(int n_cross, int n_axial, double stretch, int n_steps) {
  const auto t_start = std::chrono::steady_clock::now();
  Mesh mesh = UpgradeToTet10(MakeCylinder(n_cross, n_axial, 10.0, 60.0));
  Model m;
  m.mesh = std::move(mesh);
  Material mat;
  mat.parts = {NeoHookean{0.05}};
  mat.volumetric.K = 50.0;
  m.materials = {mat};
  m.region_material = {0};
  m.curves.push_back(LoadCurve{"ramp", {0.0, 1.0}, {0.0, 1.0}});
  m.fixed = {{"zmin", {true, true, true}}};
  m.fixed.push_back({"zmax", {true, true, false}});
  m.prescribed = {{"zmax", 2, 60.0 * stretch, 0, {}}};
  SolverOptions options;
  options.step.dt = options.step.dt_max = 1.0 / n_steps;
  Solver solver(m, options);
  State st = State::Zero(m);
  int steps = 0;
  std::string methods;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = solver.Run(&st, [&](const State&, const StepReport& rep) {
    ++steps;
    if (methods.find(rep.linear_method) == std::string::npos) methods += rep.linear_method + " ";
  });
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double setup = std::chrono::duration<double>(t0 - t_start).count();
  const double assemble = r.assemble_seconds, factor = r.factor_seconds, solve = r.solve_seconds,
               analyze = r.analyze_seconds;
  const int iterations = r.iterations;
  if (r.failed_attempts)
    std::printf("  (%d failed attempt(s) cut back, last: %s)\n", r.failed_attempts,
                r.last_failure.reason.c_str());
  if (!r.completed) {
    std::printf("size %dx%d: FAILED: %s\n", n_cross, n_axial, r.reason.c_str());
    return;
  }
  // Every Newton iteration factorises once (failed attempts included).
  const double per_it = (total - analyze) / iterations;
  const double f_it = factor / iterations;
  std::printf(
      "%9d dofs %7d elems | assembly %.3f s/it | factor %.3f s/it | solve %.3f s/it | analyze %.3f s "
      "(once) | %d steps, %.1f it/step (all attempts) | total %.3f s/it = %.2f x factor | setup %.2f s | peak RSS "
      "%.0f MiB | linear solver: %s\n",
      3 * m.mesh.NumNodes(), m.mesh.NumElements(), assemble / iterations, f_it, solve / iterations,
      analyze, steps, double(iterations) / steps, per_it, per_it / f_it, setup, PeakRssMiB(),
      methods.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  // fem_cylinder_bench [SIZES [STRETCH [STEPS [FIRST]]]]: sizes FIRST..SIZES-1 of
  // {12.7k, 64.8k, 238k} dofs; axial strain STRETCH (default 0.1) in STEPS steps (2).
  const int sizes = argc > 1 ? std::atoi(argv[1]) : 3;
  const double stretch = argc > 2 ? std::atof(argv[2]) : 0.1;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 2;
  const int first = argc > 4 ? std::atoi(argv[4]) : 0;
  std::printf("fem_cylinder_bench: Tet10 mixed, neo-Hookean K/mu = 1e3, %.3g %% stretch in %d steps\n",
              100 * stretch, steps);
  const int cross[3] = {6, 10, 16}, axial[3] = {12, 24, 36};
  for (int i = first; i < sizes && i < 3; ++i) RunSize(cross[i], axial[i], stretch, steps);
  return 0;
}
