#include "fem/petsc/petsc_backend.h"

#include <mpi.h>
#include <petscksp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosim::fem::petsc {

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// PETSc calls return an error code: turn it into an exception naming the call.
void Check(PetscErrorCode ierr, const char* what) {
  if (ierr == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(ierr, &text, nullptr);
  throw std::runtime_error(std::string("PETSc: ") + what + " failed: " + (text ? text : "unknown error"));
}
#define COSIM_PETSC(call) Check((call), #call)

bool g_we_initialized = false;

void FinalizePetsc() {
  PetscBool fin = PETSC_FALSE;
  PetscFinalized(&fin);
  if (g_we_initialized && !fin) PetscFinalize();
}

// ---- MPI communicator ----
class MpiCommunicator : public Communicator {
 public:
  explicit MpiCommunicator(int num_nodes) : Communicator(num_nodes) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    begin_.resize(size_ + 1);
    for (int r = 0; r <= size_; ++r)
      begin_[r] = static_cast<int>(static_cast<long long>(num_nodes) * r / size_);
    counts_.resize(size_);
    displs_.resize(size_);
    for (int r = 0; r < size_; ++r) {
      counts_[r] = 3 * (begin_[r + 1] - begin_[r]);
      displs_[r] = 3 * begin_[r];
    }
  }
  int Rank() const override { return rank_; }
  int Size() const override { return size_; }
  int NodeBegin(int r) const override { return begin_[std::clamp(r, 0, size_)]; }
  void Sum(double* v, int n) const override {
    MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  }
  void Min(double* v, int n) const override {
    MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  }
  void GatherOwned(Eigen::VectorXd* v) const override {
    MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, v->data(), counts_.data(), displs_.data(),
                   MPI_DOUBLE, MPI_COMM_WORLD);
  }

 private:
  int rank_ = 0, size_ = 1;
  std::vector<int> begin_, counts_, displs_;
};

// ---- the backend ----
class PetscBackend : public LinearBackend {
 public:
  PetscBackend(const LinearSolverOptions& o, const LinearSystemInfo& info)
      : opt_(o), coords_(info.coordinates), comm_(info.comm) {
    InitializePetsc();
    pcomm_ = comm_ ? PETSC_COMM_WORLD : PETSC_COMM_SELF;
    static const char* kKrylov[] = {"cg", "gmres", "minres", "preonly"};
    static const char* kPc[] = {"gamg", "hypre", "jacobi", "mumps", "none"};
    bool k = false, p = false;
    for (const char* s : kKrylov) k |= opt_.krylov == s;
    for (const char* s : kPc) p |= opt_.preconditioner == s;
    if (!k)
      throw std::invalid_argument("petsc backend: krylov '" + opt_.krylov +
                                  "' is not cg, gmres, minres or preonly");
    if (!p)
      throw std::invalid_argument("petsc backend: preconditioner '" + opt_.preconditioner +
                                  "' is not gamg, hypre, jacobi, mumps or none");
    if (opt_.krylov == "preonly" && opt_.preconditioner != "mumps")
      throw std::invalid_argument("petsc backend: krylov preonly needs preconditioner mumps (a direct solve)");
  }
  ~PetscBackend() override { Destroy(); }

  std::string Name() const override {
    return "petsc-" + (opt_.preconditioner == "mumps" && opt_.krylov == "preonly"
                           ? std::string("mumps")
                           : opt_.krylov + "+" + opt_.preconditioner) + note_;
  }
  bool IsDirect() const override { return opt_.krylov == "preonly"; }

  LinearStatus Setup(const SparseMatrix& A, const SetupHints& hints) override {
    LinearStatus st;
    st.method = Name();
    const double t0 = Now();
    ++stats_.setups;
    try {
      const bool fresh = Fill(A, hints.symmetric);
      bool rebuild = fresh || !opt_.reuse_preconditioner || IsDirect() || first_iterations_ < 0 ||
                     last_iterations_ > 2 * std::max(first_iterations_, 5);
      COSIM_PETSC(KSPSetReusePreconditioner(ksp_, rebuild ? PETSC_FALSE : PETSC_TRUE));
      reused_ = !rebuild;
      if (rebuild) {
        COSIM_PETSC(KSPSetOperators(ksp_, A_, A_));
        COSIM_PETSC(KSPSetUp(ksp_));
        first_iterations_ = -1;  // measured at the next solve
      } else {
        COSIM_PETSC(KSPSetOperators(ksp_, A_, A_));
      }
      st.ok = true;
    } catch (const std::exception& e) {
      st.ok = false;
      st.error = e.what();
      Destroy();
    }
    stats_.setup_seconds += Now() - t0;
    return st;
  }

  LinearStatus Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x, double rtol) override {
    LinearStatus st;
    st.method = Name();
    const double t0 = Now();
    ++stats_.solves;
    try {
      if (!ksp_) throw std::runtime_error("no operator (Setup failed or not called)");
      PetscScalar* p = nullptr;
      COSIM_PETSC(VecGetArray(b_, &p));
      for (PetscInt i = 0; i < n_local_; ++i) p[i] = b(lo_ + i);
      COSIM_PETSC(VecRestoreArray(b_, &p));
      if (!IsDirect())
        COSIM_PETSC(KSPSetTolerances(ksp_, rtol > 0 ? rtol : opt_.rtol, 1e-300, PETSC_DEFAULT,
                                     opt_.max_iterations));
      COSIM_PETSC(KSPSolve(ksp_, b_, x_));
      KSPConvergedReason reason;
      COSIM_PETSC(KSPGetConvergedReason(ksp_, &reason));
      if (reason < 0 && reused_) {
        // A preconditioner built for an earlier matrix (its smoothers'
        // eigenvalue bounds) may not suit this one: rebuild it and retry.
        COSIM_PETSC(KSPSetReusePreconditioner(ksp_, PETSC_FALSE));
        COSIM_PETSC(KSPSetOperators(ksp_, A_, A_));
        COSIM_PETSC(KSPSetUp(ksp_));
        reused_ = false;
        first_iterations_ = -1;
        COSIM_PETSC(KSPSolve(ksp_, b_, x_));
        COSIM_PETSC(KSPGetConvergedReason(ksp_, &reason));
      }
      if ((reason == KSP_DIVERGED_INDEFINITE_MAT || reason == KSP_DIVERGED_INDEFINITE_PC) &&
          opt_.krylov == "cg") {
        // CG needs a positive definite operator and preconditioner: go on
        // with GMRES (said in the method name) for the rest of the run.
        opt_.krylov = "gmres";
        note_ = " (cg met an indefinite operator: gmres)";
        COSIM_PETSC(KSPSetType(ksp_, KSPGMRES));
        COSIM_PETSC(KSPSetPCSide(ksp_, PC_RIGHT));
        COSIM_PETSC(KSPSolve(ksp_, b_, x_));
      }
      PetscInt its = 0;
      PetscReal rnorm = 0;
      COSIM_PETSC(KSPGetConvergedReason(ksp_, &reason));
      COSIM_PETSC(KSPGetIterationNumber(ksp_, &its));
      COSIM_PETSC(KSPGetResidualNorm(ksp_, &rnorm));
      st.iterations = static_cast<int>(its);
      stats_.krylov_iterations += its;
      last_iterations_ = static_cast<int>(its);
      if (first_iterations_ < 0) first_iterations_ = static_cast<int>(its);
      const double bn = b.norm();
      st.residual = bn > 0 ? rnorm / bn : 0.0;
      if (reason < 0) {
        std::ostringstream os;
        os << Name() << " did not converge: " << KSPConvergedReasons[reason] << " after " << its
           << " iterations (residual " << rnorm << " against |b| = " << bn << ", asked rtol "
           << (rtol > 0 ? rtol : opt_.rtol) << ")";
        throw std::runtime_error(os.str());
      }
      x->setZero(b.size());
      const PetscScalar* q = nullptr;
      COSIM_PETSC(VecGetArrayRead(x_, &q));
      for (PetscInt i = 0; i < n_local_; ++i) (*x)(lo_ + i) = q[i];
      COSIM_PETSC(VecRestoreArrayRead(x_, &q));
      if (comm_) comm_->GatherOwned(x);
      st.ok = x->allFinite();
      if (!st.ok) st.error = "non-finite solution";
    } catch (const std::exception& e) {
      st.ok = false;
      st.error = e.what();
    }
    stats_.solve_seconds += Now() - t0;
    return st;
  }

 private:
  void Destroy() {
    if (ksp_) KSPDestroy(&ksp_);
    if (A_) MatDestroy(&A_);
    if (b_) VecDestroy(&b_);
    if (x_) VecDestroy(&x_);
    ksp_ = nullptr;
    A_ = nullptr;
    b_ = x_ = nullptr;
    nnz_ = -1;
  }

  // Copies the owned rows of A into the PETSc matrix; (re)creates matrix,
  // vectors and solver if the pattern changed. Returns true if it did.
  bool Fill(const SparseMatrix& A, bool symmetric) {
    const int N = static_cast<int>(A.rows());
    lo_ = comm_ ? 3 * comm_->NodeBegin(comm_->Rank()) : 0;
    const int hi = comm_ ? 3 * comm_->NodeBegin(comm_->Rank() + 1) : N;
    n_local_ = hi - lo_;
    // Owned rows: for a symmetric matrix, row r = column r (full storage);
    // else transpose the owned part.
    Eigen::SparseMatrix<double, Eigen::RowMajor, int> rows;
    if (!symmetric) rows = A;
    auto row_begin = [&](int r) { return symmetric ? A.outerIndexPtr()[r] : rows.outerIndexPtr()[r]; };
    auto row_end = [&](int r) { return symmetric ? A.outerIndexPtr()[r + 1] : rows.outerIndexPtr()[r + 1]; };
    const int* idx = symmetric ? A.innerIndexPtr() : rows.innerIndexPtr();
    const double* val = symmetric ? A.valuePtr() : rows.valuePtr();
    long nnz = 0;
    for (int r = lo_; r < hi; ++r) nnz += row_end(r) - row_begin(r);
    const bool fresh = !A_ || nnz != nnz_ || N != N_ || symmetric != symmetric_;
    if (fresh) {
      Destroy();
      N_ = N;
      nnz_ = nnz;
      symmetric_ = symmetric;
      std::vector<PetscInt> d(n_local_, 0), o(n_local_, 0);
      for (int r = lo_; r < hi; ++r)
        for (int k = row_begin(r); k < row_end(r); ++k) (idx[k] >= lo_ && idx[k] < hi ? d : o)[r - lo_]++;
      COSIM_PETSC(MatCreate(pcomm_, &A_));
      COSIM_PETSC(MatSetSizes(A_, n_local_, n_local_, N, N));
      COSIM_PETSC(MatSetType(A_, MATAIJ));
      COSIM_PETSC(MatSetBlockSize(A_, 3));
      COSIM_PETSC(MatSeqAIJSetPreallocation(A_, 0, d.data()));
      COSIM_PETSC(MatMPIAIJSetPreallocation(A_, 0, d.data(), 0, o.data()));
      COSIM_PETSC(MatSetOption(A_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
      COSIM_PETSC(MatCreateVecs(A_, &x_, &b_));
    }
    for (int r = lo_; r < hi; ++r) {
      const PetscInt row = r, n = row_end(r) - row_begin(r);
      static_assert(sizeof(PetscInt) == sizeof(int), "PETSc built with 32-bit indices expected");
      COSIM_PETSC(MatSetValues(A_, 1, &row, n, reinterpret_cast<const PetscInt*>(idx + row_begin(r)),
                               val + row_begin(r), INSERT_VALUES));
    }
    COSIM_PETSC(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY));
    COSIM_PETSC(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY));
    COSIM_PETSC(MatSetOption(A_, MAT_SYMMETRIC, symmetric ? PETSC_TRUE : PETSC_FALSE));
    if (fresh) {
      if (opt_.preconditioner == "gamg" && static_cast<int>(coords_.size()) * 3 == N) {
        // Rigid-body modes from the owned nodes' coordinates.
        Vec c;
        COSIM_PETSC(VecCreate(pcomm_, &c));
        COSIM_PETSC(VecSetSizes(c, n_local_, N));
        COSIM_PETSC(VecSetBlockSize(c, 3));
        COSIM_PETSC(VecSetType(c, VECSTANDARD));
        PetscScalar* p = nullptr;
        COSIM_PETSC(VecGetArray(c, &p));
        for (int i = 0; i < n_local_; ++i) p[i] = coords_[(lo_ + i) / 3]((lo_ + i) % 3);
        COSIM_PETSC(VecRestoreArray(c, &p));
        MatNullSpace nsp;
        COSIM_PETSC(MatNullSpaceCreateRigidBody(c, &nsp));
        COSIM_PETSC(MatSetNearNullSpace(A_, nsp));
        COSIM_PETSC(MatNullSpaceDestroy(&nsp));
        COSIM_PETSC(VecDestroy(&c));
      }
      COSIM_PETSC(KSPCreate(pcomm_, &ksp_));
      COSIM_PETSC(KSPSetOperators(ksp_, A_, A_));
      const char* kt = opt_.krylov == "cg" ? KSPCG : opt_.krylov == "gmres" ? KSPGMRES
                       : opt_.krylov == "minres" ? KSPMINRES : KSPPREONLY;
      COSIM_PETSC(KSPSetType(ksp_, kt));
      // The tolerance applies to the true residual |b - A x| / |b| (the
      // nonlinear solver's forcing term), not to a preconditioned one.
      if (opt_.krylov == "cg" || opt_.krylov == "minres")
        COSIM_PETSC(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
      else if (opt_.krylov == "gmres")
        COSIM_PETSC(KSPSetPCSide(ksp_, PC_RIGHT));
      PC pc;
      COSIM_PETSC(KSPGetPC(ksp_, &pc));
      if (opt_.preconditioner == "gamg") {
        COSIM_PETSC(PCSetType(pc, PCGAMG));
      } else if (opt_.preconditioner == "hypre") {
        COSIM_PETSC(PCSetType(pc, PCHYPRE));
        COSIM_PETSC(PCHYPRESetType(pc, "boomeramg"));
      } else if (opt_.preconditioner == "jacobi") {
        COSIM_PETSC(PCSetType(pc, PCJACOBI));
      } else if (opt_.preconditioner == "mumps") {
        COSIM_PETSC(PCSetType(pc, symmetric ? PCCHOLESKY : PCLU));
        COSIM_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
        // MUMPS's symmetric-indefinite factorisation pivots dynamically and can
        // outgrow the workspace its analysis estimated (INFOG(1) = -9, seen
        // under 4 processes on 2 cores): 100 % extra instead of 20 % (ICNTL(14)),
        // unless the user set it (PETSC_OPTIONS).
        PetscBool set = PETSC_FALSE;
        COSIM_PETSC(PetscOptionsHasName(nullptr, nullptr, "-mat_mumps_icntl_14", &set));
        if (!set) COSIM_PETSC(PetscOptionsSetValue(nullptr, "-mat_mumps_icntl_14", "100"));
      } else {
        COSIM_PETSC(PCSetType(pc, PCNONE));
      }
      // Users may tune further with PETSc's own options (PETSC_OPTIONS).
      COSIM_PETSC(KSPSetFromOptions(ksp_));
    }
    return fresh;
  }

  LinearSolverOptions opt_;
  std::vector<Eigen::Vector3d> coords_;
  const Communicator* comm_;
  MPI_Comm pcomm_ = MPI_COMM_NULL;
  Mat A_ = nullptr;
  Vec b_ = nullptr, x_ = nullptr;
  KSP ksp_ = nullptr;
  long nnz_ = -1;
  int N_ = -1, lo_ = 0, n_local_ = 0;
  bool symmetric_ = true;
  std::string note_;
  bool reused_ = false;  // the last Setup kept an older preconditioner
  int first_iterations_ = -1, last_iterations_ = 0;
};

}  // namespace

void InitializePetsc() {
  PetscBool init = PETSC_FALSE;
  PetscInitialized(&init);
  if (init) return;
  Check(PetscInitializeNoArguments(), "PetscInitialize");
  // Errors come back as exceptions with PETSc's message, not printed tracebacks.
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  g_we_initialized = true;
  std::atexit(FinalizePetsc);
}

bool LaunchedUnderMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
    if (const char* s = std::getenv(v))
      if (std::atoi(s) > 1) return true;
  return false;
}

void RegisterPetscBackend() {
  RegisterLinearBackend("petsc", [](const LinearSolverOptions& o, const LinearSystemInfo& info) {
    return std::unique_ptr<LinearBackend>(new PetscBackend(o, info));
  });
}

std::unique_ptr<Communicator> MakeMpiCommunicator(int num_nodes) {
  InitializePetsc();
  return std::make_unique<MpiCommunicator>(num_nodes);
}

}  // namespace cosim::fem::petsc
