#include "fem/linear_solver.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <stdexcept>

#include <Eigen/SparseLU>
#include <cholmod.h>

namespace cosim::fem {

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs CHOLMOD without OpenMP teams (see the header): max-active-levels 0
// makes every parallel region inside it run on the calling thread.
class SerialOpenMp {
 public:
  SerialOpenMp() : saved_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
  ~SerialOpenMp() { omp_set_max_active_levels(saved_); }
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;

 private:
  int saved_;
};

// A CHOLMOD view of an Eigen matrix (no copy); stype -1: the lower triangle.
cholmod_sparse View(const SparseMatrix& A, int stype) {
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.x = const_cast<double*>(A.valuePtr());
  s.nz = nullptr;
  s.stype = stype;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, LinearBackendFactory> factories;
};
Registry& TheRegistry() {
  static Registry r;
  return r;
}

}  // namespace

// ---- registry ----

void RegisterLinearBackend(const std::string& name, LinearBackendFactory factory) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.factories[name] = std::move(factory);
}

std::vector<std::string> LinearBackendNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names{"cholmod"};
  for (const auto& [n, f] : r.factories)
    if (n != "cholmod") names.push_back(n);
  return names;
}

std::unique_ptr<LinearBackend> MakeLinearBackend(const LinearSolverOptions& options,
                                                 const LinearSystemInfo& info) {
  if (options.backend == "cholmod")
    return std::make_unique<LinearSolver>(LinearSolver::ParseOrdering(options.ordering));
  LinearBackendFactory f;
  {
    Registry& r = TheRegistry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.factories.find(options.backend);
    if (it != r.factories.end()) f = it->second;
  }
  if (!f) {
    std::string known;
    for (const std::string& n : LinearBackendNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("linear solver backend '" + options.backend +
                                "' is not available in this build (available: " + known + ")");
  }
  return f(options, info);
}

// ---- LinearSolver (CHOLMOD) ----

struct LinearSolver::Impl {
  cholmod_common c{};
  cholmod_factor* llt = nullptr;   // supernodal LL^T
  cholmod_factor* ldlt = nullptr;  // simplicial LDL^T (fallback)
  cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;  // solve workspace
  std::vector<int> perm;           // dof permutation from the node graph (empty: CHOLMOD's)
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu;
  // Signature of the analysed pattern.
  Eigen::Index rows = -1, nnz = -1;
  std::size_t outer_hash = 0;

  Impl() {
    cholmod_start(&c);
    c.print = 0;  // failures are reported through LinearStatus, not printed
    c.error_handler = nullptr;
  }
  ~Impl() {
    FreeFactors();
    cholmod_free_dense(&X, &c);
    cholmod_free_dense(&Y, &c);
    cholmod_free_dense(&E, &c);
    cholmod_finish(&c);
  }
  void FreeFactors() {
    if (llt) cholmod_free_factor(&llt, &c);
    if (ldlt) cholmod_free_factor(&ldlt, &c);
  }
};

LinearSolver::LinearSolver(Ordering ordering) : impl_(std::make_unique<Impl>()), ordering_(ordering) {}
LinearSolver::~LinearSolver() = default;

const char* LinearSolver::Name(Method m) {
  switch (m) {
    case Method::kCholesky: return "cholmod-llt";
    case Method::kShiftedCholesky: return "cholmod-llt-shifted";
    case Method::kLdlt: return "cholmod-ldlt";
    case Method::kLu: return "sparse-lu";
    case Method::kFailed: return "failed";
  }
  return "?";
}

LinearSolver::Ordering LinearSolver::ParseOrdering(const std::string& s) {
  if (s == "auto") return Ordering::kAuto;
  if (s == "metis") return Ordering::kMetis;
  if (s == "amd") return Ordering::kAmd;
  throw std::invalid_argument("ordering '" + s + "' is not auto, metis or amd");
}

namespace {

// If A has the 3x3-block structure of a 3-dof-per-node FE matrix, the node
// graph (lower triangle and diagonal, pattern only); else an empty matrix.
SparseMatrix NodeGraph(const SparseMatrix& A) {
  const int n = static_cast<int>(A.rows());
  if (n % 3 != 0 || A.cols() != n) return {};
  const int nn = n / 3;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(A.nonZeros() / 9 + nn);
  for (int b = 0; b < nn; ++b) {
    const int len = outer[3 * b + 1] - outer[3 * b];
    for (int j = 1; j < 3; ++j)
      if (outer[3 * b + j + 1] - outer[3 * b + j] != len) return {};
    if (len % 3 != 0) return {};
    for (int k = outer[3 * b]; k < outer[3 * b + 1]; k += 3) {
      const int r = inner[k];
      if (r % 3 != 0 || inner[k + 1] != r + 1 || inner[k + 2] != r + 2) return {};
      if (r / 3 >= b) t.emplace_back(r / 3, b, 1.0);
    }
  }
  SparseMatrix G(nn, nn);
  G.setFromTriplets(t.begin(), t.end());
  return G;
}

std::size_t HashOuter(const SparseMatrix& A) {
  std::size_t h = 1469598103934665603ull;
  const int* o = A.outerIndexPtr();
  for (Eigen::Index k = 0; k <= A.outerSize(); ++k) h = (h ^ static_cast<std::size_t>(o[k])) * 1099511628211ull;
  return h;
}

}  // namespace

LinearStatus LinearSolver::Setup(const SparseMatrix& A, const SetupHints& hints) {
  const bool symmetric = hints.symmetric;
  analyze_s_ = factor_s_ = solve_s_ = 0;
  Impl& s = *impl_;
  LinearStatus st;
  const double t_setup = Now();
  ++stats_.setups;
  auto finish = [&](Method m) {
    method_ = m;
    st.ok = m != Method::kFailed;
    st.method = Name(m);
    if (!st.ok) st.error = "singular matrix: Cholesky, LDL^T and LU all failed";
    stats_.setup_seconds += Now() - t_setup - analyze_s_;
    stats_.analyze_seconds += analyze_s_;
    return st;
  };
  auto lu = [&]() {
    const double t0 = Now();
    s.lu.compute(A);
    factor_s_ += Now() - t0;
    return finish(s.lu.info() == Eigen::Success ? Method::kLu : Method::kFailed);
  };
  if (!symmetric) return lu();

  SerialOpenMp serial;
  cholmod_sparse a = View(A, -1);
  const std::size_t h = HashOuter(A);
  if (A.rows() != s.rows || A.nonZeros() != s.nnz || h != s.outer_hash) {
    s.FreeFactors();
    s.perm.clear();
    s.rows = A.rows();
    s.nnz = A.nonZeros();
    s.outer_hash = h;
  }
  double t0 = Now();
  if (!s.llt) {
    // Symbolic analysis, once per pattern.
    s.c.supernodal = CHOLMOD_SUPERNODAL;
    s.c.final_ll = 1;
    if (ordering_ != Ordering::kAuto) {
      SparseMatrix G = NodeGraph(A);
      if (G.rows() > 0) {
        cholmod_sparse g = View(G, -1);
        std::vector<int> node_perm(G.rows());
        const int ok = ordering_ == Ordering::kMetis
                           ? cholmod_metis(&g, nullptr, 0, 0, node_perm.data(), &s.c)
                           : cholmod_amd(&g, nullptr, 0, node_perm.data(), &s.c);
        if (ok) {
          s.perm.resize(A.rows());
          for (Eigen::Index k = 0; k < G.rows(); ++k)
            for (int i = 0; i < 3; ++i) s.perm[3 * k + i] = 3 * node_perm[k] + i;
        }
      }
    }
    if (!s.perm.empty()) {
      s.c.nmethods = 1;
      s.c.method[0].ordering = CHOLMOD_GIVEN;
      s.llt = cholmod_analyze_p(&a, s.perm.data(), nullptr, 0, &s.c);
    } else {
      s.c.nmethods = 0;  // CHOLMOD's default: AMD, and METIS if AMD fills too much
      s.llt = cholmod_analyze(&a, &s.c);
    }
    ++stats_.analyses;
    analyze_s_ += Now() - t0;
    t0 = Now();
    if (!s.llt) return lu();
  }
  cholmod_factorize(&a, s.llt, &s.c);
  factor_s_ += Now() - t0;
  stats_.factor_nnz = s.c.lnz;
  stats_.factor_flops = s.c.fl;
  if (s.c.status == CHOLMOD_OK && s.llt->minor == s.llt->n) return finish(Method::kCholesky);

  if (hints.approximate_ok) {
    // Regularise: A + s diag|A| for growing s, same pattern and analysis.
    SparseMatrix As = A;
    for (double shift = 1e-4; shift <= 1.0; shift *= 10) {
      for (int c = 0; c < As.outerSize(); ++c)
        for (SparseMatrix::InnerIterator it(As, c), it0(A, c); it; ++it, ++it0)
          if (it.row() == c) it.valueRef() = it0.value() + shift * std::abs(it0.value());
      cholmod_sparse as = View(As, -1);
      t0 = Now();
      cholmod_factorize(&as, s.llt, &s.c);
      factor_s_ += Now() - t0;
      if (s.c.status == CHOLMOD_OK && s.llt->minor == s.llt->n) {
        st.method = "cholmod-llt-shifted";
        return finish(Method::kShiftedCholesky);
      }
    }
  }
  // Not positive definite: LDL^T without pivoting (works for many indefinite
  // tangents of hyperelastic problems), accepted if it solves A y = A 1 to a
  // relative 1e-5; else LU.
  t0 = Now();
  if (!s.ldlt) {
    const int saved_super = s.c.supernodal;
    s.c.supernodal = CHOLMOD_SIMPLICIAL;
    s.c.final_ll = 0;
    s.ldlt = s.perm.empty() ? cholmod_analyze(&a, &s.c)
                            : cholmod_analyze_p(&a, s.perm.data(), nullptr, 0, &s.c);
    s.c.supernodal = saved_super;
    s.c.final_ll = 1;
    analyze_s_ += Now() - t0;
    t0 = Now();
  }
  if (s.ldlt) {
    s.c.final_ll = 0;
    cholmod_factorize(&a, s.ldlt, &s.c);
    s.c.final_ll = 1;
    factor_s_ += Now() - t0;
    if (s.c.status == CHOLMOD_OK && s.ldlt->minor == s.ldlt->n) {
      const Eigen::VectorXd ones = Eigen::VectorXd::Ones(A.rows());
      const Eigen::VectorXd b = A.selfadjointView<Eigen::Lower>() * ones;
      cholmod_dense bd{};
      bd.nrow = static_cast<size_t>(b.size());
      bd.ncol = 1;
      bd.nzmax = bd.nrow;
      bd.d = bd.nrow;
      bd.x = const_cast<double*>(b.data());
      bd.xtype = CHOLMOD_REAL;
      bd.dtype = CHOLMOD_DOUBLE;
      if (cholmod_solve2(CHOLMOD_A, s.ldlt, &bd, nullptr, &s.X, nullptr, &s.Y, &s.E, &s.c)) {
        const Eigen::Map<const Eigen::VectorXd> y(static_cast<double*>(s.X->x), A.rows());
        if (y.allFinite() && (y - ones).norm() <= 1e-5 * ones.norm()) return finish(Method::kLdlt);
      }
    }
  }
  return lu();
}

LinearStatus LinearSolver::Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x, double /*rtol*/) {
  Impl& s = *impl_;
  LinearStatus st;
  st.method = Name(method_);
  const double t0 = Now();
  ++stats_.solves;
  auto done = [&](bool ok, const char* why) {
    solve_s_ += Now() - t0;
    stats_.solve_seconds += Now() - t0;
    st.ok = ok;
    if (!ok) st.error = why;
    return st;
  };
  if (method_ == Method::kFailed) return done(false, "no factorisation (Setup failed or not called)");
  if (method_ == Method::kLu) {
    Eigen::VectorXd y = s.lu.solve(b);
    if (s.lu.info() != Eigen::Success || !y.allFinite()) return done(false, "LU solve failed");
    *x = std::move(y);
    return done(true, "");
  }
  SerialOpenMp serial;
  cholmod_factor* L = (method_ == Method::kCholesky || method_ == Method::kShiftedCholesky) ? s.llt : s.ldlt;
  if (!L || static_cast<Eigen::Index>(L->n) != b.size()) return done(false, "right-hand side size does not match the factor");
  cholmod_dense bd{};
  bd.nrow = static_cast<size_t>(b.size());
  bd.ncol = 1;
  bd.nzmax = bd.nrow;
  bd.d = bd.nrow;
  bd.x = const_cast<double*>(b.data());
  bd.xtype = CHOLMOD_REAL;
  bd.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, L, &bd, nullptr, &s.X, nullptr, &s.Y, &s.E, &s.c))
    return done(false, "CHOLMOD solve failed");
  const Eigen::Map<const Eigen::VectorXd> y(static_cast<double*>(s.X->x), b.size());
  if (!y.allFinite()) return done(false, "non-finite solution");
  *x = y;
  return done(true, "");
}

LinearSolver::Method LinearSolver::Solve(const SparseMatrix& A, const Eigen::VectorXd& b,
                                         Eigen::VectorXd* x, bool symmetric) {
  SetupHints h;
  h.symmetric = symmetric;
  const LinearStatus s = Setup(A, h);
  if (!s.ok) return Method::kFailed;
  Eigen::VectorXd y;
  const LinearStatus r = Solve(b, &y);
  if (!r.ok) {
    // A factor that cannot solve (LDL^T producing non-finite values): LU.
    if (method_ != Method::kLu && symmetric) {
      impl_->lu.compute(A);
      if (impl_->lu.info() == Eigen::Success) {
        method_ = Method::kLu;
        if (Solve(b, &y).ok) {
          *x = std::move(y);
          return method_;
        }
      }
    }
    return Method::kFailed;
  }
  *x = std::move(y);
  return method_;
}

}  // namespace cosim::fem
