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

#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "fem/io/checkpoint.h"
#include "fem/io/field.h"
#include "fem/io/logfile.h"
#include "fem/io/vtu_writer.h"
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
  // Continue the outputs already in out_dir (a run resumed from a
  // checkpoint): text outputs are opened for appending, without headers;
  // FeSession::RestoreOutputs then cuts them back to the checkpoint.
  bool resume = false;
  // RunProblem: a checkpoint (<out>/checkpoint.bin) every N converged steps
  // (0: none; single-process runs only), and with `resume` continuing from it.
  int checkpoint_every = 10;
  // What else decides the answer (e.g. command-line solver flags): recorded in
  // a checkpoint, and a resumed run must have the same.
  std::string settings;
};

struct RunSummary {
  RunResult result;
  std::vector<ContactPairReport> final_contact;  // per contact pair, last converged step
  int outputs_written = 0;
  std::vector<Reaction> final_reactions;  // one per Problem::reactions entry
  std::string pvd_path;
  std::vector<std::string> files;  // everything written
};

// The FE side of a run, wired once for `cosim run` and the co-simulation:
// the solver (with the problem's SolverOptions, or `solver_options` when
// given), the contact of <contact>, and the output writers (VTU/PVD series,
// reaction and contact CSVs, FEBio logfiles, summary). Only process 0 of a
// distributed run writes. Throws std::runtime_error for I/O problems.
class FeSession {
 public:
  FeSession(const Problem& problem, const RunOptions& options,
            const SolverOptions* solver_options = nullptr);
  ~FeSession();
  FeSession(const FeSession&) = delete;
  FeSession& operator=(const FeSession&) = delete;

  Solver& solver() { return solver_; }
  const Solver& solver() const { return solver_; }
  Contact* contact() { return contact_.get(); }  // nullptr without <contact>
  const Problem& problem() const { return problem_; }
  bool root() const { return root_; }
  // Index of a rigid contact surface by name (Problem::rigid_surfaces), -1 if none.
  int RigidSurfaceIndex(const std::string& name) const;
  // Whether converged step `step` (0 = the initial state) writes fields
  // (<output every>, must points, the last step).
  bool IsOutputStep(const State& s, int step) const;
  // Reactions and contact rows of state s, and with `fields` the VTU
  // fields; `surfaces` (bones at their current pose) go into the same PVD.
  void Write(const State& s, int step, bool fields, const std::vector<TriSurface>& surfaces = {});
  // The summary text of a finished run, and writing it to summary.txt.
  std::string Summary(const RunResult& result, const State& state, double wall_seconds) const;
  void WriteSummary(const std::string& text);
  const RunSummary& summary() const { return summary_; }
  // Checkpoints: the sizes of the text outputs (reaction, contact CSVs,
  // logfiles) and the VTU series under "outputs.", and, in a resumed session,
  // cutting the outputs back to them so that what was written after the
  // checkpoint is written again, once. Process 0 only (others: no-ops).
  void SaveOutputs(Checkpoint* c) const;
  void RestoreOutputs(const Checkpoint& c);
  // What the solver and contact carry from step to step beyond the State: the
  // contact multipliers and active sets ("contact") and the sparsity pattern
  // grown by contact ("pattern"). Restore throws std::runtime_error naming the
  // checkpoint file for a malformed record.
  void SaveSolverHistory(Checkpoint* c) const;
  void RestoreSolverHistory(const Checkpoint& c);

 private:
  const Problem& problem_;
  RunOptions options_;
  bool root_;
  Solver solver_;
  std::unique_ptr<Contact> contact_;
  std::unique_ptr<std::ofstream> contact_csv_;
  std::string contact_csv_path_;
  std::unique_ptr<VtuSeriesWriter> vtu_;
  std::vector<std::unique_ptr<std::ofstream>> reaction_csv_;
  std::vector<std::string> reaction_csv_path_;
  std::unique_ptr<LogfileWriter> logfile_;
  bool want_disp_ = false;
  RunSummary summary_;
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
