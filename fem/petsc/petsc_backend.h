// PETSc linear-solver backend for cosim::fem (optional; built when PETSc is
// found): Krylov methods with algebraic multigrid, and MUMPS, on one process
// or distributed over MPI processes.
//
//   backend "petsc", krylov cg | gmres | minres | preonly,
//   preconditioner gamg | hypre | jacobi | mumps | none
//
// gamg is PETSc's smoothed-aggregation AMG with the six rigid-body modes of
// the mesh as its near null space (MatNullSpaceCreateRigidBody on the node
// coordinates, block size 3); hypre is BoomerAMG (nodal coarsening on the
// 3x3 blocks); mumps is MUMPS's direct Cholesky (LU for unsymmetric
// matrices), used with krylov preonly as a distributed direct solver.
// Krylov solves stop at the relative residual the nonlinear solver asks for
// (inexact Newton) and fail with a message naming PETSc's reason, the
// iteration count and the residual reached.
//
// Distributed runs: the matrix handed to Setup has complete rows for the
// dofs the process owns (fem/communicator.h); the backend keeps those rows in
// an MPIAIJ matrix (block size 3) and returns the solution on every process.
//
// Licenses: PETSc BSD-2-Clause, hypre Apache-2.0/MIT, MUMPS CeCILL-C (Debian
// packages libpetsc-real-dev, libhypre-dev, libmumps-dev).
#pragma once

#include <memory>

#include "fem/communicator.h"
#include "fem/linear_solver.h"

namespace cosim::fem::petsc {

// Initialises PETSc (and MPI, if nobody has) once; safe to call repeatedly.
// Finalises at process exit.
void InitializePetsc();
// True when this process runs under an MPI launcher with more than one process.
bool LaunchedUnderMpi();

// Registers backend "petsc" with fem::RegisterLinearBackend.
void RegisterPetscBackend();

// MPI_COMM_WORLD as a Communicator: process r owns a contiguous, balanced
// range of the num_nodes nodes. Calls InitializePetsc().
std::unique_ptr<Communicator> MakeMpiCommunicator(int num_nodes);

}  // namespace cosim::fem::petsc
