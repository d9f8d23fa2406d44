// Force-length experiment verification:
//  - homogeneous cylinder with roller ends against the closed form
//    [tau(lambda)/lambda]/tau(1) (law + element + solver together);
//  - literal protocol (stretch, then activate) equals the continuation sweep;
//  - coarse spindle: shape of the active force-length curve;
//  - calibration of tau_max and the CEINMS tables.
#include "experiments/force_length.h"

#include <cmath>

#include <sstream>

#include <gtest/gtest.h>

#include "experiments/muscle_geometry.h"

namespace cosim::experiments {
namespace {

TEST(ForceLengthCylinder, MatchesClosedFormAtSeveralStretches) {
  CylinderGeometry g;  // 2 x 2 x 4 cells, Tet10
  ForceLengthSetup s = CylinderSetup(g, 0.3);
  std::ostringstream log;  // the incremental point log (one row per solved point)
  s.point_log = &log;
  const std::vector<double> stretches = {0.7, 0.9, 1.0, 1.2, 1.4};
  const ForceLengthResult r = RunForceLength(s, stretches);
  ASSERT_EQ(r.points.size(), stretches.size());
  {
    std::istringstream rows(log.str());
    std::string row;
    int n = 0;
    while (std::getline(rows, row)) {
      double l = 0, passive = 0, total = 0;
      char c1 = 0, c2 = 0;
      std::istringstream(row) >> l >> c1 >> passive >> c2 >> total;
      bool found = false;
      for (const ForceLengthPoint& p : r.points)
        if (std::abs(p.stretch - l) < 1e-12) {
          found = true;
          EXPECT_NEAR(passive, p.passive, 1e-8 * (1 + std::abs(p.passive))) << row;
          EXPECT_NEAR(total, p.total, 1e-8 * (1 + std::abs(p.total))) << row;
        }
      EXPECT_TRUE(found) << row;
      ++n;
    }
    EXPECT_EQ(n, static_cast<int>(stretches.size()));
  }
  const fem::GwmActive law = std::get<fem::ActiveFiber>(s.model.materials[0].parts.back()).law;
  // Active force at stretch 1: tau(1) * reference area of the discrete quarter disk * 4.
  const double area = 4 * MeshVolume(s.model.mesh) / g.length;
  EXPECT_NEAR(r.f_iso / (law.StressFromActivation(1.0, 1.0) * area), 1.0, 1e-6);
  for (const ForceLengthPoint& p : r.points) {
    const double cf = CylinderNormalisedActive(law, p.stretch);
    EXPECT_NEAR(p.normalised, cf, 0.01 * cf) << "stretch " << p.stretch;  // the brief's 1 %
    // In fact exact up to the Newton tolerance (see CylinderNormalisedActive).
    EXPECT_NEAR(p.normalised, cf, 1e-5) << "stretch " << p.stretch;
  }
}

TEST(ForceLengthCylinder, StretchThenActivateEqualsContinuationSweep) {
  const ForceLengthSetup s = CylinderSetup(CylinderGeometry{}, 0.3);
  const ForceLengthResult sweep = RunForceLength(s, {0.8, 1.0});
  const ForceLengthPoint p = RunIsometricPoint(s, 0.8);
  EXPECT_NEAR(p.passive, sweep.points[0].passive, 1e-6 * std::abs(sweep.points[0].total) + 1e-9);
  EXPECT_NEAR(p.total, sweep.points[0].total, 1e-6 * std::abs(sweep.points[0].total));
}

TEST(Calibration, TauMaxReproducesForceOfHomogeneousBundle) {
  const fem::GwmActive law;
  const double tau_max = CalibrateTauMax(410.7, 1256.6, law);
  fem::GwmActive cal = law;
  cal.tau_max = tau_max;
  EXPECT_NEAR(cal.StressFromActivation(1.0, 1.0) * 1256.6, 410.7, 1e-9);
  EXPECT_GT(tau_max, 410.7 / 1256.6);  // g(1) < 1
  EXPECT_LT(tau_max, 1.01 * 410.7 / 1256.6);
  EXPECT_THROW(CalibrateTauMax(-1, 10), std::invalid_argument);
  EXPECT_THROW(CalibrateTauMax(1, 0), std::invalid_argument);
}

TEST(Ceinms, TablesInterpolateTheGivenPoints) {
  EXPECT_NEAR(CeinmsActiveForceLength(1.045), 0.993333, 1e-12);
  EXPECT_NEAR(CeinmsActiveForceLength(0.3), 0.0, 1e-12);
  EXPECT_NEAR(CeinmsPassiveForceLength(1.3), 0.26, 1e-12);
  EXPECT_NEAR(CeinmsPassiveForceLength(0.8), 0.0, 1e-12);
  EXPECT_NEAR(CeinmsPassiveForceLength(1.25), 0.19, 1e-12);
}

}  // namespace
}  // namespace cosim::experiments

namespace cosim::experiments {
namespace {

SpindleGeometry CoarseSpindle() {
  SpindleGeometry g;
  g.n_cross = 2;
  g.n_belly = 8;
  return g;
}

TEST(SpindleMesh, RegionsFibersAndSymmetrySets) {
  const SpindleGeometry g = CoarseSpindle();
  const fem::Mesh m = MakeSpindleQuarter(g);
  ASSERT_EQ(m.element_type, fem::ElementType::kTet10);
  int tendon = 0;
  for (int e = 0; e < m.NumElements(); ++e) {
    EXPECT_NEAR(m.element_fiber[e].norm(), 1.0, 1e-12);
    EXPECT_GT(m.element_fiber[e].z(), 0.9);
    if (m.element_region[e] == 1) {
      ++tendon;
      EXPECT_NEAR(m.element_fiber[e].z(), 1.0, 1e-12);  // tendon: constant radius, axial
    }
  }
  EXPECT_EQ(tendon, 2 * g.n_tendon * g.n_cross * g.n_cross * 6);
  for (int n : m.node_sets.at("sym_x")) EXPECT_NEAR(m.nodes[n].x(), 0.0, 1e-12);
  for (int n : m.node_sets.at("sym_y")) EXPECT_NEAR(m.nodes[n].y(), 0.0, 1e-12);
  for (int n : m.node_sets.at("insertion")) EXPECT_NEAR(m.nodes[n].z(), g.length, 1e-12);
  // Lateral nodes lie on (corner nodes) or near (mid-edge nodes of straight
  // edges: chords of the circle and of the meridian) the surface R(z).
  double max_r = 0;
  for (int n : m.node_sets.at("lateral")) {
    const double r = m.nodes[n].head<2>().norm(), R = SpindleRadius(g, m.nodes[n].z());
    EXPECT_NEAR(r / R, 1.0, 0.1) << "node " << n;
    max_r = std::max(max_r, r);
  }
  EXPECT_NEAR(max_r, g.belly_radius, 1e-9);
  fem::ValidateMesh(m, "spindle");
}

// Faster settings of the dynamic activation for the unit tests (the static
// polish makes the result independent of them to the Newton tolerance).
DynamicActivation FastActivation() {
  DynamicActivation a;
  a.dt = 2e-3;
  a.ramp = 0.02;
  a.settle_tol = 1e-3;
  return a;
}

// Where the quasi-static path exists (tau_max = 0.1 MPa) the dynamic,
// settled and polished activation must reach the same equilibrium.
TEST(ForceLengthSpindle, DynamicActivationMatchesStaticContinuation) {
  SpindleGeometry g = CoarseSpindle();
  g.n_belly = 6;
  ForceLengthSetup s = SpindleSetup(g, 0.1);
  s.max_stretch_step = 0.025;
  const std::vector<double> stretches = {1.0, 1.1};
  s.dynamic_activation = false;
  const ForceLengthResult st = RunForceLength(s, stretches);
  s.dynamic_activation = true;
  s.activation = FastActivation();
  const ForceLengthResult dy = RunForceLength(s, stretches);
  ASSERT_EQ(st.points.size(), 2u);
  ASSERT_EQ(dy.points.size(), 2u);
  for (const std::string& n : dy.notes) ADD_FAILURE() << n;  // polished, no fallback
  for (size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(dy.points[i].total, st.points[i].total, 1e-4 * std::abs(st.points[i].total))
        << "stretch " << stretches[i];
}

// The calibrated muscle (SUPSP 410.7 N of the Wu model on the belly section):
// quasi-statically it loses stability during activation; dynamically it is
// solved at every length of the coarse sweep.
TEST(ForceLengthSpindle, CoarseCalibratedCurveHasTheExpectedShape) {
  SpindleGeometry g = CoarseSpindle();
  g.n_belly = 6;
  const double tau_max = CalibrateTauMax(410.7, SpindleBellyArea(g));
  ForceLengthSetup s = SpindleSetup(g, tau_max);
  s.max_stretch_step = 0.025;  // 2.5 mm per step (cells next to the clamps are 8 mm long)
  s.activation = FastActivation();
  const std::vector<double> stretches = {0.8, 0.9, 1.0, 1.1, 1.2};
  const ForceLengthResult r = RunForceLength(s, stretches);
  std::string notes;
  for (const std::string& n : r.notes) notes += n + "\n";
  ASSERT_TRUE(r.failed_stretches.empty()) << notes;
  ASSERT_EQ(r.points.size(), stretches.size());
  const ForceLengthPoint& at1 = r.points[2];
  ASSERT_EQ(at1.stretch, 1.0);
  EXPECT_DOUBLE_EQ(at1.normalised, 1.0);
  // The study: peak near 0.9.
  EXPECT_GE(r.peak_stretch, 0.85);
  EXPECT_LE(r.peak_stretch, 1.0);
  // (Below 0.8 the sweep is too slow for a unit test: the CLI run covers
  // 0.5 ... 1.5, see examples/README.md.)
  // Passive: zero at rest, compressive when shortened, growing on lengthening.
  EXPECT_EQ(at1.passive, 0.0);
  EXPECT_LT(r.points[0].passive, r.points[1].passive);
  EXPECT_LT(r.points[1].passive, 0.0);
  EXPECT_GT(r.points[3].passive, 0.0);
  EXPECT_GT(r.points[4].passive, r.points[3].passive);
  // Active force falls beyond 1, more slowly than the Hill curve would
  // from 1.1 to 1.2 is not asserted (coarse); only the monotone fall.
  EXPECT_LT(r.points[3].normalised, 1.0);
  EXPECT_LT(r.points[4].normalised, r.points[3].normalised);
  // F_iso below the homogeneous-bundle bound tau(1) * belly area (fibers are
  // inclined, the neck is thinner and the tendons stretch), but close to it.
  const double bound = 410.7;
  EXPECT_LT(r.f_iso, bound);
  EXPECT_GT(r.f_iso, 0.8 * bound);
}

// Read in the classic Ogden form, Table 1's matrix softens towards a loss of
// strong ellipticity in compression (fem/ellipticity.h) and the passive
// spindle folds at the belly surface next to the tendon near 0.67 L0 (the
// CLI sweep, examples/README.md). Read as FEBio coefficients it stays
// strongly elliptic and the shortened lengths are solved.
TEST(ForceLengthSpindle, ShortenedLengthsSolveWithTheEllipticTable1Reading) {
  const SpindleGeometry g = CoarseSpindle();  // n_belly 8, as the CLI coarse sweep
  const double tau_max = CalibrateTauMax(410.7, SpindleBellyArea(g));
  ForceLengthSetup s = SpindleSetup(g, tau_max, fem::OgdenConvention::kFebio);
  s.activation = FastActivation();
  const std::vector<double> stretches = {0.5, 0.6, 1.0};
  const ForceLengthResult r = RunForceLength(s, stretches);
  std::string notes;
  for (const std::string& n : r.notes) notes += n + "\n";
  ASSERT_TRUE(r.failed_stretches.empty()) << notes;
  ASSERT_EQ(r.points.size(), 3u);
  // Compressed: the clamped spindle pushes, more so when shorter.
  EXPECT_LT(r.points[0].passive, r.points[1].passive);
  EXPECT_LT(r.points[1].passive, 0.0);
  // Fibre stretches there are mostly below l0 / L = 0.775, where the GWM
  // stress is zero: little active force left (the study's curve is near 0
  // at 0.5 too).
  EXPECT_LT(std::abs(r.points[0].normalised), 0.05);
  EXPECT_LT(std::abs(r.points[1].normalised), 0.2);
}

}  // namespace
}  // namespace cosim::experiments
