// End-to-end `cosim experiment run` on a full disk: exit 1 with the reason, and every file
// left behind is complete. The reference is the same run into a normal folder: a CSV or
// SVG left on the full disk must be byte-identical to the reference one (the same input and
// thread count give the same bytes), summary.txt (it holds the wall time) must have all of
// the reference's lines, and no temporary file may remain. The only file allowed to be
// short is the *.partial.csv log of finished points, which says so in its name.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

namespace {

namespace fs = std::filesystem;

using cosim::test::Shell;
using cosim::test::Slurp;

// A coarse spindle at two stretches: a few seconds.
void WriteExperiment(const std::string& path) {
  std::ofstream(path) << "<cosim_experiment type=\"force-length\">\n"
                         "  <spindle n_cross=\"2\" n_belly=\"8\"/>\n"
                         "  <stretches values=\"0.95 1\"/>\n"
                         "</cosim_experiment>\n";
}

TEST(ExperimentCliTest, FullDiskExitsOneAndLeavesOnlyCompleteFiles) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  WriteExperiment(d + "/e.xml");
  const std::string exe = std::string(COSIM_EXE) + " experiment run " + d + "/e.xml --out ";
  ASSERT_EQ(Shell(exe + d + "/ref > " + d + "/ref.log 2>&1"), 0) << Slurp(d + "/ref.log");
  const std::string ref_csv = Slurp(d + "/ref/force_length_spindle.csv");
  ASSERT_EQ(std::count(ref_csv.begin(), ref_csv.end(), '\n'), 3) << ref_csv;  // header + 2 stretches

  // 4 kB: the partial log takes the only tmpfs page, the CSV does not fit. 8 kB: the CSV
  // fits, the SVG (about 4 kB, two pages) does not.
  for (const std::string size : {"4k", "8k"}) {
    SCOPED_TRACE("tmpfs size=" + size);
    const cosim::test::TmpfsMount full("size=" + size);
    if (!full.mounted()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root with CAP_SYS_ADMIN)";
    const std::string log_path = d + "/full_" + size + ".log";
    EXPECT_EQ(Shell(exe + full.path() + " > " + log_path + " 2>&1"), 1);
    const std::string log = Slurp(log_path);
    EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
    EXPECT_NE(log.find(full.path()), std::string::npos) << log;
    for (const auto& e : fs::directory_iterator(full.path())) {
      const std::string name = e.path().filename().string();
      SCOPED_TRACE(name);
      EXPECT_EQ(name.find(".tmp"), std::string::npos) << "a temporary file was left";
      if (name.find(".partial.") != std::string::npos) continue;
      ASSERT_TRUE(fs::exists(d + "/ref/" + name)) << "not an output of the reference run";
      const std::string got = Slurp(e.path().string()), want = Slurp(d + "/ref/" + name);
      if (name == "summary.txt")
        EXPECT_EQ(std::count(got.begin(), got.end(), '\n'), std::count(want.begin(), want.end(), '\n'));
      else
        EXPECT_EQ(got, want) << "a short or different file under the final name";
    }
  }
}

}  // namespace
