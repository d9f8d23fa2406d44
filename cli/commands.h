// Sub-commands of the `cosim` executable. Each takes the arguments after its
// name and returns the process exit code (0 ok, 1 failure, 2 usage error).
// Each lives in its own cli/cmd_<name>.cc and is listed in cli/main.cc.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace cosim::cli {

using Args = std::vector<std::string>;

// True if any argument is --help or -h: every command and sub-command then prints its
// usage to stdout and exits 0, whatever else is on the line (`cosim emg process --help`).
inline bool WantsHelp(const Args& args) {
  for (const std::string& a : args)
    if (a == "--help" || a == "-h") return true;
  return false;
}

// Prints the quirks a reader accepted (MarkerTrajectories / AnalogData / C3dFile warnings)
// to stderr as "cosim <command>: warning: ...".
inline void PrintWarnings(const char* command, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "cosim %s: warning: %s\n", command, w.c_str());
}

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const Args& args);
};

}  // namespace cosim::cli
