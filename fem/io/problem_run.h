// Runs a Problem: builds the solver, steps through Model::control and writes
// results incrementally into an output folder:
//   <out>/<base>.pvd + <out>/<base>_NNNNNN.vtu   fields per output step (ParaView)
//   <out>/<reaction file>.csv                    time,Fx,Fy,Fz,Mx,My,Mz per step
//   <out>/<FEBio logfiles>                       for .feb problems with <logfile>
//   <out>/summary.txt                            how the run ended
// Files are flushed after every converged step, so a failed run keeps the
// output of the last converged step. No NaN is ever written: a non-finite
// value stops the run with an error naming the field and item.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "fem/io/field.h"
#include "fem/io/problem.h"
#include "fem/solver.h"

namespace cosim::fem::io {

struct RunOptions {
  std::string out_dir;   // created if missing
  std::string basename;  // VTU/PVD base name; "" = the problem file's stem
  int threads = 0;       // OpenMP threads; 0 = default
  bool quiet = false;    // no per-step progress
  bool verbose = false;  // also the residual history of every step
  // Distributed runs (several processes): every process solves, only
  // process 0 writes files and the log. nullptr: one process.
  const Communicator* comm = nullptr;
};

struct RunSummary {
  RunResult result;
  std::vector<ContactPairReport> final_contact;  // per contact pair, last converged step
  int outputs_written = 0;
  std::vector<Reaction> final_reactions;  // one per Problem::reactions entry
  std::string pvd_path;
  std::vector<std::string> files;  // everything written
};

// Progress and the final summary go to `log`. Throws std::runtime_error for
// I/O problems; a solver failure is returned in RunSummary::result.
RunSummary RunProblem(const Problem& problem, const RunOptions& options, std::ostream& log);

// Output fields of `state` (names from OutputSpec::fields; "region" and
// "fiber" are written by the VTU writer itself and are skipped here).
void ComputeFields(const Problem& problem, const Solver& solver, const State& state,
                   std::vector<Field>* point_fields, std::vector<Field>* cell_fields,
                   const Contact* contact = nullptr);

}  // namespace cosim::fem::io
