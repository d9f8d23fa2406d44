// Solver policy, apart from the model: the analysis type, step control
// (cut-back and growth), the nonlinear method and its convergence test, the
// Newmark parameters and the linear-solver backend.
//
// A Model says what is simulated (mesh, materials, boundary conditions,
// curves); SolverOptions say how. Problem files carry both (the <step>
// element fills SolverOptions); code that wants another policy for the same
// model builds a second Solver with other options, never a copy of the model.
//
// Units: times in s, forces in N, displacements in mm.
#pragma once

#include <string>
#include <vector>

namespace cosim::fem {

enum class Analysis { kStatic, kDynamic };

// Step control of Solver::Run.
struct StepControl {
  double end_time = 1.0;      // [s]
  double dt = 0.1;            // initial step [s]
  double dt_min = 1e-6;       // [s]
  double dt_max = 0.1;        // [s]
  int easy_iterations = 6;    // grow dt after a step that needed at most this many
                              // Newton iterations per augmented-Lagrangian pass
  double growth = 1.5;        // dt growth factor after easy steps (>= 1)
  double cutback = 0.5;       // dt factor after a failed step, in (0, 1)
  std::vector<double> must_points;  // times the stepper must land on (outputs)
};

// Newton-Raphson (a new factorisation every iteration), modified Newton (one
// factorisation reused until convergence stalls) or BFGS (the reused
// factorisation corrected by Matthies-Strang rank-two updates, as FEBio does).
enum class NonlinearMethod { kNewton, kModifiedNewton, kBfgs };

// How the first iterate of a step is obtained.
//  kTangent: the prescribed increment is imposed through the tangent at the
//    start of the step (one linear solve; Newton's first iteration).
//  kExtrapolate: every dof is extrapolated linearly from the last two
//    converged states; what the prescribed dofs then miss of their new values
//    is imposed through the tangent in Newton's first iteration (as kTangent
//    does with the whole increment), so the free dofs next to a moving
//    attachment follow it smoothly. Falls back to kTangent on the first step.
//    Smooth prescribed motions (bones) then start next to the answer.
//  kQuadratic: the same with the parabola through the last three converged
//    states (their own step sizes); linear extrapolation when only two exist.
//    Its error is O(dt^3) where the linear one is O(dt^2): under accelerating
//    bone motion the first residual of a step is much smaller, so steps can be
//    larger for the same iterations.
enum class Predictor { kTangent, kExtrapolate, kQuadratic };

// Convergence of a step: every test with a positive tolerance must hold.
//  residual:     |R_free| <= residual_tol * max(|f_int|, |f_ext|, force floor)
//  displacement: |last update| <= displacement_tol * max(|u|, 1e-6 L), L the
//                bounding-box diagonal (a step that holds a pose has u ~ 0)
//  energy:       |du_k . R_k| <= energy_tol * |du_0 . R_0|   (FEBio's etol)
// At least one of residual_tol and energy_tol must be positive.
struct ConvergenceCriteria {
  double residual_tol = 1e-8;
  double displacement_tol = 1e-8;
  double energy_tol = 0.0;
};

struct NewtonOptions {
  NonlinearMethod method = NonlinearMethod::kNewton;
  Predictor predictor = Predictor::kTangent;
  int max_iterations = 25;   // per step (plus 4 per augmented-Lagrangian pass)
  ConvergenceCriteria tol;
  bool line_search = true;
  int max_augmentations = 10;  // augmented-Lagrangian passes per step (contact)
  // Quasi-Newton (modified Newton, BFGS):
  int max_updates = 10;          // BFGS updates on one factorisation before a new one
  double max_condition = 1e5;    // a BFGS update whose condition estimate exceeds this
                                 // is refused and the tangent refactorised (Matthies-Strang)
  bool reuse_across_steps = true;  // keep the factorisation from one step to the next
  // Modified Newton / BFGS refactorise when an iteration reduces the
  // residual norm by less than this factor (0 < stall_ratio < 1).
  double stall_ratio = 0.7;
  // Viscous stabilisation of static steps (0 = off) [s]: a static step adds
  // the damping force (tau_s / dt) D (u - u_n), D a lumped shear stiffness
  // (mu0 V / h^2 of each element shared by its nodes; free dofs), and
  // (tau_s / dt) D to the tangent. It carries a quasi-static path past a limit point or a local
  // instability (a buckling muscle sheet, folding tissue) that a static
  // Newton step cannot pass, as Abaqus' *STATIC, STABILIZE does; the energy it
  // dissipates is reported per step (StepReport::stabilization_energy), to be
  // compared with the strain energy. Ignored in dynamic steps.
  double stabilization_time = 0.0;
};

struct NewmarkParameters {
  // Average acceleration by default (unconditionally stable, no dissipation).
  double beta = 0.25;
  double gamma = 0.5;
};

// The linear-solver backend (fem/linear_solver.h). "cholmod" (default): sparse
// direct Cholesky; other names come from backends registered at run time
// (the PETSc backend registers "petsc").
struct LinearSolverOptions {
  std::string backend = "cholmod";
  // Fill-reducing ordering of the direct solver: "auto" (CHOLMOD's own choice
  // between AMD and METIS on the scalar matrix), "metis" or "amd" (computed on
  // the node graph and expanded to the 3 dofs of each node).
  std::string ordering = "auto";
  // Iterative backends: Krylov method and preconditioner (backend-specific
  // names, e.g. "cg" / "gamg"), iteration limit, and the relative tolerance.
  // With inexact_newton the tolerance of each solve follows the Newton
  // residual (Eisenstat-Walker choice 2, clipped to [rtol, 0.1]).
  std::string krylov = "cg";
  std::string preconditioner = "gamg";
  int max_iterations = 1000;
  double rtol = 1e-8;
  bool inexact_newton = true;
  // Reuse the preconditioner over the Newton iterations of a step (rebuilt
  // when the Krylov iteration count doubles over its first solve).
  bool reuse_preconditioner = true;
};

struct SolverOptions {
  Analysis analysis = Analysis::kStatic;
  StepControl step;
  NewtonOptions newton;
  NewmarkParameters newmark;
  LinearSolverOptions linear;
  // Throws std::invalid_argument naming the field if any value is out of range.
  void Validate() const;
};

const char* Name(NonlinearMethod m);
const char* Name(Predictor p);
// "newton" | "modified-newton" | "bfgs"; throws std::invalid_argument otherwise.
NonlinearMethod ParseNonlinearMethod(const std::string& s);
// "tangent" | "extrapolate" | "quadratic"; throws std::invalid_argument otherwise.
Predictor ParsePredictor(const std::string& s);

}  // namespace cosim::fem
