// Benchmark: nearly incompressible neo-Hookean cylinder (Tet10 mixed element,
// K/mu = 1e3; radius 10 mm, length 60 mm), at three mesh sizes
// (size 0: 12.7k dofs, 1: 64.8k, 2: 238k).
//
// Modes (one configuration per process, so that the peak memory is its own):
//   fem_cylinder_bench [SIZES [STRETCH [STEPS [FIRST]]]]
//       the original per-iteration figures: sizes FIRST..SIZES-1, axial
//       strain STRETCH (default 0.1) in STEPS steps (2), full Newton: assembly,
//       factorisation and solve per iteration, symbolic analysis, peak RSS.
//   fem_cylinder_bench --sequence --size S [--steps 20] [solver flags]
//       a cycle-like sequence of prescribed steps: the top end, attached to a
//       rigid body, is pulled by 6 mm and twisted by 30 degrees and back
//       (z = 6 sin(pi t) mm, angle = 30 sin(pi t) deg about the axis, t in
//       [0, 1]), the bottom end clamped. Prints time per step, Newton
//       iterations and factorisations per step, the phases, peak RSS and the
//       final reaction (to compare methods at equal answers).
//   fem_cylinder_bench --orderings --size S
//       the tangent at rest factorised with CHOLMOD's own ordering choice and
//       with METIS and AMD on the node graph: fill nnz(L), flops, analysis
//       and factorisation times, the factorisation's flop rate, against
//       OpenBLAS dgemm on this machine (n = 2000).
// Solver flags are those of `cosim run --help` (--method, --predictor,
// --linear-solver, --ordering, ...). Threads: OMP_NUM_THREADS /
// OPENBLAS_NUM_THREADS, or --threads N for the assembly.
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cli/solver_flags.h"
#include "fem/mesh_gen.h"
#include "fem/solver.h"

using namespace cosim::fem;

extern "C" void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k,
                       const double* alpha, const double* a, const int* lda, const double* b,
                       const int* ldb, const double* beta, double* c, const int* ldc);

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

constexpr int kCross[3] = {6, 10, 16}, kAxial[3] = {12, 24, 36};

Model CylinderModel(int size) {
  Model m;
  m.mesh = UpgradeToTet10(MakeCylinder(kCross[size], kAxial[size], 10.0, 60.0));
  Material mat;
  mat.parts = {NeoHookean{0.05}};
  mat.volumetric.K = 50.0;
  m.materials = {mat};
  m.region_material = {0};
  m.curves.push_back(LoadCurve{"ramp", {0.0, 1.0}, {0.0, 1.0}});
  return m;
}

// ---- the original per-iteration figures ----
void RunSize(int size, double stretch, int n_steps) {
  const double t_start = Now();
  Model m = CylinderModel(size);
  m.fixed = {{"zmin", {true, true, true}}, {"zmax", {true, true, false}}};
  m.prescribed = {{"zmax", 2, 60.0 * stretch, 0, {}}};
  SolverOptions options;
  options.step.dt = options.step.dt_max = 1.0 / n_steps;
  Solver solver(m, options);
  State st = State::Zero(m);
  const double t0 = Now();
  const RunResult r = solver.Run(&st);
  const double total = Now() - t0, setup = t0 - t_start;
  if (!r.completed) {
    std::printf("size %d: FAILED: %s\n", size, r.reason.c_str());
    return;
  }
  const int it = r.iterations;
  const double per_it = (total - r.analyze_seconds) / it, f_it = r.factor_seconds / it;
  std::printf(
      "%9d dofs %7d elems | assembly %.3f s/it | factor %.3f s/it | solve %.3f s/it | analyze %.3f s "
      "(once) | %d steps, %.1f it/step | total %.3f s/it = %.2f x factor | setup %.2f s | peak RSS "
      "%.0f MiB\n",
      3 * m.mesh.NumNodes(), m.mesh.NumElements(), r.assemble_seconds / it, f_it, r.solve_seconds / it,
      r.analyze_seconds, r.steps, double(it) / r.steps, per_it, per_it / f_it, setup, PeakRssMiB());
  std::fflush(stdout);
}

// ---- the cycle-like sequence ----
int RunSequence(int size, int steps, const SolverOptions& base) {
  Model m = CylinderModel(size);
  m.curves = {LoadCurve{"cycle", {}, {}}};
  const int n = 200;
  for (int k = 0; k <= n; ++k) {
    m.curves[0].time.push_back(double(k) / n);
    m.curves[0].value.push_back(std::sin(M_PI * k / n));
  }
  m.curves[0].interpolation = LoadCurve::Interpolation::kLinear;
  m.fixed = {{"zmin", {true, true, true}}};
  RigidAttachment top;
  top.name = "top";
  top.node_set = "zmax";
  top.motion.center = Eigen::Vector3d(0, 0, 60.0);
  top.motion.axis = Eigen::Vector3d::UnitZ();
  top.motion.angle_scale = 30.0 * M_PI / 180.0;
  top.motion.angle_curve = 0;
  top.motion.translation = Eigen::Vector3d(0, 0, 6.0);
  top.motion.translation_curve = {-1, -1, 0};
  m.rigid = {top};
  SolverOptions o = base;
  o.step.end_time = 1.0;
  o.step.dt = o.step.dt_max = 1.0 / steps;
  o.step.dt_min = 1e-3 / steps;
  const double t0 = Now();
  Solver solver(m, o);
  State st = State::Zero(m);
  const double t1 = Now();
  Eigen::Vector3d peak_force = Eigen::Vector3d::Zero();
  const RunResult r = solver.Run(&st, [&](const State& s, const StepReport&) {
    const Eigen::Vector3d f = solver.ReactionOn("zmax", s).force;
    if (f.norm() > peak_force.norm()) peak_force = f;
  });
  const double run = Now() - t1;
  const Reaction fin = solver.ReactionOn("zmax", st, Eigen::Vector3d(0, 0, 60.0));
  std::printf(
      "size %d: %d dofs %d elems | %s + %s predictor, linear %s (ordering %s) | %d/%d steps%s | "
      "%.3f s/step, %.2f s run, %.2f s setup | %.2f it/step, %.2f factorisations/step%s | assembly "
      "%.2f s, factor %.2f s, solve %.2f s, analyze %.2f s | peak RSS %.0f MiB | peak |F| %.9g N, "
      "final Fz %.9g N, Mz %.9g N mm\n",
      size, 3 * m.mesh.NumNodes(), m.mesh.NumElements(), Name(o.newton.method), Name(o.newton.predictor),
      solver.linear().Name().c_str(), o.linear.ordering.c_str(), r.steps, steps,
      r.completed ? "" : " (FAILED)", run / std::max(r.steps, 1), run, t1 - t0,
      double(r.iterations) / std::max(r.steps, 1), double(r.factorizations) / std::max(r.steps, 1),
      r.linear_iterations
          ? (", " + std::to_string(r.linear_iterations / std::max(r.iterations, 1)) + " Krylov it/Newton it").c_str()
          : "",
      r.assemble_seconds, r.factor_seconds, r.solve_seconds, r.analyze_seconds, PeakRssMiB(),
      peak_force.norm(), fin.force.z(), fin.moment.z());
  if (!r.completed) std::printf("  failure: %s\n", r.reason.c_str());
  std::fflush(stdout);
  return r.completed ? 0 : 1;
}

// ---- orderings and flop rates ----
double DgemmGflops(int n) {
  std::vector<double> a(static_cast<size_t>(n) * n, 1.0 / n), b(a), c(a);
  const double one = 1.0, zero = 0.0;
  dgemm_("N", "N", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);  // warm up
  const double t0 = Now();
  const int reps = 3;
  for (int r = 0; r < reps; ++r)
    dgemm_("N", "N", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);
  return reps * 2.0 * n * double(n) * n / (Now() - t0) / 1e9;
}

int RunOrderings(int size) {
  Model m = CylinderModel(size);
  m.fixed = {{"zmin", {true, true, true}}, {"zmax", {true, true, true}}};
  ResidualOperator op(m);
  const StepLoads loads = op.Loads(0.0, {});
  Eigen::VectorXd u = Eigen::VectorXd::Zero(op.NumDofs()), f;
  SparseMatrix K = op.Pattern();
  op.Assemble(u, loads, false, &f, &K);
  const std::vector<char>& c = op.constrained();
  for (int col = 0; col < K.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(K, col); it; ++it)
      if (c[it.row()] || c[col]) it.valueRef() = it.row() == col ? 1.0 : 0.0;
  std::printf("size %d: %d dofs, nnz(K) = %ld (both triangles)\n", size, op.NumDofs(),
              static_cast<long>(K.nonZeros()));
  for (const char* name : {"auto", "metis", "amd"}) {
    LinearSolver ls(LinearSolver::ParseOrdering(name));
    SetupHints h;
    LinearStatus s = ls.Setup(K, h);  // analysis + first factorisation
    const double analyze = ls.stats().analyze_seconds;
    double best = 1e300;
    for (int r = 0; r < 3; ++r) {
      const double t0 = Now();
      s = ls.Setup(K, h);
      best = std::min(best, Now() - t0);
    }
    const LinearStats& st = ls.stats();
    std::printf("  ordering %-5s: nnz(L) %.3e, %.3e flops, analysis %.3f s, factorisation %.3f s "
                "(best of 3) = %.1f GFlop/s (%s)\n",
                name, st.factor_nnz, st.factor_flops, analyze, best, st.factor_flops / best / 1e9,
                s.method.c_str());
  }
  std::printf("  OpenBLAS dgemm n = 2000: %.1f GFlop/s (threads: OPENBLAS_NUM_THREADS=%s)\n",
              DgemmGflops(2000), std::getenv("OPENBLAS_NUM_THREADS") ? std::getenv("OPENBLAS_NUM_THREADS") : "default");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  bool sequence = false, orderings = false;
  int size = 0, steps = 20;
  SolverOptions options;
  std::vector<std::string> solver_flags;
  std::vector<std::string> positional;
  try {
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--sequence") sequence = true;
      else if (a == "--orderings") orderings = true;
      else if (a == "--size" && i + 1 < args.size()) size = std::atoi(args[++i].c_str());
      else if (a == "--steps" && i + 1 < args.size()) steps = std::atoi(args[++i].c_str());
      else if (a == "--threads" && i + 1 < args.size()) omp_set_num_threads(std::atoi(args[++i].c_str()));
      else if (cosim::cli::IsSolverFlag(a) && i + 1 < args.size()) {
        solver_flags.push_back(a);
        solver_flags.push_back(args[++i]);
      } else if (a == "--help" || a == "-h") {
        std::printf("see the comment at the top of bench/fem_cylinder_bench.cc\n%s",
                    cosim::cli::SolverFlagsHelp());
        return 0;
      } else if (!a.empty() && a[0] != '-') positional.push_back(a);
      else {
        std::fprintf(stderr, "fem_cylinder_bench: unexpected argument '%s'\n", a.c_str());
        return 2;
      }
    }
    cosim::cli::ApplySolverFlags(solver_flags, &options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fem_cylinder_bench: %s\n", e.what());
    return 2;
  }
  if (size < 0 || size > 2 || steps < 1) {
    std::fprintf(stderr, "fem_cylinder_bench: --size 0..2, --steps >= 1\n");
    return 2;
  }
  try {
    if (orderings) return RunOrderings(size);
    if (sequence) return RunSequence(size, steps, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fem_cylinder_bench: %s\n", e.what());
    return 1;
  }
  const int sizes = positional.size() > 0 ? std::atoi(positional[0].c_str()) : 3;
  const double stretch = positional.size() > 1 ? std::atof(positional[1].c_str()) : 0.1;
  const int nsteps = positional.size() > 2 ? std::atoi(positional[2].c_str()) : 2;
  const int first = positional.size() > 3 ? std::atoi(positional[3].c_str()) : 0;
  std::printf("fem_cylinder_bench: Tet10 mixed, neo-Hookean K/mu = 1e3, %.3g %% stretch in %d steps\n",
              100 * stretch, nsteps);
  for (int i = first; i < sizes && i < 3; ++i) RunSize(i, stretch, nsteps);
  return 0;
}
