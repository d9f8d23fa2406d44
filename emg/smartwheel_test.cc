// The SmartWheel's own raw export (no header, ';'): read as analog channels,
// recognised by ReadAnalogFile, cycles detected on its Mz; bad rows named.
#include "emg/smartwheel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "emg/analog_io.h"
#include "emg/cycles.h"

namespace cosim::emg {
namespace {

// n rows at 240 Hz; Mz (column 23) = a 1 Hz train of half-sine pushes of
// 0.4 s and 20 N m; Fx (column 18) = row number.
std::string WheelText(int n) {
  std::ostringstream o;
  o << "\n";  // the wheel's files start with an empty line
  for (int i = 0; i < n; ++i) {
    const double t = i / 240.0, phase = std::fmod(t, 1.0);
    const double mz = phase < 0.4 ? 20 * std::sin(M_PI * phase / 0.4) : 0.0;
    for (int c = 0; c < 25; ++c) {
      double v = 0;
      if (c == 0 || c == 1) v = i + 1;
      else if (c == 3) v = std::fmod(36.0 * t, 360.0);
      else if (c >= 6 && c <= 17) v = 2000 + c;
      else if (c == 18) v = i;
      else if (c == 23) v = mz;
      o << (c ? ";" : "") << v;
    }
    o << "\n";
  }
  return o.str();
}

TEST(SmartWheel, RawExportReadsAsChannelsAt240Hz) {
  const std::string text = WheelText(480);
  EXPECT_TRUE(LooksLikeSmartWheel(text));
  EXPECT_FALSE(LooksLikeSmartWheel("time,Mz\n0,1\n"));
  const mocap::AnalogData a = ParseSmartWheelCsv(text, "wheel.csv");
  EXPECT_DOUBLE_EQ(a.rate_hz, 240.0);
  ASSERT_GE(a.ChannelIndex("Mz"), 0);
  EXPECT_EQ(a.samples[a.ChannelIndex("Fx")].size(), 480u);
  EXPECT_DOUBLE_EQ(a.samples[a.ChannelIndex("Fx")][7], 7.0);
  EXPECT_EQ(a.units[a.ChannelIndex("Mz")], "N m");
  // Through the file dispatcher, and cycle detection on Mz at 0.5 N m.
  const auto dir = std::filesystem::temp_directory_path() / "cosim_smartwheel_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "wheel.csv").string();
  std::ofstream(path) << WheelText(240 * 5);
  const mocap::AnalogData b = ReadAnalogFile(path);
  const int mz = b.ChannelIndex("Mz");
  ASSERT_GE(mz, 0);
  std::vector<double> t(b.samples[mz].size());
  for (size_t k = 0; k < t.size(); ++k) t[k] = k / b.rate_hz;
  const CycleDetection d = DetectCycles(t, b.samples[mz]);
  ASSERT_EQ(d.cycles.size(), 4u);  // 5 pushes, the last opens no cycle
  // Push from the 0.5 N m crossing of 20 sin(pi s / 0.4): s = 0.4 asin(0.025) / pi.
  const double s0 = 0.4 * std::asin(0.025) / M_PI;
  EXPECT_NEAR(d.cycles[1].push.start_s, 1.0 + s0, 1e-3);
  EXPECT_NEAR(d.cycles[1].push.end_s, 1.4 - s0, 1e-3);
  EXPECT_NEAR(d.cycles[1].Duration(), 1.0, 1e-3);
  std::filesystem::remove_all(dir);
}

TEST(SmartWheel, BadRowsAreNamed) {
  std::string text = WheelText(10);
  // A short row on line 5 (line 1 is empty).
  std::istringstream in(text);
  std::string line, out;
  int n = 0;
  while (std::getline(in, line)) out += (++n == 5 ? std::string("1;2;3") : line) + "\n";
  try {
    ParseSmartWheelCsv(out, "wheel.csv");
    ADD_FAILURE();
  } catch (const mocap::MocapError& e) {
    EXPECT_NE(std::string(e.what()).find("wheel.csv:5:"), std::string::npos) << e.what();
  }
  // A missing sample (index jumps).
  std::string gap = WheelText(10);
  const size_t at = gap.find("\n4;4;");
  gap.replace(at, 5, "\n9;9;");
  try {
    ParseSmartWheelCsv(gap, "wheel.csv");
    ADD_FAILURE();
  } catch (const mocap::MocapError& e) {
    EXPECT_NE(std::string(e.what()).find("does not follow"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::emg
