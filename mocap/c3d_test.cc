#include "mocap/c3d.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

#include "mocap/c3d_binary.h"
#include "mocap/mocap_test_util.h"
#include "mocap/trc.h"

namespace cosim::mocap {
namespace {

using testing::ExpectMocapError;
using testing::FindLoc;
using testing::kData;
using testing::ParamLoc;
using testing::ReadBytes;

// Rounds to 5 significant digits (the precision of the OpenSim std TRC, "%.5g").
double Round5(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.5g", v);
  return std::strtod(buf, nullptr);
}

// OpenSim's std_walking2_markers.trc was exported (by Mokka) from walking2.c3d: same lab axes
// and unit (mm; the transform we apply is the identity, then mm -> m in both readers), every
// 10th frame (Time = frame index / 250 Hz) plus the last frame, values printed with 5
// significant digits. So each TRC value must equal the C3D float rounded to 5 significant
// digits. The exporter rounded 4 of the 8205 values once more (double rounding, e.g.
// 159.404998779 -> 159.41): they are still within half a unit of the 5th digit plus 2 ulp of
// the float32 sample, and that bound is asserted for all values.
TEST(C3dTest, Walking2MarkersMatchOpenSimTrcToPrintedPrecision) {
  const C3dFile c = ReadC3d(kData + "walking2.c3d");
  const MarkerTrajectories t = ReadTrc(kData + "std_walking2_markers.trc");
  ASSERT_EQ(c.markers.names, t.names);
  EXPECT_EQ(c.markers.rate_hz, t.rate_hz);
  EXPECT_EQ(c.markers.source_units, "mm");
  int compared = 0, exact = 0;
  double max_diff_mm = 0.0;
  for (int r = 0; r < t.NumFrames(); ++r) {
    const long fr = std::lround(t.time_s[r] * 250.0);
    ASSERT_LT(fr, c.markers.NumFrames());
    EXPECT_DOUBLE_EQ(c.markers.time_s[fr], t.time_s[r]);
    for (int k = 0; k < t.NumMarkers(); ++k) {
      const Eigen::Vector3d& pt = t.positions[r][k];
      const Eigen::Vector3d& pc = c.markers.positions[fr][k];
      ASSERT_EQ(pt.hasNaN(), pc.hasNaN()) << "row " << r << " marker " << t.names[k];
      if (pt.hasNaN()) continue;
      for (int i = 0; i < 3; ++i) {
        const double c_mm = static_cast<double>(static_cast<float>(pc[i] * 1000.0));  // the file's float
        const double t_mm = pt[i] * 1000.0;
        ++compared;
        if (Round5(c_mm) / 1000.0 == pt[i]) ++exact;
        const int e = static_cast<int>(std::floor(std::log10(std::abs(Round5(c_mm)))));
        const double half_unit = 0.5 * std::pow(10.0, e - 4);
        const double float_ulp = std::abs(c_mm) * std::ldexp(1.0, -23);
        EXPECT_LE(std::abs(t_mm - c_mm), half_unit + 2 * float_ulp + 1e-9)
            << "row " << r << " marker " << t.names[k] << " axis " << i;
        max_diff_mm = std::max(max_diff_mm, std::abs(t_mm - c_mm));
      }
    }
  }
  EXPECT_EQ(compared, 8205);
  EXPECT_GE(exact, compared - 4);
  EXPECT_LE(max_diff_mm, 0.0501);
  std::printf("walking2: %d coordinates, %d equal to the C3D value rounded to 5 digits, max |diff| %.4f mm\n",
              compared, exact, max_diff_mm);
}

TEST(C3dTest, Walking2HeaderParametersAndAnalog) {
  const C3dFile c = ReadC3d(kData + "walking2.c3d");
  EXPECT_EQ(c.processor, C3dProcessor::kIntel);
  EXPECT_LT(c.point_scale, 0.0);  // float storage
  EXPECT_EQ(c.first_frame, 1);
  EXPECT_EQ(c.last_frame, 1249);
  EXPECT_EQ(c.markers.NumFrames(), 1249);
  EXPECT_EQ(c.markers.NumMarkers(), 44);
  EXPECT_EQ(c.analog.NumChannels(), 12);
  EXPECT_EQ(c.analog.rate_hz, 2000.0);
  EXPECT_EQ(c.analog_samples_per_frame, 8);
  EXPECT_EQ(c.analog.names[2], "Fz1");
  EXPECT_EQ(c.analog.units[3], "Nmm");
  EXPECT_EQ(c.analog.samples[0].size(), 1249u * 8u);
  // Multi-dimensional float parameter: FORCE_PLATFORM:CORNERS is 3 x 4 x 2.
  const C3dParameter& corners = c.Parameter("force_platform:corners");
  EXPECT_EQ(corners.dims, (std::vector<int>{3, 4, 2}));
  EXPECT_EQ(corners.NumElements(), 24u);
  EXPECT_EQ(corners.floats.size(), 24u);
  EXPECT_FLOAT_EQ(corners.floats[0], 664.6f);
  EXPECT_EQ(c.GetNumber("FORCE_PLATFORM:USED"), 2.0);
  EXPECT_EQ(c.GetString("MANUFACTURER:SOFTWARE"), "Vicon Nexus");
  EXPECT_EQ(c.GetStrings("POINT:LABELS").size(), 44u);
  EXPECT_EQ(c.FindParameter("POINT:NOPE"), nullptr);
  EXPECT_THROW(c.Parameter("POINT:NOPE"), MocapError);
  EXPECT_THROW(c.GetString("POINT:USED"), MocapError);
  EXPECT_THROW(c.GetNumber("POINT:USED", 3), MocapError);
  // Invalid samples (NaN) are exactly those with residual -1.
  for (int f = 0; f < c.markers.NumFrames(); ++f)
    for (int k = 0; k < c.markers.NumMarkers(); ++k)
      ASSERT_EQ(c.markers.positions[f][k].hasNaN(), c.residuals[f][k] < 0.0f);
}

TEST(C3dTest, WuAdlShoulderTrial) {
  const C3dFile c = ReadC3d(kData + "F0_aisselle_05.c3d");
  EXPECT_EQ(c.markers.NumMarkers(), 27);
  EXPECT_EQ(c.markers.rate_hz, 100.0);
  EXPECT_EQ(c.markers.NumFrames(), 426);
  EXPECT_EQ(c.first_frame, 53);
  EXPECT_EQ(c.last_frame, 478);
  EXPECT_EQ(c.analog.rate_hz, 1000.0);
  EXPECT_EQ(c.analog_samples_per_frame, 10);
  EXPECT_EQ(c.analog.NumChannels(), 6);
  EXPECT_EQ(c.analog.names[0], "Force.1");
  EXPECT_EQ(c.markers.names[0], "T10");
  EXPECT_EQ(c.markers.names[2], "C7");
  EXPECT_EQ(c.markers.names[21], "SEML");
  EXPECT_EQ(c.markers.names[22], "*22");
  EXPECT_EQ(c.GetString("ANALOG:FORMAT"), "SIGNED");
  // Byte-type parameter.
  const C3dParameter& flags = c.Parameter("EVENT:GENERIC_FLAGS");
  EXPECT_EQ(flags.type, 1);
  EXPECT_EQ(flags.ints, (std::vector<int>{1, 1, 1}));
  EXPECT_FLOAT_EQ(static_cast<float>(c.GetNumber("EVENT:TIMES", 3)), 2.61f);
  int nan_samples = 0;
  for (int f = 0; f < 426; ++f)
    for (int k = 0; k < 27; ++k) {
      const Eigen::Vector3d& p = c.markers.positions[f][k];
      ASSERT_EQ(p.hasNaN(), c.residuals[f][k] < 0.0f);
      if (p.hasNaN()) {
        ++nan_samples;
        continue;
      }
      EXPECT_LT(p.norm(), 5.0);  // inside a lab volume
      // The 22 labelled markers (upper body; the unlabelled "*22".."*26" are scene markers)
      // lie within 1 m of their centroid.
      if (k < 22) {
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int q = 0; q < 22; ++q) centroid += c.markers.positions[f][q] / 22.0;
        EXPECT_LT((p - centroid).norm(), 1.0);
      }
      EXPECT_GE(c.residuals[f][k], 0.0f);
    }
  EXPECT_EQ(nan_samples, 0);
  // Trunk markers T10 and C7 are 0.1 .. 0.5 m apart in every frame (a human spine).
  for (int f = 0; f < 426; ++f) {
    const double d = (c.markers.positions[f][0] - c.markers.positions[f][2]).norm();
    EXPECT_GT(d, 0.1);
    EXPECT_LT(d, 0.5);
  }
  for (const auto& ch : c.analog.samples) {
    ASSERT_EQ(ch.size(), 4260u);
    for (double v : ch) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(C3dTest, DecFloatDecodingMatchesVaxDefinition) {
  using c3d_binary::LoadFloat;
  // VAX F-float 1.0: exponent 129, fraction 0 -> high word 0x4080, stored little-endian.
  const std::uint8_t one[4] = {0x80, 0x40, 0x00, 0x00};
  EXPECT_EQ(LoadFloat(one, C3dProcessor::kDec), 1.0);
  const std::uint8_t minus_half[4] = {0x00, 0xC0, 0x00, 0x00};  // sign, exponent 128
  EXPECT_EQ(LoadFloat(minus_half, C3dProcessor::kDec), -0.5);
  const std::uint8_t zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(LoadFloat(zero, C3dProcessor::kDec), 0.0);
  // Exponent 255: 0.5 * 2^127 = 2^126 (would be Inf/NaN if read as IEEE).
  const std::uint8_t big[4] = {0x80, 0x7F, 0x00, 0x00};
  EXPECT_EQ(LoadFloat(big, C3dProcessor::kDec), std::ldexp(1.0, 126));
  // For exponents 2..254 the value is the IEEE single with the words swapped, divided by 4.
  std::mt19937 rng(7);
  for (int i = 0; i < 10000; ++i) {
    std::uint32_t bits = rng();
    const std::uint32_t e = (bits >> 23) & 0xFF;
    if (e < 2 || e > 254) continue;
    const std::uint8_t dec[4] = {static_cast<std::uint8_t>((bits >> 16) & 0xFF), static_cast<std::uint8_t>(bits >> 24),
                                 static_cast<std::uint8_t>(bits & 0xFF), static_cast<std::uint8_t>((bits >> 8) & 0xFF)};
    float ieee;
    std::memcpy(&ieee, &bits, 4);
    ASSERT_EQ(LoadFloat(dec, C3dProcessor::kDec), static_cast<double>(ieee) / 4.0) << std::hex << bits;
    if (e < 3) continue;  // ieee / 4 would be a float denormal
    std::uint8_t back[4];
    ASSERT_TRUE(c3d_binary::StoreFloat(back, ieee / 4.0f, C3dProcessor::kDec));
    ASSERT_EQ(std::memcmp(back, dec, 4), 0);
  }
}

// Synthetic trial whose values are exactly representable in every storage variant:
// coordinates are multiples of 0.125 mm (int16 storage with scale 0.125), analog values are
// (raw - offset) * scale * gen_scale with integer raw and power-of-two scales.
struct Synthetic {
  MarkerTrajectories m;
  AnalogData a;
  C3dWriteOptions o;
};

Synthetic MakeSynthetic(int frames, int markers, int channels, int spf) {
  Synthetic s;
  s.m.rate_hz = 200.0;
  s.a.rate_hz = 200.0 * spf;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < markers; ++k) s.m.names.push_back(std::string(1, 'M').append(std::to_string(k)));
  for (int f = 0; f < frames; ++f) {
    s.m.time_s.push_back(f / 200.0);
    std::vector<Eigen::Vector3d> row;
    for (int k = 0; k < markers; ++k) {
      if ((f * 7 + k) % 11 == 3) {
        row.emplace_back(nan, nan, nan);
        continue;
      }
      const int ix = (f * 37 + k * 1001) % 30000 - 15000, iy = (f * 13 - k * 77) % 20000, iz = (k * f) % 32000;
      row.emplace_back(ix * 0.125 / 1000.0, iy * 0.125 / 1000.0, iz * 0.125 / 1000.0);
    }
    s.m.positions.push_back(row);
  }
  s.o.point_scale = 0.125;
  s.o.analog_gen_scale = 0.5;
  for (int c = 0; c < channels; ++c) {
    s.a.names.push_back("EMG" + std::to_string(c));
    s.a.units.push_back(c % 2 ? "V" : "mV");
    s.o.analog_scale.push_back(std::ldexp(1.0, -c - 3));
    s.o.analog_offset.push_back(c * 100 - 50);
  }
  for (int c = 0; c < channels; ++c) {
    std::vector<double> ch;
    for (int i = 0; i < frames * spf; ++i) {
      const int raw = (i * 97 + c * 1234) % 60000 - 30000;
      ch.push_back((raw - s.o.analog_offset[c]) * static_cast<double>(static_cast<float>(s.o.analog_scale[c])) *
                   static_cast<double>(static_cast<float>(s.o.analog_gen_scale)));
    }
    s.a.samples.push_back(ch);
  }
  return s;
}

void ExpectSame(const Synthetic& s, const C3dFile& r) {
  ASSERT_EQ(r.markers.NumFrames(), s.m.NumFrames());
  ASSERT_EQ(r.markers.names, s.m.names);
  EXPECT_EQ(r.markers.rate_hz, s.m.rate_hz);
  EXPECT_EQ(r.first_frame, s.o.first_frame);
  EXPECT_EQ(r.last_frame, s.o.first_frame + s.m.NumFrames() - 1);
  for (int f = 0; f < s.m.NumFrames(); ++f) {
    ASSERT_EQ(r.markers.time_s[f], f / 200.0);
    for (int k = 0; k < s.m.NumMarkers(); ++k) {
      const Eigen::Vector3d& a = s.m.positions[f][k];
      const Eigen::Vector3d& b = r.markers.positions[f][k];
      if (a.hasNaN()) {
        ASSERT_TRUE(b.array().isNaN().all()) << f << " " << k;
        ASSERT_EQ(r.residuals[f][k], -1.0f);
      } else {
        ASSERT_EQ(a, b) << "frame " << f << " marker " << k;
        ASSERT_EQ(r.residuals[f][k], 0.0f);
      }
    }
  }
  ASSERT_EQ(r.analog.names, s.a.names);
  EXPECT_EQ(r.analog.units, s.a.units);
  if (s.a.NumChannels() > 0) {
    EXPECT_EQ(r.analog.rate_hz, s.a.rate_hz);
  }
  for (int c = 0; c < s.a.NumChannels(); ++c) ASSERT_EQ(r.analog.samples[c], s.a.samples[c]) << "channel " << c;
}

TEST(C3dTest, WriterReaderRoundTripEveryProcessorAndStorage) {
  for (C3dProcessor proc : {C3dProcessor::kIntel, C3dProcessor::kDec, C3dProcessor::kMips}) {
    for (bool float_storage : {true, false}) {
      SCOPED_TRACE("processor " + std::to_string(static_cast<int>(proc)) + (float_storage ? " float" : " int16"));
      Synthetic s = MakeSynthetic(50, 5, 3, 4);
      s.o.processor = proc;
      s.o.float_storage = float_storage;
      const std::vector<std::uint8_t> bytes = EncodeC3d(s.m, s.a, s.o);
      EXPECT_EQ(bytes[512 + 3], static_cast<int>(proc));
      const C3dFile r = ParseC3d(bytes.data(), bytes.size(), "synthetic");
      EXPECT_EQ(r.processor, proc);
      EXPECT_EQ(r.point_scale < 0, float_storage);
      EXPECT_EQ(r.GetString("ANALOG:FORMAT"), "SIGNED");
      ExpectSame(s, r);
    }
  }
}

TEST(C3dTest, UnsignedAnalogAndUnitsCmAndM) {
  for (const std::string units : {"cm", "m"}) {
    Synthetic s = MakeSynthetic(20, 2, 2, 2);
    for (auto& ch : s.a.samples) ch.clear();
    for (int c = 0; c < 2; ++c)
      for (int i = 0; i < 40; ++i) {  // raw in 0 .. 65535, offset 2048 (12-bit style)
        const int raw = (i * 3001 + c * 17) % 65536;
        s.a.samples[c].push_back((raw - 2048.0) * static_cast<double>(static_cast<float>(s.o.analog_scale[c])) * 0.5);
      }
    s.o.analog_offset = {2048, 2048};
    s.o.analog_unsigned = true;
    s.o.float_storage = false;
    s.o.units = units;
    // Power-of-two steps (exact as float): 2^-6 cm = 0.156 mm, 2^-13 m = 0.122 mm.
    const double per_metre = units == "cm" ? 100.0 : 1.0;
    s.o.point_scale = units == "cm" ? std::ldexp(1.0, -6) : std::ldexp(1.0, -13);
    // Coordinates that are whole steps: p = i * step / per_metre, as the reader computes them.
    for (auto& row : s.m.positions)
      for (auto& p : row)
        if (!p.hasNaN())
          for (int i = 0; i < 3; ++i) p[i] = std::round(p[i] * per_metre / s.o.point_scale) * s.o.point_scale / per_metre;
  for (C3dProcessor proc : {C3dProcessor::kIntel, C3dProcessor::kMips}) {
      s.o.processor = proc;
      const auto bytes = EncodeC3d(s.m, s.a, s.o);
      const C3dFile r = ParseC3d(bytes.data(), bytes.size(), "unsigned");
      EXPECT_EQ(r.markers.source_units, units);
      EXPECT_EQ(r.GetString("ANALOG:FORMAT"), "UNSIGNED");
      for (int c = 0; c < 2; ++c) ASSERT_EQ(r.analog.samples[c], s.a.samples[c]);
      for (int f = 0; f < 20; ++f)
        for (int k = 0; k < 2; ++k) {
          if (s.m.positions[f][k].hasNaN()) continue;
          ASSERT_EQ(r.markers.positions[f][k], s.m.positions[f][k]);
        }
    }
  }
}

TEST(C3dTest, MoreThan65535FramesViaTrialFieldsOrFloatPointFrames) {
  for (bool trial : {true, false}) {
    for (C3dProcessor proc : {C3dProcessor::kIntel, C3dProcessor::kDec}) {
      SCOPED_TRACE(trial ? "TRIAL:ACTUAL_*_FIELD" : "float POINT:FRAMES");
      Synthetic s = MakeSynthetic(70000, 1, 1, 1);
      s.o.write_trial_fields = trial;
      s.o.processor = proc;
      s.o.first_frame = trial ? 70001 : 1;  // start beyond 16 bits too
      const auto bytes = EncodeC3d(s.m, s.a, s.o);
      const C3dFile r = ParseC3d(bytes.data(), bytes.size(), "long");
      EXPECT_EQ(r.FindParameter("TRIAL:ACTUAL_END_FIELD") != nullptr, trial);
      EXPECT_EQ(r.Parameter("POINT:FRAMES").type, 4);
      ExpectSame(s, r);
    }
  }
}

TEST(C3dTest, Walking2RewrittenAsFloatInEveryProcessorReadsBackIdentically) {
  // Real data through the writer: walking2 (float storage, analog scale 1, offset 0) re-encoded
  // for Intel, DEC and MIPS must decode to the same doubles.
  const C3dFile c = ReadC3d(kData + "walking2.c3d");
  for (C3dProcessor proc : {C3dProcessor::kIntel, C3dProcessor::kDec, C3dProcessor::kMips}) {
    C3dWriteOptions o;
    o.processor = proc;
    o.float_storage = true;
    const auto bytes = EncodeC3d(c.markers, c.analog, o);
    const C3dFile r = ParseC3d(bytes.data(), bytes.size(), "rewritten");
    ASSERT_EQ(r.markers.NumFrames(), 1249);
    ASSERT_EQ(r.markers.names, c.markers.names);
    for (int f = 0; f < 1249; ++f)
      for (int k = 0; k < 44; ++k) {
        const Eigen::Vector3d& a = c.markers.positions[f][k];
        const Eigen::Vector3d& b = r.markers.positions[f][k];
        if (a.hasNaN()) ASSERT_TRUE(b.hasNaN());
        else ASSERT_EQ(a, b) << "processor " << static_cast<int>(proc) << " frame " << f << " marker " << k;
      }
    ASSERT_EQ(r.analog.names, c.analog.names);
    ASSERT_EQ(r.analog.units, c.analog.units);
    for (int ch = 0; ch < 12; ++ch) ASSERT_EQ(r.analog.samples[ch], c.analog.samples[ch]);
  }
}

TEST(C3dTest, MoreThan255LabelsUseLabels2) {
  Synthetic s = MakeSynthetic(3, 300, 0, 1);
  const auto bytes = EncodeC3d(s.m, s.a, s.o);
  const C3dFile r = ParseC3d(bytes.data(), bytes.size(), "many");
  EXPECT_EQ(r.GetStrings("POINT:LABELS").size(), 255u);
  EXPECT_EQ(r.GetStrings("POINT:LABELS2").size(), 45u);
  EXPECT_EQ(r.markers.names[299], "M299");
  ExpectSame(s, r);
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "mocap_many.c3d";
  WriteC3d(path, s.m, s.a, s.o);
  ExpectSame(s, ReadC3d(path));
  std::remove(path.c_str());
}

TEST(C3dTest, CorruptFilesThrowWithOffsetOrParameter) {
  const std::vector<std::uint8_t> good = ReadBytes(kData + "F0_aisselle_05.c3d");
  auto parse = [](std::vector<std::uint8_t> b) { return ParseC3d(b.data(), b.size(), "bad.c3d"); };
  {
    auto b = good;
    b.resize(b.size() - 600);
    ExpectMocapError([&] { parse(b); }, {"bad.c3d", "truncated", "426 frames", "byte offset"});
  }
  ExpectMocapError([&] { parse(std::vector<std::uint8_t>(good.begin(), good.begin() + 100)); },
                   {"bad.c3d", "byte offset 0", "header block"});
  {
    auto b = good;
    b[1] = 0x51;
    ExpectMocapError([&] { parse(b); }, {"not a C3D file"});
  }
  {
    auto b = good;
    b[512 + 3] = 90;
    ExpectMocapError([&] { parse(b); }, {"byte offset 515", "processor type 90"});
  }
  {
    auto b = good;
    // POINT:USED (int16 scalar) = 28 disagrees with the header.
    b[FindLoc(b, "POINT:USED").data] = 28;
    ExpectMocapError([&] { parse(b); }, {"POINT:USED = 28", "header point count 27"});
  }
  ExpectMocapError([] { ReadC3d("/nonexistent/z.c3d"); }, {"/nonexistent/z.c3d", "cannot open"});
  {
    auto b = good;
    const ParamLoc l = FindLoc(b, "ANALOG:SCALE");
    b[l.data - 3] = 9;  // type byte (before ndims and the one dimension)
    ExpectMocapError([&] { parse(b); }, {"parameter SCALE has invalid type 9"});
  }
  {
    auto b = good;
    // Offset word of ANALOG:SCALE set to 3: the next item would start inside this one.
    const ParamLoc l = FindLoc(b, "ANALOG:SCALE");
    const std::size_t off = l.data - 5;  // offset word, type, ndims, dim
    b[off] = 3, b[off + 1] = 0;
    ExpectMocapError([&] { parse(b); }, {"byte offset " + std::to_string(off), "points inside SCALE"});
  }
  {
    auto b = good;
    const ParamLoc l = FindLoc(b, "POINT:UNITS");
    b[l.data] = 'i', b[l.data + 1] = 'n';
    ExpectMocapError([&] { parse(b); }, {"POINT:UNITS 'in'"});
  }
  {
    // ANALOG:RATE against the header layout: read with the header's 10 samples per frame
    // (c3d_quirks_test.cc has the details).
    auto b = good;
    const ParamLoc l = FindLoc(b, "ANALOG:RATE");
    const float r = 1234.0f;
    std::memcpy(&b[l.data], &r, 4);
    const C3dFile f = parse(b);
    ASSERT_EQ(f.warnings.size(), 1u);
    EXPECT_NE(f.warnings[0].find("ANALOG:RATE / POINT:RATE = 1234 / 100"), std::string::npos) << f.warnings[0];
    EXPECT_EQ(f.analog_samples_per_frame, 10);
  }
}

}  // namespace
}  // namespace cosim::mocap
