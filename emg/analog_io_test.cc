#include "emg/analog_io.h"

#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "emg/svg_plot.h"
#include "mocap/sto.h"
#include "tests/cli_test_util.h"

namespace cosim::emg {
namespace {

TEST(AnalogCsvTest, ReadsHeaderTimeAndChannels) {
  const auto d = ParseAnalogCsv("# comment\ntime,\"EMG 1\",EMG2\n0,1,2\n0.0005,-1,2.5\n\n0.001,3,nan\n", "x.csv");
  EXPECT_DOUBLE_EQ(d.rate_hz, 2000);
  EXPECT_DOUBLE_EQ(d.start_time_s, 0);
  ASSERT_EQ(d.names, (std::vector<std::string>{"EMG 1", "EMG2"}));
  EXPECT_EQ(d.samples[0], (std::vector<double>{1, -1, 3}));
  EXPECT_TRUE(std::isnan(d.samples[1][2]));
  const auto s = ParseAnalogCsv("t;a\n1;2\n1.5;3\n", "y.csv");  // semicolons
  EXPECT_DOUBLE_EQ(s.rate_hz, 2);
  EXPECT_DOUBLE_EQ(s.start_time_s, 1);
}

void ExpectError(const std::string& text, const std::string& needle) {
  try {
    ParseAnalogCsv(text, "bad.csv");
    FAIL() << "no error for " << text;
  } catch (const mocap::MocapError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
  }
}

TEST(AnalogCsvTest, ErrorsNameLineAndValue) {
  ExpectError("time,a\n0,1\n0.1,x1\n", "bad.csv:3");
  ExpectError("time,a\n0,1\n0.1,x1\n", "'x1'");
  ExpectError("time,a\n0,1\n0.1\n", "1 fields");
  ExpectError("0,1\n1,2\n", "header");
  ExpectError("time,a\n0,1\n0.1,1\n0.3,1\n", "non-uniform");
  ExpectError("", "empty");
}

TEST(AnalogCsvTest, EnvelopesRoundTripThroughSto) {
  EnvelopeSet e;
  e.rate_hz = 100;
  e.start_s = 0.25;
  e.names = {"deltoid", "supraspinatus"};
  e.values = {{0.1, 0.2, 0.3}, {0.0, 0.5, 1.0}};
  e.source_names = {"EMG 1"};
  e.source_normalisers = {0.125};
  const test::ScratchDir scratch;
  const auto path = scratch / "emg_envelopes_roundtrip.sto";
  WriteEnvelopesSto(path, e, "test envelopes a=b");
  const auto t = mocap::ReadSto(path);
  ASSERT_EQ(t.labels, e.names);
  ASSERT_EQ(t.NumRows(), 3);
  EXPECT_DOUBLE_EQ(t.time[2], 0.27);
  EXPECT_DOUBLE_EQ(t.data(1, 1), 0.5);
  EXPECT_EQ(t.HeaderValue("normaliser_EMG_1"), "0.125");
}

TEST(AnalogFileTest, ReadsStoAndCsvByExtensionAndRejectsOthers) {
  mocap::Table t;
  t.name = "emg";
  t.labels = {"DELT1", "SUPSP"};
  t.time = {0.0, 0.0005, 0.001, 0.0015};
  t.data.resize(4, 2);
  t.data << 1, 2, 3, 4, 5, 6, 7, 8;
  const test::ScratchDir scratch;
  const auto dir = std::filesystem::path(scratch.path());
  const auto sto = (dir / "emg_analog_in.sto").string();
  mocap::WriteSto(sto, t);
  const auto d = ReadAnalogFile(sto);
  EXPECT_DOUBLE_EQ(d.rate_hz, 2000);
  EXPECT_EQ(d.names, t.labels);
  EXPECT_EQ(d.samples[1], (std::vector<double>{2, 4, 6, 8}));
  const auto csv = (dir / "emg_analog_in.CSV").string();
  std::ofstream(csv) << "time,A\n0,1\n0.5,2\n";
  EXPECT_DOUBLE_EQ(ReadAnalogFile(csv).rate_hz, 2);
  EXPECT_THROW(ReadAnalogFile((dir / "x.emg").string()), mocap::MocapError);
  EXPECT_THROW(ReadAnalogFile((dir / "does_not_exist.csv").string()), mocap::MocapError);
}

TEST(SvgPlotTest, HasAxesLabelsAndLegend) {
  PlotOptions o;
  o.title = "EMG envelopes";
  o.y_label = "excitation [fraction of MVC]";
  const std::string svg = SvgLinePlot({{"deltoid", {0, 1, 2}, {0, 0.5, 0.25}},
                                       {"infra<spinatus>", {0, 1, 2}, {0.1, 0.2, 0.3}}},
                                      o);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("time [s]"), std::string::npos);
  EXPECT_NE(svg.find("excitation [fraction of MVC]"), std::string::npos);
  EXPECT_NE(svg.find(">deltoid<"), std::string::npos);
  EXPECT_NE(svg.find("infra&lt;spinatus&gt;"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 10, true);
  EXPECT_THROW(SvgLinePlot({{"x", {0, 1}, {0}}}, o), std::invalid_argument);
}

// Non-finite points are gaps in the plot, never numbers in the file; an unwritable plot is an
// error naming the path, and nothing is left behind.
TEST(SvgPlotTest, NonFinitePointsAreNeverWrittenAndUnwritablePathsFail) {
  const test::ScratchDir scratch;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  WriteSvgLinePlot(scratch / "p.svg", {{"a", {0, 1, 2, 3}, {0, nan, inf, 1}}, {"b", {nan, nan}, {nan, nan}}}, {});
  const std::string svg = test::Slurp(scratch / "p.svg");
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  for (const char* bad : {"nan", "NaN", "inf"}) EXPECT_EQ(svg.find(bad), std::string::npos) << bad;
  std::ofstream(scratch / "file") << "x";
  try {
    WriteSvgLinePlot(scratch / "file/p.svg", {{"a", {0, 1}, {0, 1}}}, {});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("file/p.svg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Not a directory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(scratch.path()), std::filesystem::directory_iterator()), 2);
}

}  // namespace
}  // namespace cosim::emg
