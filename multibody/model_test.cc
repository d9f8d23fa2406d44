// Model reading and forward kinematics of the Simbody system, checked against an
// independent transform-chain calculation written here from the file's numbers.
#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

#include <cmath>
#include <fstream>
#include <map>

#include "multibody/model.h"
#include "multibody/system.h"

namespace cosim::multibody {
namespace {

const std::string kData = std::string(COSIM_SOURCE_DIR) + "/multibody/testdata/";

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Eigen::Isometry3d Iso(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Eigen::Matrix3d Xyz(double a, double b, double c) {
  return Rot(Eigen::Vector3d::UnitX(), a) * Rot(Eigen::Vector3d::UnitY(), b) *
         Rot(Eigen::Vector3d::UnitZ(), c);
}

// Hand-written chain of Wu_Shoulder_Model_via_points.osim (numbers copied from the file):
// ground_thorax, SCJ, ACJ, GHJ. Returns ground positions of a few markers.
std::map<std::string, Eigen::Vector3d> WuMarkersByHand(const std::map<std::string, double>& q) {
  const Eigen::Vector3d X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  const Eigen::Isometry3d X_GT =
      Iso(Rot(Z, q.at("thorax_tilt")) * Rot(X, q.at("thorax_list")) * Rot(Y, q.at("thorax_rotation")),
          Eigen::Vector3d(q.at("thorax_tx"), q.at("thorax_ty"), q.at("thorax_tz")));
  const Eigen::Isometry3d X_GC =
      X_GT * Iso(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.006325, 0.00693, 0.025465)) *
      Iso(Rot(Eigen::Vector3d(0.015299995323, 0.98929869757099997, -0.14509995564299999),
              q.at("sternoclavicular_r1")) *
              Rot(Eigen::Vector3d(-0.994472543667, 0, -0.10499695182), q.at("sternoclavicular_r2")) *
              Rot(Eigen::Vector3d(-0.103812017405, 0.14541602438000001, 0.98390916496199998),
                  q.at("sternoclavicular_r3")),
          Eigen::Vector3d::Zero());
  const Eigen::Isometry3d X_CF = Iso(Xyz(-0.52, 0.52, 0), Eigen::Vector3d(-0.01433, 0.02007, 0.135535));
  const Eigen::Isometry3d X_SM = Iso(Xyz(-0.52, 0.52, 0), Eigen::Vector3d::Zero());
  const Eigen::Isometry3d X_GS =
      X_GC * X_CF *
      Iso(Rot(Z, q.at("Acromioclavicular_r1")) * Rot(Y, q.at("Acromioclavicular_r2")) *
              Rot(-X, q.at("Acromioclavicular_r3")),
          Eigen::Vector3d::Zero()) *
      X_SM.inverse();
  const Eigen::Isometry3d X_GH =
      X_GS * Iso(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.00955, -0.034, 0.009)) *
      Iso(Rot(Eigen::Vector3d(0.0001, 1, 0.0001), q.at("shoulder_plane")) * Rot(Z, q.at("shoulder_ele")) *
              Rot(Y, q.at("shoulder_rotation")),
          Eigen::Vector3d::Zero());
  return {
      {"STER", X_GT * Eigen::Vector3d(0.02, 0, 0)},
      {"CLAV_AC", X_GC * Eigen::Vector3d(-0.007596920754771295, 0.020027095508203765, 0.11334283326876311)},
      {"Acrom", X_GS * Eigen::Vector3d(-0.0117397, 0.0154095, -0.001193)},
      {"SCAP_IA", X_GS * Eigen::Vector3d(-0.126717, -0.125, -0.077119599999999996)},
      {"EPICl", X_GH * Eigen::Vector3d(-0.0094649399999999998, -0.27348699999999998, 0.0307692)},
      {"DELT", X_GH * Eigen::Vector3d(0.0050001067123125733, -0.10453396465085869, 0.016080804899861412)},
  };
}

TEST(OsimReader, WuShoulderModelHasTheShoulderJointsAndMarkers) {
  const Model m = ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false);
  EXPECT_EQ(m.bodies.size(), 7u);
  EXPECT_EQ(m.markers.size(), 22u);
  ASSERT_NE(m.FindCoordinate("sternoclavicular_r1"), nullptr);
  EXPECT_TRUE(m.FindCoordinate("sternoclavicular_r3")->locked);  // SC is 2-DOF
  EXPECT_FALSE(m.FindCoordinate("sternoclavicular_r2")->locked);
  EXPECT_NEAR(m.FindCoordinate("shoulder_plane")->default_value, -1.5708, 1e-12);
  EXPECT_FALSE(m.FindCoordinate("thorax_tx")->rotational);
  EXPECT_TRUE(m.FindCoordinate("Acromioclavicular_r3")->rotational);
  EXPECT_EQ(m.path_points.size(), 105u);
  EXPECT_FALSE(m.ignored.empty());  // muscles and wrap objects are reported
  EXPECT_NE(m.IgnoredWarning().find("WrapCylinder"), std::string::npos);
  EXPECT_EQ(m.bodies[m.BodyIndex("thorax")].mesh_files.front(), "thorax.vtp");
  EXPECT_DOUBLE_EQ(m.bodies[m.BodyIndex("thorax")].mass, 20.0);
}

TEST(SkeletonSystem, WuMarkersMatchHandWrittenChainAtDefaultAndSetPoses) {
  SkeletonSystem sys(ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false));
  ASSERT_EQ(sys.NumCoordinates(), 17);
  std::vector<std::map<std::string, double>> poses;
  std::map<std::string, double> def;
  for (int i = 0; i < sys.NumCoordinates(); ++i) def[sys.coordinate_names()[i]] = sys.coordinate(i).default_value;
  poses.push_back(def);
  const double sets[3][15] = {
      {0.1, -0.2, 0.3, 0.05, 1.2, -0.1, 0.3, -0.2, 0.0, 0.2, -0.3, 0.4, -1.0, 0.8, 0.5},
      {-0.3, 0.25, -0.6, -0.2, 0.9, 0.3, -0.4, 0.35, 0.1, -0.5, 0.2, -0.25, 0.3, 1.6, -0.7},
      {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.7, 0.6, 0.0, 0.9, 0.8, -0.6, 1.2, 2.2, 1.4}};
  const char* names[15] = {"thorax_tilt", "thorax_list", "thorax_rotation", "thorax_tx", "thorax_ty",
                           "thorax_tz", "sternoclavicular_r1", "sternoclavicular_r2", "sternoclavicular_r3",
                           "Acromioclavicular_r1", "Acromioclavicular_r2", "Acromioclavicular_r3",
                           "shoulder_plane", "shoulder_ele", "shoulder_rotation"};
  for (const auto& set : sets) {
    auto p = def;
    for (int k = 0; k < 15; ++k) p[names[k]] = set[k];
    poses.push_back(p);
  }
  for (const auto& pose : poses) {
    Eigen::VectorXd q(sys.NumCoordinates());
    for (int i = 0; i < sys.NumCoordinates(); ++i) q[i] = pose.at(sys.coordinate_names()[i]);
    const auto model_markers = sys.MarkerPositions(q);
    for (const auto& [name, expected] : WuMarkersByHand(pose)) {
      const int k = sys.model().MarkerIndex(name);
      ASSERT_GE(k, 0) << name;
      EXPECT_LT((model_markers[k] - expected).norm(), 1e-12) << name;
    }
  }
}

TEST(OsimReader, OpenSim3LayoutWithScapulothoracicJointAndPointConstraint) {
  const Model m = ReadOsim(kData + "subject1_abdbonepin.osim", false);
  EXPECT_EQ(m.bodies.size(), 7u);  // thorax clavicle scapula humerus ulna radius hand
  ASSERT_EQ(m.joints.size(), 7u);
  const Joint* st = nullptr;
  for (const Joint& j : m.joints)
    if (j.type == JointType::kScapulothoracic) st = &j;
  ASSERT_NE(st, nullptr);
  EXPECT_EQ(st->coordinates.size(), 4u);
  EXPECT_NEAR(st->ellipsoid_radii.y(), 0.1663947, 1e-12);
  EXPECT_NEAR(st->winging_direction, 0.2873, 1e-12);
  ASSERT_EQ(m.point_constraints.size(), 1u);
  EXPECT_EQ(m.point_constraints[0].body_2, "scapula");
  EXPECT_EQ(m.markers.size(), 11u);
  EXPECT_TRUE(m.FindCoordinate("elbow_flexion")->locked);
  EXPECT_TRUE(m.FindCoordinate("scapula_abduction")->clamped);
  // The clavicle's third rotation axis is a constant: the joint has 2 coordinates.
  EXPECT_EQ(m.joints[1].coordinates.size(), 2u);
  SkeletonSystem sys(m);
  EXPECT_EQ(sys.NumCoordinates(), 17);
}

TEST(ScalarFunction, NaturalSplineInterpolatesKnotsAndDerivativesMatchFiniteDifferences) {
  ScalarFunction f;
  f.kind = ScalarFunction::Kind::kNaturalCubicSpline;
  f.x = {-1.0, -0.2, 0.5, 1.3, 2.0};
  f.y = {0.3, -0.1, 0.8, 0.2, 0.4};
  f.Prepare("test");
  for (size_t i = 0; i < f.x.size(); ++i) EXPECT_NEAR(f.Eval(f.x[i]), f.y[i], 1e-14);
  EXPECT_NEAR(f.Eval(-1.0, 2), 0.0, 1e-12);  // natural end condition
  const double h = 1e-6;
  for (double x : {-1.5, -0.7, 0.1, 0.9, 1.7, 2.4}) {
    EXPECT_NEAR(f.Eval(x, 1), (f.Eval(x + h) - f.Eval(x - h)) / (2 * h), 1e-7) << x;
    EXPECT_NEAR(f.Eval(x, 2), (f.Eval(x + h, 1) - f.Eval(x - h, 1)) / (2 * h), 1e-6) << x;
  }
  ScalarFunction p;
  p.kind = ScalarFunction::Kind::kPolynomial;
  p.coefficients = {2.0, -1.0, 0.5, 3.0};  // 2x^3 - x^2 + 0.5x + 3
  p.Prepare("poly");
  EXPECT_NEAR(p.Eval(1.5), 2 * 3.375 - 2.25 + 0.75 + 3, 1e-12);
  EXPECT_NEAR(p.Eval(1.5, 1), 6 * 2.25 - 3 + 0.5, 1e-12);
  EXPECT_NEAR(p.Eval(1.5, 2), 12 * 1.5 - 2, 1e-12);
}

TEST(OsimReader, BadInputNamesFileAndLine) {
  try {
    ParseOsim("<OpenSimDocument Version=\"40000\"><Model name=\"m\"><BodySet><objects>\n"
              "<Body name=\"b\"><mass>abc</mass></Body></objects></BodySet></Model></OpenSimDocument>",
              "bad.osim", false);
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.osim:2"), std::string::npos) << w;
    EXPECT_NE(w.find("abc"), std::string::npos) << w;
  }
  EXPECT_THROW(ParseOsim("<notxml", "x.osim", false), ModelError);
  EXPECT_THROW(ReadOsim("/nonexistent/model.osim", false), ModelError);
}

// A joint loop, a link with two parents or a link that is its own parent is an
// error naming the joint and its line, checked before urdfdom (which leaks the
// links of a loop; found by fuzz/urdf_fuzz.cc).
TEST(UrdfReader, JointsThatAreNotATreeAreErrors) {
  const cosim::test::ScratchDir scratch;
  const std::string head = R"(<?xml version="1.0"?>
<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
)";
  auto error_of = [&](const std::string& joint) {
    const std::string path = scratch / "r.urdf";
    std::ofstream(path) << head << joint << "</robot>\n";
    try {
      ReadUrdf(path, false);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string loop = error_of(R"(  <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="j3" type="fixed"><parent link="c"/><child link="a"/></joint>
)");
  EXPECT_NE(loop.find("loop"), std::string::npos) << loop;
  const std::string two = error_of(R"(  <joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint>
)");
  EXPECT_NE(two.find("r.urdf:5: joint 'j2'"), std::string::npos) << two;
  EXPECT_NE(two.find("already the child"), std::string::npos) << two;
  const std::string self = error_of(R"(  <joint name="j2" type="fixed"><parent link="c"/><child link="c"/></joint>
)");
  EXPECT_NE(self.find("its own parent"), std::string::npos) << self;
}

TEST(UrdfReader, TwoLinkArmForwardKinematicsMatchesClosedForm) {
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "two_link.urdf";
  std::ofstream(path) << R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";
  Model m = ReadUrdf(path, false);
  m.markers.push_back({"tip", "fore", Eigen::Vector3d(0.25, 0, 0), false});
  SkeletonSystem sys(m);
  ASSERT_EQ(sys.NumCoordinates(), 2);
  Eigen::VectorXd q(2);
  q << 0.4, -0.9;
  const Eigen::Vector3d tip = sys.MarkerPositions(q)[0];
  const Eigen::Vector3d expected(0.3 * std::cos(0.4) + 0.25 * std::cos(0.4 - 0.9),
                                 0.3 * std::sin(0.4) + 0.25 * std::sin(0.4 - 0.9), 1.0);
  EXPECT_LT((tip - expected).norm(), 1e-12);
  EXPECT_TRUE(sys.coordinate(0).clamped);
  EXPECT_DOUBLE_EQ(sys.coordinate(0).range_max, 3.0);
}

}  // namespace
}  // namespace cosim::multibody
