#include "fem/io/checkpoint.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iterator>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

namespace cosim::fem::io {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

Checkpoint Sample() {
  Checkpoint c;
  c.SetString("kind", "test run");
  c.SetDoubles("x", {1.5, -0.0, std::numeric_limits<double>::denorm_min(), 1e300});
  c.SetInts("n", {-3, 0, std::numeric_limits<std::int64_t>::max()});
  c.SetDouble("t", 0.125);
  c.SetString("text", std::string("two\nlines\0with a zero", 21));
  c.SetDoubles("empty", {});
  return c;
}

TEST(Checkpoint, RoundTripIsBitwise) {
  const Checkpoint c = Sample();
  const Checkpoint r = Checkpoint::Parse(c.Serialize(), "mem");
  EXPECT_EQ(r.String("kind"), "test run");
  ASSERT_EQ(r.Doubles("x").size(), 4u);
  for (size_t i = 0; i < 4; ++i)
    EXPECT_EQ(std::memcmp(&r.Doubles("x")[i], &c.Doubles("x")[i], sizeof(double)), 0) << i;  // -0.0 and denormals too
  EXPECT_EQ(r.Ints("n"), c.Ints("n"));
  EXPECT_EQ(r.Double("t"), 0.125);
  EXPECT_EQ(r.String("text"), c.String("text"));
  EXPECT_TRUE(r.Doubles("empty").empty());
  EXPECT_EQ(r.Serialize(), c.Serialize());
}

// The fuzz seed was written by fuzz/make_seeds.py with Python's struct and zlib.crc32: an
// independent writer of the documented layout.
TEST(Checkpoint, ReadsTheLayoutAsDocumented) {
  const Checkpoint c = Checkpoint::Read(std::string(COSIM_SOURCE_DIR) + "/fuzz/corpus/checkpoint/state.bin");
  EXPECT_EQ(c.String("kind"), "cosim run");
  EXPECT_EQ(c.Double("state.time"), 0.3);
  ASSERT_EQ(c.Doubles("state.u").size(), 12u);
  EXPECT_EQ(c.Doubles("state.u")[11], 0.01 * 11);
  EXPECT_EQ(c.Ints("pattern"), (std::vector<std::int64_t>{0, 1, 0, 2, 1, 3}));
  EXPECT_EQ(c.String("outputs.files"), "reactions_zmin.csv\ncontact.csv\n");
}

TEST(Checkpoint, EveryDamageIsReportedWithTheFileAndOffset) {
  const std::string good = Sample().Serialize();
  // Any single flipped byte is caught (magic, version, sizes or data: the CRC covers all).
  for (size_t at : {size_t{0}, size_t{17}, size_t{30}, good.size() / 2, good.size() - 5, good.size() - 1}) {
    std::string bad = good;
    bad[at] ^= 0x20;
    const std::string e = ErrorOf([&] { Checkpoint::Parse(bad, "ck.bin"); });
    EXPECT_NE(e.find("ck.bin: checkpoint"), std::string::npos) << at << ": " << e;
    EXPECT_NE(e.find("byte offset"), std::string::npos) << e;
  }
  // Truncated anywhere: refused, never read past the end.
  for (size_t n = 0; n < good.size(); n += 7) {
    const std::string e = ErrorOf([&] { Checkpoint::Parse(good.substr(0, n), "ck.bin"); });
    EXPECT_FALSE(e.empty()) << n;
  }
  EXPECT_NE(ErrorOf([&] { Checkpoint::Parse(std::string("COSIM-CHECKPOINT\x02\0\0\0", 20), "v"); }).find("version 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { Checkpoint::Parse("not a checkpoint at all", "x"); }).find("not a cosim checkpoint"),
            std::string::npos);
}

TEST(Checkpoint, MissingRecordsAndWrongTypesNameTheKey) {
  const Checkpoint c = Checkpoint::Parse(Sample().Serialize(), "ck.bin");
  EXPECT_NE(ErrorOf([&] { c.Doubles("nope"); }).find("ck.bin: the checkpoint has no number record 'nope'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { c.Ints("x"); }).find("no integer record 'x'"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { c.Double("x"); }).find("holds 4 numbers, one expected"), std::string::npos);
}

TEST(Checkpoint, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "checkpoint.bin";
  Checkpoint a = Sample();
  a.WriteAtomic(path);
  a.SetDouble("t", 2.0);
  a.WriteAtomic(path);
  EXPECT_EQ(Checkpoint::Read(path).Double("t"), 2.0);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // An unwritable place: a clear error naming the file, the old checkpoint untouched.
  const std::string e = ErrorOf([&] { a.WriteAtomic("/proc/no_such_dir/checkpoint.bin"); });
  EXPECT_NE(e.find("/proc/no_such_dir/checkpoint.bin: checkpoint cannot open"), std::string::npos) << e;
}

TEST(Checkpoint, StateRoundTripChecksTheModel) {
  Model m;
  m.mesh.nodes.assign(4, Eigen::Vector3d::Zero());
  m.mesh.region_names = {"a", "b"};
  State s;
  s.time = 0.3;
  s.dt_prev = 0.01;
  s.u = Eigen::VectorXd::LinSpaced(12, -1, 1);
  s.u_prev = 0.5 * s.u;
  s.region_activation = {0.25, std::nan("")};  // NaN: a region no muscle drives
  Checkpoint c;
  SaveState(s, "state", &c);
  const State r = LoadState(Checkpoint::Parse(c.Serialize(), "ck"), "state", m);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.dt_prev, s.dt_prev);
  EXPECT_EQ(r.u, s.u);
  EXPECT_EQ(r.u_prev, s.u_prev);
  EXPECT_EQ(r.v.size(), 0);
  ASSERT_EQ(r.region_activation.size(), 2u);
  EXPECT_EQ(r.region_activation[0], 0.25);
  EXPECT_TRUE(std::isnan(r.region_activation[1]));
  m.mesh.nodes.resize(5);
  EXPECT_NE(ErrorOf([&] { LoadState(c, "state", m); }).find("has 12 values, the model has 15 dofs"),
            std::string::npos);
}

TEST(Checkpoint, OutputsAreCutBackToTheirCheckpointedSizes) {
  const cosim::test::ScratchDir scratch;
  const std::string dir = scratch / "out";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/a.csv") << "h\n1\n";
  std::ofstream(dir + "/b.csv") << "";
  Checkpoint c;
  SaveFileSizes("outputs", dir, {"a.csv", "b.csv"}, &c);
  std::ofstream(dir + "/a.csv", std::ios::app) << "2\n3";  // rows after the checkpoint, the last one torn
  std::ofstream(dir + "/b.csv", std::ios::app) << "x\n";
  TruncateToCheckpoint(Checkpoint::Parse(c.Serialize(), "ck"), "outputs", dir);
  std::ifstream a(dir + "/a.csv");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), "h\n1\n");
  EXPECT_EQ(FileSize(dir + "/b.csv"), 0u);
  // A file shorter than its checkpointed size is not this checkpoint's output.
  std::ofstream(dir + "/a.csv", std::ios::trunc) << "h";
  const std::string e = ErrorOf([&] { TruncateToCheckpoint(c, "outputs", dir); });
  EXPECT_NE(e.find("a.csv: has 1 bytes, the checkpoint recorded 4"), std::string::npos) << e;
}

TEST(Checkpoint, FingerprintFollowsTheContent) {
  const cosim::test::ScratchDir scratch;
  const std::string p = scratch / "f.xml";
  std::ofstream(p) << "<a/>";
  const std::string h1 = FingerprintFiles({p});
  EXPECT_EQ(h1, FingerprintFiles({p}));
  std::ofstream(p) << "<b/>";
  EXPECT_NE(h1, FingerprintFiles({p}));
  EXPECT_NE(ErrorOf([&] { FingerprintFiles({p + ".missing"}); }).find("f.xml.missing: cannot read"), std::string::npos);
}

}  // namespace
}  // namespace cosim::fem::io
