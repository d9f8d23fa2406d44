// The PETSc backend on one process: Krylov + AMG (GAMG with rigid-body
// modes, BoomerAMG) and MUMPS give full Newton's answer with CHOLMOD, and
// the uniaxial closed form; failures name PETSc's reason. (Distributed runs
// are tested through the CLI under mpirun: tests/mpi/.)
#include "fem/petsc/petsc_backend.h"

#include <gtest/gtest.h>

#include "fem/mesh_gen.h"
#include "fem/reference_solutions.h"
#include "fem/solver.h"
#include "fem/test_models.h"

namespace cosim::fem {
namespace {

using test_models::MakeModel;
using test_models::NeoHookeanMaterial;

Model Block() {
  Model model = MakeModel(UpgradeToTet10(MakeBox(3, 3, 3, 1.0, 1.0, 1.0)), NeoHookeanMaterial(1.0, 1e3));
  model.fixed = {{"xmin", {true, false, false}}, {"ymin", {false, true, false}}, {"zmin", {false, false, true}}};
  model.prescribed = {{"xmax", 0, 0.3, 0, {}}};
  return model;
}

double Force(const Model& model, const SolverOptions& o, RunResult* out = nullptr) {
  Solver solver(model, o);
  State state = State::Zero(model);
  const RunResult r = solver.Run(&state);
  EXPECT_TRUE(r.completed) << solver.linear().Name() << ": " << r.reason;
  if (out) *out = r;
  return solver.ReactionOn("xmax", state).force.x();
}

class PetscBackendTest : public ::testing::TestWithParam<std::pair<const char*, const char*>> {
 protected:
  void SetUp() override { petsc::RegisterPetscBackend(); }
};

TEST_P(PetscBackendTest, SameAnswerAsCholmodAndTheClosedForm) {
  const Model model = Block();
  const double ref = Force(model, SolverOptions{});
  SolverOptions o;
  o.linear.backend = "petsc";
  o.linear.krylov = GetParam().first;
  o.linear.preconditioner = GetParam().second;
  RunResult r;
  const double f = Force(model, o, &r);
  EXPECT_NEAR(f / ref, 1.0, 1e-8);
  const reference::UniaxialNeoHookean cf = reference::SolveUniaxialNeoHookean(1.0, 1e3, 1.3);
  EXPECT_NEAR(f / (cf.sigma11 * cf.t * cf.t), 1.0, 1e-6);
  if (std::string(GetParam().first) != "preonly") {
    EXPECT_GT(r.linear_iterations, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, PetscBackendTest,
                         ::testing::Values(std::make_pair("cg", "gamg"), std::make_pair("cg", "hypre"),
                                           std::make_pair("gmres", "gamg"),
                                           std::make_pair("preonly", "mumps")),
                         [](const auto& info) {
                           return std::string(info.param.first) + "_" + info.param.second;
                         });

// MUMPS as the kept factorisation of BFGS.
TEST(PetscBackend, MumpsServesBfgs) {
  petsc::RegisterPetscBackend();
  const Model model = Block();
  const double ref = Force(model, SolverOptions{});
  SolverOptions o;
  o.newton.method = NonlinearMethod::kBfgs;
  o.linear.backend = "petsc";
  o.linear.krylov = "preonly";
  o.linear.preconditioner = "mumps";
  RunResult r;
  EXPECT_NEAR(Force(model, o, &r) / ref, 1.0, 1e-8);
  EXPECT_LT(r.factorizations, r.iterations);
}

TEST(PetscBackend, KrylovFailureNamesTheReason) {
  petsc::RegisterPetscBackend();
  const Model model = Block();
  SolverOptions o;
  o.linear.backend = "petsc";
  o.linear.preconditioner = "jacobi";
  o.linear.max_iterations = 2;
  o.step.dt_min = 0.05;
  Solver solver(model, o);
  State state = State::Zero(model);
  const RunResult r = solver.Run(&state);
  ASSERT_FALSE(r.completed);
  EXPECT_NE(r.last_failure.reason.find("DIVERGED_ITS after 2 iterations"), std::string::npos)
      << r.last_failure.reason;
}

TEST(PetscBackend, BadOptionsAreRefused) {
  petsc::RegisterPetscBackend();
  const Model model = Block();
  SolverOptions o;
  o.linear.backend = "petsc";
  o.linear.preconditioner = "ilu0";
  EXPECT_THROW(Solver(model, o), std::invalid_argument);
  o.linear.preconditioner = "gamg";
  o.newton.method = NonlinearMethod::kBfgs;  // needs a direct solver
  EXPECT_THROW(Solver(model, o), std::invalid_argument);
}

}  // namespace
}  // namespace cosim::fem
