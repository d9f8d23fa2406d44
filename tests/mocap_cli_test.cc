// `cosim mocap info FILE` on files made here: a C3D (markers with a missing sample, analog,
// events), a C3D with a quirk (its warning is printed), a TRC with virtual marker names, a
// MOT table, an EMG CSV; a corrupt C3D is an error naming the byte offset, exit 1.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "mocap/c3d.h"
#include "tests/cli_test_util.h"

namespace {

using cosim::test::Shell;
using cosim::test::Slurp;

const std::string kExe = COSIM_EXE;

int Info(const cosim::test::ScratchDir& d, const std::string& file, std::string* out) {
  const int rc = Shell(kExe + " mocap info " + file + " > " + (d / "info.txt") + " 2>&1");
  *out = Slurp(d / "info.txt");
  return rc;
}

void ExpectHas(const std::string& out, const std::string& part) {
  EXPECT_NE(out.find(part), std::string::npos) << "missing '" << part << "' in:\n" << out;
}

cosim::mocap::MarkerTrajectories TwoMarkers(int frames) {
  cosim::mocap::MarkerTrajectories m;
  m.rate_hz = 50;
  m.names = {"RSHO", "RELB"};
  for (int f = 0; f < frames; ++f) {
    m.time_s.push_back(f / 50.0);
    m.positions.push_back({Eigen::Vector3d(0.1, 0.2, 0.3 + f * 0.01), Eigen::Vector3d(0.4, 0.5, 0.6)});
  }
  m.positions[3][1] = Eigen::Vector3d::Constant(std::nan(""));  // RELB missing in one frame
  return m;
}

TEST(MocapCli, InfoOfAC3dListsMarkersAnalogAndEvents) {
  const cosim::test::ScratchDir d;
  cosim::mocap::AnalogData a;
  a.rate_hz = 200;
  a.names = {"EMG_DELT", "TORQUE"};
  a.units = {"V", "Nm"};
  a.samples = {std::vector<double>(40, 0.5), std::vector<double>(40, 2.0)};
  cosim::mocap::WriteC3d(d / "trial.c3d", TwoMarkers(10), a);
  std::string out;
  ASSERT_EQ(Info(d, d / "trial.c3d", &out), 0) << out;
  ExpectHas(out, "C3D, Intel, float storage");
  ExpectHas(out, "frames 1 to 10");
  ExpectHas(out, "markers: 2 at 50 Hz, 10 frames, file units mm");
  ExpectHas(out, "RSHO                             10 / 10 frames valid");
  ExpectHas(out, "RELB                              9 / 10 frames valid");
  ExpectHas(out, "analog: 2 channels at 200 Hz, 40 samples (0.2 s)");
  ExpectHas(out, "TORQUE                       Nm");
  ExpectHas(out, "4 analog samples per frame");
  ExpectHas(out, "events: 0");
  ExpectHas(out, "quirks: 0");

  // The header's last frame says 1149: the quirk is read and reported.
  std::vector<std::uint8_t> b;
  {
    std::ifstream in(d / "trial.c3d", std::ios::binary);
    b.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  b[8] = 1149 & 0xFF, b[9] = 1149 >> 8;
  std::ofstream(d / "quirk.c3d", std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
  ASSERT_EQ(Info(d, d / "quirk.c3d", &out), 0) << out;
  ExpectHas(out, "quirks: 1");
  ExpectHas(out, "warning: C3D " + (d / "quirk.c3d") + ": frame counts disagree");

  // Truncated inside the parameter section: refused with the byte offset.
  b.resize(700);
  std::ofstream(d / "bad.c3d", std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
  EXPECT_EQ(Info(d, d / "bad.c3d", &out), 1) << out;
  ExpectHas(out, "bad.c3d");
  ExpectHas(out, "byte offset");
}

TEST(MocapCli, InfoOfTrcMotAndCsv) {
  const cosim::test::ScratchDir d;
  std::ofstream(d / "virtual.trc") << "PathFileType\t4\t(X/Y/Z)\tvirtual.trc\n"
                                      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
                                      "100\t100\t2\t1\tmm\t100\t1\t2\n"
                                      "Frame#\tTime\tP\t\t\tV1\t\t\t\n"
                                      "\t\tX1\tY1\tZ1\n\n"
                                      "1\t0\t1\t2\t3\n2\t0.01\t\t\t\n";
  std::string out;
  ASSERT_EQ(Info(d, d / "virtual.trc", &out), 0) << out;
  ExpectHas(out, "markers: 1 at 100 Hz, 2 frames, file units mm");
  ExpectHas(out, "P                                 1 / 2 frames valid");
  ExpectHas(out, "quirks: 1");
  ExpectHas(out, "ignored (virtual markers?): V1");

  std::ofstream(d / "q.mot") << "ik\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\nendheader\n"
                                 "time\telv_angle\tshoulder_elv\n0\t1\t2\n0.01\t3\tNaN\n0.02\t5\t6\n";
  ASSERT_EQ(Info(d, d / "q.mot", &out), 0) << out;
  ExpectHas(out, "OpenSim table 'ik', 3 rows, 2 columns, angles in degrees");
  ExpectHas(out, "mean rate 100 Hz");
  ExpectHas(out, "shoulder_elv                      2 / 3 rows finite");

  std::ofstream(d / "emg.csv") << "time,DELT1,SUPSP\n0,1,2\n0.0005,1,2\n0.001,1,2\n";
  ASSERT_EQ(Info(d, d / "emg.csv", &out), 0) << out;
  ExpectHas(out, "analog: 2 channels at 2000 Hz, 3 samples");

  EXPECT_EQ(Info(d, d / "x.xyz", &out), 2) << out;
  EXPECT_EQ(Info(d, d / "missing.trc", &out), 1) << out;
  ExpectHas(out, "cannot open");
}

}  // namespace
