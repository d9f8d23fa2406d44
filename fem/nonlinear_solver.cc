#include "fem/nonlinear_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cosim::fem {

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* StatusText(ElementStatus s) {
  switch (s) {
    case ElementStatus::kOk: return "ok";
    case ElementStatus::kInvertedReference: return "element inverted in the reference mesh";
    case ElementStatus::kInverted: return "element inverted (J <= 0)";
    case ElementStatus::kNotFinite: return "non-finite stress in element";
  }
  return "?";
}

std::string Describe(const AssemblyStatus& as) {
  std::ostringstream os;
  os << StatusText(as.status) << ": element " << as.element + 1 << " (1-based), J = " << as.min_J;
  if (!as.message.empty()) os << " (" << as.message << ")";
  return os.str();
}

}  // namespace

NonlinearSolver::NonlinearSolver(ResidualOperator* op, const NewtonOptions& newton,
                                 const LinearSolverOptions& linear)
    : op_(op), opt_(newton), lin_opt_(linear), quasi_newton_(newton.method != NonlinearMethod::kNewton) {
  LinearSystemInfo info;
  info.coordinates = op->model().mesh.nodes;
  info.constrained = op->constrained();
  info.comm = op->comm().Size() > 1 ? &op->comm() : nullptr;
  linear_ = MakeLinearBackend(linear, info);
  if (quasi_newton_ && !linear_->IsDirect())
    throw std::invalid_argument(std::string("nonlinear method ") + Name(newton.method) +
                                " reuses a factorisation and needs a direct linear solver; '" +
                                linear.backend + "' with " + linear.krylov + "/" +
                                linear.preconditioner + " is iterative (use newton)");
  if (op->comm().Size() > 1 && linear_->Name() == "cholmod")
    throw std::invalid_argument(
        "a distributed run needs a distributed linear solver (the petsc backend); cholmod runs on "
        "one process");
  K_ = op->Pattern();
}

double NonlinearSolver::FreeDot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  const std::vector<char>& c = op_->constrained();
  double s = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!c[i]) s += a(i) * b(i);
  return s;
}

bool NonlinearSolver::Factorize(const TimeIntegrator& ti, StepReport* rep, std::string* why) {
  const std::vector<char>& constrained = op_->constrained();
  const int ndof = static_cast<int>(K_.rows());
  // Constrained rows and columns -> diag * identity, diag = mean |K_ii| over
  // the free dofs (owned ones, summed over processes).
  const Communicator& comm = op_->comm();
  double sums[2] = {0, 0};
  for (int c = 0; c < ndof; ++c) {
    if (constrained[c] || !comm.Owns(c / 3)) continue;
    for (SparseMatrix::InnerIterator itK(K_, c); itK; ++itK)
      if (itK.row() == c) {
        sums[0] += std::abs(itK.value());
        sums[1] += 1;
      }
  }
  comm.Sum(sums, 2);
  diag_ = sums[1] > 0 ? sums[0] / sums[1] : 1.0;
  if (quasi_newton_) {
    // Keep the free-row / constrained-column block for later prescribed increments.
    std::vector<Eigen::Triplet<double, int>> t;
    for (int c = 0; c < ndof; ++c) {
      if (!constrained[c]) continue;
      for (SparseMatrix::InnerIterator itK(K_, c); itK; ++itK)
        if (!constrained[itK.row()]) t.emplace_back(static_cast<int>(itK.row()), c, itK.value());
    }
    K_fc_.resize(ndof, ndof);
    K_fc_.setFromTriplets(t.begin(), t.end());
  }
  for (int c = 0; c < ndof; ++c)
    for (SparseMatrix::InnerIterator itK(K_, c); itK; ++itK) {
      const int r = static_cast<int>(itK.row());
      if (constrained[r] || constrained[c]) itK.valueRef() = (r == c) ? diag_ : 0.0;
    }
  const LinearStats before = linear_->stats();
  SetupHints hints;
  hints.symmetric = op_->symmetric();
  hints.approximate_ok = qn_;
  const LinearStatus s = linear_->Setup(K_, hints);
  const LinearStats& after = linear_->stats();
  rep->analyze_seconds += after.analyze_seconds - before.analyze_seconds;
  rep->factor_seconds += after.setup_seconds - before.setup_seconds;
  ++rep->factorizations;
  rep->linear_method = s.method;
  bfgs_.Clear();
  if (!s.ok) {
    factor_valid_ = false;
    *why = s.error;
    return false;
  }
  factor_valid_ = true;
  factor_pattern_ = op_->PatternVersion();
  factor_c0_ = ti.MassFactor();
  return true;
}

bool NonlinearSolver::ApplyInverse(const Eigen::VectorXd& b, Eigen::VectorXd* x, double rtol,
                                   StepReport* rep, std::string* why) {
  Eigen::VectorXd tmp = b;
  for (int i = static_cast<int>(bfgs_.v.size()) - 1; i >= 0; --i) tmp += bfgs_.v[i] * bfgs_.w[i].dot(tmp);
  const LinearStats before = linear_->stats();
  const LinearStatus s = linear_->Solve(tmp, x, rtol);
  const LinearStats& after = linear_->stats();
  rep->solve_seconds += after.solve_seconds - before.solve_seconds;
  rep->linear_iterations += s.iterations;
  if (!s.ok) {
    *why = s.error;
    return false;
  }
  for (size_t i = 0; i < bfgs_.v.size(); ++i) *x += bfgs_.w[i] * bfgs_.v[i].dot(*x);
  return true;
}

bool NonlinearSolver::Update(double s, const Eigen::VectorXd& du, const Eigen::VectorXd& R0,
                             const Eigen::VectorXd& R1) {
  const std::vector<char>& c = op_->constrained();
  const Eigen::Index n = du.size();
  Eigen::VectorXd d(n), g(n), r0(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool f = !c[i];
    d(i) = f ? s * du(i) : 0.0;
    g(i) = f ? R0(i) - R1(i) : 0.0;
    r0(i) = f ? R0(i) : 0.0;
  }
  const double dg = d.dot(g);       // ~ d^T K d > 0 for a positive definite secant
  const double dr = s * d.dot(r0);  // = d^T K_prev d
  if (!(dg > 0) || !(dr > 0)) return false;
  const double cond = std::sqrt(dg / dr);
  if (!(cond <= opt_.max_condition)) return false;
  bfgs_.v.push_back(-cond * s * r0 - g);
  bfgs_.w.push_back(d / dg);
  return true;
}

StepReport NonlinearSolver::Solve(const StepLoads& loads, const TimeIntegrator& ti,
                                  bool tangent_predictor, Eigen::VectorXd* u_io,
                                  Eigen::VectorXd* f_int_out, bool full_newton) {
  qn_ = quasi_newton_ && !full_newton;
  StepReport rep;
  rep.time = loads.time;
  rep.dt = ti.dt();
  rep.region_activation = loads.region_activation;
  rep.linear_method = linear_->Name() + " (kept)";
  const int ndof = op_->NumDofs();
  const std::vector<char>& constrained = op_->constrained();
  const bool dynamic = ti.dynamic();
  const double c0 = ti.MassFactor();
  // Viscous stabilisation of a static step: damping (tau_s / dt) D.
  const bool stab = !dynamic && opt_.stabilization_time > 0 && ti.dt() > 0;
  const double cs = stab ? opt_.stabilization_time / ti.dt() : 0.0;
  const ConvergenceCriteria& tol = opt_.tol;
  const Communicator& comm = op_->comm();
  Eigen::VectorXd& u = *u_io;

  Eigen::VectorXd du_c = Eigen::VectorXd::Zero(ndof);
  bool bc_changes = false;
  if (tangent_predictor)
    for (int i = 0; i < ndof; ++i)
      if (constrained[i]) {
        du_c(i) = loads.u_prescribed(i) - u(i);
        if (du_c(i) != 0) bc_changes = true;
      }
  if (!opt_.reuse_across_steps || (dynamic && c0 != factor_c0_)) factor_valid_ = false;
  // A kept factorisation starts each step without the last step's BFGS
  // updates: they describe secants around the previous state, and applied
  // to the new prescribed increment they spoil the first iterate.
  bfgs_.Clear();

  auto fail = [&](const std::string& why, const AssemblyStatus* s) {
    factor_valid_ = false;
    bfgs_.Clear();
    rep.converged = false;
    rep.reason = why;
    if (s) {
      rep.element = s->element;
      rep.min_J = s->min_J;
    }
    return rep;
  };
  Eigen::VectorXd f_int(ndof), R, R_new, rhs(ndof), du(ndof);
  bool K_at_u = false;  // K_ holds the tangent at the current u
  auto assemble = [&](const Eigen::VectorXd& uu, bool update, bool with_K) {
    const double t0 = Now();
    const AssemblyStatus s = op_->Assemble(uu, loads, update, &f_int, with_K ? &K_ : nullptr);
    rep.assemble_seconds += Now() - t0;
    K_at_u = with_K && s.ok;
    return s;
  };
  // R = f_ext - f_int - M a(u).
  auto residual = [&](const Eigen::VectorXd& uu) {
    Eigen::VectorXd r = loads.f_ext - f_int;
    if (stab) r -= cs * stab_diag_.cwiseProduct(uu - ti.StartDisplacement());
    if (dynamic) {
      Eigen::VectorXd ma = op_->Mass() * ti.Acceleration(uu);
      comm.GatherOwned(&ma);
      r -= ma;
    }
    return r;
  };

  const bool need_diag = stab && stab_diag_.size() != ndof;
  const bool need_K0 = !qn_ || !factor_valid_;
  AssemblyStatus as = assemble(u, true, need_K0);
  if (!as.ok) return fail(Describe(as) + " at the start of the step", &as);
  if (need_diag) {
    // D: a lumped shear stiffness, mu0_e V_e / h_e^2 of each element (initial
    // shear modulus, volume and mean edge of its corner tetrahedron) shared
    // equally by its nodes. Not the tangent's diagonal: in a nearly
    // incompressible body that holds the bulk modulus, and damping K/mu0 times
    // stronger than the shear stiffness made isochoric modes relax a thousand
    // times slower than tau_s (a muscle belly left behind its moving bones).
    const Model& model = op_->model();
    const Mesh& mesh = model.mesh;
    const int nn = mesh.NodesPerElem();
    stab_diag_ = Eigen::VectorXd::Zero(ndof);
    for (int e = 0; e < mesh.NumElements(); ++e) {
      const int* c = &mesh.connectivity[static_cast<size_t>(nn) * e];
      const Eigen::Vector3d &x0 = mesh.nodes[c[0]], &x1 = mesh.nodes[c[1]], &x2 = mesh.nodes[c[2]], &x3 = mesh.nodes[c[3]];
      const double V = std::abs((x1 - x0).cross(x2 - x0).dot(x3 - x0)) / 6.0;
      const double h = ((x1 - x0).norm() + (x2 - x0).norm() + (x3 - x0).norm() + (x2 - x1).norm() +
                        (x3 - x1).norm() + (x3 - x2).norm()) / 6.0;
      const double mu = InitialShearModulus(model.materials.at(model.region_material.at(mesh.element_region[e])));
      const double d = mu * V / (h * h) / nn;
      for (int k = 0; k < nn; ++k)
        for (int j = 0; j < 3; ++j) stab_diag_(3 * c[k] + j) += d;
    }
    for (int i = 0; i < ndof; ++i)
      if (constrained[i]) stab_diag_(i) = 0.0;
  }

  double rnorm_prev = std::numeric_limits<double>::infinity();
  double energy0 = 0, energy_last = 0, eta_du_norm = 0;
  bool reform_next = false;
  for (int it = 0;; ++it) {
    R = residual(u);
    const double rnorm = std::sqrt(FreeDot(R, R));
    rep.residual_history.push_back(rnorm);
    rep.min_J = as.min_J;
    rep.energy = as.energy;
    const double fscale = std::max({f_int.norm(), loads.f_ext.norm(), op_->force_floor()});
    if (!std::isfinite(rnorm)) return fail("residual is not finite", nullptr);
    bool converged;
    if (it == 0) {
      const double r0tol = tol.residual_tol > 0 ? tol.residual_tol : 1e-12;
      converged = !bc_changes && rnorm <= r0tol * fscale;
    } else {
      converged = true;
      if (tol.residual_tol > 0) converged &= rnorm <= tol.residual_tol * fscale;
      if (tol.displacement_tol > 0)
        converged &= eta_du_norm <= tol.displacement_tol * std::max(u.norm(), op_->length_floor());
      if (tol.energy_tol > 0) converged &= energy_last <= tol.energy_tol * energy0;
    }
    if (converged) {
      // Augmented Lagrangian: update multipliers and go on iterating if they moved.
      const bool more = rep.augmentations < opt_.max_augmentations && op_->Augment(u, rep.time);
      if (!more) {
        rep.converged = true;
        rep.iterations = it;
        if (stab) {
          const Eigen::VectorXd d = u - ti.StartDisplacement();
          double e = 0;
          for (int i = 0; i < ndof; ++i)
            if (!constrained[i] && comm.Owns(i / 3)) e += cs * stab_diag_(i) * d(i) * d(i);
          comm.Sum(&e, 1);
          rep.stabilization_energy = e;
        }
        break;
      }
      ++rep.augmentations;
      as = assemble(u, true, !qn_);
      if (!as.ok) return fail("assembly failed after an augmentation: " + Describe(as), &as);
      R = residual(u);
    }
    if (it >= opt_.max_iterations + 4 * rep.augmentations) {
      std::ostringstream os;
      os << "Newton did not converge in " << opt_.max_iterations << " iterations (residual " << rnorm
         << " N, tolerance " << tol.residual_tol * fscale << " N)";
      return fail(os.str(), nullptr);
    }
    // Refactorise? Newton: always. Quasi-Newton: when there is no usable
    // factorisation, the pattern grew, or the last iteration asked for it.
    bool reform = !qn_ || !factor_valid_ || reform_next ||
                  factor_pattern_ != op_->PatternVersion();
    if (qn_ && !reform && it > 0 && it == opt_.max_iterations / 2 && rep.factorizations == 0)
      reform = true;  // slow progress on an old factorisation: one fresh tangent
    reform_next = false;
    if (reform && !K_at_u) {
      as = assemble(u, false, true);
      if (!as.ok) return fail(Describe(as) + ", Newton iteration " + std::to_string(it + 1), &as);
    }
    // Linear system with Dirichlet conditions: du_c imposed on iteration 0.
    const bool impose = it == 0 && bc_changes;
    rhs = R;
    if (reform) {
      if (dynamic) {
        const SparseMatrix& M = op_->Mass();
        double* kv = K_.valuePtr();
        const double* mv = M.valuePtr();
        for (Eigen::Index k = 0; k < K_.nonZeros(); ++k) kv[k] += c0 * mv[k];
      }
      if (stab)
        for (int c = 0; c < ndof; ++c)
          for (SparseMatrix::InnerIterator itK(K_, c); itK; ++itK)
            if (itK.row() == c) itK.valueRef() += cs * stab_diag_(c);
      if (impose) {
        Eigen::VectorXd kdc = K_ * du_c;
        comm.GatherOwned(&kdc);
        rhs -= kdc;
      }
      std::string why;
      if (!Factorize(ti, &rep, &why)) return fail("linear solver failed (singular tangent): " + why, nullptr);
      K_at_u = false;  // K_ now holds the effective, Dirichlet-treated matrix
    } else if (impose) {
      // Kept factorisation: the prescribed increment through its own coupling block.
      Eigen::VectorXd kdc = K_fc_ * du_c;
      comm.GatherOwned(&kdc);
      rhs -= kdc;
    }
    // The constrained rows and columns of the matrix are decoupled (identity
    // times diag): their right-hand side is zero, and their update is set to
    // the prescribed increment after the solve. (Putting diag * du_c there
    // would make an iterative solver's relative tolerance measure the
    // constrained rows instead of the equations.)
    for (int i = 0; i < ndof; ++i)
      if (constrained[i]) rhs(i) = 0.0;
    double lin_tol = lin_opt_.rtol;
    if (!linear_->IsDirect() && lin_opt_.inexact_newton) {
      // Eisenstat-Walker (choice 2, gamma 0.9, alpha 2), clipped to
      // [rtol, 1e-4], no finer than the Newton tolerance needs; the
      // prescribed increment (iteration 0) to 1e-6. Looser forcing terms
      // (the usual eta_max = 0.1) let nearly incompressible iterates leave the
      // region where the tangent is positive definite: on the Tet10 block
      // (K/mu = 1e3) eta_max = 1e-2 took 170 Newton iterations for 10 steps,
      // 1e-4 about 50, exact solves 40.
      double eta = it == 0 ? 1e-6 : 0.9 * std::pow(rnorm / rnorm_prev, 2.0);
      if (tol.residual_tol > 0 && rnorm > 0) eta = std::max(eta, 0.5 * tol.residual_tol * fscale / rnorm);
      lin_tol = std::clamp(eta, lin_opt_.rtol, 1e-4);
    }
    std::string why;
    if (!ApplyInverse(rhs, &du, lin_tol, &rep, &why))
      return fail("linear solver failed: " + why, nullptr);
    for (int i = 0; i < ndof; ++i)
      if (constrained[i]) du(i) = impose ? du_c(i) : 0.0;  // exact, no round-off
    if (it == 0) energy0 = std::abs(FreeDot(du, rhs));  // includes the prescribed increment

    // Line search (not on iteration 0, whose prescribed part must be taken whole; if that
    // iterate inverts an element, only its free part is cut back).
    const double s0 = FreeDot(du, R);
    double eta = 1.0;
    Eigen::VectorXd u_trial;
    for (int ls = 0;; ++ls) {
      if (it == 0 && eta < 1.0) {
        u_trial = u + eta * du;
        for (int i = 0; i < ndof; ++i)
          if (constrained[i]) u_trial(i) = u(i) + du(i);
      } else {
        u_trial = u + eta * du;
      }
      as = assemble(u_trial, ls == 0, !qn_);
      if (!as.ok) {
        if (opt_.line_search && ls < 6) {
          eta *= 0.5;
          continue;
        }
        return fail(Describe(as) + ", Newton iteration " + std::to_string(it + 1), &as);
      }
      if (it == 0 || !opt_.line_search || ls >= 3) break;
      const double s1 = FreeDot(du, residual(u_trial));
      if (!(std::abs(s1) > 0.9 * std::abs(s0)) || s0 == s1) break;
      const double eta_new = std::clamp(eta * s0 / (s0 - s1), 0.1, 1.0);
      if (std::abs(eta_new - eta) < 1e-3) break;
      eta = eta_new;
    }
    eta_du_norm = eta * du.norm();
    if (qn_ || tol.energy_tol > 0) {
      R_new = residual(u_trial);
      energy_last = std::abs(eta * FreeDot(du, R_new));
    }
    if (qn_ && !impose) {
      const double rnorm_new = std::sqrt(FreeDot(R_new, R_new));
      if (opt_.method == NonlinearMethod::kBfgs) {
        const bool updated = static_cast<int>(bfgs_.v.size()) < opt_.max_updates && Update(eta, du, R, R_new);
        if (updated) ++rep.bfgs_updates;
        reform_next = !updated || rnorm_new > rnorm;
      } else {
        reform_next = rnorm_new > opt_.stall_ratio * rnorm;
      }
    }
    rnorm_prev = rnorm;
    u = std::move(u_trial);
  }
  *f_int_out = std::move(f_int);
  return rep;
}

}  // namespace cosim::fem
