#include "mocap/trc.h"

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

TEST(TrcTest, ReadsOpenSimWalking2HeaderAndValuesInMetres) {
  const MarkerTrajectories m = ReadTrc(kData + "std_walking2_markers.trc");
  EXPECT_EQ(m.NumFrames(), 126);
  EXPECT_EQ(m.NumMarkers(), 44);
  EXPECT_DOUBLE_EQ(m.rate_hz, 250.0);
  EXPECT_EQ(m.source_units, "mm");
  EXPECT_EQ(m.names.front(), "RTH1");
  EXPECT_EQ(m.names.back(), "RKJC");
  EXPECT_EQ(m.MarkerIndex("LASI"), 24);  // 25th name in the header row
  // Row of Frame# 54 in the file: "54  2.12  -549.42  321.52  867.64  -382.78  430.94  1685.9".
  EXPECT_DOUBLE_EQ(m.time_s[53], 2.12);
  EXPECT_DOUBLE_EQ(m.positions[53][0].x(), -549.42 / 1000.0);
  EXPECT_DOUBLE_EQ(m.positions[53][0].y(), 321.52 / 1000.0);
  EXPECT_DOUBLE_EQ(m.positions[53][0].z(), 867.64 / 1000.0);
  EXPECT_DOUBLE_EQ(m.positions[53][1].z(), 1685.9 / 1000.0);
  // Frame 1 is all NaN in the file.
  for (const auto& p : m.positions[0]) EXPECT_TRUE(p.array().isNaN().all());
}

TEST(TrcTest, ReadsOpenSimAbdbonepinWhoseNumFramesDisagreesWithItsRows) {
  // OpenSim's IK test input declares NumFrames 3514 (rows 0-based Frame# from 0); OpenSim reads
  // the rows present, and so do we.
  const MarkerTrajectories m = ReadTrc(kData + "abdbonepin_first200.trc");
  EXPECT_EQ(m.NumFrames(), 200);
  EXPECT_EQ(m.NumMarkers(), 11);
  // The header says 3514 frames (the file this excerpt was cut from has 1991): reported.
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find(":3: NumFrames is 3514 but the file has 200 data rows"), std::string::npos) << m.warnings[0];
  EXPECT_EQ(m.rate_hz, 100.0);
  EXPECT_EQ(m.names[0], "gu");
  EXPECT_EQ(m.names[10], "ijc");
  // First row: "0  0  246.329  -29.647  -6.82 ..."; last marker of row 2: 310.29 -16.63 -154.554.
  EXPECT_EQ(m.positions[0][0], Eigen::Vector3d(246.329 / 1000, -29.647 / 1000, -6.82 / 1000));
  EXPECT_EQ(m.positions[2][10], Eigen::Vector3d(310.29 / 1000, -16.63 / 1000, -154.554 / 1000));
  EXPECT_EQ(m.time_s[199], 1.99);
}

MarkerTrajectories MakeTrajectories() {
  MarkerTrajectories m;
  m.rate_hz = 120.0;
  m.names = {"A", "B_long name", "C"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int f = 0; f < 7; ++f) {
    m.time_s.push_back(f / 120.0);
    std::vector<Eigen::Vector3d> row;
    row.emplace_back(0.1 * f + 1.0 / 3.0, -0.25 + f * 1e-7, 1.2345678901234567);
    row.emplace_back(f == 3 ? Eigen::Vector3d(nan, nan, nan) : Eigen::Vector3d(f, -f, 1e-9 * f));
    row.emplace_back(std::sin(f), std::cos(f), std::exp(f));
    m.positions.push_back(row);
  }
  return m;
}

TEST(TrcTest, RoundTripInMetresIsExact) {
  const MarkerTrajectories m = MakeTrajectories();
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "m.trc";
  WriteTrc(path, m, "m");
  const MarkerTrajectories r = ReadTrc(path);
  ASSERT_EQ(r.NumFrames(), m.NumFrames());
  EXPECT_EQ(r.names, m.names);
  EXPECT_EQ(r.rate_hz, m.rate_hz);
  EXPECT_EQ(r.source_units, "m");
  for (int f = 0; f < m.NumFrames(); ++f) {
    EXPECT_EQ(r.time_s[f], m.time_s[f]);
    for (int k = 0; k < m.NumMarkers(); ++k)
      for (int c = 0; c < 3; ++c) {
        if (std::isnan(m.positions[f][k][c])) EXPECT_TRUE(std::isnan(r.positions[f][k][c]));
        else EXPECT_EQ(r.positions[f][k][c], m.positions[f][k][c]);
      }
  }
  std::remove(path.c_str());
}

TEST(TrcTest, RoundTripInMillimetresWithinTwoRoundings) {
  // Writing multiplies by 1000 and reading divides by 1000: two correctly rounded operations,
  // so the result is within 2 ulp (relative 2 * 2^-52) of the original.
  const MarkerTrajectories m = MakeTrajectories();
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "mm.trc";
  WriteTrc(path, m, "mm");
  const MarkerTrajectories r = ReadTrc(path);
  EXPECT_EQ(r.source_units, "mm");
  for (int f = 0; f < m.NumFrames(); ++f)
    for (int k = 0; k < m.NumMarkers(); ++k)
      for (int c = 0; c < 3; ++c) {
        const double a = m.positions[f][k][c], b = r.positions[f][k][c];
        if (std::isnan(a)) EXPECT_TRUE(std::isnan(b));
        else EXPECT_LE(std::abs(a - b), 2 * std::numeric_limits<double>::epsilon() * std::abs(a));
      }
  // The file follows the OpenSim layout.
  std::ifstream in(path);
  std::string l1, l2, l3, l4, l5;
  std::getline(in, l1), std::getline(in, l2), std::getline(in, l3), std::getline(in, l4), std::getline(in, l5);
  EXPECT_EQ(l1, "PathFileType\t4\t(X/Y/Z)\tmm.trc");
  EXPECT_EQ(l2, "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames");
  EXPECT_EQ(l3, "120\t120\t7\t3\tmm\t120\t1\t7");
  EXPECT_EQ(l4.substr(0, 14), "Frame#\tTime\tA\t");
  EXPECT_EQ(l5, "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3");
  std::remove(path.c_str());
}

TEST(TrcTest, BlankFieldsNaNAndShortRowsAreMissing) {
  std::istringstream in(
      "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
      "100\t100\t3\t2\tcm\t100\t1\t3\n"
      "Frame#\tTime\tP\t\t\tQ\n"
      "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
      "\n"
      "1\t0\t1\t2\t3\t\t\t\r\n"
      "2\t0.01\t1\tnan\t3\t4\t5\t6\n"
      "3\t0.02\t7\t8\t9\n");
  const MarkerTrajectories m = ParseTrc(in, "inline");
  ASSERT_EQ(m.NumFrames(), 3);
  EXPECT_EQ(m.positions[0][0], Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_TRUE(m.positions[0][1].array().isNaN().all());
  EXPECT_TRUE(m.positions[1][0].array().isNaN().all());  // one NaN coordinate -> marker missing
  EXPECT_EQ(m.positions[1][1], Eigen::Vector3d(0.04, 0.05, 0.06));
  EXPECT_TRUE(m.positions[2][1].array().isNaN().all());  // row ends early
  EXPECT_EQ(m.source_units, "cm");
}

const char* kHead =
    "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";

TEST(TrcTest, MalformedInputThrowsWithLineAndField) {
  auto parse = [](const std::string& s) {
    std::istringstream in(s);
    return ParseTrc(in, "bad.trc");
  };
  const std::string names = "Frame#\tTime\tP\n\t\tX1\tY1\tZ1\n";
  ExpectMocapError([&] { parse(std::string(kHead) + "100\t100\t2\t1\tmm\t100\t1\t2\n" + names + "\n"); },
                   {"bad.trc:6", "no data rows"});
  ExpectMocapError([&] { parse(std::string(kHead) + "100\t100\t2\t1\tmm\t100\t1\t2\n" + names + "1\t0\t1\t2\t3\t4\n"); },
                   {"bad.trc:6", "extra field 6"});
  ExpectMocapError([&] { parse(std::string(kHead) + "100\t100\t1\t1\tmm\t100\t1\t1\n" + names + "1\t0\t1\tabc\t3\n"); },
                   {"bad.trc:6", "field 4", "'abc'"});
  ExpectMocapError([&] { parse(std::string(kHead) + "100\t100\t1\t1\tinch\t100\t1\t1\n" + names); },
                   {"bad.trc:3", "unknown Units 'inch'"});
  ExpectMocapError([&] { parse(std::string(kHead) + "100\t100\t1\t2\tmm\t100\t1\t1\n" + names); },
                   {"NumMarkers is 2", "1 marker names"});
  ExpectMocapError([&] { parse("hello\n"); }, {"bad.trc:1", "PathFileType"});
  ExpectMocapError([&] { parse(std::string(kHead)); }, {"bad.trc:3", "file ends"});
  ExpectMocapError([&] { ReadTrc("/nonexistent/x.trc"); }, {"/nonexistent/x.trc", "cannot open"});
}

// A Motion Analysis export lists virtual markers (no data columns) after the real ones:
// NumMarkers 2, the X/Y/Z row and the data have 2 markers, the names row has 4. The data is
// unambiguous (the names sit above their X columns), so it reads, with a warning naming the
// file, the line and the ignored names.
TEST(TrcTest, ExtraMarkerNamesWithoutColumnsReadWithAWarning) {
  std::istringstream in(std::string(kHead) + "100\t100\t2\t2\tmm\t100\t1\t2\n" +
                        "Frame#\tTime\tP\t\t\tQ\t\t\tV1\t\t\tV2\t\t\t\n"
                        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
                        "\n"
                        "1\t0\t1\t2\t3\t4\t5\t6\n"
                        "2\t0.01\t7\t8\t9\t10\t11\t12\n");
  const MarkerTrajectories m = ParseTrc(in, "virtual.trc");
  ASSERT_EQ(m.NumMarkers(), 2);
  EXPECT_EQ(m.names, (std::vector<std::string>{"P", "Q"}));
  ASSERT_EQ(m.NumFrames(), 2);
  EXPECT_EQ(m.positions[1][1], Eigen::Vector3d(0.010, 0.011, 0.012));
  ASSERT_EQ(m.warnings.size(), 1u);
  const std::string& w = m.warnings[0];
  for (const char* part : {"virtual.trc:4", "4 marker names for NumMarkers 2", "V1, V2", "ignored"})
    EXPECT_NE(w.find(part), std::string::npos) << w;
}

// Extra names that are not in the X/Y/Z column layout: which ones have data is ambiguous,
// so the file is refused, naming the names line.
TEST(TrcTest, ExtraMarkerNamesOutsideTheColumnLayoutAreRefused) {
  std::istringstream in(std::string(kHead) + "100\t100\t1\t2\tmm\t100\t1\t1\n" +
                        "Frame#\tTime\tP\tV1\tQ\tV2\n"
                        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
                        "1\t0\t1\t2\t3\t4\t5\t6\n");
  ExpectMocapError([&] { ParseTrc(in, "ambiguous.trc"); },
                   {"ambiguous.trc:4", "4 marker names", "'V1' is not above column X2", "cannot tell"});
}

}  // namespace
}  // namespace cosim::mocap
