#include "mocap/sto.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

#include "mocap/mocap_test_util.h"

namespace cosim::mocap {
namespace {

using testing::kData;

using testing::ExpectMocapError;

TEST(StoTest, ReadsOpenSimIkMotion) {
  const Table t = ReadSto(kData + "std_subject1_abdbonepin_IK_first300.mot");
  EXPECT_EQ(t.name, "Coordinates");
  EXPECT_TRUE(t.in_degrees);
  EXPECT_EQ(t.HeaderValue("version"), "1");
  ASSERT_EQ(t.NumRows(), 300);
  ASSERT_EQ(t.NumColumns(), 17);
  EXPECT_EQ(t.labels.front(), "ground_thorax_rot_x");
  EXPECT_EQ(t.labels.back(), "pro_sup");
  EXPECT_EQ(t.ColumnIndex("shoulder_elv"), 12);
  ASSERT_EQ(t.comments.size(), 2u);
  EXPECT_EQ(t.comments[1], "Angles are in degrees.");
  // First data row of the file: 0.00000000 0.55133044 -9.84151471 -4.40664944 0.31587326 ...
  EXPECT_EQ(t.time[0], 0.0);
  EXPECT_EQ(t.data(0, 0), 0.55133044);
  EXPECT_EQ(t.data(0, 1), -9.84151471);
  EXPECT_EQ(t.data(0, 3), 0.31587326);
  EXPECT_EQ(t.time[299], 2.99);
  EXPECT_EQ(t.data.rows(), 300);
}

TEST(StoTest, RoundTripIsExact) {
  Table t = ReadSto(kData + "std_subject1_abdbonepin_IK_first300.mot");
  t.data(5, 5) = 1.0 / 3.0;  // a value needing all 17 digits
  t.header.emplace_back("DataType", "double");
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "mocap_sto_roundtrip.sto";
  WriteSto(path, t);
  const Table r = ReadSto(path);
  EXPECT_EQ(r.name, t.name);
  EXPECT_EQ(r.labels, t.labels);
  EXPECT_EQ(r.time, t.time);
  EXPECT_EQ(r.in_degrees, t.in_degrees);
  EXPECT_EQ(r.header, t.header);
  EXPECT_EQ(r.comments, t.comments);
  ASSERT_EQ(r.data.rows(), t.data.rows());
  EXPECT_TRUE((r.data.array() == t.data.array()).all());
  // OpenSim Storage header, tab separated labels.
  std::ifstream in(path);
  std::string l[4];
  for (auto& s : l) std::getline(in, s);
  EXPECT_EQ(l[0], "Coordinates");
  EXPECT_EQ(l[1], "version=1");
  EXPECT_EQ(l[2], "nRows=300");
  EXPECT_EQ(l[3], "nColumns=18");
  std::remove(path.c_str());
}

TEST(StoTest, RoundTripInRadians) {
  Table t;
  t.name = "states";
  t.labels = {"a", "b/value with space"};
  t.time = {0.0, 0.5};
  t.data.resize(2, 2);
  t.data << 1e-300, -0.0, -2.5, 3.0;
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "mocap_sto_rad.sto";
  WriteSto(path, t);
  const Table r = ReadSto(path);
  EXPECT_FALSE(r.in_degrees);
  EXPECT_EQ(r.data(0, 0), 1e-300);
  EXPECT_TRUE(std::signbit(r.data(0, 1)));
  EXPECT_EQ(r.data(1, 1), 3.0);
  EXPECT_EQ(r.labels, t.labels);  // labels may contain spaces: the label line is tab separated
  // NaN is read (OpenSim files have it) but never written (writer_output_test.cc).
  t.data(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WriteSto(path, t), MocapError);
}

TEST(StoTest, ReadsOpenSim1xHeader) {
  std::istringstream in(
      "walk_subject01.mot\n"
      "datacolumns 3\n"
      "datarows 2\n"
      "range 0.0 0.01\n"
      "endheader\n"
      "time    hip_flexion_r    knee_angle_r\n"
      "  0.000  12.5  -3.25\n"
      "  0.010  13.0  -3.5\n");
  const Table t = ParseSto(in, "old.mot");
  EXPECT_EQ(t.name, "walk_subject01.mot");
  EXPECT_EQ(t.labels, (std::vector<std::string>{"hip_flexion_r", "knee_angle_r"}));
  EXPECT_EQ(t.HeaderValue("range"), "0.0 0.01");
  EXPECT_FALSE(t.in_degrees);
  ASSERT_EQ(t.NumRows(), 2);
  EXPECT_EQ(t.data(1, 1), -3.5);
  EXPECT_EQ(t.time[1], 0.01);
}

TEST(StoTest, ReadsOpenSim4HeaderWithoutName) {
  std::istringstream in(
      "version=3\r\nOpenSimVersion=4.1\r\nDataType=double\r\ninDegrees=no\r\nendheader\r\n"
      "time\tq1\tq2\t\r\n0\t1\t2\r\n0.1\t+3\t-4e-1\r\n");
  const Table t = ParseSto(in, "v4.sto");
  EXPECT_EQ(t.name, "");
  EXPECT_EQ(t.HeaderValue("OpenSimVersion"), "4.1");
  EXPECT_EQ(t.NumColumns(), 2);
  EXPECT_EQ(t.data(1, 0), 3.0);
  EXPECT_EQ(t.data(1, 1), -0.4);
}

TEST(StoTest, MalformedInputThrowsWithLineAndField) {
  auto parse = [](const std::string& s) {
    std::istringstream in(s);
    return ParseSto(in, "bad.sto");
  };
  ExpectMocapError([&] { parse("x\nnRows=3\nendheader\ntime\ta\n0\t1\n"); }, {"bad.sto", "3 rows", "has 1"});
  ExpectMocapError([&] { parse("x\nnColumns=3\nendheader\ntime\ta\n0\t1\n"); }, {"bad.sto:4", "3 columns"});
  ExpectMocapError([&] { parse("x\nendheader\ntime\ta\n0\t1\n0.1\tfoo\n"); }, {"bad.sto:5", "column 2", "'foo'"});
  ExpectMocapError([&] { parse("x\nendheader\ntime\ta\n0\t1\t2\n"); }, {"bad.sto:4", "3 values, expected 2"});
  ExpectMocapError([&] { parse("x\nversion=1\ntime\ta\n"); }, {"bad.sto", "endheader"});
  ExpectMocapError([&] { parse("x\ninDegrees=maybe\nendheader\n"); }, {"bad.sto:2", "'maybe'"});
  ExpectMocapError([&] { parse("x\nnRows=-1\nendheader\n"); }, {"bad.sto:2", "nRows"});
  ExpectMocapError([&] { ReadSto("/nonexistent/y.mot"); }, {"/nonexistent/y.mot"});
  Table t;
  t.labels = {"a"};
  t.time = {0.0};
  const cosim::test::ScratchDir scratch;
  ExpectMocapError([&] { WriteSto(scratch / "x.sto", t); }, {"0 rows"});
}

}  // namespace
}  // namespace cosim::mocap
