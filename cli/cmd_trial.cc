// `cosim trial run FILE --out DIR [...]`: one co-simulation trial (skeleton,
// EMG and FE muscles) from its trial file (coupling/TRIAL_FORMAT.md).
// Exit 0 when the trial completed, 1 on bad input or a failed step (the
// outputs of the converged steps are kept), 2 on a usage error.
// `cosim trial report DIR [...]`: the HTML report of a trial output folder
// (coupling/TRIAL_FORMAT.md, "Report"); exit 0 when written (also for a failed
// run), 1 on missing or bad input, 2 on a usage error.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "coupling/trial_run.h"
#include "report/trial_report.h"

namespace cosim::cli {

namespace {
void Usage(std::FILE* to) {
  std::fprintf(to,
               "usage: cosim trial run FILE --out DIR [--passive | --activation A | --isometric A [--at-reference] [--hold S]]\n"
               "                          [--max-steps N] [--no-contact]\n"
               "                          [--threads N] [--quiet] [--verbose] [--dry-run]\n"
               "                          [--checkpoint N] [--resume DIR]\n"
               "  FILE           trial file (<cosim_trial>, coupling/TRIAL_FORMAT.md)\n"
               "  --out DIR      output folder: <name>.pvd/.vtu (fields and bones), muscles.csv,\n"
               "                 fiber_stretch.csv, lines_of_action.csv, bone_motions.csv,\n"
               "                 excitation.sto, summary.txt\n"
               "  --passive      activation held at 0 (the passive twin of the run)\n"
               "  --activation A every muscle at the constant activation A in [0, 1] through the\n"
               "                 motion (ramped from 0 over the positioning) instead of the EMG's\n"
               "  --isometric A  at the cycle's first pose, every muscle ramped to activation A\n"
               "                 in [0, 1] and held (the study's activation sweep)\n"
               "  --at-reference with --isometric: at the model's reference pose q_ref instead\n"
               "                 (no positioning motion)\n"
               "  --hold S       with --isometric: hold the activation S seconds after its ramp\n"
               "                 (default: as long as the ramp, the cycle's positioning time)\n"
               "  --max-steps N  stop after N steps of the cycle\n"
               "  --no-contact   without the problem's contact pairs (muscles may pass through\n"
               "                 the bones; the bones still move and are written)\n"
               "  --threads N    OpenMP threads for assembly\n"
               "  --quiet        no progress lines\n"
               "  --verbose      every FE attempt: iterations and residual history\n"
               "  --dry-run      the skeleton (scaling, IK: ik.mot), the cycle and the EMG\n"
               "                 (excitation.sto) only, no FE steps\n"
               "  --checkpoint N a checkpoint (DIR/checkpoint.bin) every N steps, positioning\n"
               "                 included (default: the file's <output checkpoint>, 10; 0: none)\n"
               "  --resume DIR   continue the run in DIR (its --out) from its checkpoint, with\n"
               "                 the same FILE and options: the outputs are cut back to the\n"
               "                 checkpoint and the run goes on as if never stopped (bitwise,\n"
               "                 for the same thread count)\n"
               "  --allow-changes with --resume: accept a trial file or FE model changed since the\n"
               "                 checkpoint (e.g. other <step> settings for a hard phase); the run\n"
               "                 goes on with them, no longer bitwise the original (summary says so)\n"
               "\n"
               "usage: cosim trial report DIR [--out FILE.html] [--compare DIR2] [--frames frames.txt]\n"
               "                          [--no-snapshots]\n"
               "  DIR            a trial output folder (cosim trial run --out DIR; also a failed,\n"
               "                 interrupted or dry run)\n"
               "  --out FILE     the page (default DIR/report/report.html); PNG snapshots beside it\n"
               "  --compare DIR2 a second run of the trial (e.g. --passive): line-of-action\n"
               "                 distances and MTU stretch differences at common times\n"
               "  --frames F     frames.txt of the model (cosim model build): FE frame -> ground\n"
               "                 rotation for the snapshot views (default: the shoulder model's)\n"
               "  --no-snapshots no PNG snapshots of the model (plots and tables only)\n");
}

int ReportCommand(const Args& args) {
  std::string dir;
  report::ReportOptions o;
  try {
    for (size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
        return args[++i];
      };
      if (a == "--out") {
        o.out_html = value();
      } else if (a == "--compare") {
        o.compare_dir = value();
      } else if (a == "--frames") {
        o.frames_path = value();
      } else if (a == "--no-snapshots") {
        o.snapshots = false;
      } else if (!a.empty() && a[0] != '-' && dir.empty()) {
        dir = a;
      } else {
        throw std::invalid_argument("unexpected argument '" + a + "'");
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "cosim trial report: %s\n", e.what());
    return 2;
  }
  if (dir.empty()) {
    std::fprintf(stderr, "cosim trial report: needs the trial output folder DIR\n");
    Usage(stderr);
    return 2;
  }
  try {
    const report::ReportResult r = report::WriteTrialReport(dir, o);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "cosim trial report: warning: %s\n", w.c_str());
    std::printf("wrote %s (%zu snapshots)\n", r.html_path.c_str(), r.png_paths.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim trial report: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
}  // namespace

int TrialCommand(const Args& args) {
  if (args.empty()) {
    Usage(stderr);
    return 2;
  }
  if (args[0] == "help" || WantsHelp(args)) {  // --help anywhere wins
    Usage(stdout);
    return 0;
  }
  if (args[0] == "report") return ReportCommand(args);
  if (args[0] != "run") {
    std::fprintf(stderr, "cosim trial: unknown sub-command '%s'\n", args[0].c_str());
    Usage(stderr);
    return 2;
  }
  std::string file, resume_dir;
  coupling::TrialRunOptions o;
  try {
    for (size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") {
        Usage(stdout);
        return 0;
      } else if (a == "--out") {
        o.out_dir = value();
      } else if (a == "--passive") {
        o.passive = true;
      } else if (a == "--isometric") {
        const double v = ParseFiniteNumber(a, value());
        if (v < 0 || v > 1) throw std::invalid_argument("--isometric: activation must be in [0, 1]");
        o.isometric_activation = v;
      } else if (a == "--activation") {
        const double v = ParseFiniteNumber(a, value());
        if (v < 0 || v > 1) throw std::invalid_argument("--activation: must be in [0, 1]");
        o.constant_activation = v;
      } else if (a == "--at-reference") {
        o.at_reference = true;
      } else if (a == "--hold") {
        o.isometric_hold = ParseFiniteNumber(a, value());
        if (!(o.isometric_hold >= 0)) throw std::invalid_argument("--hold: must be >= 0 seconds");
      } else if (a == "--max-steps") {
        o.max_steps = static_cast<int>(ParseFiniteNumber(a, value()));
      } else if (a == "--threads") {
        o.threads = static_cast<int>(ParseFiniteNumber(a, value()));
      } else if (a == "--quiet") {
        o.quiet = true;
      } else if (a == "--verbose") {
        o.verbose = true;
      } else if (a == "--dry-run") {
        o.dry_run = true;
      } else if (a == "--no-contact") {
        o.no_contact = true;
      } else if (a == "--checkpoint") {
        const double v = ParseFiniteNumber(a, value());
        if (v < 0 || v != std::floor(v)) throw std::invalid_argument("--checkpoint: a whole number of steps >= 0");
        o.checkpoint_every = static_cast<int>(v);
      } else if (a == "--resume") {
        resume_dir = value();
      } else if (a == "--allow-changes") {
        o.allow_changes = true;
      } else if (!a.empty() && a[0] != '-' && file.empty()) {
        file = a;
      } else {
        throw std::invalid_argument("unexpected argument '" + a + "'");
      }
    }
    if (!resume_dir.empty()) {
      if (!o.out_dir.empty() && o.out_dir != resume_dir)
        throw std::invalid_argument("--resume " + resume_dir + " and --out " + o.out_dir + " name different folders");
      if (o.dry_run) throw std::invalid_argument("--resume continues FE steps; --dry-run has none");
      o.out_dir = resume_dir;
      o.resume = true;
    } else if (o.allow_changes) {
      throw std::invalid_argument("--allow-changes goes with --resume DIR");
    }
    if (o.isometric_hold >= 0 && !o.isometric_activation)
      throw std::invalid_argument("--hold goes with --isometric A");
    if (o.constant_activation && (o.passive || o.isometric_activation))
      throw std::invalid_argument("--activation A is a run of its own: not with --passive or --isometric");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "cosim trial: %s\n", e.what());
    return 2;
  }
  if (file.empty() || o.out_dir.empty()) {
    Usage(stderr);
    return 2;
  }
  try {
    const coupling::TrialSpec spec = coupling::ReadTrialFile(file);
    const coupling::TrialRunResult r = coupling::RunTrial(spec, o, std::cout);
    if (!r.completed && o.max_steps < 0) {
      std::fprintf(stderr, "cosim trial: the trial stopped: %s\n", r.reason.c_str());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim trial: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace cosim::cli
