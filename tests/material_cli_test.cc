// End-to-end `cosim material check`: exit 3 and the non-elliptic ranges for
// Table 1's muscle read classically, exit 0 for neo-Hookean in a problem
// file, the CSV rows, and usage errors (exit 2) for bad options.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

namespace {

namespace fs = std::filesystem;

const std::string kSource = COSIM_SOURCE_DIR;
const std::string kExe = COSIM_EXE;

using cosim::test::Shell;
using cosim::test::Slurp;

TEST(MaterialCli, ClassicTable1MuscleIsReportedNotStronglyElliptic) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  const std::string log = d + "/classic.txt", csv = d + "/classic.csv";
  EXPECT_EQ(Shell(kExe + " material check --preset muscle --csv " + csv + " > " + log + " 2>&1"), 3);
  const std::string out = Slurp(log);
  // Plane strain along the fibre: onset 0.7269 (closed-form root 0.72..., see
  // fem/ellipticity_test.cc); uniaxial tension: 1.356.
  EXPECT_NE(out.find("plane strain along fibre   NOT strongly elliptic for stretch [0.5000, 0.72"), std::string::npos) << out;
  EXPECT_NE(out.find("uniaxial along fibre       NOT strongly elliptic for stretch [1.35"), std::string::npos) << out;
  const std::string rows = Slurp(csv);
  EXPECT_EQ(rows.rfind("material,path,stretch,min_eigenvalue_MPa", 0), 0u);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 1 + 4 * 21);

  const std::string flog = d + "/febio.txt";
  Shell(kExe + " material check --preset muscle --ogden-convention febio > " + flog + " 2>&1");
  const std::string f = Slurp(flog);
  EXPECT_NE(f.find("uniaxial along fibre       strongly elliptic"), std::string::npos) << f;
  EXPECT_NE(f.find("plane strain along fibre   strongly elliptic"), std::string::npos) << f;
}

TEST(MaterialCli, ProblemFileMaterialsAreChecked) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  const std::string log = d + "/problem.txt";
  EXPECT_EQ(Shell(kExe + " material check --problem " + kSource + "/examples/uniaxial_block.xml --from 0.3 --to 3 > " +
                  log + " 2>&1"),
            0);
  const std::string out = Slurp(log);
  EXPECT_NE(out.find("1 material(s)"), std::string::npos) << out;
  EXPECT_EQ(out.find("NOT"), std::string::npos) << out;
}

TEST(MaterialCli, BadOptionsAreUsageErrors) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  EXPECT_EQ(Shell(kExe + " material check --preset bone > " + d + "/bad1.txt 2>&1"), 2);
  EXPECT_NE(Slurp(d + "/bad1.txt").find("'bone' is not muscle, tendon or aponeurosis"), std::string::npos);
  EXPECT_EQ(Shell(kExe + " material check --preset muscle --ogden-convention ansys > " + d + "/bad2.txt 2>&1"), 2);
  EXPECT_NE(Slurp(d + "/bad2.txt").find("'ansys' is not classic, febio or abaqus"), std::string::npos);
  EXPECT_EQ(Shell(kExe + " material check --preset muscle --from 1.5 --to 0.5 > " + d + "/bad3.txt 2>&1"), 2);
  EXPECT_EQ(Shell(kExe + " material check > " + d + "/bad4.txt 2>&1"), 2);
  EXPECT_EQ(Shell(kExe + " material check --problem " + d + "/missing.xml > " + d + "/bad5.txt 2>&1"), 1);
  EXPECT_NE(Slurp(d + "/bad5.txt").find("missing.xml"), std::string::npos) << Slurp(d + "/bad5.txt");
}

}  // namespace
