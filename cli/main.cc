// cosim command-line tool: `cosim <command> [args]`, `cosim help`.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "cli/thread_defaults.h"

namespace cosim::cli {
// Declarations of the sub-commands (defined in cli/cmd_*.cc).
// [commands: add one line per sub-command here and one row in kCommands]
int RunEmg(const Args& args);  // cli/cmd_emg.cc
int RunRun(const Args& args);  // cli/cmd_run.cc
int IkCommand(const Args&);     // cli/cmd_ik.cc
int ScaleCommand(const Args&);  // cli/cmd_scale.cc
int ExperimentCommand(const Args&);  // cli/cmd_experiment.cc
int MaterialCommand(const Args&);    // cli/cmd_material.cc
int ModelCommand(const Args&);       // cli/cmd_model.cc
int TrialCommand(const Args&);       // cli/cmd_trial.cc
int MocapCommand(const Args&);       // cli/cmd_mocap.cc
int SweepCommand(const Args&);       // cli/cmd_sweep.cc
}  // namespace cosim::cli

namespace {

using cosim::cli::Command;

const Command kCommands[] = {
    {"emg", "EMG processing: envelopes, channels, cycles", cosim::cli::RunEmg},
    {"run", "solve a problem file (.xml cosim problem or .feb FEBio)", cosim::cli::RunRun},
    {"ik", "marker inverse kinematics: model + TRC/C3D -> .mot", cosim::cli::IkCommand},
    {"scale", "scale a model from a static trial, place markers", cosim::cli::ScaleCommand},
    {"experiment", "simple-muscle experiments: force-length, transverse, calibrate", cosim::cli::ExperimentCommand},
    {"material", "material checks: strong ellipticity along standard paths", cosim::cli::MaterialCommand},
    {"model", "build an FE model from segmented surfaces and a skeleton", cosim::cli::ModelCommand},
    {"trial", "co-simulation of a trial (run: skeleton + EMG drive the FE muscles; report: its HTML page)", cosim::cli::TrialCommand},
    {"mocap", "motion and analog files: what a C3D/TRC/MOT/STO/CSV holds, and its quirks", cosim::cli::MocapCommand},
    {"sweep", "parameter sweeps: serial, under mpirun, or as a Slurm job array", cosim::cli::SweepCommand},
    {"version", "print the version", [](const cosim::cli::Args& args) {
       if (cosim::cli::WantsHelp(args)) std::printf("usage: cosim version\n");
       else std::printf("cosim 0.1.0\n");
       return 0;
     }},
};

void PrintHelp() {
  std::printf("usage: cosim <command> [arguments]\n\ncommands:\n");
  for (const Command& c : kCommands) std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf("\n`cosim <command> --help` describes each command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  cosim::cli::ApplyThreadDefaults(argv);
  if (argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help") ||
      !std::strcmp(argv[1], "-h")) {
    PrintHelp();
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  cosim::cli::Args args(argv + 2, argv + argc);
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.run(args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cosim %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "cosim: unknown command '%s' (try `cosim help`)\n", name.c_str());
  return 2;
}
