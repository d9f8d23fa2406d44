// The trial file parser, glob patterns and MTU selection (coupling/trial_file.h,
// coupling/muscle_lines.h). The shipped example trials must parse.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "coupling/muscle_lines.h"
#include "coupling/trial_file.h"
#include "fem/io/problem_error.h"
#include "fem/mesh_gen.h"

namespace cosim::coupling {
namespace {

TEST(TrialFile, GlobMatchesStarsAnywhere) {
  EXPECT_TRUE(GlobMatch("*_insertion", "deltoid_insertion"));
  EXPECT_TRUE(GlobMatch("*_origin_*", "deltoid_origin_scapula"));
  EXPECT_TRUE(GlobMatch("deltoid", "deltoid"));
  EXPECT_FALSE(GlobMatch("deltoid", "deltoid_belly"));
  EXPECT_FALSE(GlobMatch("*_origin_clavicle", "deltoid_origin_scapula"));
  EXPECT_TRUE(GlobMatch("*", ""));
}

TEST(TrialFile, ShippedExamplesParse) {
  for (const char* f : {"/examples/box_lift/box_lift.xml", "/examples/box_lift/box_lift_fv.xml",
                        "/examples/propulsion/propulsion.xml", "/examples/abduction/abduction.xml"}) {
    SCOPED_TRACE(f);
    const TrialSpec s = ReadTrialFile(std::string(COSIM_SOURCE_DIR) + f);
    EXPECT_EQ(s.emg.muscles.size(), 4u);
    EXPECT_EQ(s.bones.size(), 3u);
    EXPECT_EQ(s.inversion_check, "quadrature");
    EXPECT_EQ(s.solver.newton.method, fem::NonlinearMethod::kBfgs);
    EXPECT_DOUBLE_EQ(s.solver.newton.tol.residual_tol, 1e-5);
  }
  EXPECT_FALSE(ReadTrialFile(std::string(COSIM_SOURCE_DIR) + "/examples/box_lift/box_lift.xml").force_velocity);
  EXPECT_TRUE(ReadTrialFile(std::string(COSIM_SOURCE_DIR) + "/examples/box_lift/box_lift_fv.xml").force_velocity);
  const TrialSpec p = ReadTrialFile(std::string(COSIM_SOURCE_DIR) + "/examples/propulsion/propulsion.xml");
  EXPECT_EQ(p.emg.synthesize, "mulroy1996");
  EXPECT_EQ(p.cycle.source, CycleSpec::Source::kMarker);
  EXPECT_EQ(p.cycle.axis, 1);
  EXPECT_EQ(p.cycle.index, 1);
  ASSERT_EQ(p.skeleton.clusters.size(), 3u);
  EXPECT_EQ(p.skeleton.clusters[0].lock.size(), 3u);
  EXPECT_TRUE(p.wheel.has_value());
}

const char* kMinimal = R"(<?xml version="1.0"?>
<cosim_trial version="1" name="t">
  <model problem="m.xml" frames="frames.txt"/>
  <skeleton model="s.osim" markers="m.c3d"/>
  <bones><bone name="humerus" body="humerus" attachments="*_insertion"/></bones>
  <emg file="e.c3d" normalisation="trial_peak">
    <muscle name="m" regions="m_belly" channels="A"/>
  </emg>
  <cycle source="times" start="0" end="1"/>
  STEP
</cosim_trial>
)";

std::string WithStep(const std::string& step) {
  std::string s = kMinimal;
  s.replace(s.find("STEP"), 4, step);
  return s;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseTrialFile(text, "t.xml", "/base");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(TrialFile, StepOptionsAndPathsResolve) {
  const TrialSpec s = ParseTrialFile(
      WithStep(R"(<step dt="0.02" analysis="dynamic" method="newton" residual_tol="1e-6" displacement_tol="0" inversion_check="vertices"/>)"),
      "t.xml", "/base");
  EXPECT_EQ(s.problem, "/base/m.xml");
  EXPECT_DOUBLE_EQ(s.dt, 0.02);
  EXPECT_EQ(s.solver.analysis, fem::Analysis::kDynamic);
  EXPECT_EQ(s.solver.newton.method, fem::NonlinearMethod::kNewton);
  EXPECT_DOUBLE_EQ(s.solver.newton.tol.residual_tol, 1e-6);
  EXPECT_DOUBLE_EQ(s.solver.newton.tol.displacement_tol, 0.0);
  EXPECT_EQ(s.inversion_check, "vertices");
}

TEST(TrialFile, BadValuesNameTheFileAndLine) {
  // <step> is on line 10 of kMinimal.
  const std::string bad_check = ErrorOf(WithStep(R"(<step inversion_check="corners"/>)"));
  EXPECT_NE(bad_check.find("t.xml:10"), std::string::npos) << bad_check;
  EXPECT_NE(bad_check.find("inversion_check"), std::string::npos) << bad_check;
  const std::string bad_analysis = ErrorOf(WithStep(R"(<step analysis="explicit"/>)"));
  EXPECT_NE(bad_analysis.find("t.xml:10"), std::string::npos) << bad_analysis;
  const std::string unknown = ErrorOf(WithStep(R"(<step checkpoint_every="3"/>)"));
  EXPECT_NE(unknown.find("checkpoint_every"), std::string::npos) << unknown;
  const std::string dt = ErrorOf(WithStep(R"(<step dt="-1"/>)"));
  EXPECT_NE(dt.find("dt"), std::string::npos) << dt;
}

TEST(TrialFile, ForceVelocityIsReadFromTheModelElement) {
  const std::string model = R"(<model problem="m.xml" frames="frames.txt"/>)";
  auto with_model = [&](const std::string& m) {
    std::string s = WithStep("");
    s.replace(s.find(model), model.size(), m);
    return s;
  };
  EXPECT_FALSE(ParseTrialFile(WithStep(""), "t.xml", "/base").force_velocity.has_value());
  const TrialSpec s = ParseTrialFile(
      with_model(R"(<model problem="m.xml" frames="frames.txt"><force_velocity v_max="12" curvature="0.3"/></model>)"),
      "t.xml", "/base");
  ASSERT_TRUE(s.force_velocity.has_value());
  EXPECT_TRUE(s.force_velocity->enabled);
  EXPECT_DOUBLE_EQ(s.force_velocity->v_max, 12.0);
  EXPECT_DOUBLE_EQ(s.force_velocity->curvature, 0.3);
  EXPECT_DOUBLE_EQ(s.force_velocity->eccentric_max, 1.5);
  const std::string bad = ErrorOf(
      with_model(R"(<model problem="m.xml" frames="frames.txt"><force_velocity eccentric_max="0.9"/></model>)"));
  EXPECT_NE(bad.find("t.xml:3"), std::string::npos) << bad;
  EXPECT_NE(bad.find("eccentric_max"), std::string::npos) << bad;
  const std::string unknown = ErrorOf(
      with_model(R"(<model problem="m.xml" frames="frames.txt"><force_velocity vmax="9"/></model>)"));
  EXPECT_NE(unknown.find("vmax"), std::string::npos) << unknown;
}

TEST(TrialFile, SynthesizedEmgNeedsNoFile) {
  std::string s = WithStep("");
  const std::string old = R"(file="e.c3d" normalisation="trial_peak")";
  s.replace(s.find(old), old.size(), R"(synthesize="mulroy1996")");
  const TrialSpec t = ParseTrialFile(s, "t.xml", "/base");
  EXPECT_EQ(t.emg.synthesize, "mulroy1996");
  EXPECT_TRUE(t.emg.file.empty());
}

TEST(TrialFile, CoordinatesFileReplacesTheMarkers) {
  const std::string sk = R"(<skeleton model="s.osim" markers="m.c3d"/>)";
  auto with_skeleton = [&](const std::string& k, const std::string& extra = "") {
    std::string s = WithStep(extra);
    s.replace(s.find(sk), sk.size(), k);
    return s;
  };
  const TrialSpec t =
      ParseTrialFile(with_skeleton(R"(<skeleton model="s.osim" coordinates="q.mot" offset="true"/>)"), "t.xml", "/base");
  EXPECT_EQ(t.skeleton.coordinates, "/base/q.mot");
  EXPECT_TRUE(t.skeleton.markers.empty());
  EXPECT_TRUE(t.skeleton.coordinates_offset);
  // Exactly one of markers and coordinates; the marker-trial options do not go with coordinates.
  for (const auto& [k, what] : std::vector<std::pair<std::string, std::string>>{
           {R"(<skeleton model="s.osim"/>)", "needs either 'markers'"},
           {R"(<skeleton model="s.osim" markers="m.c3d" coordinates="q.mot"/>)", "needs either 'markers'"},
           {R"(<skeleton model="s.osim" coordinates="q.mot" lowpass_hz="6"/>)", "'lowpass_hz' is for a marker trial"},
           {R"(<skeleton model="s.osim" coordinates="q.mot"><rename trial="A" model="B"/></skeleton>)",
            "<rename> is for a marker trial"},
           {R"(<skeleton model="s.osim" markers="m.c3d" offset="true"/>)", "'offset' goes with 'coordinates'"}}) {
    const std::string e = ErrorOf(with_skeleton(k));
    EXPECT_NE(e.find("t.xml:4"), std::string::npos) << k << ": " << e;
    EXPECT_NE(e.find(what), std::string::npos) << k << ": " << e;
  }
  // A marker-defined cycle needs markers.
  std::string marker_cycle = with_skeleton(R"(<skeleton model="s.osim" coordinates="q.mot"/>)");
  const std::string cyc = R"(<cycle source="times" start="0" end="1"/>)";
  marker_cycle.replace(marker_cycle.find(cyc), cyc.size(), R"(<cycle source="marker" marker="HAND"/>)");
  const std::string e = ErrorOf(marker_cycle);
  EXPECT_NE(e.find("t.xml:9"), std::string::npos) << e;
  EXPECT_NE(e.find("needs a marker trial"), std::string::npos) << e;
  // <muscle paths>: the skeleton's 1D paths of the muscle.
  std::string paths = WithStep("");
  const std::string m = R"(channels="A"/>)";
  paths.replace(paths.find(m), m.size(), R"(channels="A" paths="DELT1 DELT2"/>)");
  EXPECT_EQ(ParseTrialFile(paths, "t.xml", "/base").emg.muscles[0].paths, (std::vector<std::string>{"DELT1", "DELT2"}));
}

// Two muscles meshed apart (two boxes with no shared node) and a region shared by
// both (a fusion zone): each MTU is its own box, fusion part included.
TEST(MtuElements, SharedRegionSplitsByConnectivity) {
  fem::Mesh a = fem::MakeBox(2, 2, 4, 10, 10, 40);
  const fem::Mesh b0 = fem::MakeBox(2, 2, 4, 10, 10, 40);
  const int na = a.NumNodes(), ea = a.NumElements(), npe = a.NodesPerElem();
  a.region_names = {"sup_belly", "inf_belly", "sup_inf_fusion"};
  for (const auto& x : b0.nodes) a.nodes.push_back(x + Eigen::Vector3d(30, 0, 0));
  for (int c : b0.connectivity) a.connectivity.push_back(c + na);
  a.element_region.assign(a.NumElements(), 0);
  for (int e = ea; e < a.NumElements(); ++e) a.element_region[e] = 1;
  // The last quarter of each box (its "tendon end") is the shared fusion region.
  auto centroid_z = [&](int e) {
    double z = 0;
    for (int k = 0; k < 4; ++k) z += a.nodes[a.connectivity[static_cast<size_t>(e) * npe + k]](2);
    return z / 4;
  };
  int fused = 0;
  for (int e = 0; e < a.NumElements(); ++e)
    if (centroid_z(e) > 30) {
      a.element_region[e] = 2;
      ++fused;
    }
  ASSERT_GT(fused, 0);
  const std::vector<int> sup = MtuElements(a, "sup"), inf = MtuElements(a, "inf");
  ASSERT_EQ(static_cast<int>(sup.size()), ea);
  ASSERT_EQ(static_cast<int>(inf.size()), a.NumElements() - ea);
  for (int e : sup) EXPECT_LT(e, ea);
  for (int e : inf) EXPECT_GE(e, ea);
  EXPECT_THROW(MtuElements(a, "teres"), std::invalid_argument);
}

}  // namespace
}  // namespace cosim::coupling
