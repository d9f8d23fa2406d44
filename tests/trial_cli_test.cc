// `cosim trial run --dry-run` end to end on the two shipped trials: the skeleton
// (scaling, clusters, IK), the cycle and the EMG chain, without FE steps.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "emg/synthetic.h"
#include "mocap/sto.h"
#include "fem/io/vtu_reader.h"
#include "multibody/model.h"
#include "multibody/system.h"
#include "tests/cli_test_util.h"

namespace fs = std::filesystem;

namespace {

int Shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Mean over the frames of the IK's RMS marker error [m] (ik_marker_errors.sto).
double MeanIkRms(const std::string& path) {
  const cosim::mocap::Table err = cosim::mocap::ReadSto(path);
  const int rms = err.ColumnIndex("rms_error_m");
  EXPECT_GE(rms, 0);
  EXPECT_GT(err.NumRows(), 0);
  if (rms < 0 || err.NumRows() == 0) return std::nan("");
  double mean = 0;
  for (int i = 0; i < err.NumRows(); ++i) mean += err.data(i, rms) / err.NumRows();
  return mean;
}

double ColumnMean(const cosim::mocap::Table& t, const std::string& label, double t0, double t1) {
  const int c = t.ColumnIndex(label);
  EXPECT_GE(c, 0) << label;
  double s = 0;
  int n = 0;
  for (int i = 0; i < t.NumRows(); ++i)
    if (t.time[i] >= t0 && t.time[i] <= t1) {
      s += t.data(i, c);
      ++n;
    }
  return n ? s / n : std::nan("");
}

// The data rows of a trial CSV output (comment and header lines skipped), split at commas:
// for muscles.csv, cells 0-3 are time, muscle, activation, mtu_length as written.
std::vector<std::vector<std::string>> CsvRows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("time", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// The propulsion trial: 18 glove-height cycles, the second one simulated; the
// synthetic Mulroy EMG, processed like a recording and normalised by the
// synthetic MVC, has per cycle the mean of the published pattern it was made
// from (the chain neither loses nor adds amplitude).
TEST(TrialCliTest, PropulsionDryRunGivesTheCycleIkAndThePatternMeans) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  const std::string cmd = std::string(COSIM_EXE) + " trial run " + COSIM_SOURCE_DIR +
                          "/examples/propulsion/propulsion.xml --out " + d + " --dry-run > " + d + "/log.txt 2>&1";
  ASSERT_EQ(Shell(cmd), 0) << Slurp(d + "/log.txt");
  const std::string summary = Slurp(d + "/summary.txt");
  EXPECT_NE(summary.find("18 cycles between maxima of GloveR3 y; cycle 1: 0.60006-1.0858 s"), std::string::npos)
      << summary;
  ASSERT_TRUE(fs::exists(d + "/emg/synthetic_emg.csv"));
  ASSERT_TRUE(fs::exists(d + "/emg/synthetic_mvc.csv"));
  // IK: every frame of the cycle window, the marker fit within 20 mm RMS on average.
  const cosim::mocap::Table q = cosim::mocap::ReadSto(d + "/ik.mot");
  EXPECT_GE(q.NumRows(), 30);
  EXPECT_GE(q.ColumnIndex("shoulder_ele"), 0);
  EXPECT_LT(MeanIkRms(d + "/ik_marker_errors.sto"), 0.020);
  // EMG: cycle means against the patterns' means (deltoid: the mean of its heads).
  const cosim::mocap::Table u = cosim::mocap::ReadSto(d + "/excitation.sto");
  const auto patterns = cosim::emg::Mulroy1996Patterns();
  auto pattern_mean = [&](const std::string& ch) {
    for (const auto& p : patterns)
      if (p.channel == ch) return cosim::emg::PatternMean(p);
    ADD_FAILURE() << ch;
    return 0.0;
  };
  const double t0 = 0.60006, t1 = 1.0858;
  const double delt = (pattern_mean("Delt_ant") + pattern_mean("Delt_med") + pattern_mean("Delt_post")) / 3;
  const std::pair<std::string, double> expect[] = {{"deltoid", delt},
                                                   {"supraspinatus", pattern_mean("Supra")},
                                                   {"infraspinatus", pattern_mean("Infra")},
                                                   {"subscapularis", pattern_mean("Subscap")}};
  for (const auto& [muscle, m] : expect) {
    const double got = ColumnMean(u, muscle, t0, t1);
    std::printf("%s: cycle mean excitation %.4f, pattern mean %.4f\n", muscle.c_str(), got, m);
    EXPECT_NEAR(got, m, 0.1 * m) << muscle;
  }
}

// The box lift: scaled on its first 0.4 s, IK on the Wu marker set, the six
// real EMG channels normalised by the trial's own peak (each envelope's largest
// value over the trial is 1).
TEST(TrialCliTest, BoxLiftDryRunScalesFitsAndNormalisesByThePeak) {
  const cosim::test::ScratchDir scratch;
  const std::string d = scratch.path();
  const std::string cmd = std::string(COSIM_EXE) + " trial run " + COSIM_SOURCE_DIR +
                          "/examples/box_lift/box_lift.xml --out " + d + " --dry-run > " + d + "/log.txt 2>&1";
  ASSERT_EQ(Shell(cmd), 0) << Slurp(d + "/log.txt");
  const std::string summary = Slurp(d + "/summary.txt");
  EXPECT_NE(summary.find("scale 'humerus': factor"), std::string::npos) << summary;
  EXPECT_LT(MeanIkRms(d + "/ik_marker_errors.sto"), 0.020);
  const cosim::mocap::Table u = cosim::mocap::ReadSto(d + "/excitation.sto");
  ASSERT_EQ(u.NumColumns(), 4);
  // The normaliser is the largest 0.5 s moving average of the envelope (the MVC
  // convention, emg/processing.h): that moving average of every single-channel
  // excitation peaks at exactly 1; the deltoid, a mean of three heads, at most 1.
  const double fs = (u.NumRows() - 1) / (u.time.back() - u.time.front());
  const int w = static_cast<int>(std::lround(0.5 * fs));
  ASSERT_GT(u.NumRows(), w);
  for (int c = 0; c < u.NumColumns(); ++c) {
    double sum = 0, best = 0;
    for (int i = 0; i < u.NumRows(); ++i) {
      sum += u.data(i, c);
      if (i >= w) sum -= u.data(i - w, c);
      if (i >= w - 1) best = std::max(best, sum / w);
    }
    if (u.labels[c] == "deltoid") EXPECT_LE(best, 1.0 + 1e-6);
    else EXPECT_NEAR(best, 1.0, 1e-6) << u.labels[c];
  }
}

}  // namespace

// The co-simulation with its FE steps, killed with SIGKILL (the COSIM_KILL_AT test hook)
// during a checkpoint write, right after one and between checkpoints, and resumed each
// time: the outputs end byte for byte equal to the uninterrupted run's, and a run on one
// thread agrees with them to the solver tolerance. The box-lift
// trial's isometric activation sweep at q_ref (skeleton, EMG, the coarse shoulder model
// with its contact pairs): 4 hold steps and 8 ramp-and-hold steps, a checkpoint every 2.
TEST(TrialCliTest, KilledCoSimulationResumesToTheUninterruptedResultBitwise) {
  const cosim::test::ScratchDir scratch;
  const std::string cmd = std::string(COSIM_EXE) + " trial run " + COSIM_SOURCE_DIR +
                          "/examples/box_lift/box_lift.xml --isometric 0.1 --at-reference --checkpoint 2 "
                          "--threads 2 --quiet";
  const std::string ref = scratch / "ref";
  ASSERT_EQ(Shell(cmd + " --out " + ref + " > " + ref + ".log 2>&1"), 0) << Slurp(ref + ".log");
  const std::vector<std::vector<std::string>> chains = {
      {"step:3", "checkpoint_tmp:1", "checkpoint:2"},
      {"checkpoint:1", "step:6"},
  };
  for (size_t c = 0; c < chains.size(); ++c) {
    const std::string out = scratch / ("chain" + std::to_string(c)), log = out + ".log";
    for (size_t k = 0; k < chains[c].size(); ++k) {
      const std::string how = k > 0 ? " --resume " + out : " --out " + out;
      ASSERT_EQ(Shell("COSIM_KILL_AT=" + chains[c][k] + " " + cmd + how + " >> " + log + " 2>&1"), 137)
          << "not killed at " << chains[c][k] << ": " << Slurp(log);
      ASSERT_TRUE(fs::exists(out + "/checkpoint.bin")) << chains[c][k];
    }
    ASSERT_EQ(Shell(cmd + " --resume " + out + " >> " + log + " 2>&1"), 0) << Slurp(log);
    int compared = 0;
    for (const auto& e : fs::directory_iterator(ref)) {
      const std::string name = e.path().filename().string();
      if (name == "summary.txt" || name == "checkpoint.bin") continue;
      ASSERT_TRUE(fs::exists(out + "/" + name)) << name;
      EXPECT_TRUE(Slurp(ref + "/" + name) == Slurp(out + "/" + name)) << "chain " << c << ": " << name << " differs";
      ++compared;
    }
    EXPECT_GE(compared, 20) << "CSV tables, STO, PVD, VTU of muscles and bones";
    EXPECT_NE(Slurp(out + "/summary.txt").find("completed, 8 steps"), std::string::npos) << Slurp(out + "/summary.txt");
  }
  // Determinism across thread counts: the same run on 1 thread agrees with the 2-thread one
  // to the solver tolerance (the chains above, separate processes on 2 threads, equal it bitwise).
  const std::string one = scratch / "one";
  std::string cmd1 = cmd;
  cmd1.replace(cmd1.find("--threads 2"), 11, "--threads 1");
  ASSERT_EQ(Shell(cmd1 + " --out " + one + " > " + one + ".log 2>&1"), 0) << Slurp(one + ".log");
  for (const char* csv : {"muscles.csv", "fiber_stretch.csv", "lines_of_action.csv"}) {
    std::ifstream fa(ref + "/" + csv), fb(one + "/" + csv);
    std::string la, lb;
    std::vector<std::vector<double>> ra, rb;
    auto numbers = [](const std::string& line) {
      std::vector<double> v;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) {
        char* end = nullptr;
        const double x = std::strtod(cell.c_str(), &end);
        v.push_back(end && *end == 0 && !cell.empty() ? x : 0.0);  // a name column: 0
      }
      return v;
    };
    while (std::getline(fa, la) && std::getline(fb, lb)) {
      if (la.empty() || la[0] == '#' || la.rfind("time", 0) == 0) continue;
      ra.push_back(numbers(la));
      rb.push_back(numbers(lb));
    }
    ASSERT_GT(ra.size(), 8u) << csv;
    ASSERT_EQ(ra.size(), rb.size()) << csv;
    for (size_t j = 0; j < ra[0].size(); ++j) {
      double scale = 0;
      for (const auto& r : ra) scale = std::max(scale, std::abs(r[j]));
      for (size_t i = 0; i < ra.size(); ++i) {
        ASSERT_EQ(ra[i].size(), rb[i].size()) << csv << " row " << i;
        // residual_tol 1e-5 of the force level: displacements and forces agree far better.
        EXPECT_LE(std::abs(ra[i][j] - rb[i][j]), 1e-5 * scale + 1e-300) << csv << " row " << i << " column " << j;
      }
    }
  }
  // --allow-changes is for --resume only.
  EXPECT_EQ(Shell(cmd + " --allow-changes --out " + scratch / "x" + " > " + scratch / "ac.log" + " 2>&1"), 2);
  EXPECT_NE(Slurp(scratch / "ac.log").find("--allow-changes goes with --resume DIR"), std::string::npos);
  // --hold is for --isometric only.
  EXPECT_EQ(Shell(std::string(COSIM_EXE) + " trial run " + COSIM_SOURCE_DIR + "/examples/box_lift/box_lift.xml --hold 0.5 --out " +
                  scratch / "x" + " > " + scratch / "hold.log" + " 2>&1"),
            2);
  EXPECT_NE(Slurp(scratch / "hold.log").find("--hold goes with --isometric A"), std::string::npos);
  // Other options than the run had: refused with what to give.
  const std::string log = scratch / "other.log";
  EXPECT_EQ(Shell(cmd + " --passive --resume " + scratch / "chain0" + " > " + log + " 2>&1"), 1);
  EXPECT_NE(Slurp(log).find("cannot resume: the run was started with options"), std::string::npos) << Slurp(log);
}

// Full activation of every muscle at q_ref with contact, the study's sweep point that the
// study's law cannot reach in a quasi-static step (the activated bellies lose strong
// ellipticity on the active stress plateau): with Hill's force-velocity relation
// (box_lift_fv.xml) and the deltoid's tendinous origin it completes, the written active
// stress is there, and the deltoid's aponeurosis carries none.
TEST(TrialCliTest, FullActivationSweepPointCompletesWithForceVelocity) {
  const cosim::test::ScratchDir scratch;
  const std::string out = scratch / "a1";
  const std::string cmd = std::string(COSIM_EXE) + " trial run " + COSIM_SOURCE_DIR +
                          "/examples/box_lift/box_lift_fv.xml --isometric 1 --at-reference --hold 0.025 "
                          "--threads 1 --quiet --out " + out;
  ASSERT_EQ(Shell(cmd + " > " + out + ".log 2>&1"), 0) << Slurp(out + ".log");
  const std::string summary = Slurp(out + "/summary.txt");
  EXPECT_EQ(summary.rfind("box_lift: completed", 0), 0u) << summary;
  EXPECT_NE(summary.find("force-velocity: Hill"), std::string::npos) << summary;
  // The deltoid's aponeurosis is a region of its own; every muscle reaches activation 1.
  std::ifstream csv(out + "/fiber_stretch.csv");
  std::string line;
  bool aponeurosis = false;
  while (std::getline(csv, line)) aponeurosis = aponeurosis || line.find(",deltoid_aponeurosis,") != std::string::npos;
  EXPECT_TRUE(aponeurosis) << "no deltoid_aponeurosis rows in fiber_stretch.csv";
  int full = 0;
  for (const auto& r : CsvRows(out + "/muscles.csv"))
    if (std::abs(std::stod(r.at(2)) - 1.0) < 1e-12) ++full;
  EXPECT_GE(full, 4) << "every muscle at full activation in the hold";
  // The last written state (box_lift_NNNNNN.vtu; the bones are box_lift_<bone>_NNNNNN.vtu).
  std::string last;
  for (const auto& f : fs::directory_iterator(out)) {
    const std::string n = f.path().filename().string();
    if (n.size() == std::string("box_lift_000000.vtu").size() && n.rfind("box_lift_", 0) == 0 && n > fs::path(last).filename().string())
      last = f.path().string();
  }
  ASSERT_FALSE(last.empty());
  const cosim::fem::io::VtuData v = cosim::fem::io::ReadVtuData(last);
  const auto* act = v.CellField("fiber_stress_active");
  ASSERT_NE(act, nullptr);
  double belly_max = 0, apo_max = 0;
  for (int e = 0; e < v.mesh.NumElements(); ++e) {
    const std::string& r = v.mesh.region_names[v.mesh.element_region[e]];
    if (r.size() > 6 && r.compare(r.size() - 6, 6, "_belly") == 0) belly_max = std::max(belly_max, act->values[e]);
    if (r == "deltoid_aponeurosis") apo_max = std::max(apo_max, std::abs(act->values[e]));
  }
  // tau_max 0.3 MPa at most times the eccentric plateau 1.5, over J ~ 1.
  EXPECT_GT(belly_max, 0.1) << last;
  EXPECT_LT(belly_max, 0.3 * 1.5 * 1.05) << last;
  EXPECT_EQ(apo_max, 0.0) << last;
}

// <skeleton coordinates="...">: a .mot of joint coordinates drives the skeleton without IK
// (here offsets from q_ref: glenohumeral elevation +0 to +6 deg), and <muscle paths> writes
// the skeleton's 1D via-point path lengths next to the FE MTU lengths (muscle_paths.csv).
// Checked against the file itself (ik.mot: the offsets, every other coordinate constant),
// against muscles.csv (the same FE length) and against the via-point polyline recomputed here
// from the .osim with the skeleton's forward kinematics at the ik.mot coordinates.
TEST(TrialCliTest, CoordinatesFileDrivesTheSkeletonAndThePathsAreWritten) {
  const cosim::test::ScratchDir scratch;
  const std::string src = COSIM_SOURCE_DIR;
  {
    std::ofstream mot(scratch / "elevate.mot");
    mot << "Coordinates\nversion=1\nnRows=3\nnColumns=2\ninDegrees=yes\nendheader\ntime\tshoulder_ele\n"
           "-0.1\t0\n0.05\t3\n0.2\t6\n";
  }
  std::string xml = Slurp(src + "/examples/abduction/abduction.xml");
  auto replace = [&](const std::string& a, const std::string& b) {
    const size_t at = xml.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    xml.replace(at, a.size(), b);
  };
  replace("../../models/", src + "/models/");
  replace("../../models/", src + "/models/");
  replace("../../models/", src + "/models/");
  replace("coordinates=\"abduction.mot\"", "coordinates=\"elevate.mot\" offset=\"true\"");
  replace("<cycle source=\"times\" start=\"0\" end=\"3.1\"", "<cycle source=\"times\" start=\"0\" end=\"0.05\"");
  replace("<output every=\"4\"", "<output every=\"1\"");
  std::ofstream(scratch / "t.xml") << xml;
  const std::string out = scratch / "run";
  const std::string cmd = std::string(COSIM_EXE) + " trial run " + scratch / "t.xml" + " --passive --threads 1 --quiet";
  ASSERT_EQ(Shell(cmd + " --out " + out + " > " + out + ".log 2>&1"), 0) << Slurp(out + ".log");

  // ik.mot: shoulder_ele follows the offsets; the others do not move.
  const cosim::mocap::Table ik = cosim::mocap::ReadSto(out + "/ik.mot");
  ASSERT_TRUE(ik.in_degrees);
  ASSERT_EQ(ik.NumRows(), 3);
  const int ele = ik.ColumnIndex("shoulder_ele");
  ASSERT_GE(ele, 0);
  EXPECT_NEAR(ik.data(1, ele) - ik.data(0, ele), 3.0, 1e-9);
  EXPECT_NEAR(ik.data(2, ele) - ik.data(0, ele), 6.0, 1e-9);
  for (int c = 0; c < ik.NumColumns(); ++c)
    if (c != ele) {
      EXPECT_EQ(ik.data(0, c), ik.data(2, c)) << ik.labels[c];
    }

  // The skeleton, to recompute the paths: forward kinematics at the coordinates of time t.
  const cosim::multibody::Model model =
      cosim::multibody::ReadOsim(src + "/models/shoulder/wu/Wu_Shoulder_Model_via_points.osim", false);
  const cosim::multibody::SkeletonSystem sys(model);
  // The skeleton interpolates ik.mot by natural cubic splines: through these collinear
  // samples (20 deg/s throughout) that is the straight line.
  auto coordinates_at = [&](double t) {
    Eigen::VectorXd q = sys.DefaultCoordinates();
    int r = t <= ik.time[1] ? 0 : 1;
    const double s = std::clamp((t - ik.time[r]) / (ik.time[r + 1] - ik.time[r]), 0.0, 1.0);
    for (int c = 0; c < ik.NumColumns(); ++c) {
      const int i = sys.CoordinateIndex(ik.labels[c]);
      EXPECT_GE(i, 0) << ik.labels[c];
      const double v = (1 - s) * ik.data(r, c) + s * ik.data(r + 1, c);
      q(i) = sys.coordinate(i).rotational ? v * M_PI / 180 : v;
    }
    return q;
  };
  auto path_mm = [&](const std::vector<std::string>& names, const Eigen::VectorXd& q) {
    const std::vector<Eigen::Isometry3d> X = sys.BodyPoses(q);
    double sum = 0;
    for (const std::string& n : names) {
      std::vector<Eigen::Vector3d> p;
      for (const auto& pt : model.path_points)
        if (pt.muscle == n) {
          const int b = model.BodyIndex(pt.body);
          p.push_back(b < 0 ? pt.location : Eigen::Vector3d(X[b] * pt.location));
        }
      EXPECT_GE(p.size(), 2u) << n;
      for (size_t k = 1; k < p.size(); ++k) sum += 1e3 * (p[k] - p[k - 1]).norm();
    }
    return sum / names.size();
  };
  const std::map<std::string, std::vector<std::string>> paths = {
      {"deltoid", {"DELT1", "DELT2", "DELT3"}}, {"supraspinatus", {"SUPSP"}},
      {"infraspinatus", {"INFSP"}}, {"subscapularis", {"SUBSC"}}};

  // muscles.csv: the FE length per (time, muscle).
  std::map<std::pair<std::string, std::string>, std::string> fe_length;
  for (const auto& r : CsvRows(out + "/muscles.csv")) fe_length[{r.at(0), r.at(1)}] = r.at(3);
  std::ifstream f(out + "/muscle_paths.csv");
  std::string line;
  int rows = 0;
  double moved = 0;
  std::map<std::string, double> first_path;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("time", 0) == 0) {
      EXPECT_EQ(line, "time,muscle,mtu_length,path_length,mtu_stretch,path_stretch");
      continue;
    }
    std::stringstream ss(line);
    std::string t, m, L, P, Ls, Ps;
    for (std::string* c : {&t, &m, &L, &P, &Ls, &Ps}) std::getline(ss, *c, ',');
    ASSERT_TRUE(paths.count(m)) << line;
    ++rows;
    EXPECT_EQ(L, (fe_length[{t, m}])) << "muscles.csv and muscle_paths.csv disagree at " << t << " " << m;
    const double expected = path_mm(paths.at(m), coordinates_at(std::stod(t)));
    EXPECT_NEAR(std::stod(P), expected, 1e-6 * expected) << line;
    if (!first_path.count(m)) first_path[m] = std::stod(P);
    moved = std::max(moved, std::abs(std::stod(P) - first_path[m]));
    // The stretch is over the path at q_ref (the file's first row: offset 0).
    EXPECT_NEAR(std::stod(Ps), expected / path_mm(paths.at(m), coordinates_at(-0.1)), 1e-9) << line;
  }
  EXPECT_EQ(rows, 4 * 3) << "the cycle's three output times (0, 0.025, 0.05 s), 4 muscles each";
  EXPECT_GT(moved, 0.1) << "3 deg of elevation moves some path by more than 0.1 mm";

  // --activation A: the same motion with every muscle at activation A in the cycle (ramped from
  // 0 over the positioning), not the EMG's.
  const std::string act = scratch / "act";
  ASSERT_EQ(Shell(std::string(COSIM_EXE) + " trial run " + scratch / "t.xml" + " --activation 0.1 --threads 1 --quiet --out " +
                  act + " > " + act + ".log 2>&1"),
            0)
      << Slurp(act + ".log");
  {
    int at = 0, rows_a = 0;
    for (const auto& r : CsvRows(act + "/muscles.csv")) {
      ++rows_a;
      at += std::stod(r.at(2)) == 0.1;
    }
    EXPECT_EQ(rows_a, 12);
    EXPECT_EQ(at, 12) << "every muscle at activation 0.1 at every output of the cycle";
  }
  EXPECT_EQ(Shell(cmd + " --activation 0.1 --out " + scratch / "x" + " > " + scratch / "x.log" + " 2>&1"), 2);
  EXPECT_NE(Slurp(scratch / "x.log").find("--activation A is a run of its own"), std::string::npos) << Slurp(scratch / "x.log");

  // A column that is no coordinate of the model: an error naming the file and the column.
  {
    std::ofstream mot(scratch / "elevate.mot");
    mot << "Coordinates\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\ntime\tshoulder_elevation\n"
           "-0.1\t0\n0.2\t6\n";
  }
  EXPECT_EQ(Shell(cmd + " --dry-run --out " + scratch / "bad" + " > " + scratch / "bad.log" + " 2>&1"), 1);
  EXPECT_NE(Slurp(scratch / "bad.log").find("elevate.mot: column 'shoulder_elevation' is not a coordinate of"),
            std::string::npos)
      << Slurp(scratch / "bad.log");
}
