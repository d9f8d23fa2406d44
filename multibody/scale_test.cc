// Scaling, marker placement and the .osim writer.
#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

#include <cmath>
#include <cstdio>

#include "multibody/scale.h"
#include "multibody/system.h"

namespace cosim::multibody {
namespace {

const std::string kData = std::string(COSIM_SOURCE_DIR) + "/multibody/testdata/";

TEST(Scale, RecoversKnownSegmentFactorsAndPlacesMarkers) {
  const Model generic = ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false);
  const std::map<std::string, Eigen::Vector3d> truth = {
      {"thorax", Eigen::Vector3d::Constant(1.08)}, {"clavicle", Eigen::Vector3d::Constant(0.95)},
      {"scapula", Eigen::Vector3d::Constant(1.05)}, {"humerus", Eigen::Vector3d::Constant(0.92)}};
  Model subject = ApplyScaleFactors(generic, truth);
  // Hand check of one scaled joint origin: SC joint in the thorax (file: 0.006325 0.00693 0.025465).
  EXPECT_NEAR(subject.joints[1].X_PF.translation().x(), 0.006325 * 1.08, 1e-15);
  // The subject's markers sit 1 cm off the generic ones on the scapula (placement must find them).
  subject.markers[subject.MarkerIndex("Acrom")].location += Eigen::Vector3d(0.0, 0.01, 0.0);
  SkeletonSystem subj(subject);
  Eigen::VectorXd q = subj.DefaultCoordinates();
  q[subj.CoordinateIndex("thorax_tx")] = 0.3;
  q[subj.CoordinateIndex("thorax_ty")] = 1.1;
  q[subj.CoordinateIndex("shoulder_ele")] = 0.3;
  mocap::MarkerTrajectories trial;
  for (const Marker& m : subject.markers) trial.names.push_back(m.name);
  for (int f = 0; f < 3; ++f) {
    trial.time_s.push_back(0.01 * f);
    trial.positions.push_back(subj.MarkerPositions(q));
  }
  ScaleOptions opt;  // automatic measurements: pairs of markers on each body
  const ScaleResult r = ScaleModel(generic, trial, opt);
  for (const auto& [body, s] : truth) {
    // Acrom moved: the scapula measurement includes it, so only the bodies without it are exact.
    if (body == "scapula") continue;
    EXPECT_LT((r.body_scale.at(body) - s).norm(), 1e-9) << body;
  }
  EXPECT_NEAR(r.body_scale.at("scapula").x(), 1.05, 0.05);
  double worst = 0;
  for (const auto& [n, e] : r.marker_error_after)
    if (!r.model.markers[r.model.MarkerIndex(n)].fixed) worst = std::max(worst, e);
  EXPECT_LT(worst, 1e-6);  // every non-fixed marker placed on its experimental position
  EXPECT_FALSE(r.ReportText().empty());
  std::printf("%s", r.ReportText().substr(0, 400).c_str());
}

TEST(OsimWriter, WrittenModelReadsBackWithIdenticalKinematics) {
  const cosim::test::ScratchDir scratch;
  for (const char* file : {"Wu_Shoulder_Model_via_points.osim", "subject1_abdbonepin.osim"}) {
    const Model m = ReadOsim(kData + file, false);
    const std::string out = scratch / (std::string("roundtrip_") + file);
    WriteOsim(m, out);
    const Model back = ReadOsim(out, false);
    ASSERT_EQ(back.markers.size(), m.markers.size());
    SkeletonSystem a(m), b(back);
    ASSERT_EQ(a.NumCoordinates(), b.NumCoordinates());
    Eigen::VectorXd q = a.DefaultCoordinates();
    for (int i = 0; i < q.size(); ++i) q[i] += 0.1 * std::sin(1.0 + i);
    const auto pa = a.MarkerPositions(q), pb = b.MarkerPositions(q);
    for (size_t k = 0; k < pa.size(); ++k) EXPECT_LT((pa[k] - pb[k]).norm(), 1e-12) << file << " " << k;
    for (int i = 0; i < a.NumCoordinates(); ++i) {
      EXPECT_EQ(a.coordinate(i).locked, b.coordinate(i).locked);
      EXPECT_EQ(a.coordinate(i).clamped, b.coordinate(i).clamped);
      EXPECT_DOUBLE_EQ(a.coordinate(i).range_max, b.coordinate(i).range_max);
    }
  }
}

}  // namespace
}  // namespace cosim::multibody
