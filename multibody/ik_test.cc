// Inverse kinematics: synthetic recovery on the Wu model and comparison with OpenSim's
// own IK result for the bone-pin shoulder abduction trial.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "mocap/sto.h"
#include "mocap/trc.h"
#include "multibody/ik.h"

namespace cosim::multibody {
namespace {

const std::string kData = std::string(COSIM_SOURCE_DIR) + "/multibody/testdata/";
constexpr double kDeg = 180.0 / M_PI;

// Known joint angles -> markers by forward kinematics (+ noise, seed 7) -> IK. Returns the
// RMS angle error over all frames and rotational, unlocked coordinates [deg].
double WuSyntheticRecoveryRms(double noise_sigma_per_axis) {
  SkeletonSystem sys(ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false));
  const int nc = sys.NumCoordinates();
  const Eigen::VectorXd q0 = sys.DefaultCoordinates();
  const int frames = 120;
  const double rate = 100.0;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, noise_sigma_per_axis);  // [m]
  mocap::MarkerTrajectories trial;
  trial.rate_hz = rate;
  for (const Marker& m : sys.model().markers) trial.names.push_back(m.name);
  Eigen::MatrixXd truth(frames, nc);
  for (int f = 0; f < frames; ++f) {
    const double t = f / rate;
    Eigen::VectorXd q = q0;
    for (int i = 0; i < nc; ++i) {
      const Coordinate& c = sys.coordinate(i);
      if (c.locked) continue;
      const double amp = c.rotational ? 0.25 : 0.03;  // [rad] / [m]
      // Centre the motion inside the coordinate's range (clamped coordinates are restricted).
      const double centre = std::clamp(q0[i], c.range_min + amp + 0.05, c.range_max - amp - 0.05);
      q[i] = centre + amp * std::sin(2 * M_PI * (0.4 + 0.07 * i) * t + 0.9 * i);
    }
    q[sys.CoordinateIndex("shoulder_ele")] += 0.8;  // away from the gimbal-lock pose
    truth.row(f) = q.transpose();
    trial.time_s.push_back(t);
    std::vector<Eigen::Vector3d> p = sys.MarkerPositions(q);
    for (auto& v : p) v += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (f % 10 == 3) p[2] = Eigen::Vector3d::Constant(NAN);  // a missing marker now and then
    trial.positions.push_back(p);
  }
  IkOptions opt;
  opt.initial_coordinates = truth.row(0).transpose();
  const IkResult r = SolveIk(sys, trial, opt);
  EXPECT_EQ(r.q.rows(), frames);
  EXPECT_EQ(r.markers_observed[3], 21);  // the NaN marker was skipped
  EXPECT_EQ(r.markers_observed[4], 22);
  EXPECT_TRUE(r.warnings.empty());
  double sum = 0;
  int n = 0;
  std::printf("  noise sigma %.2f mm per axis:\n", noise_sigma_per_axis * 1e3);
  for (int i = 0; i < nc; ++i) {
    if (sys.coordinate(i).locked || !sys.coordinate(i).rotational) continue;
    const double rms = std::sqrt((r.q.col(i) - truth.col(i)).squaredNorm() / frames) * kDeg;
    std::printf("    %-22s RMS %.3f deg\n", sys.coordinate_names()[i].c_str(), rms);
    sum += rms * rms;
    ++n;
  }
  const double overall = std::sqrt(sum / n);
  double marker_rms = 0;
  for (double e : r.rms_error) marker_rms += e * e / frames;
  std::printf("    overall RMS over %d rotational coordinates: %.3f deg; marker RMS %.2f mm\n", n, overall,
              std::sqrt(marker_rms) * 1e3);
  return overall;
}

TEST(InverseKinematics, RecoversKnownWuAnglesExactlyWithoutNoise) {
  // Solver converges to the truth (0.09 deg with the Assembler alone, which stops at its
  // tolerance; < 0.001 deg with the Gauss-Newton predictor).
  EXPECT_LT(WuSyntheticRecoveryRms(0.0), 0.01);
}

// 2 mm RMS 3-D marker noise (sigma 2/sqrt(3) mm per axis).
TEST(InverseKinematics, RecoversKnownWuAnglesFromNoisyMarkersBelowOneDegree) {
  EXPECT_LT(WuSyntheticRecoveryRms(0.002 / std::sqrt(3.0)), 1.0);
}

TEST(InverseKinematics, BonePinAbductionMatchesOpenSimResult) {
  SkeletonSystem sys(ReadOsim(kData + "subject1_abdbonepin.osim", false));
  const mocap::MarkerTrajectories trial = mocap::ReadTrc(kData + "abdbonepin_every5th.trc");
  IkOptions opt = ReadIkSetup(kData + "setup_ik_abdbonepin.xml");
  EXPECT_EQ(opt.marker_weights.at("ijc"), 0.0);  // apply=false
  const IkResult r = SolveIk(sys, trial, opt);
  const mocap::Table ref = mocap::ReadSto(kData + "std_subject1_abdbonepin_IK_every5th.mot");
  ASSERT_EQ(static_cast<int>(r.time.size()), ref.NumRows());
  const mocap::Table ours = r.CoordinatesTable();
  double worst = 0;
  for (int c = 0; c < ours.NumColumns(); ++c) {
    const int rc = ref.ColumnIndex(ours.labels[c]);
    ASSERT_GE(rc, 0) << ours.labels[c];
    const int ci = sys.CoordinateIndex(ours.labels[c]);
    if (sys.coordinate(ci).locked) continue;
    double s = 0;
    for (int f = 0; f < ref.NumRows(); ++f) {
      EXPECT_NEAR(ref.time[f], ours.time[f], 1e-9);
      const double d = ours.data(f, c) - ref.data(f, rc);
      s += d * d;
    }
    const double rms = std::sqrt(s / ref.NumRows());
    std::printf("  %-22s RMS difference to OpenSim %.4f %s\n", ours.labels[c].c_str(), rms,
                sys.coordinate(ci).rotational ? "deg" : "m");
    if (sys.coordinate(ci).rotational) worst = std::max(worst, rms);
    else EXPECT_LT(rms, 0.001);
  }
  std::printf("  worst rotational RMS difference: %.4f deg\n", worst);
  EXPECT_LT(worst, 0.2);  // OpenSim's own regression tolerance for this trial
  double mean_rms = 0;
  for (double e : r.rms_error) mean_rms += e / r.rms_error.size();
  std::printf("  mean marker RMS error %.2f mm\n", mean_rms * 1e3);
  for (double e : r.constraint_error) EXPECT_LT(e, 1e-6);  // AC point constraint [m]
}

// Weighted IK objective, computed independently of the solver from forward kinematics:
// sum_i w_i |x_i(q) - o_i|^2 / (2 sum_i w_i) + constraint_weight |p1(q) - p2(q)|^2 / 2 [m^2].
double IkObjective(const SkeletonSystem& sys, const mocap::MarkerTrajectories& trial, int frame,
                   const IkOptions& opt, const Eigen::VectorXd& q) {
  const Model& m = sys.model();
  const std::vector<Eigen::Vector3d> x = sys.MarkerPositions(q);
  double num = 0, den = 0;
  for (size_t t = 0; t < trial.names.size(); ++t) {
    const int k = m.MarkerIndex(trial.names[t]);
    const Eigen::Vector3d& o = trial.positions[frame][t];
    if (k < 0 || !o.allFinite()) continue;
    const auto it = opt.marker_weights.find(trial.names[t]);
    const double w = it == opt.marker_weights.end() ? opt.default_weight : it->second;
    num += w * (x[k] - o).squaredNorm();
    den += w;
  }
  const std::vector<Eigen::Isometry3d> X = sys.BodyPoses(q);
  double c = 0;
  for (const PointConstraint& pc : m.point_constraints)
    c += (X[m.BodyIndex(pc.body_1)] * pc.location_1 - X[m.BodyIndex(pc.body_2)] * pc.location_2).squaredNorm();
  return 0.5 * num / den + 0.5 * opt.constraint_weight * c;
}

// The Gauss-Newton predictor minimizes the Assembler's own objective: on the bone-pin trial
// (stiff point-constraint penalty) the Assembler accepts the predicted point without
// iterating (one gradient evaluation) in every frame, and the objective there is never
// larger than where the Assembler alone stops (it stops at its convergence tolerance, which
// on this trial leaves ~0.1 deg in weakly observed coordinates).
TEST(InverseKinematics, GaussNewtonPredictionIsAcceptedByTheAssemblerAndIsNoWorse) {
  SkeletonSystem sys(ReadOsim(kData + "subject1_abdbonepin.osim", false));
  mocap::MarkerTrajectories trial = mocap::ReadTrc(kData + "abdbonepin_every5th.trc");
  const int frames = 120;  // the first 6 s (the Assembler alone takes ~3 ms per frame)
  IkOptions opt = ReadIkSetup(kData + "setup_ik_abdbonepin.xml");
  InverseKinematics with(sys, trial.names, opt);
  IkOptions alone = opt;
  alone.gauss_newton_predictor = false;
  InverseKinematics without(sys, trial.names, alone);
  double worst = 0, worst_rel = -1, total_without = 0;
  std::string worst_name;
  int accepted = 0;
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd a = with.SolveFrame(trial.time_s[f], trial.positions[f]);
    accepted += with.last_gradient_evaluations() == 1;
    const Eigen::VectorXd b = without.SolveFrame(trial.time_s[f], trial.positions[f]);
    total_without += without.last_gradient_evaluations();
    for (int i = 0; i < sys.NumCoordinates(); ++i)
      if (sys.coordinate(i).rotational && std::abs(a[i] - b[i]) * kDeg > worst) {
        worst = std::abs(a[i] - b[i]) * kDeg;
        worst_name = sys.coordinate_names()[i];
      }
    const double fa = IkObjective(sys, trial, f, opt, a), fb = IkObjective(sys, trial, f, opt, b);
    worst_rel = std::max(worst_rel, (fa - fb) / fb);
    EXPECT_LE(fa, fb * (1 + 1e-9)) << "frame " << f;
  }
  std::printf("  predictor accepted at once in %d of %d frames; Assembler alone: %.1f gradient evaluations/frame\n",
              accepted, frames, total_without / frames);
  std::printf("  largest coordinate difference %.4f deg (%s); objective change (with - alone)/alone at most %.3g\n",
              worst, worst_name.c_str(), worst_rel);
  EXPECT_EQ(accepted, frames);
}

// Truth outside a clamped coordinate's range (elbow hyper-extended): the result stays in
// the range, and locked coordinates stay at their defaults.
TEST(InverseKinematics, ClampedRangesAndLocksAreHonoured) {
  SkeletonSystem sys(ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false));
  const int elbow = sys.CoordinateIndex("elbow_flexion");
  const int sc3 = sys.CoordinateIndex("sternoclavicular_r3");
  ASSERT_TRUE(sys.coordinate(elbow).clamped);
  ASSERT_TRUE(sys.coordinate(sc3).locked);
  mocap::MarkerTrajectories trial;
  for (const Marker& m : sys.model().markers) trial.names.push_back(m.name);
  Eigen::VectorXd q = sys.DefaultCoordinates();
  q[sys.CoordinateIndex("shoulder_ele")] = 0.8;
  for (int f = 0; f < 20; ++f) {
    q[elbow] = 0.3 - 0.04 * f;  // goes down to -0.46 rad, below the range minimum 0
    trial.time_s.push_back(0.01 * f);
    trial.positions.push_back(sys.MarkerPositions(q));
  }
  IkOptions opt;
  const IkResult r = SolveIk(sys, trial, opt);
  for (int f = 0; f < 20; ++f) {
    EXPECT_GE(r.q(f, elbow), sys.coordinate(elbow).range_min - 1e-9) << f;
    EXPECT_EQ(r.q(f, sc3), sys.coordinate(sc3).default_value);
  }
  EXPECT_NEAR(r.q(0, elbow), 0.3, 1e-3);  // inside the range it is recovered
  EXPECT_NEAR(r.q(19, elbow), 0.0, 1e-3);  // outside it sits on the bound
  opt.restrict_clamped_to_range = false;
  const IkResult free = SolveIk(sys, trial, opt);
  EXPECT_NEAR(free.q(19, elbow), 0.3 - 0.04 * 19, 1e-3);
}

TEST(InverseKinematics, TooFewMatchingMarkersIsAClearError) {
  SkeletonSystem sys(ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false));
  mocap::MarkerTrajectories trial;
  trial.names = {"STER", "nope1", "nope2"};
  trial.time_s = {0.0};
  trial.positions = {{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  try {
    SolveIk(sys, trial, IkOptions{});
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("only 1 trial markers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::multibody
