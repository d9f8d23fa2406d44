// Distributed runs of the cosim executable: when it is started by an MPI
// launcher with several processes (`mpirun -np N build/cosim run ...`), every
// process reads the input, owns a contiguous share of the nodes, assembles
// the elements touching them and solves with the PETSc backend; process 0
// alone writes the outputs. Without a launcher nothing here starts MPI.
#pragma once

#include <memory>
#include <string>

#include "fem/communicator.h"
#include "fem/solver_options.h"

namespace cosim::cli {

// Makes the PETSc backend available (if built). Call before a solver is made.
void RegisterLinearBackends();

struct Parallel {
  std::unique_ptr<fem::Communicator> comm;  // nullptr: one process
  int rank = 0, size = 1;
  bool root() const { return rank == 0; }
  std::string note;  // what was changed, e.g. the backend (to print on rank 0)
};

// One process: an empty Parallel. Under an MPI launcher with several
// processes: the MPI communicator over num_nodes nodes; a single-process
// linear backend (cholmod) is replaced by PETSc's MUMPS (said in `note`).
// Throws std::runtime_error if launched with several processes by a build
// without PETSc.
Parallel SetUpParallel(int num_nodes, fem::SolverOptions* options);

}  // namespace cosim::cli
