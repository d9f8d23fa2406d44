// Experiment files: the shipped examples parse to the documented values, and
// malformed files are rejected with the file and line named.
#include "experiments/experiment_file.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

namespace cosim::experiments {
namespace {

std::string Example(const std::string& rel) { return std::string(COSIM_SOURCE_DIR) + "/examples/" + rel; }

std::string WriteTemp(const cosim::test::ScratchDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir / name;
  std::ofstream(path) << text;
  return path;
}

// The message of the runtime_error ReadExperimentFile throws ("" if none).
std::string ErrorOf(const std::string& path) {
  try {
    ReadExperimentFile(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentFile, ShippedExamplesParse) {
  const ExperimentFile fl = ReadExperimentFile(Example("force_length/spindle.xml"));
  EXPECT_EQ(fl.type, "force-length");
  EXPECT_EQ(fl.spindle.n_cross, 3);
  EXPECT_EQ(fl.spindle.n_belly, 12);
  EXPECT_DOUBLE_EQ(fl.calibrate_force, 410.7);
  EXPECT_LT(fl.tau_max, 0);  // calibrated
  ASSERT_EQ(fl.stretches.size(), 21u);
  EXPECT_NEAR(fl.stretches.front(), 0.5, 1e-12);
  EXPECT_NEAR(fl.stretches[10], 1.0, 1e-12);
  EXPECT_NEAR(fl.stretches.back(), 1.5, 1e-12);
  EXPECT_TRUE(fl.has_cylinder);
  EXPECT_EQ(fl.cylinder.n_axial, 6);
  EXPECT_DOUBLE_EQ(fl.activation.dt, 0.001);

  const ExperimentFile tr = ReadExperimentFile(Example("transverse/transverse.xml"));
  EXPECT_EQ(tr.type, "transverse");
  ASSERT_EQ(tr.load_fractions.size(), 4u);
  EXPECT_NEAR(tr.load_fractions[3], 0.24, 1e-15);
  EXPECT_DOUBLE_EQ(tr.indenter_radius, 10.0);
  EXPECT_NO_THROW(ReadExperimentFile(Example("force_length/spindle_coarse.xml")));
  EXPECT_EQ(fl.table1_reading, fem::OgdenConvention::kClassic);  // the default
  EXPECT_EQ(ReadExperimentFile(Example("force_length/spindle_coarse_febio.xml")).table1_reading,
            fem::OgdenConvention::kFebio);
  EXPECT_EQ(ReadExperimentFile(Example("force_length/spindle_febio.xml")).table1_reading,
            fem::OgdenConvention::kFebio);
  EXPECT_NO_THROW(ReadExperimentFile(Example("transverse/transverse_coarse.xml")));
}

TEST(ExperimentFile, BadFilesNameTheFileAndLine) {
  const cosim::test::ScratchDir scratch;
  struct Case {
    const char* text;
    const char* expect;  // part of the message, after "FILE:LINE: "
    int line;
  };
  const Case cases[] = {
      {"<cosim_experiment type=\"force-length\">\n  <stretches values=\"0.9 1.1\"/>\n</cosim_experiment>\n",
       "must contain 1", 2},
      {"<cosim_experiment type=\"transverse\">\n\n  <loads percent=\"6 abc\"/>\n</cosim_experiment>\n",
       "not a finite number: 'abc'", 3},
      {"<cosim_experiment type=\"transverse\">\n  <spindle n_cross=\"0\"/>\n</cosim_experiment>\n",
       "n_cross", 2},
      {"<cosim_experiment type=\"transverse\">\n  <spindle colour=\"red\"/>\n</cosim_experiment>\n",
       "unknown attribute 'colour'", 2},
      {"<cosim_experiment type=\"transverse\">\n  <stretches values=\"1\"/>\n</cosim_experiment>\n",
       "does not apply to a transverse", 2},
      {"<cosim_experiment type=\"walk\"/>\n", "type must be", 1},
      {"<cosim_experiment type=\"force-length\">\n  <muscle ogden_convention=\"ansys\"/>\n</cosim_experiment>\n",
       "is not classic, febio or abaqus", 2},
      {"<cosim_experiment type=\"transverse\">\n  <muscle tau_max=\"0.3\" calibrate_force=\"400\"/>\n</cosim_experiment>\n",
       "not both", 2},
      {"<cosim_experiment type=\"transverse\">\n  <activation dt=\"nan\"/>\n</cosim_experiment>\n",
       "not a finite number", 2},
      {"<cosim_experiment type=\"transverse\">\n  <unknown/>\n</cosim_experiment>\n", "unknown element", 2},
      {"<cosim_experiment type=\"transverse\">\n  <loads percent=\"6\"/>\n  <loads percent=\"7\"/>\n</cosim_experiment>\n",
       "given twice", 3},
      {"<cosim_experiment type=\"transverse\">\n  <loads percent=\"6\">\n</cosim_experiment>\n",
       "cannot read", 0},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = WriteTemp(scratch, "bad_experiment_" + std::to_string(k++) + ".xml", c.text);
    const std::string msg = ErrorOf(path);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    if (c.line > 0) EXPECT_EQ(msg.rfind(path + ":" + std::to_string(c.line) + ":", 0), 0u) << msg;
    else EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
  }
  EXPECT_NE(ErrorOf(scratch / "no_such_experiment.xml").find("cannot read"),
            std::string::npos);
}

}  // namespace
}  // namespace cosim::experiments
