// The writers never write NaN or infinity (a check names the column / marker and row), and
// an output that cannot be written completely (folder missing or not writable, read-only
// file system, disk full) is an error naming the path and the reason, with no partial file
// left under the final name (writes go to a temporary file renamed into place).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "mocap/c3d.h"
#include "mocap/mocap_test_util.h"
#include "mocap/sto.h"
#include "mocap/trc.h"
#include "tests/cli_test_util.h"

namespace cosim::mocap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectMocapError;

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

Table SmallTable(int rows = 3) {
  Table t;
  t.name = "q";
  t.labels = {"a", "b"};
  t.data.resize(rows, 2);
  for (int r = 0; r < rows; ++r) {
    t.time.push_back(r * 0.01);
    t.data(r, 0) = r;
    t.data(r, 1) = -0.5 * r;
  }
  return t;
}

MarkerTrajectories SmallMarkers() {
  MarkerTrajectories m;
  m.rate_hz = 100;
  m.names = {"P", "Q"};
  for (int f = 0; f < 3; ++f) {
    m.time_s.push_back(f * 0.01);
    m.positions.push_back({Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(1, 2, 3)});
  }
  return m;
}

// Only the expected file (or none) is in the folder: no temporary file is left behind.
void ExpectOnlyFiles(const std::string& dir, std::set<std::string> expected) {
  std::set<std::string> found;
  for (const auto& e : fs::directory_iterator(dir)) found.insert(e.path().filename().string());
  EXPECT_EQ(found, expected);
}

TEST(WriterOutput, StoRefusesNonFiniteValuesNamingColumnAndRow) {
  const cosim::test::ScratchDir d;
  Table t = SmallTable();
  t.data(1, 1) = kNan;
  ExpectMocapError([&] { WriteSto(d / "q.sto", t); }, {"q.sto", "column 'b' row 1", "time 0.01", "NaN"});
  t.data(1, 1) = 0;
  t.time[2] = kInf;
  ExpectMocapError([&] { WriteSto(d / "q.sto", t); }, {"time of row 2 is inf"});
  ExpectOnlyFiles(d.path(), {});
}

TEST(WriterOutput, TrcWritesMissingMarkersEmptyAndRefusesOtherNonFiniteValues) {
  const cosim::test::ScratchDir d;
  MarkerTrajectories m = SmallMarkers();
  m.positions[1][0] = Eigen::Vector3d(kNan, kNan, kNan);  // missing: written as empty fields
  WriteTrc(d / "m.trc", m, "mm");
  const std::string text = cosim::test::Slurp(d / "m.trc");
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const MarkerTrajectories r = ReadTrc(d / "m.trc");
  EXPECT_TRUE(r.positions[1][0].array().isNaN().all());
  EXPECT_EQ(r.positions[1][1], m.positions[1][1]);
  m.positions[2][1] = Eigen::Vector3d(1, kInf, 3);
  ExpectMocapError([&] { WriteTrc(d / "bad.trc", m, "mm"); }, {"bad.trc", "marker 'Q' frame 2", "inf"});
  m.positions[2][1] = Eigen::Vector3d(1, kNan, 3);
  ExpectMocapError([&] { WriteTrc(d / "bad.trc", m, "mm"); }, {"marker 'Q' frame 2", "non-finite"});
  ExpectOnlyFiles(d.path(), {"m.trc"});
}

TEST(WriterOutput, C3dRefusesNonFiniteValuesAndStoresMissingMarkersInvalid) {
  const cosim::test::ScratchDir d;
  MarkerTrajectories m = SmallMarkers();
  AnalogData a;
  a.rate_hz = 100;
  a.names = {"EMG"};
  a.samples = {{0.1, 0.2, 0.3}};
  m.positions[0][1] = Eigen::Vector3d(kNan, kNan, kNan);
  WriteC3d(d / "ok.c3d", m, a);
  const C3dFile f = ReadC3d(d / "ok.c3d");
  EXPECT_TRUE(f.markers.positions[0][1].array().isNaN().all());
  EXPECT_EQ(f.residuals[0][1], -1.0f);
  a.samples[0][2] = kNan;
  ExpectMocapError([&] { WriteC3d(d / "bad.c3d", m, a); }, {"analog channel EMG sample 2 is not finite"});
  a.samples[0][2] = 0;
  m.positions[2][0] = Eigen::Vector3d(kInf, 0, 0);
  ExpectMocapError([&] { WriteC3d(d / "bad.c3d", m, a); }, {"marker P frame 2", "non-finite"});
  ExpectOnlyFiles(d.path(), {"ok.c3d"});
}

TEST(WriterOutput, UnwritablePathIsAnErrorNamingItAndLeavesNothing) {
  const cosim::test::ScratchDir d;
  std::ofstream(d / "file") << "not a folder";
  ExpectMocapError([&] { WriteSto(d / "file/q.sto", SmallTable()); }, {"file/q.sto", "cannot open for writing", "Not a directory"});
  ExpectMocapError([&] { WriteTrc(d / "missing/m.trc", SmallMarkers()); }, {"missing/m.trc", "No such file"});
  ExpectOnlyFiles(d.path(), {"file"});
}

// A failed rewrite keeps the previous complete file.
TEST(WriterOutput, FailedRewriteKeepsThePreviousFile) {
  const cosim::test::ScratchDir d;
  WriteSto(d / "q.sto", SmallTable());
  const std::string before = cosim::test::Slurp(d / "q.sto");
  Table bad = SmallTable();
  bad.data(0, 0) = kNan;
  EXPECT_THROW(WriteSto(d / "q.sto", bad), MocapError);
  EXPECT_EQ(cosim::test::Slurp(d / "q.sto"), before);
  ExpectOnlyFiles(d.path(), {"q.sto"});
}

// A real tmpfs: 64 kB (disk full) and read-only. Needs root with mount rights; skipped with
// a message otherwise.
TEST(WriterOutput, DiskFullIsAnErrorAndLeavesNoPartialFile) {
  const cosim::test::TmpfsMount fs("size=64k");
  if (!fs.mounted()) GTEST_SKIP() << "cannot mount a 64 kB tmpfs here (needs root with CAP_SYS_ADMIN)";
  const Table big = SmallTable(20000);  // about 600 kB of text
  ExpectMocapError([&] { WriteSto(fs / "big.sto", big); }, {"big.sto", "No space left on device"});
  ExpectOnlyFiles(fs.path(), {});
  WriteSto(fs / "small.sto", SmallTable());  // and the space is free again
  ExpectOnlyFiles(fs.path(), {"small.sto"});
}

TEST(WriterOutput, ReadOnlyFileSystemIsAnError) {
  const cosim::test::TmpfsMount fs("size=64k,ro");
  if (!fs.mounted()) GTEST_SKIP() << "cannot mount a read-only tmpfs here (needs root with CAP_SYS_ADMIN)";
  ExpectMocapError([&] { WriteTrc(fs / "m.trc", SmallMarkers()); }, {"m.trc", "Read-only file system"});
  ExpectOnlyFiles(fs.path(), {});
}

}  // namespace
}  // namespace cosim::mocap
