// Robustness of the readers against corrupted input: thousands of deterministic random
// mutations of real files. Every parse must either return a self-consistent result or throw
// MocapError: never crash, hang, or throw anything else.
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "mocap/c3d.h"
#include "mocap/sto.h"
#include "mocap/mocap_test_util.h"
#include "mocap/trc.h"

namespace cosim::mocap {
namespace {

using testing::kData;
using testing::LocateParameters;
using testing::ParamLoc;
using testing::ReadBytes;

// Checks the invariants a successfully parsed file must satisfy.
void CheckConsistent(const C3dFile& f, std::size_t file_size, const std::string& what) {
  const MarkerTrajectories& m = f.markers;
  ASSERT_EQ(m.positions.size(), m.time_s.size()) << what;
  ASSERT_EQ(f.residuals.size(), m.time_s.size()) << what;
  ASSERT_TRUE(std::isfinite(m.rate_hz) && std::isfinite(f.analog.rate_hz)) << what;
  for (double t : m.time_s) ASSERT_TRUE(std::isfinite(t)) << what;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    ASSERT_EQ(m.positions[i].size(), m.names.size()) << what;
    for (std::size_t k = 0; k < m.names.size(); ++k) {
      const Eigen::Vector3d& p = m.positions[i][k];
      // NaN exactly when invalid; otherwise finite.
      ASSERT_EQ(p.hasNaN(), f.residuals[i][k] < 0) << what;
      ASSERT_TRUE(p.hasNaN() ? p.array().isNaN().all() : p.allFinite()) << what;
    }
  }
  ASSERT_EQ(f.analog.samples.size(), f.analog.names.size()) << what;
  ASSERT_EQ(f.analog.units.size(), f.analog.names.size()) << what;
  for (const auto& ch : f.analog.samples) {
    ASSERT_EQ(ch.size(), m.time_s.size() * static_cast<std::size_t>(f.analog_samples_per_frame)) << what;
    for (double v : ch) ASSERT_TRUE(std::isfinite(v)) << what;
  }
  // Allocation is bounded by the file size: every point / analog value takes >= 2 bytes.
  const std::size_t values = m.time_s.size() * (4 * m.names.size() + f.analog.names.size() *
                                                                          static_cast<std::size_t>(f.analog_samples_per_frame));
  ASSERT_LE(values, file_size) << what;
}

enum class Outcome { kOk, kMocapError };

Outcome TryParse(const std::vector<std::uint8_t>& b, const std::string& what) {
  try {
    const C3dFile f = ParseC3d(b.data(), b.size(), "mutant");
    CheckConsistent(f, b.size(), what);
    return Outcome::kOk;
  } catch (const MocapError& e) {
    EXPECT_NE(std::string(e.what()).find("mutant"), std::string::npos) << e.what();
    return Outcome::kMocapError;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": unexpected exception type: " << e.what();
  } catch (...) {
    ADD_FAILURE() << what << ": unexpected non-std exception";
  }
  return Outcome::kMocapError;
}

// Applies one random mutation; returns a description.
std::string Mutate(std::vector<std::uint8_t>& b, const std::vector<ParamLoc>& params, std::size_t data_start,
                   std::mt19937& rng) {
  auto uni = [&](std::size_t n) { return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1)); };
  const int kind = static_cast<int>(rng() % 100);
  std::ostringstream d;
  if (kind < 35) {  // flip bytes in header + parameter section
    const int n = 1 + static_cast<int>(rng() % 8);
    d << "flip " << n << " metadata bytes:";
    for (int i = 0; i < n; ++i) {
      const std::size_t o = uni(std::min(data_start, b.size()));
      b[o] = static_cast<std::uint8_t>(rng());
      d << " " << o;
    }
  } else if (kind < 45) {  // flip bytes anywhere
    const int n = 1 + static_cast<int>(rng() % 16);
    d << "flip " << n << " bytes:";
    for (int i = 0; i < n; ++i) {
      const std::size_t o = uni(b.size());
      b[o] = static_cast<std::uint8_t>(rng());
      d << " " << o;
    }
  } else if (kind < 60) {  // truncate
    const std::size_t len = rng() % 2 ? uni(b.size()) : uni(std::min<std::size_t>(b.size(), 4096));
    b.resize(len);
    d << "truncate to " << len;
  } else if (kind < 92 && !params.empty()) {  // random value of a random parameter
    const ParamLoc& p = params[uni(params.size())];
    const int what = static_cast<int>(rng() % 10);
    if (what == 0) {
      static const int kTypes[] = {-1, 1, 2, 4, 0, 3, -2, 127};
      b[p.type_byte] = static_cast<std::uint8_t>(kTypes[rng() % 8]);
      d << "type at " << p.type_byte;
    } else if (what == 1) {
      b[p.type_byte + 1] = static_cast<std::uint8_t>(rng() % 8);  // ndims
      d << "ndims at " << p.type_byte + 1;
    } else if (p.count > 0 && p.data + 4 <= b.size()) {
      const std::size_t e = uni(p.count);
      if (p.type == 2 && p.data + 2 * e + 2 <= b.size()) {
        static const int kVals[] = {0, 1, -1, 2, 255, 256, 32767, -32768, 65535, 12345};
        const int v = rng() % 3 ? kVals[rng() % 10] : static_cast<int>(rng() % 65536);
        b[p.data + 2 * e] = static_cast<std::uint8_t>(v & 0xFF);
        b[p.data + 2 * e + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
        d << "int16 param at " << p.data + 2 * e << " = " << v;
      } else if (p.type == 4 && p.data + 4 * e + 4 <= b.size()) {
        static const float kVals[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e30f, -1e30f, 1e-30f, 1e9f, 0.5f, 65536.0f,
                                      std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                                      -std::numeric_limits<float>::infinity()};
        const float v = rng() % 3 ? kVals[rng() % 13] : std::ldexp(static_cast<float>(rng() % 1000) - 500.0f, static_cast<int>(rng() % 60) - 30);
        std::memcpy(&b[p.data + 4 * e], &v, 4);
        d << "float param at " << p.data + 4 * e << " = " << v;
      } else if (p.data + e < b.size()) {
        b[p.data + e] = static_cast<std::uint8_t>(rng());
        d << "byte/char param at " << p.data + e;
      }
    }
  } else {  // random header word
    const std::size_t w = uni(12);
    const std::uint16_t v = static_cast<std::uint16_t>(rng());
    if (2 * w + 1 < b.size()) {
      b[2 * w] = static_cast<std::uint8_t>(v & 0xFF);
      b[2 * w + 1] = static_cast<std::uint8_t>(v >> 8);
    }
    d << "header word " << w + 1 << " = " << v;
  }
  return d.str();
}

void Fuzz(const std::vector<std::uint8_t>& original, int iterations, std::uint32_t seed, int* ok, int* rejected) {
  const std::vector<ParamLoc> params = LocateParameters(original);
  ASSERT_FALSE(params.empty());
  const std::size_t data_start = (static_cast<std::size_t>(original[16] | (original[17] << 8)) - 1) * 512;
  std::mt19937 rng(seed);
  for (int i = 0; i < iterations; ++i) {
    std::vector<std::uint8_t> b = original;
    std::string what = "iteration " + std::to_string(i) + ": " + Mutate(b, params, data_start, rng);
    if (rng() % 4 == 0) what += "; " + Mutate(b, params, data_start, rng);  // sometimes two
    (TryParse(b, what) == Outcome::kOk ? *ok : *rejected) += 1;
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "stopping after failure in " << what;
      return;
    }
  }
}

TEST(RobustnessTest, MutatedWuAdlC3dReturnsOrThrowsMocapError) {
  const auto original = ReadBytes(kData + "F0_aisselle_05.c3d");
  int ok = 0, rejected = 0;
  Fuzz(original, 3000, 12345u, &ok, &rejected);
  std::printf("F0_aisselle_05.c3d: 3000 mutants, %d parsed consistently, %d rejected with MocapError\n", ok, rejected);
  EXPECT_GT(ok, 0);
  EXPECT_GT(rejected, 0);
}

TEST(RobustnessTest, MutatedWalking2C3dReturnsOrThrowsMocapError) {
  const auto original = ReadBytes(kData + "walking2.c3d");
  int ok = 0, rejected = 0;
  Fuzz(original, 600, 777u, &ok, &rejected);
  std::printf("walking2.c3d: 600 mutants, %d parsed consistently, %d rejected with MocapError\n", ok, rejected);
  EXPECT_GT(ok, 0);
  EXPECT_GT(rejected, 0);
}

TEST(RobustnessTest, MutatedSyntheticDecAndMipsC3dReturnsOrThrows) {
  // The DEC / MIPS paths: byte flips and truncations of writer output (no parameter walk,
  // which assumes Intel byte order).
  MarkerTrajectories m;
  m.rate_hz = 100;
  m.names = {"A", "B"};
  AnalogData a;
  a.rate_hz = 300;
  a.names = {"EMG"};
  a.units = {"V"};
  a.samples.assign(1, {});
  for (int f = 0; f < 40; ++f) {
    m.time_s.push_back(f / 100.0);
    m.positions.push_back({Eigen::Vector3d(0.001 * f, 0.5, -0.25), Eigen::Vector3d(1, 2, 3)});
    for (int s = 0; s < 3; ++s) a.samples[0].push_back(0.25 * s);
  }
  std::mt19937 rng(99);
  int ok = 0, rejected = 0;
  for (C3dProcessor proc : {C3dProcessor::kDec, C3dProcessor::kMips}) {
    for (bool fl : {true, false}) {
      C3dWriteOptions o;
      o.processor = proc;
      o.float_storage = fl;
      const auto original = EncodeC3d(m, a, o);
      for (int i = 0; i < 500; ++i) {
        auto b = original;
        std::string what;
        if (rng() % 3 == 0) {
          b.resize(rng() % b.size());
          what = "truncate ";
          what += std::to_string(b.size());
        } else {
          for (int k = 0, n = 1 + static_cast<int>(rng() % 6); k < n; ++k) {
            const std::size_t o2 = rng() % std::min<std::size_t>(b.size(), rng() % 2 ? 1536 : b.size());
            b[o2] = static_cast<std::uint8_t>(rng());
            what += ' ';
            what += std::to_string(o2);
          }
        }
        (TryParse(b, what) == Outcome::kOk ? ok : rejected) += 1;
        if (HasFailure()) return;
      }
    }
  }
  EXPECT_GT(ok, 0);
  EXPECT_GT(rejected, 0);
}

template <typename Parse>
void FuzzText(const std::string& original, int iterations, std::uint32_t seed, Parse parse, int* ok, int* rejected) {
  std::mt19937 rng(seed);
  static const char kChars[] = "\t\n\r 0123456789.-+eENaN,xyz=";
  for (int i = 0; i < iterations; ++i) {
    std::string s = original;
    const int kind = static_cast<int>(rng() % 4);
    if (kind == 0) {
      s.resize(rng() % s.size());
    } else if (kind == 1) {  // concentrated on the header lines
      for (int k = 0, n = 1 + static_cast<int>(rng() % 6); k < n; ++k)
        s[rng() % std::min<std::size_t>(s.size(), 1200)] = kChars[rng() % (sizeof(kChars) - 1)];
    } else if (kind == 2) {
      for (int k = 0, n = 1 + static_cast<int>(rng() % 20); k < n; ++k)
        s[rng() % s.size()] = static_cast<char>(rng() % 2 ? kChars[rng() % (sizeof(kChars) - 1)] : static_cast<char>(rng()));
    } else {  // delete or duplicate a range
      const std::size_t a = rng() % s.size(), len = rng() % 500;
      if (rng() % 2) s.erase(a, len);
      else {
        const std::string dup = s.substr(a, len);
        s.insert(a, dup);
      }
    }
    try {
      std::istringstream in(s);
      parse(in);
      ++*ok;
    } catch (const MocapError&) {
      ++*rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "iteration " << i << ": unexpected exception " << e.what();
      return;
    }
  }
}

TEST(RobustnessTest, MutatedTrcAndStoReturnOrThrowMocapError) {
  std::ifstream trc_in(kData + "std_walking2_markers.trc", std::ios::binary);
  const std::string trc((std::istreambuf_iterator<char>(trc_in)), std::istreambuf_iterator<char>());
  int ok = 0, rejected = 0;
  FuzzText(trc, 1500, 5u, [](std::istream& in) {
    const MarkerTrajectories m = ParseTrc(in, "mutant.trc");
    ASSERT_EQ(m.positions.size(), m.time_s.size());
    for (const auto& row : m.positions) {
      ASSERT_EQ(row.size(), m.names.size());
      for (const auto& p : row) ASSERT_TRUE(p.allFinite() || p.array().isNaN().all());
    }
  }, &ok, &rejected);
  std::printf("TRC: 1500 mutants, %d parsed, %d rejected with MocapError\n", ok, rejected);
  EXPECT_GT(rejected, 0);
  std::ifstream sto_in(kData + "std_subject1_abdbonepin_IK_first300.mot", std::ios::binary);
  const std::string sto((std::istreambuf_iterator<char>(sto_in)), std::istreambuf_iterator<char>());
  ok = rejected = 0;
  FuzzText(sto, 1500, 6u, [](std::istream& in) {
    const Table t = ParseSto(in, "mutant.mot");
    ASSERT_EQ(t.data.rows(), t.NumRows());
    ASSERT_EQ(t.data.cols(), t.NumColumns());
  }, &ok, &rejected);
  std::printf("MOT: 1500 mutants, %d parsed, %d rejected with MocapError\n", ok, rejected);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace cosim::mocap
