// Transverse loading, coarse: the force control of the indenter is exact
// (contact force = load), the half mesh is symmetric and closed, and the
// effect has the study's shape: the longitudinal force drops, more with a
// larger load, and the contracting muscle lifts the indenter.
#include "experiments/transverse.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "experiments/force_length.h"
#include "fem/mesh.h"

namespace cosim::experiments {
namespace {

TEST(SpindleHalfMesh, SymmetricAboutTheLoadPlaneWithTheRightVolume) {
  SpindleGeometry g;
  g.n_cross = 2;
  g.n_belly = 6;
  const fem::Mesh half = MakeSpindleHalf(g);
  fem::ValidateMesh(half, "half spindle");
  for (int n : half.node_sets.at("sym_x")) EXPECT_NEAR(half.nodes[n].x(), 0.0, 1e-12);
  double ymin = 0, ymax = 0;
  for (const auto& x : half.nodes) {
    EXPECT_GE(x.x(), -1e-12);
    ymin = std::min(ymin, x.y());
    ymax = std::max(ymax, x.y());
  }
  EXPECT_NEAR(ymax, g.belly_radius, 1e-9);
  EXPECT_NEAR(ymin, -g.belly_radius, 1e-9);
  // Twice the quarter model's volume (same cells, mirrored).
  EXPECT_NEAR(MeshVolume(half), 2 * MeshVolume(MakeSpindleQuarter(g)), 1e-9 * MeshVolume(half));
}

TEST(Transverse, CoarseLoadsReduceTheForceMonotonically) {
  TransverseSetup s;
  s.geometry.n_cross = 2;
  s.geometry.n_belly = 6;
  s.tau_max = CalibrateTauMax(410.7, SpindleBellyArea(s.geometry));
  s.load_fractions = {0.06, 0.12};
  s.activation.dt = 2e-3;
  s.activation.ramp = 0.02;
  s.activation.settle_tol = 1e-3;
  std::ostringstream log;  // incremental: F_iso line, header, one row per load
  s.point_log = &log;
  const TransverseResult r = RunTransverse(s);
  for (const std::string& n : r.notes) ADD_FAILURE() << n;
  ASSERT_EQ(r.points.size(), 2u);
  const std::string text = log.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 + 2) << text;
  EXPECT_EQ(text.rfind("# F_iso = ", 0), 0u) << text;
  EXPECT_GT(r.f_iso, 0.8 * 410.7);
  EXPECT_LT(r.f_iso, 410.7);
  for (const TransversePoint& p : r.points) {
    // Load control: the contact force equals the load (half model x 2).
    EXPECT_NEAR(p.contact_force, p.load, 1e-6 * p.load) << p.load_fraction;
    EXPECT_GT(p.indentation, 0.0);
    EXPECT_GT(p.passive_force, 0.0);  // the loaded, sagging muscle is stretched
    EXPECT_GT(p.lift, 0.0);           // activation lifts the indenter
    EXPECT_LT(p.lift, p.indentation);
    EXPECT_LT(p.dF, 0.0);             // the study: the force drops
    EXPECT_LE(p.max_penetration, s.penetration_tol * 1.0000001);
  }
  EXPECT_LT(r.points[1].dF, r.points[0].dF);  // monotone in the load
  EXPECT_GT(r.points[1].indentation, r.points[0].indentation);
}

TEST(Transverse, RejectsBadSetup) {
  TransverseSetup s;
  s.load_fractions = {0.1, -0.2};
  EXPECT_THROW(RunTransverse(s), std::invalid_argument);
  s.load_fractions = {0.1};
  s.indenter_radius = 0;
  EXPECT_THROW(RunTransverse(s), std::invalid_argument);
  s.indenter_radius = 10;
  s.activation.dt = -1;
  EXPECT_THROW(RunTransverse(s), std::invalid_argument);
}

}  // namespace
}  // namespace cosim::experiments
