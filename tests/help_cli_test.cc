// Every command and sub-command listed by `cosim help` prints its usage on --help and on
// -h, to stdout, with exit status 0 (wherever the flag is on the line).
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

namespace {

using cosim::test::Shell;
using cosim::test::Slurp;

const std::string kExe = COSIM_EXE;

// Runs `cosim ARGS`, returns the exit status; stdout / stderr into the two strings.
int Cosim(const cosim::test::ScratchDir& d, const std::string& args, std::string* out, std::string* err) {
  const int rc = Shell(kExe + " " + args + " > " + (d / "out.txt") + " 2> " + (d / "err.txt") + " < /dev/null");
  *out = Slurp(d / "out.txt");
  *err = Slurp(d / "err.txt");
  return rc;
}

std::vector<std::string> CommandsOfHelp(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help.substr(help.find("commands:")));
  std::string line;
  std::getline(in, line);
  const std::regex row(R"(^  ([a-z][a-z-]*)\s+\S.*)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, row)) names.push_back(m[1]);
  }
  return names;
}

// Sub-commands named in a usage text: "cosim NAME SUB ..." with SUB a lower-case word.
std::set<std::string> SubCommandsOf(const std::string& name, const std::string& usage) {
  std::set<std::string> subs;
  const std::regex use("cosim " + name + " ([a-z][a-z-]*)");
  for (auto it = std::sregex_iterator(usage.begin(), usage.end(), use); it != std::sregex_iterator(); ++it)
    subs.insert((*it)[1]);
  return subs;
}

TEST(HelpCli, EveryCommandAndSubCommandPrintsItsUsageOnHelp) {
  const cosim::test::ScratchDir d;
  std::string out, err;
  ASSERT_EQ(Cosim(d, "help", &out, &err), 0) << err;
  const std::vector<std::string> commands = CommandsOfHelp(out);
  ASSERT_GE(commands.size(), 9u) << out;  // emg run ik scale experiment material model mocap version
  int checked = 0;
  for (const std::string& c : commands) {
    for (const char* flag : {"--help", "-h"}) {
      ASSERT_EQ(Cosim(d, c + " " + flag, &out, &err), 0) << "cosim " << c << " " << flag << ": " << err;
      EXPECT_NE(out.find("usage"), std::string::npos) << "cosim " << c << " " << flag << ":\n" << out;
      ++checked;
    }
    const std::string usage = out;
    for (const std::string& sub : SubCommandsOf(c, usage)) {
      for (const std::string tail : {" --help", " -h", " --out --help", " FILE --help"}) {
        ASSERT_EQ(Cosim(d, c + " " + sub + tail, &out, &err), 0) << "cosim " << c << " " << sub << tail << ": " << err;
        EXPECT_NE(out.find("usage"), std::string::npos) << "cosim " << c << " " << sub << tail << ":\n" << out;
        EXPECT_EQ(err, "") << "cosim " << c << " " << sub << tail;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 2 * 9 + 4 * 10);  // the sub-commands: emg 3, experiment 4, material, model, mocap
}

}  // namespace
