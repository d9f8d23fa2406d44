// The FEBio-style logfile text: header lines, one line per item with the
// record's delimiter and 12 significant digits, main-log records with FEBio's
// "Data Record #" block; files flushed after every step.
#include "fem/io/logfile.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

namespace cosim::fem::io {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(LogfileTest, WritesFebioDataRecordText) {
  const cosim::test::ScratchDir scratch;
  const std::string dir = scratch / "logfile_test_out";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  LogRecord disp;
  disp.kind = LogRecord::Kind::kNode;
  disp.data = {"ux", "uy"};
  disp.file = "disp.txt";
  disp.delim = ",";
  disp.items = {2, 0};
  LogRecord stress;
  stress.kind = LogRecord::Kind::kElement;
  stress.data = {"sx", "J"};
  stress.name = "element stress";
  LogfileWriter w({disp, stress}, dir, "run.log", {10, 20, 30}, {7, 8}, 3, 2);
  auto value = [](LogRecord::Kind k, int i, const std::string& v) -> double {
    if (k == LogRecord::Kind::kNode) return v == "ux" ? 0.1 * (i + 1) : -1.0 / 3.0;
    return v == "J" ? 1.0 : 2.5e-7 * (i + 1);
  };
  w.Write(1, 0.1, value);
  // Flushed per step: readable before the writer is gone.
  EXPECT_EQ(Slurp(dir + "/disp.txt"),
            "*Step  = 1\n*Time  = 0.1\n*Data  = ux;uy\n"
            "30,0.3,-0.333333333333\n"
            "10,0.1,-0.333333333333\n");
  w.Write(2, 0.123456789012, value);
  EXPECT_EQ(Slurp(dir + "/disp.txt"),
            "*Step  = 1\n*Time  = 0.1\n*Data  = ux;uy\n"
            "30,0.3,-0.333333333333\n"
            "10,0.1,-0.333333333333\n"
            "*Step  = 2\n*Time  = 0.123456789\n*Data  = ux;uy\n"
            "30,0.3,-0.333333333333\n"
            "10,0.1,-0.333333333333\n");
  const std::string main = Slurp(dir + "/run.log");
  const std::string block1 =
      "\nData Record #2\n"
      "===========================================================================\n"
      "Step = 1\nTime = 0.1\nData = element stress\n"
      "7 2.5e-07 1\n"
      "8 5e-07 1\n";
  EXPECT_EQ(main.substr(0, block1.size()), block1);
  EXPECT_NE(main.find("Step = 2\nTime = 0.123456789\n"), std::string::npos);
}

TEST(LogfileTest, KnownVariablesAreFebioNames) {
  EXPECT_TRUE(IsKnownLogVariable(LogRecord::Kind::kNode, "Rx"));
  EXPECT_TRUE(IsKnownLogVariable(LogRecord::Kind::kElement, "sxz"));
  EXPECT_FALSE(IsKnownLogVariable(LogRecord::Kind::kElement, "ux"));
}

TEST(LogfileTest, NonFiniteValueIsAnErrorNotWritten) {
  const cosim::test::ScratchDir scratch;
  const std::string dir = scratch / "logfile_test_nan";
  std::filesystem::create_directories(dir);
  LogRecord r;
  r.data = {"ux"};
  r.file = "u.txt";
  LogfileWriter w({r}, dir, "", {}, {}, 1, 0);
  EXPECT_THROW(w.Write(1, 1.0, [](LogRecord::Kind, int, const std::string&) { return std::nan(""); }),
               std::runtime_error);
}

// A full disk is an error naming the file and the step, not a silently short logfile.
TEST(LogfileTest, DiskFullIsAnError) {
  const cosim::test::TmpfsMount fs("size=64k");
  if (!fs.mounted()) GTEST_SKIP() << "cannot mount a 64 kB tmpfs here (needs root with CAP_SYS_ADMIN)";
  LogRecord r;
  r.data = {"ux", "uy", "uz"};
  r.file = "u.txt";
  LogfileWriter w({r}, fs.path(), "", {}, {}, 2000, 0);  // about 60 kB per step
  try {
    for (int step = 1; step <= 20; ++step)
      w.Write(step, 0.1 * step, [](LogRecord::Kind, int i, const std::string&) { return 1.0 + i; });
    ADD_FAILURE() << "no error on a full disk";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(fs / "u.txt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("write failed at step"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::fem::io
