#include "cli/parallel.h"

#include <cstdlib>
#include <stdexcept>

#ifdef COSIM_HAVE_PETSC
#include "fem/petsc/petsc_backend.h"
#endif

namespace cosim::cli {

namespace {
bool SeveralMpiProcesses() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
    if (const char* s = std::getenv(v))
      if (std::atoi(s) > 1) return true;
  return false;
}
}  // namespace

void RegisterLinearBackends() {
#ifdef COSIM_HAVE_PETSC
  static const bool done = (fem::petsc::RegisterPetscBackend(), true);
  (void)done;
#endif
}

Parallel SetUpParallel(int num_nodes, fem::SolverOptions* options) {
  RegisterLinearBackends();
  Parallel p;
  if (!SeveralMpiProcesses()) return p;
#ifdef COSIM_HAVE_PETSC
  p.comm = fem::petsc::MakeMpiCommunicator(num_nodes);
  p.rank = p.comm->Rank();
  p.size = p.comm->Size();
  if (options->linear.backend == "cholmod") {
    options->linear.backend = "petsc";
    options->linear.krylov = "preonly";
    options->linear.preconditioner = "mumps";
    p.note = "distributed run on " + std::to_string(p.size) +
             " processes: linear solver petsc with MUMPS (cholmod runs on one process)";
  } else {
    p.note = "distributed run on " + std::to_string(p.size) + " processes";
  }
  return p;
#else
  (void)num_nodes;
  (void)options;
  throw std::runtime_error(
      "started by an MPI launcher with several processes, but this cosim was built without PETSc "
      "(no distributed solver): install libpetsc-real-dev and rebuild, or run one process");
#endif
}

}  // namespace cosim::cli
