// LinearSolver: CHOLMOD path with one symbolic analysis per pattern, and the
// fallback for matrices that are not positive definite.
#include "fem/linear_solver.h"

#include <gtest/gtest.h>

#include <omp.h>

#include "fem/assembler.h"
#include "fem/mesh_gen.h"

namespace cosim::fem {
namespace {

Eigen::SparseMatrix<double> Laplacian1d(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 + shift);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

TEST(LinearSolverTest, CholeskySolvesAndReusesTheSymbolicAnalysis) {
  const int n = 200;
  LinearSolver s;
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1, 1), x;
  for (double shift : {0.01, 0.1, 1.0}) {
    const Eigen::SparseMatrix<double> A = Laplacian1d(n, shift);
    EXPECT_EQ(s.Solve(A, b, &x), LinearSolver::Method::kCholesky);
    EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm());
  }
  EXPECT_EQ(s.analyses(), 1);  // same pattern: analysed once
}

TEST(LinearSolverTest, IndefiniteMatrixFallsBackAndIsStillSolved) {
  const int n = 50;
  const Eigen::SparseMatrix<double> A = Laplacian1d(n, -2.5);  // eigenvalues in (-2.5, 1.5)
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n), x;
  LinearSolver s;
  const LinearSolver::Method m = s.Solve(A, b, &x);
  EXPECT_NE(m, LinearSolver::Method::kCholesky);
  EXPECT_NE(m, LinearSolver::Method::kFailed);
  EXPECT_LT((A * x - b).norm(), 1e-8 * b.norm());
}

TEST(LinearSolverTest, SingularMatrixIsReportedNotReturned) {
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 1.0;  // rows 1, 2 empty
  A.makeCompressed();
  Eigen::VectorXd b = Eigen::VectorXd::Ones(3), x = Eigen::VectorXd::Zero(3);
  LinearSolver s;
  EXPECT_EQ(s.Solve(A, b, &x), LinearSolver::Method::kFailed);
  EXPECT_TRUE(x.allFinite());
}

// A 3-dof-per-node FE matrix (Tet10 box, neo-Hookean at rest, one face
// clamped) solved with each fill-reducing ordering: the same solution.
// (Which fills least depends on the mesh: bench/fem_cylinder_bench --orderings.)
TEST(LinearSolverTest, OrderingsGiveTheSameSolution) {
  Model m;
  m.mesh = UpgradeToTet10(MakeBox(4, 4, 4, 1.0, 1.0, 1.0));
  Material mat;
  mat.parts = {NeoHookean{1.0}};
  mat.volumetric.K = 100;
  m.materials = {mat};
  m.region_material = {0};
  Assembler a(m);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * m.mesh.NumNodes()), f;
  SparseMatrix K = a.Pattern();
  a.Assemble(u, std::vector<double>(m.mesh.NumElements(), 0.0), &f, &K);
  for (int n : m.mesh.node_sets.at("zmin"))
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < K.outerSize(); ++c)
        for (SparseMatrix::InnerIterator it(K, c); it; ++it)
          if (it.row() == 3 * n + i || c == 3 * n + i) it.valueRef() = it.row() == c ? 1.0 : 0.0;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(K.rows(), -1, 1);
  Eigen::VectorXd x_ref;
  int k = 0;
  for (auto o : {LinearSolver::Ordering::kAuto, LinearSolver::Ordering::kMetis, LinearSolver::Ordering::kAmd}) {
    LinearSolver s(o);
    Eigen::VectorXd x;
    ASSERT_EQ(s.Solve(K, b, &x), LinearSolver::Method::kCholesky);
    EXPECT_LT((K * x - b).norm(), 1e-10 * b.norm());
    if (k == 0) x_ref = x;
    EXPECT_LT((x - x_ref).norm(), 1e-9 * x_ref.norm());
    EXPECT_GT(s.stats().factor_nnz, 0);
    ++k;
  }
}

// One factorisation, many right-hand sides (quasi-Newton): Setup once, Solve
// repeatedly; counters say so.
TEST(LinearSolverTest, OneSetupServesManySolves) {
  const int n = 100;
  const Eigen::SparseMatrix<double> A = Laplacian1d(n, 0.1);
  LinearSolver s;
  SetupHints h;
  ASSERT_TRUE(s.Setup(A, h).ok);
  for (int r = 0; r < 5; ++r) {
    const Eigen::VectorXd b = Eigen::VectorXd::Constant(n, r + 1.0);
    Eigen::VectorXd x;
    ASSERT_TRUE(s.Solve(b, &x).ok);
    EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm());
  }
  EXPECT_EQ(s.stats().setups, 1);
  EXPECT_EQ(s.stats().solves, 5);
}

// An indefinite matrix, when an approximation is enough: the supernodal
// Cholesky of a shifted matrix, which solves (A + s diag|A|) x = b, not the
// slow simplicial LDL^T.
TEST(LinearSolverTest, IndefiniteMatrixIsShiftedWhenAnApproximationIsEnough) {
  const int n = 50;
  const Eigen::SparseMatrix<double> A = Laplacian1d(n, -0.05);  // one eigenvalue below zero
  LinearSolver s;
  SetupHints h;
  h.approximate_ok = true;
  const LinearStatus st = s.Setup(A, h);
  ASSERT_TRUE(st.ok) << st.error;
  EXPECT_EQ(s.method(), LinearSolver::Method::kShiftedCholesky);
  Eigen::VectorXd x;
  ASSERT_TRUE(s.Solve(Eigen::VectorXd::Ones(n), &x).ok);
  // Some shift s in {1e-4, ..., 1} reproduces b; the unshifted system does not.
  bool found = false;
  for (double shift = 1e-4; shift <= 1.0; shift *= 10) {
    Eigen::SparseMatrix<double> As = A;
    for (int i = 0; i < n; ++i) As.coeffRef(i, i) += shift * std::abs(A.coeff(i, i));
    found |= (As * x - Eigen::VectorXd::Ones(n)).norm() < 1e-8 * std::sqrt(n);
  }
  EXPECT_TRUE(found);
  EXPECT_GT((A * x - Eigen::VectorXd::Ones(n)).norm(), 1e-6);
}

TEST(LinearBackendTest, UnknownBackendListsTheKnownOnes) {
  LinearSolverOptions o;
  o.backend = "pardiso";
  try {
    MakeLinearBackend(o, {});
    ADD_FAILURE() << "made a backend that does not exist";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pardiso"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cholmod"), std::string::npos);
  }
  o.backend = "cholmod";
  EXPECT_EQ(MakeLinearBackend(o, {})->Name(), "cholmod");
}

// Element colouring makes the assembled force and tangent bitwise identical
// for any number of threads.
TEST(AssemblerTest, AssemblyIsBitwiseIdenticalForAnyThreadCount) {
  Model m;
  m.mesh = UpgradeToTet10(MakeBox(9, 9, 9, 1.0, 1.0, 1.0));
  Material mat;
  mat.parts = {NeoHookean{1.0}};
  mat.volumetric.K = 100;
  m.materials = {mat};
  m.region_material = {0};
  Assembler a(m);
  Eigen::VectorXd u(3 * m.mesh.NumNodes());
  for (int i = 0; i < u.size(); ++i) u(i) = 0.01 * std::sin(0.37 * i);
  const std::vector<double> act(m.mesh.NumElements(), 0.0);
  Eigen::VectorXd f1, f2;
  SparseMatrix K1 = a.Pattern(), K2 = a.Pattern();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  ASSERT_TRUE(a.Assemble(u, act, &f1, &K1).ok);
  omp_set_num_threads(2);
  ASSERT_TRUE(a.Assemble(u, act, &f2, &K2).ok);
  omp_set_num_threads(saved);
  EXPECT_EQ((f1 - f2).cwiseAbs().maxCoeff(), 0.0);
  double dk = 0;
  for (Eigen::Index k = 0; k < K1.nonZeros(); ++k) dk = std::max(dk, std::abs(K1.valuePtr()[k] - K2.valuePtr()[k]));
  EXPECT_EQ(dk, 0.0);
  EXPECT_GT(a.NumColors(), 1);
}

}  // namespace
}  // namespace cosim::fem
