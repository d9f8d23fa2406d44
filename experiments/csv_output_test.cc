// The experiments' CSV writers refuse non-finite values (naming file, column, row) and leave
// no file; a finite result is written as before.
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "experiments/force_length.h"
#include "experiments/transverse.h"
#include "tests/cli_test_util.h"

namespace cosim::experiments {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentCsv, NonFiniteValuesAreRefusedAndNothingIsWritten) {
  const test::ScratchDir d;
  ForceLengthResult fl;
  fl.points.resize(3);
  fl.points[1].stretch = 1.05;
  fl.points[2].total = std::numeric_limits<double>::quiet_NaN();
  WriteForceLengthCsv(d / "ok.csv", ForceLengthResult{});
  const std::string e1 = ErrorOf([&] { WriteForceLengthCsv(d / "fl.csv", fl); });
  EXPECT_NE(e1.find("fl.csv: column 'total_N' row 2 is nan"), std::string::npos) << e1;
  EXPECT_FALSE(std::filesystem::exists(d / "fl.csv"));

  TransverseResult tr;
  tr.f_iso = 400;
  tr.points.resize(2);
  tr.points[0].lift = std::numeric_limits<double>::infinity();
  const std::string e2 = ErrorOf([&] { WriteTransverseCsv(d / "tr.csv", tr); });
  EXPECT_NE(e2.find("tr.csv: column 'lift_mm' row 0 is inf"), std::string::npos) << e2;
  EXPECT_FALSE(std::filesystem::exists(d / "tr.csv"));
  tr.points[0].lift = 1.5;
  WriteTransverseCsv(d / "tr.csv", tr);
  EXPECT_NE(test::Slurp(d / "tr.csv").find("lift_mm"), std::string::npos);
}

}  // namespace
}  // namespace cosim::experiments
