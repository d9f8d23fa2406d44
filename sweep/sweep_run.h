// Running a sweep (sweep/sweep_file.h): each case in its own folder, a marker file
// written atomically when a case has finished (so a restarted sweep skips it), the
// summary CSV joining the chosen outputs of every case, and the Slurm job-array
// scripts. Format and usage: sweep/SWEEP_FORMAT.md.
//
// A case is run as a child process of the cosim executable (`cosim run`,
// `cosim experiment run` or `cosim trial run` on the case's copy of the base file,
// `--out` the case folder), with its output in the case folder's log.txt and an
// environment without the MPI launcher's variables (a case is one process).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sweep/sweep_file.h"

namespace cosim::sweep {

// Files in the case folder <out>/case_NNNN/:
//   <base file name>   the base file with this case's values
//   parameters.csv     the case's parameter values (header + one row)
//   log.txt            stdout and stderr of the command
//   DONE               written last, atomically: exit status, wall time, the parameters
//   ...                the command's outputs
struct CaseResult {
  int index = -1;
  int exit_code = -1;    // of the command (-1: not run; 128 + signal when killed)
  double wall_s = 0;
  int rank = 0;          // MPI rank or Slurm task that ran it
  bool skipped = false;  // finished in an earlier run (DONE found)
};

struct RunOptions {
  std::string out_dir;
  std::string exe;        // the cosim executable ("" = this process's /proc/self/exe)
  int jobs = 1;           // cases run at once by this process
  bool retry_failed = false;  // rerun cases whose DONE records a non-zero exit
  bool quiet = false;
  int rank = 0;           // for the DONE marker and the log lines
};

// The absolute path of the running executable.
std::string SelfExe();

// Writes the case folder's input file and parameters.csv (not the DONE marker).
void PrepareCase(const SweepSpec& spec, const std::string& out_dir, int index);

// True when the case has a DONE marker written for the same parameter values (and,
// unless retry_failed, whatever its exit status; with retry_failed only exit 0 counts).
// Throws SweepError when the marker records other parameter values (the sweep file
// changed under an existing output folder).
bool CaseDone(const SweepSpec& spec, const std::string& out_dir, int index, bool retry_failed,
              CaseResult* recorded = nullptr);

// The command line of a case (argv, the executable first).
std::vector<std::string> CaseCommand(const SweepSpec& spec, const std::string& exe,
                                     const std::string& out_dir, int index);

// A running case (child process).
class CaseProcess {
 public:
  CaseProcess(const SweepSpec& spec, const RunOptions& options, int index);
  ~CaseProcess();
  CaseProcess(const CaseProcess&) = delete;
  CaseProcess& operator=(const CaseProcess&) = delete;
  // Non-blocking: true once the child has ended (and its DONE marker is written).
  bool Poll();
  void Wait();
  const CaseResult& result() const { return result_; }

 private:
  void Finish(int status);
  const SweepSpec& spec_;
  RunOptions options_;
  CaseResult result_;
  int pid_ = -1;
  double start_ = 0;
  bool done_ = false;
};

// Runs one case to the end (prepared, run, DONE written) unless it is done already.
CaseResult RunCase(const SweepSpec& spec, const RunOptions& options, int index);

// Runs every case not done yet, `options.jobs` at a time, then writes the summary.
// Returns the results of all cases (skipped ones with their recorded status).
std::vector<CaseResult> RunSweep(const SweepSpec& spec, const RunOptions& options);

// Under an MPI launcher with several processes (built with MPI): cases handed out
// dynamically, one at a time, by rank 0 (which also runs cases) to every rank; rank 0
// writes the summary. Returns the exit status for this rank (the same on every rank).
// Throws SweepError when this cosim was built without MPI.
int RunSweepMpi(const SweepSpec& spec, const RunOptions& options, int* argc, char*** argv);
bool LaunchedWithSeveralMpiProcesses();
bool BuiltWithMpi();

struct MergeReport {
  int cases = 0, finished = 0, failed = 0, missing = 0;
  std::vector<int> missing_cases, failed_cases;
  std::string path;  // the summary CSV
};
// <out>/summary.csv: case, the parameters, status (exit code, empty if not finished),
// then the outputs (copied as written by the case, empty when absent). Written through a
// temporary file renamed into place. An output that cannot be found in a finished case
// is an empty cell, and for a case that exited 0 a warning (in `warnings`) naming the case,
// file and column.
MergeReport MergeSummary(const SweepSpec& spec, const std::string& out_dir,
                         std::vector<std::string>* warnings);

// The value of one output in a case folder; throws SweepError naming the file, the column
// or text, and the row when it is not there.
std::string ReadOutputValue(const Output& o, const std::string& case_dir);

// Slurm: writes <out>/sweep.sbatch (a job array, task i runs case i with
// `cosim sweep FILE --out DIR --case $SLURM_ARRAY_TASK_ID`), <out>/merge.sbatch (the merge
// step) and <out>/submit.sh (sbatch both, the merge after the array), and prepares every case
// folder. `sbatch_options`: extra "#SBATCH" lines (e.g. "--time=01:00:00"). Returns the paths.
std::vector<std::string> WriteSlurmScripts(const SweepSpec& spec, const std::string& out_dir,
                                           const std::string& exe,
                                           const std::vector<std::string>& sbatch_options,
                                           int max_parallel);

// Writes `text` to `path` through a temporary file renamed into place.
void WriteAtomically(const std::string& path, const std::string& text);

}  // namespace cosim::sweep
