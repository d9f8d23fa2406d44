// `cosim run problem.xml|file.feb --out DIR [--threads N] [--quiet]`
//
// Reads the problem (fem/io/problem.h), prints its warnings, solves it
// (fem::Solver::Run) printing one line per step, and writes VTU/PVD fields,
// reaction CSVs and FEBio logfiles into DIR as it goes
// (fem/io/problem_run.h). Exit code 0 when the analysis completed, 1 when the
// input is bad or the solver stopped early (the output of the last converged
// step is kept), 2 on a usage error.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "cli/commands.h"
#include "cli/parallel.h"
#include "cli/solver_flags.h"
#include "fem/io/problem.h"
#include "fem/io/problem_run.h"

namespace cosim::cli {

namespace {
void Usage(std::FILE* to) {
  std::fprintf(to,
               "usage: cosim run <problem.xml | file.feb> --out DIR [--threads N] [--quiet|--verbose] [solver flags]\n"
               "                 [--checkpoint N] [--resume DIR]\n"
               "  problem.xml  cosim problem file (fem/io/PROBLEM_FORMAT.md)\n"
               "  file.feb     FEBio 4.0 input, supported subset (same document)\n"
               "  --out DIR    output folder (created): <name>.pvd + .vtu fields,\n"
               "               reactions_<set>.csv, FEBio logfiles, summary.txt\n"
               "  --threads N  OpenMP threads for assembly (default: all)\n"
               "  --quiet      no per-step progress lines\n"
               "  --verbose    also each step's residual history\n"
               "  --checkpoint N  a checkpoint (DIR/checkpoint.bin) every N converged steps\n"
               "               (default 10; 0: none; single-process runs)\n"
               "  --resume DIR continue the run in DIR (its --out) from its checkpoint, with the\n"
               "               same input and flags: outputs are cut back to the checkpoint and the\n"
               "               run goes on as if never stopped (bitwise, for the same threads)\n"
               "%s",
               SolverFlagsHelp());
}
}  // namespace

int RunRun(const Args& args) {
  if (WantsHelp(args)) {
    Usage(stdout);
    return 0;
  }
  std::string input, out, resume;
  fem::io::RunOptions opt;
  Args solver_flags;  // (flag, value) pairs, applied over the file's options
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (IsSolverFlag(a)) {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "cosim run: %s needs a value\n", a.c_str());
        return 2;
      }
      solver_flags.push_back(a);
      solver_flags.push_back(args[++i]);
      continue;
    }
    if (a == "--out" && i + 1 < args.size()) {
      out = args[++i];
    } else if (a == "--threads" && i + 1 < args.size()) {
      char* end = nullptr;
      const long n = std::strtol(args[++i].c_str(), &end, 10);
      if (*end || n < 1 || n > 1024) {
        std::fprintf(stderr, "cosim run: --threads needs a positive integer, got '%s'\n",
                     args[i].c_str());
        return 2;
      }
      opt.threads = static_cast<int>(n);
    } else if (a == "--checkpoint" && i + 1 < args.size()) {
      char* end = nullptr;
      const long n = std::strtol(args[++i].c_str(), &end, 10);
      if (*end || args[i].empty() || n < 0 || n > 1000000000) {
        std::fprintf(stderr, "cosim run: --checkpoint needs a whole number of steps >= 0, got '%s'\n",
                     args[i].c_str());
        return 2;
      }
      opt.checkpoint_every = static_cast<int>(n);
    } else if (a == "--resume" && i + 1 < args.size()) {
      resume = args[++i];
    } else if (a == "--quiet") {
      opt.quiet = true;
    } else if (a == "--verbose") {
      opt.verbose = true;
    } else if (!a.empty() && a[0] != '-' && input.empty()) {
      input = a;
    } else {
      std::fprintf(stderr, "cosim run: unexpected argument '%s'\n", a.c_str());
      Usage(stderr);
      return 2;
    }
  }
  if (!resume.empty()) {
    if (!out.empty() && out != resume) {
      std::fprintf(stderr, "cosim run: --resume %s and --out %s name different folders\n", resume.c_str(),
                   out.c_str());
      return 2;
    }
    out = resume;
    opt.resume = true;
  }
  if (input.empty() || out.empty()) {
    Usage(stderr);
    return 2;
  }
  opt.out_dir = out;
  // The command-line solver flags change the answer: a resumed run must have the same.
  for (const std::string& f : solver_flags) opt.settings += f + " ";
  fem::io::Problem problem;
  try {
    problem = fem::io::ReadProblem(input);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim run: error: %s\n", e.what());
    return 1;
  }
  try {
    ApplySolverFlags(solver_flags, &problem.options);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "cosim run: %s\n", e.what());
    return 2;
  }
  Parallel par;
  try {
    par = SetUpParallel(problem.model.mesh.NumNodes(), &problem.options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim run: error: %s\n", e.what());
    return 1;
  }
  opt.comm = par.comm.get();
  if (!par.root()) opt.quiet = true;
  if (par.root() && !par.note.empty()) std::printf("%s\n", par.note.c_str());
  if (par.root())
    for (const std::string& w : problem.warnings)
      std::fprintf(stderr, "cosim run: warning: %s\n", w.c_str());
  const fem::Mesh& mesh = problem.model.mesh;
  if (par.root()) std::printf("%s: %d %s elements, %d nodes, %zu materials, end time %g s\n", input.c_str(),
              mesh.NumElements(), mesh.element_type == fem::ElementType::kTet10 ? "tet10" : "tet4",
              mesh.NumNodes(), problem.model.materials.size(), problem.options.step.end_time);
  std::fflush(stdout);
  fem::io::RunSummary sum;
  try {
    sum = fem::io::RunProblem(problem, opt, std::cout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim run: error: %s\n", e.what());
    return 1;
  }
  if (!sum.result.completed) {
    if (par.root())
      std::fprintf(stderr, "cosim run: the analysis stopped early: %s\n", sum.result.reason.c_str());
    return 1;
  }
  return 0;
}

}  // namespace cosim::cli
