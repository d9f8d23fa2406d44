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

// Synthetic Wu trial: known joint angles (120 frames at 100 Hz, every unlocked coordinate a
// sinusoid of 0.25 rad / 0.03 m at 0.4 + 0.07 i Hz inside its range, shoulder_ele + 0.8 rad
// away from gimbal lock) -> the 22 markers by forward kinematics.
struct WuSynthetic {
  SkeletonSystem sys{ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false)};
  static constexpr int kFrames = 120;
  static constexpr double kRate = 100.0;  // [Hz]
  Eigen::MatrixXd truth;                  // frames x coordinates [rad | m]
  std::vector<std::vector<Eigen::Vector3d>> clean;  // noise-free marker positions [m]
  WuSynthetic() {
    const int nc = sys.NumCoordinates();
    const Eigen::VectorXd q0 = sys.DefaultCoordinates();
    truth.resize(kFrames, nc);
    for (int f = 0; f < kFrames; ++f) {
      const double t = f / kRate;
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
      clean.push_back(sys.MarkerPositions(q));
    }
  }
  static bool Missing(int frame, int marker) { return frame % 10 == 3 && marker == 2; }  // now and then
  // The markers + Gaussian noise of `sigma_per_axis` [m] on each axis (drawn frame by frame,
  // marker by marker, x y z), with the missing samples NaN.
  mocap::MarkerTrajectories Noisy(double sigma_per_axis, std::mt19937& rng) const {
    std::normal_distribution<double> noise(0.0, sigma_per_axis);
    mocap::MarkerTrajectories trial;
    trial.rate_hz = kRate;
    for (const Marker& m : sys.model().markers) trial.names.push_back(m.name);
    for (int f = 0; f < kFrames; ++f) {
      trial.time_s.push_back(f / kRate);
      std::vector<Eigen::Vector3d> p = clean[f];
      for (auto& v : p) v += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      for (int k = 0; k < static_cast<int>(p.size()); ++k)
        if (Missing(f, k)) p[k] = Eigen::Vector3d::Constant(NAN);
      trial.positions.push_back(p);
    }
    return trial;
  }
  std::vector<int> RotationalCoordinates() const {
    std::vector<int> r;
    for (int i = 0; i < sys.NumCoordinates(); ++i)
      if (!sys.coordinate(i).locked && sys.coordinate(i).rotational) r.push_back(i);
    return r;
  }
};

// Per-coordinate error statistics of IK results against the truth, over frames (and
// Monte-Carlo repetitions): mean squared error and its standard error [rad^2].
struct ErrorStats {
  Eigen::VectorXd sum, sum_sq;
  int n = 0;
  explicit ErrorStats(int nc) : sum(Eigen::VectorXd::Zero(nc)), sum_sq(Eigen::VectorXd::Zero(nc)) {}
  void Add(const Eigen::MatrixXd& q, const Eigen::MatrixXd& truth) {
    for (int f = 0; f < q.rows(); ++f) {
      const Eigen::ArrayXd e2 = (q.row(f) - truth.row(f)).array().square();
      sum += e2.matrix();
      sum_sq += e2.square().matrix();
      ++n;
    }
  }
  double Mse(int i) const { return sum[i] / n; }
  double MseStandardError(int i) const {
    const double m = Mse(i);
    return std::sqrt(std::max(0.0, sum_sq[i] / n - m * m) / n);
  }
  double RmsDeg(int i) const { return std::sqrt(Mse(i)) * kDeg; }
};

// Runs IK on one noisy realization (seed 7) and prints and returns the RMS angle error over
// all frames and rotational, unlocked coordinates [deg].
double WuSyntheticRecoveryRms(double noise_sigma_per_axis, const IkOptions& options = {}) {
  const WuSynthetic syn;
  const SkeletonSystem& sys = syn.sys;
  std::mt19937 rng(7);
  const mocap::MarkerTrajectories trial = syn.Noisy(noise_sigma_per_axis, rng);
  IkOptions opt = options;
  opt.initial_coordinates = syn.truth.row(0).transpose();
  const IkResult r = SolveIk(sys, trial, opt);
  const int frames = WuSynthetic::kFrames;
  EXPECT_EQ(r.q.rows(), frames);
  EXPECT_EQ(r.markers_observed[3], 21);  // the NaN marker was skipped
  EXPECT_EQ(r.markers_observed[4], 22);
  EXPECT_TRUE(r.warnings.empty());
  ErrorStats st(sys.NumCoordinates());
  st.Add(r.q, syn.truth);
  double sum = 0;
  int n = 0;
  std::printf("  noise sigma %.2f mm per axis (%.2f mm RMS 3-D)%s:\n", noise_sigma_per_axis * 1e3,
              noise_sigma_per_axis * std::sqrt(3.0) * 1e3,
              options.marker_lowpass_hz > 0 ? (", markers low-passed at " + std::to_string(options.marker_lowpass_hz) + " Hz").c_str() : ", per-frame IK");
  for (int i : syn.RotationalCoordinates()) {
    std::printf("    %-22s RMS %.3f deg\n", sys.coordinate_names()[i].c_str(), st.RmsDeg(i));
    sum += st.Mse(i);
    ++n;
  }
  const double overall = std::sqrt(sum / n) * kDeg;
  double marker_rms = 0;
  for (double e : r.rms_error) marker_rms += e * e / frames;
  std::printf("    overall RMS over %d rotational coordinates: %.3f deg; marker RMS %.2f mm\n", n, overall,
              std::sqrt(marker_rms) * 1e3);
  return overall;
}

// Cramer-Rao (= Gauss-Markov, the noise being Gaussian and the estimator least squares)
// bound of per-frame marker IK: covariance sigma^2 (J^T J)^-1 with J = d(marker positions) /
// d(unlocked coordinates) at the true pose (central finite differences of forward
// kinematics, independent of the IK code), over the markers observed in that frame.
// Returns, per coordinate, the bound on the mean squared error over the frames [rad^2 | m^2].
Eigen::VectorXd CramerRaoMse(const WuSynthetic& syn, double sigma_per_axis) {
  const SkeletonSystem& sys = syn.sys;
  const int nc = sys.NumCoordinates();
  std::vector<int> free;
  for (int i = 0; i < nc; ++i)
    if (!sys.coordinate(i).locked) free.push_back(i);
  const int nf = static_cast<int>(free.size());
  const int nm = static_cast<int>(sys.model().markers.size());
  Eigen::VectorXd mse = Eigen::VectorXd::Zero(nc);
  const double h = 1e-6;  // [rad | m]
  for (int f = 0; f < WuSynthetic::kFrames; ++f) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * nm, nf);
    for (int j = 0; j < nf; ++j) {
      Eigen::VectorXd qp = syn.truth.row(f).transpose(), qm = qp;
      qp[free[j]] += h;
      qm[free[j]] -= h;
      const auto pp = sys.MarkerPositions(qp), pm = sys.MarkerPositions(qm);
      for (int k = 0; k < nm; ++k)
        if (!WuSynthetic::Missing(f, k)) J.block<3, 1>(3 * k, j) = (pp[k] - pm[k]) / (2 * h);
    }
    const Eigen::MatrixXd cov = sigma_per_axis * sigma_per_axis * (J.transpose() * J).inverse();
    for (int j = 0; j < nf; ++j) mse[free[j]] += cov(j, j) / WuSynthetic::kFrames;
  }
  return mse;
}

TEST(InverseKinematics, RecoversKnownWuAnglesExactlyWithoutNoise) {
  // Solver converges to the truth (0.09 deg with the Assembler alone, which stops at its
  // tolerance; < 0.001 deg with the Gauss-Newton predictor).
  EXPECT_LT(WuSyntheticRecoveryRms(0.0), 0.01);
}

// Reading "2 mm" as 2 mm RMS 3-D marker error (sigma 2/sqrt(3) mm per axis): per-frame IK.
TEST(InverseKinematics, RecoversKnownWuAnglesFromNoisyMarkersBelowOneDegree) {
  EXPECT_LT(WuSyntheticRecoveryRms(0.002 / std::sqrt(3.0)), 1.0);
}

// Per-frame least-squares IK is efficient: with sigma = 2 mm per axis, its error per
// coordinate equals the Cramer-Rao bound to within Monte-Carlo error (5 noise realizations
// x 120 frames; |MSE - bound| < 4 standard errors of the MSE). The bound itself, pooled over
// the 13 rotational coordinates, is above 1 deg: no per-frame estimator from these 22
// markers reaches the 1 deg target under this reading of "2 mm" (see the test below for
// the low-pass option).
TEST(InverseKinematics, PerFrameIkErrorIsTheCramerRaoBoundForTwoMillimetresPerAxis) {
  const WuSynthetic syn;
  const double sigma = 0.002;  // [m] per axis
  const Eigen::VectorXd bound = CramerRaoMse(syn, sigma);
  ErrorStats st(syn.sys.NumCoordinates());
  std::mt19937 rng(2024);
  IkOptions opt;
  opt.initial_coordinates = syn.truth.row(0).transpose();
  for (int rep = 0; rep < 5; ++rep) st.Add(SolveIk(syn.sys, syn.Noisy(sigma, rng), opt).q, syn.truth);
  double pooled_bound = 0, pooled = 0;
  const std::vector<int> rot = syn.RotationalCoordinates();
  std::printf("  sigma 2 mm per axis, %d samples per coordinate:\n", st.n);
  std::printf("    %-22s %10s %10s %8s\n", "coordinate", "CRLB", "achieved", "z");
  for (int i : rot) {
    const double z = (st.Mse(i) - bound[i]) / st.MseStandardError(i);
    std::printf("    %-22s %6.3f deg %6.3f deg %+8.2f\n", syn.sys.coordinate_names()[i].c_str(),
                std::sqrt(bound[i]) * kDeg, st.RmsDeg(i), z);
    EXPECT_LT(std::abs(z), 4.0) << syn.sys.coordinate_names()[i];
    pooled_bound += bound[i] / rot.size();
    pooled += st.Mse(i) / rot.size();
  }
  std::printf("    pooled over %zu rotational coordinates: CRLB %.3f deg, achieved %.3f deg\n", rot.size(),
              std::sqrt(pooled_bound) * kDeg, std::sqrt(pooled) * kDeg);
  const Eigen::VectorXd bound_3d = CramerRaoMse(syn, sigma / std::sqrt(3.0));
  double pooled_3d = 0;
  for (int i : rot) pooled_3d += bound_3d[i] / rot.size();
  std::printf("    (2 mm RMS 3-D reading: pooled CRLB %.3f deg)\n", std::sqrt(pooled_3d) * kDeg);
  EXPECT_GT(std::sqrt(pooled_bound) * kDeg, 1.0);  // the statement above
}

// Reading "2 mm" as sigma = 2 mm per axis: per-frame IK is at the Cramer-Rao bound, above
// 1 deg (test above). With the markers low-passed at 6 Hz before IK
// (IkOptions::marker_lowpass_hz, off by default), the usual preprocessing, the noise above
// 6 Hz is removed. The synthetic motion (0.4-1.5 Hz) is attenuated by < 0.5 % in amplitude;
// that bias, with the filter's edge effects (up to 0.3 deg in the first and last 10 frames),
// is measured on the noise-free markers and is part of the error with noise.
TEST(InverseKinematics, RecoversKnownWuAnglesBelowOneDegreeWithTwoMillimetresPerAxisAnd6HzLowPass) {
  IkOptions lowpass;
  lowpass.marker_lowpass_hz = 6.0;
  const double per_frame = WuSyntheticRecoveryRms(0.002);
  const double bias = WuSyntheticRecoveryRms(0.0, lowpass);
  const double filtered = WuSyntheticRecoveryRms(0.002, lowpass);
  const double filtered_3d = WuSyntheticRecoveryRms(0.002 / std::sqrt(3.0), lowpass);
  std::printf("  overall RMS: sigma 2 mm/axis per-frame %.3f deg, 6 Hz low-pass %.3f deg (filter bias %.3f deg); "
              "2 mm RMS 3-D with low-pass %.3f deg\n", per_frame, filtered, bias, filtered_3d);
  EXPECT_GT(per_frame, 1.0);   // consistent with the bound
  EXPECT_LT(bias, 0.1);        // the filter barely touches the motion itself
  EXPECT_LT(filtered, 1.0);    // the target, under this reading, with the filter
  EXPECT_LT(filtered_3d, filtered);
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
