// Helpers shared by the end-to-end CLI tests (tests/*_cli_test.cc).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace cosim::test {

// A fresh (emptied) output folder <build>/<suite>/<name>.
inline std::string FreshDir(const std::string& suite, const std::string& name) {
  const std::string d = std::string(COSIM_BINARY_DIR) + "/" + suite + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The whole file ("" if it cannot be read).
inline std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command line; returns its exit status (-1 if it did not exit).
inline int Shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace cosim::test
