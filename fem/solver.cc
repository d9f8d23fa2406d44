#include "fem/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include <Eigen/Geometry>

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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Solver::Solver(const Model& model) : model_(model), assembler_(model) {
  model_.Validate();
  for (const Material& m : model.materials) {
    ValidateMaterial(m);
    for (const IsochoricPart& p : m.parts)
      if (const auto* a = std::get_if<ActiveFiber>(&p))
        if (a->measure != ActiveFiber::Measure::kKirchhoff) symmetric_ = false;
  }
  const Mesh& mesh = model.mesh;
  constrained_.assign(3 * mesh.NumNodes(), 0);
  for (const FixedBc& b : model.fixed)
    for (int n : mesh.node_sets.at(b.node_set))
      for (int j = 0; j < 3; ++j)
        if (b.dofs[j]) constrained_[3 * n + j] = 1;
  for (const PrescribedBc& b : model.prescribed)
    for (int n : mesh.node_sets.at(b.node_set)) constrained_[3 * n + b.dof] = 1;
  for (const RigidAttachment& r : model.rigid)
    for (int n : mesh.node_sets.at(r.node_set))
      for (int j = 0; j < 3; ++j) constrained_[3 * n + j] = 1;
  // Absolute force scale for residual checks when forces vanish (rigid
  // motions): 1e-3 * (largest shear modulus) * (bounding-box diagonal)^2.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& x : mesh.nodes) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  double mu_max = 0;
  for (const Material& m : model.materials) mu_max = std::max(mu_max, InitialShearModulus(m));
  const double L = mesh.nodes.empty() ? 1.0 : (hi - lo).norm();
  force_floor_ = 1e-3 * std::max(mu_max, 1e-300) * L * L;
  K_ = assembler_.Pattern();
  if (model.control.analysis == Analysis::kDynamic) M_ = assembler_.Mass();
}

std::vector<double> Solver::ElementActivation(double t, const StepInputs& inputs) const {
  const Mesh& mesh = model_.mesh;
  std::vector<double> region(mesh.region_names.size(), 0.0);
  for (const RegionActivation& a : model_.activations)
    region[mesh.RegionId(a.region)] += a.scale * model_.Curve(a.curve, t);
  for (size_t r = 0; r < region.size() && r < inputs.region_activation.size(); ++r)
    if (std::isfinite(inputs.region_activation[r])) region[r] = inputs.region_activation[r];
  for (double& a : region) a = std::clamp(a, 0.0, 1.0);
  std::vector<double> out(mesh.NumElements());
  for (int e = 0; e < mesh.NumElements(); ++e) out[e] = region[mesh.element_region[e]];
  return out;
}

Eigen::VectorXd Solver::ExternalForce(double t) const {
  const Mesh& mesh = model_.mesh;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * mesh.NumNodes());
  for (const NodalLoad& l : model_.nodal_loads) {
    const Eigen::Vector3d F = l.force * model_.Curve(l.curve, t);
    for (int n : mesh.node_sets.at(l.node_set)) f.segment<3>(3 * n) += F;
  }
  for (const SurfaceLoad& l : model_.surface_loads) {
    const double c = model_.Curve(l.curve, t);
    for (const Facet& fc : mesh.facet_sets.at(l.facet_set)) {
      const Eigen::Vector3d &x0 = mesh.nodes[fc.nodes[0]], &x1 = mesh.nodes[fc.nodes[1]],
                            &x2 = mesh.nodes[fc.nodes[2]];
      const Eigen::Vector3d area_normal = 0.5 * (x1 - x0).cross(x2 - x0);  // |.| = area
      // Dead load per unit reference area: traction plus pressure along -N.
      const Eigen::Vector3d F = c * (l.traction * area_normal.norm() - l.pressure * area_normal);
      if (fc.num_nodes == 3) {
        for (int k = 0; k < 3; ++k) f.segment<3>(3 * fc.nodes[k]) += F / 3.0;
      } else {
        // Quadratic triangle, uniform load: corners 0, mid-edge nodes 1/3 each.
        for (int k = 3; k < 6; ++k) f.segment<3>(3 * fc.nodes[k]) += F / 3.0;
      }
    }
  }
  return f;
}

Eigen::VectorXd Solver::PrescribedValues(double t, const StepInputs& inputs) const {
  const Mesh& mesh = model_.mesh;
  Eigen::VectorXd uc = Eigen::VectorXd::Constant(3 * mesh.NumNodes(), kNaN);
  for (const FixedBc& b : model_.fixed)
    for (int n : mesh.node_sets.at(b.node_set))
      for (int j = 0; j < 3; ++j)
        if (b.dofs[j]) uc(3 * n + j) = 0.0;
  for (const PrescribedBc& b : model_.prescribed) {
    const double v = b.scale * model_.Curve(b.curve, t);
    const std::vector<int>& nodes = mesh.node_sets.at(b.node_set);
    for (size_t i = 0; i < nodes.size(); ++i)
      uc(3 * nodes[i] + b.dof) = b.node_values.empty() ? v : v * b.node_values[i];
  }
  for (size_t r = 0; r < model_.rigid.size(); ++r) {
    const RigidAttachment& ra = model_.rigid[r];
    const Eigen::Isometry3d X_WB = (r < inputs.rigid_poses.size() && inputs.rigid_poses[r])
                                       ? *inputs.rigid_poses[r]
                                       : RigidPoseAt(ra.motion, model_, t);
    for (int n : mesh.node_sets.at(ra.node_set))
      uc.segment<3>(3 * n) = X_WB * mesh.nodes[n] - mesh.nodes[n];
  }
  return uc;
}

namespace {
class SparseBlockSink : public BlockSink {
 public:
  SparseBlockSink(const Assembler& a, SparseMatrix* K) : a_(a), K_(K) {}
  void Add(int node_a, int node_b, const Eigen::Matrix3d& block) override {
    a_.AddBlock(K_, node_a, node_b, block);
  }

 private:
  const Assembler& a_;
  SparseMatrix* K_;
};
}  // namespace

AssemblyStatus Solver::AssembleAll(const Eigen::VectorXd& u, double t,
                                   const std::vector<double>& act, bool update_contributors,
                                   Eigen::VectorXd* f_int, SparseMatrix* K) {
  if (update_contributors && !contributors_.empty()) {
    std::vector<std::pair<int, int>> pairs;
    for (ForceContributor* c : contributors_) {
      c->Update(u, t);
      const auto cp = c->Couplings();
      pairs.insert(pairs.end(), cp.begin(), cp.end());
    }
    if (assembler_.ExtendPattern(pairs)) {
      K_ = assembler_.Pattern();
      if (model_.control.analysis == Analysis::kDynamic) M_ = assembler_.Mass();
    }
  }
  AssemblyStatus as = assembler_.Assemble(u, act, f_int, K);
  if (!as.ok) return as;
  SparseBlockSink sink(assembler_, K);
  for (ForceContributor* c : contributors_) as.energy += c->Assemble(u, t, f_int, K ? &sink : nullptr);
  return as;
}

StepReport Solver::Step(State* state, double dt, const StepInputs& inputs) {
  const StepControl& ctl = model_.control;
  const bool dynamic = ctl.analysis == Analysis::kDynamic;
  StepReport rep;
  rep.dt = dt;
  rep.time = state->time + dt;
  const int ndof = static_cast<int>(state->u.size());
  const Eigen::VectorXd uc1 = PrescribedValues(rep.time, inputs);
  const Eigen::VectorXd f_ext = ExternalForce(rep.time);
  const std::vector<double> act = ElementActivation(rep.time, inputs);

  // Newmark coefficients: a(u) = c0 (u - u_n) - c1 v_n - c2 a_n.
  const double beta = ctl.newmark_beta, gamma = ctl.newmark_gamma;
  const double c0 = dynamic ? 1.0 / (beta * dt * dt) : 0.0;
  const double c1 = dynamic ? 1.0 / (beta * dt) : 0.0;
  const double c2 = dynamic ? 1.0 / (2 * beta) - 1.0 : 0.0;
  auto accel = [&](const Eigen::VectorXd& u) -> Eigen::VectorXd {
    return c0 * (u - state->u) - c1 * state->v - c2 * state->a;
  };

  Eigen::VectorXd u = state->u;
  Eigen::VectorXd du_c = Eigen::VectorXd::Zero(ndof);
  bool bc_changes = false;
  for (int i = 0; i < ndof; ++i)
    if (constrained_[i]) {
      du_c(i) = uc1(i) - u(i);
      if (du_c(i) != 0) bc_changes = true;
    }

  Eigen::VectorXd f_int(ndof), R(ndof), rhs(ndof), du(ndof);
  double t0 = Now();
  AssemblyStatus as = AssembleAll(u, rep.time, act, true, &f_int, &K_);
  rep.assemble_seconds += Now() - t0;
  auto fail = [&](const std::string& why, const AssemblyStatus* s) {
    for (ForceContributor* c : contributors_) c->Rollback();
    rep.converged = false;
    rep.reason = why;
    if (s) {
      rep.element = s->element;
      rep.min_J = s->min_J;
    }
    return rep;
  };
  if (!as.ok) {
    std::ostringstream os;
    os << StatusText(as.status) << ": element " << as.element + 1 << " (1-based), J = " << as.min_J
       << " at the start of the step";
    return fail(os.str(), &as);
  }
  auto residual = [&](const Eigen::VectorXd& uu, const Eigen::VectorXd& fi) {
    Eigen::VectorXd r = f_ext - fi;
    if (dynamic) r -= M_ * accel(uu);
    return r;
  };
  auto free_dot = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    double s = 0;
    for (int i = 0; i < ndof; ++i)
      if (!constrained_[i]) s += a(i) * b(i);
    return s;
  };

  for (int it = 0;; ++it) {
    R = residual(u, f_int);
    const double rnorm = std::sqrt(free_dot(R, R));
    rep.residual_history.push_back(rnorm);
    rep.min_J = as.min_J;
    rep.energy = as.energy;
    const double fscale = std::max({f_int.norm(), f_ext.norm(), force_floor_});
    if (!std::isfinite(rnorm)) return fail("residual is not finite", nullptr);
    if ((it > 0 || !bc_changes) && rnorm <= ctl.residual_tol * fscale &&
        (it == 0 || eta_du_norm_ <= ctl.displacement_tol * std::max(u.norm(), 1e-300))) {
      // Augmented Lagrangian: update multipliers and go on iterating if they moved.
      bool more = false;
      if (rep.augmentations < ctl.max_augmentations)
        for (ForceContributor* c : contributors_) more = c->Augment(u, rep.time) || more;
      if (!more) {
        rep.converged = true;
        rep.iterations = it;
        break;
      }
      ++rep.augmentations;
      t0 = Now();
      as = AssembleAll(u, rep.time, act, true, &f_int, &K_);
      rep.assemble_seconds += Now() - t0;
      if (!as.ok) return fail("assembly failed after an augmentation", &as);
      R = residual(u, f_int);
    }
    if (it >= ctl.max_iterations + 4 * rep.augmentations) {
      std::ostringstream os;
      os << "Newton did not converge in " << ctl.max_iterations << " iterations (residual "
         << rnorm << " N, tolerance " << ctl.residual_tol * fscale << " N)";
      return fail(os.str(), nullptr);
    }
    // Linear system with Dirichlet conditions: du_c imposed on iteration 0.
    const Eigen::VectorXd& dc = (it == 0) ? du_c : Eigen::VectorXd::Zero(ndof).eval();
    if (dynamic) {
      double* kv = K_.valuePtr();
      const double* mv = M_.valuePtr();
      for (Eigen::Index k = 0; k < K_.nonZeros(); ++k) kv[k] += c0 * mv[k];
    }
    rhs = R;
    if (it == 0 && bc_changes) rhs -= K_ * dc;
    double diag = 0;
    int nd = 0;
    for (int c = 0; c < ndof; ++c) {
      for (SparseMatrix::InnerIterator itK(K_, c); itK; ++itK)
        if (itK.row() == c && !constrained_[c]) {
          diag += std::abs(itK.value());
          ++nd;
        }
    }
    diag = nd ? diag / nd : 1.0;
    for (int c = 0; c < ndof; ++c)
      for (SparseMatrix::InnerIterator itK(K_, c); itK; ++itK) {
        const int r = static_cast<int>(itK.row());
        if (constrained_[r] || constrained_[c]) itK.valueRef() = (r == c) ? diag : 0.0;
      }
    for (int i = 0; i < ndof; ++i)
      if (constrained_[i]) rhs(i) = diag * dc(i);
    const LinearSolver::Method m = linear_.Solve(K_, rhs, &du, symmetric_);
    rep.linear_method = LinearSolver::Name(m);
    rep.analyze_seconds += linear_.analyze_seconds();
    rep.factor_seconds += linear_.factor_seconds();
    rep.solve_seconds += linear_.solve_seconds();
    if (m == LinearSolver::Method::kFailed) return fail("linear solver failed (singular tangent)", nullptr);
    for (int i = 0; i < ndof; ++i)
      if (constrained_[i]) du(i) = dc(i);  // exact, no round-off

    // Line search (not on iteration 0, whose prescribed part must be taken whole).
    const double s0 = free_dot(du, R);
    double eta = 1.0;
    Eigen::VectorXd u_trial;
    for (int ls = 0;; ++ls) {
      u_trial = u + eta * du;
      t0 = Now();
      as = AssembleAll(u_trial, rep.time, act, ls == 0, &f_int, &K_);
      rep.assemble_seconds += Now() - t0;
      if (!as.ok) {
        if (it > 0 && ctl.line_search && ls < 6) {
          eta *= 0.5;
          continue;
        }
        std::ostringstream os;
        os << StatusText(as.status) << ": element " << as.element + 1 << " (1-based), J = "
           << as.min_J << ", Newton iteration " << it + 1;
        return fail(os.str(), &as);
      }
      if (it == 0 || !ctl.line_search || ls >= 3) break;
      const double s1 = free_dot(du, residual(u_trial, f_int));
      if (!(std::abs(s1) > 0.9 * std::abs(s0)) || s0 == s1) break;
      const double eta_new = std::clamp(eta * s0 / (s0 - s1), 0.1, 1.0);
      if (std::abs(eta_new - eta) < 1e-3) break;
      eta = eta_new;
    }
    eta_du_norm_ = eta * du.norm();
    u = std::move(u_trial);
  }
  // Converged: commit.
  for (ForceContributor* c : contributors_) c->Commit();
  if (dynamic) {
    const Eigen::VectorXd a1 = accel(u);
    state->v = state->v + dt * ((1 - gamma) * state->a + gamma * a1);
    state->a = a1;
    inertia_ = M_ * a1;
  }
  state->u = u;
  state->time = rep.time;
  f_int_ = f_int;
  f_ext_ = f_ext;
  return rep;
}

RunResult Solver::Run(State* state, const Observer& observer, std::ostream* progress) {
  const StepControl& ctl = model_.control;
  RunResult res;
  if (ctl.analysis == Analysis::kDynamic) {
    // Initial acceleration from M a0 = f_ext(0) - f_int(u0) on the free dofs.
    Eigen::VectorXd f_int;
    const auto act = ElementActivation(state->time, {});
    const AssemblyStatus as = assembler_.Assemble(state->u, act, &f_int, nullptr);
    if (!as.ok) {
      res.reason = "initial state has an inverted element " + std::to_string(as.element + 1);
      return res;
    }
    Eigen::VectorXd r = ExternalForce(state->time) - f_int;
    SparseMatrix M = M_;
    for (int c = 0; c < M.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(M, c); it; ++it)
        if (constrained_[it.row()] || constrained_[c]) it.valueRef() = (it.row() == c) ? 1.0 : 0.0;
    for (int i = 0; i < r.size(); ++i)
      if (constrained_[i]) r(i) = 0;
    LinearSolver ls;
    Eigen::VectorXd a0 = Eigen::VectorXd::Zero(r.size());
    if (r.norm() > 0 && ls.Solve(M, r, &a0) == LinearSolver::Method::kFailed) {
      res.reason = "singular mass matrix (zero density?)";
      return res;
    }
    state->a = a0;
  }
  std::vector<double> must = ctl.must_points;
  must.push_back(ctl.end_time);
  std::sort(must.begin(), must.end());
  double dt = ctl.dt;
  const double eps = 1e-12 * std::max(1.0, ctl.end_time);
  while (state->time < ctl.end_time - eps) {
    double next_must = ctl.end_time;
    for (double m : must)
      if (m > state->time + eps) {
        next_must = m;
        break;
      }
    const double dt_try = std::min({dt, ctl.dt_max, next_must - state->time});
    StepReport rep = Step(state, dt_try);
    res.iterations += static_cast<int>(rep.residual_history.size()) - 1;
    res.assemble_seconds += rep.assemble_seconds;
    res.factor_seconds += rep.factor_seconds;
    res.solve_seconds += rep.solve_seconds;
    res.analyze_seconds += rep.analyze_seconds;
    if (rep.converged) {
      ++res.steps;
      if (progress) {
        *progress << "step " << res.steps << "  t = " << rep.time << "  dt = " << dt_try
                  << "  iterations " << rep.iterations << "  residual "
                  << rep.residual_history.back() << " N  (" << rep.linear_method << ")\n";
        progress->flush();
      }
      if (observer) observer(*state, rep);
      // Each augmented-Lagrangian pass is a new (warm-started) Newton solve:
      // a step is easy if it averaged at most easy_iterations per pass.
      if (rep.iterations <= ctl.easy_iterations * (1 + rep.augmentations) && dt_try >= dt * (1 - 1e-9))
        dt = std::min(dt * ctl.growth, ctl.dt_max);
    } else {
      ++res.failed_attempts;
      res.last_failure = rep;
      dt = dt_try * ctl.cutback;
      if (progress) {
        *progress << "step failed at t = " << rep.time << ": " << rep.reason << "; cutting dt to "
                  << dt << "\n";
        progress->flush();
      }
      if (dt < ctl.dt_min) {
        res.reason = "time step fell below dt_min = " + std::to_string(ctl.dt_min) +
                     " at t = " + std::to_string(state->time) + "; last failure: " + rep.reason;
        res.final_time = state->time;
        return res;
      }
    }
  }
  res.completed = true;
  res.final_time = state->time;
  return res;
}

Reaction Solver::ReactionOn(const std::string& node_set, const State& state,
                            const Eigen::Vector3d& p_W) const {
  Reaction r;
  const auto it = model_.mesh.node_sets.find(node_set);
  if (it == model_.mesh.node_sets.end() || f_int_.size() == 0) return r;
  for (int n : it->second) {
    Eigen::Vector3d f = f_int_.segment<3>(3 * n) - f_ext_.segment<3>(3 * n);
    if (inertia_.size()) f += inertia_.segment<3>(3 * n);
    const Eigen::Vector3d x = model_.mesh.nodes[n] + state.u.segment<3>(3 * n);
    r.force += f;
    r.moment += (x - p_W).cross(f);
  }
  return r;
}

}  // namespace cosim::fem
