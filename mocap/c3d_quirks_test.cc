// Real-world C3D quirks (after the c3d.org sample collection): each is reproduced on a small
// file written here by EncodeC3d and patched, and either reads with a warning naming the
// file and what was assumed, or is refused with the byte offset when the data is ambiguous.
#include <cstring>

#include <gtest/gtest.h>

#include "mocap/c3d.h"
#include "mocap/c3d_binary.h"
#include "mocap/mocap_test_util.h"

namespace cosim::mocap {
namespace {

using testing::ExpectMocapError;
using testing::FindLoc;
using testing::LocateParameters;
using testing::ParamLoc;
using testing::WarningWith;

using Bytes = std::vector<std::uint8_t>;

// `frames` frames of `markers` markers with long labels (so that POINT:LABELS spans more
// than one 512-byte block) and `channels` analog channels at 2 samples per frame.
struct Trial {
  MarkerTrajectories m;
  AnalogData a;
};

Trial MakeTrial(int frames, int markers, int channels) {
  Trial t;
  t.m.rate_hz = 100.0;
  t.a.rate_hz = 200.0;
  for (int k = 0; k < markers; ++k) t.m.names.push_back("a_rather_long_marker_label_" + std::to_string(k));
  for (int f = 0; f < frames; ++f) {
    t.m.time_s.push_back(f / 100.0);
    std::vector<Eigen::Vector3d> row;
    for (int k = 0; k < markers; ++k) row.emplace_back(0.001 * (f + k), 0.002 * k, -0.0005 * f);
    t.m.positions.push_back(row);
  }
  for (int c = 0; c < channels; ++c) {
    t.a.names.push_back("EMG" + std::to_string(c + 1));
    t.a.units.push_back("V");
    std::vector<double> s;
    for (int i = 0; i < 2 * frames; ++i) s.push_back(0.25 * (i % 9) - c);
    t.a.samples.push_back(s);
  }
  return t;
}

C3dFile Parse(const Bytes& b, const std::string& name = "quirk.c3d") { return ParseC3d(b.data(), b.size(), name); }

void SetU16(Bytes& b, std::size_t at, int v) {
  b[at] = static_cast<std::uint8_t>(v & 0xFF);
  b[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
}
void SetF32(Bytes& b, std::size_t at, float v) { std::memcpy(&b[at], &v, 4); }

std::size_t ParamStart(const Bytes& b) { return (b[0] - 1) * 512; }

// Phoenix-style files (c3d.org sample13): the parameter block count is smaller than the
// parameters, which run on (up to the data section). POINT:LABELS crosses the declared end.
TEST(C3dQuirks, ParameterSectionLongerThanDeclaredReadsWithAWarning) {
  const Trial t = MakeTrial(4, 40, 1);
  Bytes b = EncodeC3d(t.m, t.a);
  const ParamLoc labels = FindLoc(b, "POINT:LABELS");
  const std::size_t labels_end = labels.data + labels.count;
  const std::size_t start = ParamStart(b);
  // A declared end strictly inside the labels' data.
  const std::size_t blocks = (labels.data + 600 - start) / 512;
  ASSERT_GT(start + blocks * 512, labels.data);
  ASSERT_LT(start + blocks * 512, labels_end);
  b[start + 2] = static_cast<std::uint8_t>(blocks);
  const C3dFile f = Parse(b, "phoenix.c3d");
  EXPECT_EQ(f.markers.names, t.m.names);  // every label, and the parameters after them
  EXPECT_EQ(f.analog.names, t.a.names);
  EXPECT_EQ(f.markers.NumFrames(), 4);
  WarningWith(f.warnings, {"phoenix.c3d", "declared " + std::to_string(blocks) + " blocks long", "parameter LABELS",
                           "the data section start"});
  EXPECT_EQ(f.markers.warnings, f.warnings);
}

// sample15-style: a character parameter (ANALOG:UNITS, the last one) declares more strings
// than there is room for before the data section: the whole strings present are kept.
TEST(C3dQuirks, CharacterParameterOverrunningTheSectionKeepsItsWholeStrings) {
  Trial t = MakeTrial(40, 2, 2);
  t.a.units = {"volts_x_1000", "volts_x_1000"};  // 12 characters: 150 of them overrun
  Bytes b = EncodeC3d(t.m, t.a);
  const std::vector<ParamLoc> all = LocateParameters(b);
  ASSERT_EQ(all.back().key, "ANALOG:UNITS");
  const ParamLoc units = all.back();
  ASSERT_EQ(units.ndims, 2);
  b[units.dims + 1] = 150;  // 150 strings of 12 characters: past the data start, inside the file
  const C3dFile f = Parse(b, "fp.c3d");
  ASSERT_EQ(f.analog.units.size(), 2u);
  EXPECT_EQ(f.analog.units, t.a.units);
  EXPECT_EQ(f.analog.samples, t.a.samples);
  WarningWith(f.warnings, {"fp.c3d", "byte offset " + std::to_string(units.data), "parameter UNITS declares",
                           "kept its first"});
}

// A non-character parameter running past the data section start is not recoverable.
TEST(C3dQuirks, NumericParameterOverrunningTheSectionIsRefused) {
  const Trial t = MakeTrial(3, 2, 1);
  Bytes b = EncodeC3d(t.m, t.a);
  const ParamLoc scale = FindLoc(b, "ANALOG:SCALE");
  b[scale.dims] = 255;  // 255 floats: past the data start
  ExpectMocapError([&] { Parse(b); }, {"byte offset", "ANALOG:SCALE"});
}

// sample18-style damage: the chain breaks (invalid type) after the parameters that define
// the data. Kept: what came before; the analog labels are lost and say so.
TEST(C3dQuirks, BrokenParameterChainAfterTheEssentialParametersReadsWithAWarning) {
  const Trial t = MakeTrial(3, 2, 2);
  Bytes b = EncodeC3d(t.m, t.a);
  const ParamLoc labels = FindLoc(b, "ANALOG:LABELS");
  b[labels.type_byte] = 7;
  const C3dFile f = Parse(b, "damaged.c3d");
  EXPECT_EQ(f.markers.names, t.m.names);
  EXPECT_EQ(f.analog.names, (std::vector<std::string>{"Channel1", "Channel2"}));
  EXPECT_EQ(f.analog.samples, t.a.samples);
  WarningWith(f.warnings, {"damaged.c3d", "broken at byte offset " + std::to_string(labels.item), "invalid type 7",
                           "ignored the rest"});
}

// ... but a break before a parameter needed to scale the data is refused, with its offset.
TEST(C3dQuirks, BrokenParameterChainBeforeTheAnalogScalingIsRefused) {
  const Trial t = MakeTrial(3, 2, 2);
  Bytes b = EncodeC3d(t.m, t.a);
  const ParamLoc scale = FindLoc(b, "ANALOG:SCALE");
  b[scale.type_byte] = 7;
  ExpectMocapError([&] { Parse(b, "damaged.c3d"); },
                   {"damaged.c3d", "byte offset " + std::to_string(scale.item), "broken before ANALOG:SCALE",
                    "invalid type 7"});
}

// The header's frame range says more frames than the file holds, POINT:FRAMES says the
// number that fits exactly: that one is read, with a warning.
TEST(C3dQuirks, HeaderFrameCountDisagreeingWithPointFramesUsesTheOneTheFileHolds) {
  const Trial t = MakeTrial(5, 2, 1);
  Bytes b = EncodeC3d(t.m, t.a);
  SetU16(b, 8, 1149);  // header last frame
  const C3dFile f = Parse(b, "frames.c3d");
  EXPECT_EQ(f.markers.NumFrames(), 5);
  EXPECT_EQ(f.last_frame, 5);
  EXPECT_EQ(f.markers.positions[4][1], t.m.positions[4][1]);
  WarningWith(f.warnings, {"frames.c3d", "frame counts disagree", "POINT:FRAMES says 5", "1149", "read 5 frames"});
}

// Both fit but only one matches the data section: read that one, with a warning.
TEST(C3dQuirks, ShorterHeaderFrameCountGivesWayToTheExactPointFrames) {
  const Trial t = MakeTrial(40, 2, 1);
  Bytes b = EncodeC3d(t.m, t.a);
  SetU16(b, 8, 10);  // header: frames 1..10 of the 40 stored
  const C3dFile f = Parse(b, "frames.c3d");
  EXPECT_EQ(f.markers.NumFrames(), 40);
  WarningWith(f.warnings, {"frames.c3d", "POINT:FRAMES says 40", "the header (frames 1 to 10) says 10"});
}

// No source's count fits: truncated, refused with the byte offset as before.
TEST(C3dQuirks, FrameCountsThatNoneFitAreRefusedAsTruncated) {
  const Trial t = MakeTrial(5, 2, 1);
  Bytes b = EncodeC3d(t.m, t.a);
  SetU16(b, 8, 1149);
  SetU16(b, FindLoc(b, "POINT:FRAMES").data, 800);
  ExpectMocapError([&] { Parse(b, "short.c3d"); },
                   {"short.c3d", "byte offset", "file truncated", "1149 frames", "room for 5"});
}

// MotionMonitor-style (c3d.org sample24): ANALOG:RATE / POINT:RATE is not the number of
// analog samples per frame the header stores. The header layout is what the data section
// holds: it is used, the analog rate follows from it, and the warning says so.
TEST(C3dQuirks, AnalogRateRatioDisagreeingWithTheHeaderUsesTheHeaderLayout) {
  const Trial t = MakeTrial(4, 2, 1);
  Bytes b = EncodeC3d(t.m, t.a);
  SetF32(b, FindLoc(b, "ANALOG:RATE").data, 980.0f);
  SetF32(b, FindLoc(b, "POINT:RATE").data, 140.0f);
  SetF32(b, 20, 140.0f);
  const C3dFile f = Parse(b, "monitor.c3d");
  EXPECT_EQ(f.analog_samples_per_frame, 2);
  EXPECT_DOUBLE_EQ(f.analog.rate_hz, 280.0);
  EXPECT_EQ(f.analog.samples, t.a.samples);
  WarningWith(f.warnings, {"monitor.c3d", "ANALOG:RATE / POINT:RATE = 980 / 140 = 7",
                           "2 analog sample(s) per frame", "assumed 2 per frame", "280 Hz"});
  SetF32(b, FindLoc(b, "ANALOG:RATE").data, 1000.0f);  // 1000 / 140: not even an integer
  WarningWith(Parse(b, "monitor.c3d").warnings, {"1000 / 140 = 7.14", "assumed 2 per frame"});
}

// An intact file has no warning.
TEST(C3dQuirks, IntactFileHasNoWarning) {
  const Trial t = MakeTrial(4, 40, 2);
  const Bytes b = EncodeC3d(t.m, t.a);
  EXPECT_TRUE(Parse(b).warnings.empty());
  EXPECT_TRUE(ReadC3d(testing::kData + "F0_aisselle_05.c3d").warnings.empty());
  EXPECT_TRUE(ReadC3d(testing::kData + "walking2.c3d").warnings.empty());
}

}  // namespace
}  // namespace cosim::mocap
