#include "cli/solver_flags.h"

#include <stdexcept>

#include "cli/numbers.h"
#include "fem/linear_solver.h"

namespace cosim::cli {

namespace {
int ParsePositiveInt(const std::string& flag, const std::string& v) {
  const double d = ParseFiniteNumber(flag, v);
  if (d < 1 || d != static_cast<int>(d))
    throw std::invalid_argument(flag + ": not a positive integer: '" + v + "'");
  return static_cast<int>(d);
}
}  // namespace

bool IsSolverFlag(const std::string& a) {
  static const char* kFlags[] = {"--method", "--predictor", "--linear-solver", "--ordering",
                                 "--krylov", "--preconditioner", "--linear-rtol",
                                 "--linear-max-iterations", "--residual-tol", "--displacement-tol",
                                 "--energy-tol", "--max-updates", "--max-iterations", "--stabilization"};
  for (const char* f : kFlags)
    if (a == f) return true;
  return false;
}

void ApplySolverFlags(const Args& pairs, fem::SolverOptions* options) {
  for (size_t i = 0; i < pairs.size(); ++i) ParseSolverFlag(pairs, &i, options);
  options->Validate();
}

bool ParseSolverFlag(const Args& args, size_t* i, fem::SolverOptions* o) {
  const std::string& a = args[*i];
  if (!IsSolverFlag(a)) return false;
  if (*i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
  const std::string& v = args[++*i];
  try {
    if (a == "--method") o->newton.method = fem::ParseNonlinearMethod(v);
    else if (a == "--predictor") o->newton.predictor = fem::ParsePredictor(v);
    else if (a == "--linear-solver") o->linear.backend = v;
    else if (a == "--ordering") o->linear.ordering = v;
    else if (a == "--krylov") o->linear.krylov = v;
    else if (a == "--preconditioner") o->linear.preconditioner = v;
    else if (a == "--linear-rtol") o->linear.rtol = ParseFiniteNumber(a, v);
    else if (a == "--linear-max-iterations") o->linear.max_iterations = ParsePositiveInt(a, v);
    else if (a == "--residual-tol") o->newton.tol.residual_tol = ParseFiniteNumber(a, v);
    else if (a == "--displacement-tol") o->newton.tol.displacement_tol = ParseFiniteNumber(a, v);
    else if (a == "--energy-tol") o->newton.tol.energy_tol = ParseFiniteNumber(a, v);
    else if (a == "--max-updates") o->newton.max_updates = ParsePositiveInt(a, v);
    else if (a == "--max-iterations") o->newton.max_iterations = ParsePositiveInt(a, v);
    else if (a == "--stabilization") o->newton.stabilization_time = ParseFiniteNumber(a, v);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    throw std::invalid_argument(m.rfind(a, 0) == 0 ? m : a + ": " + m);
  }
  return true;
}

const char* SolverFlagsHelp() {
  return "  solver (override the file's <step>/<linear_solver>; fem/io/PROBLEM_FORMAT.md):\n"
         "  --method M            newton (default) | modified-newton | bfgs\n"
         "  --predictor P         tangent (default) | extrapolate (from the last two steps)\n"
         "                        | quadratic (the parabola through the last three)\n"
         "  --max-updates N       BFGS updates per factorisation (default 10)\n"
         "  --max-iterations N    Newton iterations per step (default 25)\n"
         "  --residual-tol X      relative residual (default 1e-8; 0 = off)\n"
         "  --displacement-tol X  relative update (default 1e-8; 0 = off)\n"
         "  --energy-tol X        relative energy |du.R| (default 0 = off; FEBio uses 0.01)\n"
         "  --stabilization T     viscous stabilisation of static steps, time constant [s] (default 0 = off)\n"
         "  --linear-solver B     cholmod (default) | petsc (if built: iterative or MUMPS, MPI)\n"
         "  --ordering O          cholmod: auto (default) | metis | amd (on the node graph)\n"
         "  --krylov K            petsc: cg (default) | gmres | minres | preonly (direct)\n"
         "  --preconditioner P    petsc: gamg (default) | hypre | mumps | jacobi\n"
         "  --linear-rtol X       iterative: relative tolerance floor (default 1e-8)\n"
         "  --linear-max-iterations N  iterative: Krylov iteration limit (default 1000)\n";
}

}  // namespace cosim::cli
