// End-to-end `cosim emg process`: a synthetic recording (a 100 Hz sinusoid
// burst of amplitude A, inside the 20-500 Hz band) normalised by an MVC trial
// with amplitude 2A gives an envelope of 0.5 on the plateau: the mean of a
// full-wave rectified sinusoid is 2A/pi, and the 4 Hz envelope passes that
// mean with the 200 Hz rectification ripple attenuated by (4/200)^8.
// A channel that is not in the file is an error that lists what is there.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "mocap/sto.h"
#include "tests/cli_test_util.h"

namespace {

namespace fs = std::filesystem;

using cosim::test::Shell;


// fs = 2000 Hz, 4 s; burst of amplitude `amp` on [1, 3] s.
void WriteBurstCsv(const std::string& path, const std::string& channel, double amp) {
  std::ofstream out(path);
  out << "time," << channel << "\n";
  out.precision(12);
  for (int i = 0; i < 8000; ++i) {
    const double t = i / 2000.0;
    const double v = (t >= 1.0 && t <= 3.0) ? amp * std::sin(2 * M_PI * 100.0 * t) : 0.0;
    out << t << "," << v << "\n";
  }
}

TEST(EmgCliTest, MvcNormalisedEnvelopeOfASinusoidIsTheRatioOfAmplitudes) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  WriteBurstCsv(d + "/trial.csv", "SUPSP", 0.2e-3);
  WriteBurstCsv(d + "/mvc.csv", "SUPSP", 0.4e-3);
  const std::string cmd = std::string(COSIM_EXE) + " emg process --input " + d +
                          "/trial.csv --channels SUPSP --type surface --mvc " + d +
                          "/mvc.csv --out " + d + "/env.sto --plot " + d + "/env.svg > " + d +
                          "/log.txt 2>&1";
  ASSERT_EQ(Shell(cmd), 0) << cmd;
  ASSERT_TRUE(fs::exists(d + "/env.svg"));
  const cosim::mocap::Table t = cosim::mocap::ReadSto(d + "/env.sto");
  ASSERT_EQ(t.labels.size(), 1u);
  double plateau = 0, outside = 0;
  int n = 0;
  for (size_t i = 0; i < t.time.size(); ++i) {
    if (t.time[i] > 1.5 && t.time[i] < 2.5) {
      plateau += t.data(i, 0);
      ++n;
      EXPECT_NEAR(t.data(i, 0), 0.5, 0.01) << "t = " << t.time[i];
    }
    if (t.time[i] < 0.5) outside = std::max(outside, std::abs(t.data(i, 0)));
  }
  ASSERT_GT(n, 10);
  EXPECT_NEAR(plateau / n, 0.5, 0.005);
  EXPECT_LT(outside, 0.02);  // before the burst (zero-phase filter leaks a little)
}

TEST(EmgCliTest, MissingChannelIsAnErrorListingTheChannels) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  WriteBurstCsv(d + "/trial.csv", "SUPSP", 1.0);
  const std::string cmd = std::string(COSIM_EXE) + " emg process --input " + d +
                          "/trial.csv --channels INFSP --out " + d + "/env.sto > " + d +
                          "/log.txt 2>&1";
  EXPECT_NE(Shell(cmd), 0);
  std::ifstream in(d + "/log.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("INFSP"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("SUPSP"), std::string::npos) << ss.str();
  EXPECT_FALSE(fs::exists(d + "/env.sto"));
}

// An output that cannot be written (its folder is a file here; a full or read-only disk
// gives the same path) is exit 1 with the path and the reason, and nothing is written.
TEST(EmgCliTest, UnwritableOutputExitsOneNamingThePath) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  WriteBurstCsv(d + "/trial.csv", "SUPSP", 1.0);
  std::ofstream(d + "/file") << "x";
  const std::string cmd = std::string(COSIM_EXE) + " emg process --input " + d + "/trial.csv --channels SUPSP --out " +
                          d + "/file/env.sto > " + d + "/log.txt 2>&1";
  EXPECT_EQ(Shell(cmd), 1);
  const std::string log = cosim::test::Slurp(d + "/log.txt");
  EXPECT_NE(log.find("file/env.sto"), std::string::npos) << log;
  EXPECT_NE(log.find("Not a directory"), std::string::npos) << log;
  const cosim::test::TmpfsMount full("size=16k");
  if (!full.mounted()) GTEST_SKIP() << "cannot mount a 16 kB tmpfs here (needs root with CAP_SYS_ADMIN)";
  const std::string cmd2 = std::string(COSIM_EXE) + " emg process --input " + d + "/trial.csv --channels SUPSP --out " +
                           (full / "env.sto") + " > " + d + "/log2.txt 2>&1";
  EXPECT_EQ(Shell(cmd2), 1);
  const std::string log2 = cosim::test::Slurp(d + "/log2.txt");
  EXPECT_NE(log2.find("No space left on device"), std::string::npos) << log2;
  EXPECT_TRUE(fs::is_empty(full.path()));
}

}  // namespace
