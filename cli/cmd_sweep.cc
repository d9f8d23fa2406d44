// `cosim sweep SWEEP.xml --out DIR [...]`: a parameter sweep (sweep/SWEEP_FORMAT.md):
// every case of the sweep file in its own folder DIR/case_NNNN, then DIR/summary.csv.
// Serial (--jobs N cases at once), under MPI (`mpirun -np N cosim sweep ...`: cases handed
// out dynamically over the ranks, rank 0 merges), or as a Slurm job array (--slurm writes
// the scripts; --case I runs one case; --merge writes the summary).
// Exit 0 when every case finished with exit 0, 3 when the summary was written but some
// cases failed or are missing, 1 on bad input, 2 on a usage error.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli/commands.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_run.h"

namespace cosim::cli {

namespace {
void Usage(std::FILE* to) {
  std::fprintf(to,
               "usage: cosim sweep SWEEP.xml --out DIR [--jobs N] [--retry-failed] [--quiet]\n"
               "       mpirun -np N cosim sweep SWEEP.xml --out DIR      (cases over the MPI ranks)\n"
               "       cosim sweep SWEEP.xml --out DIR --slurm [--sbatch OPTION]... [--max-parallel M]\n"
               "       cosim sweep SWEEP.xml --out DIR --case I           (one case: a Slurm array task)\n"
               "       cosim sweep SWEEP.xml --out DIR --merge            (summary.csv of the cases done)\n"
               "       cosim sweep SWEEP.xml --list                       (the cases, no run)\n"
               "  SWEEP.xml       sweep file (<cosim_sweep>, sweep/SWEEP_FORMAT.md): a base problem,\n"
               "                  experiment or trial file, the parameters and the outputs\n"
               "  --out DIR       output folder: DIR/case_NNNN/ per case (input, log.txt, outputs,\n"
               "                  DONE), DIR/summary.csv; a case with a DONE marker is not rerun\n"
               "  --jobs N        cases run at once by this process (default 1)\n"
               "  --retry-failed  also rerun cases that finished with a non-zero exit\n"
               "  --slurm         write DIR/sweep.sbatch (job array), DIR/merge.sbatch, DIR/submit.sh\n"
               "                  and prepare the case folders; submit with DIR/submit.sh\n"
               "  --sbatch OPT    an extra #SBATCH line for both scripts (e.g. --sbatch --time=01:00:00)\n"
               "  --max-parallel M  at most M array tasks at once (--array=0-K%%M)\n"
               "  --case I        run case I (0-based; default $SLURM_ARRAY_TASK_ID if I is 'slurm')\n"
               "  --merge         write DIR/summary.csv from the case folders (exit 3 if cases are missing)\n"
               "  --exe PATH      the cosim executable each case runs (default: this one)\n"
               "  --quiet         no line per case\n");
}

int ParseInt(const std::string& opt, const std::string& v, int min) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < min || n > 100000000)
    throw std::invalid_argument(opt + " needs an integer >= " + std::to_string(min) + ", got '" + v + "'");
  return static_cast<int>(n);
}
}  // namespace

int SweepCommand(const Args& args) {
  if (WantsHelp(args)) {
    Usage(stdout);
    return 0;
  }
  std::string file;
  sweep::RunOptions ro;
  bool slurm = false, merge = false, list = false;
  int only_case = -1, max_parallel = 0;
  std::vector<std::string> sbatch;
  try {
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
        return args[++i];
      };
      if (a == "--out") ro.out_dir = value();
      else if (a == "--jobs") ro.jobs = ParseInt(a, value(), 1);
      else if (a == "--retry-failed") ro.retry_failed = true;
      else if (a == "--quiet") ro.quiet = true;
      else if (a == "--slurm") slurm = true;
      else if (a == "--sbatch") sbatch.push_back(value());
      else if (a == "--max-parallel") max_parallel = ParseInt(a, value(), 1);
      else if (a == "--merge") merge = true;
      else if (a == "--list") list = true;
      else if (a == "--exe") ro.exe = value();
      else if (a == "--case") {
        std::string v = value();
        if (v == "slurm") {
          const char* t = std::getenv("SLURM_ARRAY_TASK_ID");
          if (!t) throw std::invalid_argument("--case slurm: SLURM_ARRAY_TASK_ID is not set");
          v = t;
        }
        only_case = ParseInt("--case", v, 0);
      } else if (!a.empty() && a[0] != '-' && file.empty()) file = a;
      else throw std::invalid_argument("unexpected argument '" + a + "'");
    }
    if (file.empty()) throw std::invalid_argument("no sweep file given");
    if (!list && ro.out_dir.empty()) throw std::invalid_argument("--out DIR is required");
    if (slurm + merge + (only_case >= 0) + list > 1)
      throw std::invalid_argument("--slurm, --merge, --case and --list exclude each other");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "cosim sweep: %s\n", e.what());
    Usage(stderr);
    return 2;
  }
  const sweep::SweepSpec spec = sweep::ReadSweepFile(file);  // errors: exit 1 in main()
  const int n = static_cast<int>(spec.cases.size());
  if (list) {
    std::printf("case");
    for (const sweep::Parameter& p : spec.parameters) std::printf(",%s", p.name.c_str());
    std::printf("\n");
    for (int i = 0; i < n; ++i) {
      std::printf("%s", sweep::CaseName(i).c_str());
      for (const std::string& v : spec.cases[i]) std::printf(",%s", v.c_str());
      std::printf("\n");
    }
    return 0;
  }
  if (ro.exe.empty()) ro.exe = sweep::SelfExe();
  if (sweep::LaunchedWithSeveralMpiProcesses()) {
    if (slurm || merge || only_case >= 0)
      throw std::runtime_error("--slurm, --merge and --case run in one process, not under mpirun");
    return sweep::RunSweepMpi(spec, ro, nullptr, nullptr);
  }
  if (slurm) {
    const auto paths = sweep::WriteSlurmScripts(spec, ro.out_dir, ro.exe, sbatch, max_parallel);
    std::printf("cosim sweep: %d cases prepared; Slurm scripts:\n", n);
    for (const std::string& p : paths) std::printf("  %s\n", p.c_str());
    std::printf("submit with: bash %s\n", paths.back().c_str());
    return 0;
  }
  if (only_case >= 0) {
    if (only_case >= n)
      throw std::runtime_error("--case " + std::to_string(only_case) + ": the sweep " + file + " has " +
                               std::to_string(n) + " cases (0 to " + std::to_string(n - 1) + ")");
    const sweep::CaseResult r = sweep::RunCase(spec, ro, only_case);
    return r.exit_code == 0 ? 0 : 3;
  }
  if (!merge) {
    if (!ro.quiet) std::printf("cosim sweep: %s: %d cases into %s\n", file.c_str(), n, ro.out_dir.c_str());
    sweep::RunSweep(spec, ro);
  }
  std::vector<std::string> warnings;
  const sweep::MergeReport m = sweep::MergeSummary(spec, ro.out_dir, &warnings);
  for (const std::string& w : warnings) std::fprintf(stderr, "cosim sweep: warning: %s\n", w.c_str());
  std::printf("cosim sweep: %d cases, %d finished, %d failed, %d missing: %s\n", m.cases, m.finished, m.failed,
              m.missing, m.path.c_str());
  if (!m.missing_cases.empty()) {
    std::printf("  missing:");
    for (int i : m.missing_cases) std::printf(" %d", i);
    std::printf("\n");
  }
  return (m.failed || m.missing) ? 3 : 0;
}

}  // namespace cosim::cli
