// Strong-ellipticity checks against independent references:
//   - the acoustic tensor against central finite differences of P = F S;
//   - the small-strain closed form mu I + (K + mu/3) n (x) n (neo-Hookean);
//   - the isotropic closed form for the shear entries,
//     e_i . Q(e_j) e_i = (sigma_i - sigma_j)/(l_i^2 - l_j^2) at J = 1, with
//     sigma_i - sigma_j = sum mu_k (l_i^a_k - l_j^a_k) for Ogden (classic);
//   - the active fibre's longitudinal entry d(T/lambda)/dlambda (the slope
//     of the nominal active stress: negative on the descending limb);
//   - the onset stretch of the Table 1 classic reading from a root of the
//     closed form found by bisection here.
#include "fem/ellipticity.h"

#include "fem/element.h"
#include "fem/mesh_gen.h"
#include "fem/solver.h"
#include "fem/test_models.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

namespace cosim::fem {
namespace {

Mat3 FirstPiola(const Material& m, const MaterialPointInput& in) {
  const IsochoricResponse r = EvaluateIsochoric(m, in);
  const double J = in.F.determinant();
  const Mat3 C = in.F.transpose() * in.F;
  return in.F * (r.S + J * m.volumetric.dU(J) * C.inverse());
}

Mat3 FdAcoustic(const Material& m, MaterialPointInput in, const Vec3& n) {
  const double h = 1e-6;
  Mat3 Q = Mat3::Zero();
  const Mat3 F0 = in.F;
  for (int k = 0; k < 3; ++k)
    for (int L = 0; L < 3; ++L) {
      in.F = F0, in.F(k, L) += h;
      const Mat3 Pp = FirstPiola(m, in);
      in.F = F0, in.F(k, L) -= h;
      const Mat3 Pm = FirstPiola(m, in);
      const Mat3 dP = (Pp - Pm) / (2 * h);  // dP_iJ / dF_kL
      for (int i = 0; i < 3; ++i)
        for (int J = 0; J < 3; ++J) Q(i, k) += dP(i, J) * n(J) * n(L);
    }
  return Q;
}

const std::vector<double> kTable1MuscleMu = {0.01522, 0.03846, 0.0376, -2e-5};
const std::vector<double> kTable1Alpha = {2, -2, 4, -4};

Material OgdenOnly(OgdenConvention reading, double K) {
  Material m;
  m.name = "ogden";
  m.parts.push_back(FromOgdenConvention(reading, kTable1MuscleMu, kTable1Alpha));
  m.volumetric.K = K;
  return m;
}

TEST(Ellipticity, AcousticTensorMatchesFiniteDifferencesOfP) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (const Material& mat : {MusclePreset(0.336), TendonPreset(), AponeurosisPreset()}) {
    for (int trial = 0; trial < 4; ++trial) {
      MaterialPointInput in;
      in.F = Mat3::Identity() + Mat3::NullaryExpr([&](Eigen::Index, Eigen::Index) { return u(rng); });
      in.F(2, 2) += 0.3;  // stretch the fibre so HGO and active parts are on
      in.a0 = Vec3(0.2, -0.1, 1.0).normalized();
      in.activation = trial % 2 ? 1.0 : 0.0;
      const Vec3 n = Vec3(u(rng), u(rng), 1.0).normalized();
      const Mat3 Q = AcousticTensor(mat, in, n);
      const Mat3 Qfd = FdAcoustic(mat, in, n);
      EXPECT_LT((Q - Qfd).norm(), 1e-6 * Qfd.norm()) << mat.name << " trial " << trial;
    }
  }
}

TEST(Ellipticity, NeoHookeanSmallStrainClosedForm) {
  Material m;
  m.parts.push_back(NeoHookean{0.4});
  m.volumetric.K = 20.0;
  MaterialPointInput in;
  const Vec3 n = Vec3(1, 2, 2) / 3.0;
  const Mat3 expected = 0.4 * Mat3::Identity() + (20.0 + 0.4 / 3) * n * n.transpose();
  EXPECT_LT((AcousticTensor(m, in, n) - expected).norm(), 1e-12);
  const EllipticityResult r = CheckEllipticity(m, in);
  EXPECT_NEAR(r.min_eigenvalue, 0.4, 1e-12);
  // Neo-Hookean stays strongly elliptic at large stretches on every path.
  for (DeformationPath p : AllDeformationPaths())
    EXPECT_TRUE(ScanEllipticity(m, p, 0.3, 3.0, 12).elliptic_everywhere()) << ToString(p);
}

TEST(Ellipticity, OgdenShearEntriesMatchIsotropicClosedForm) {
  // J = 1, F diagonal: a shear perturbation F_ij leaves J unchanged, so the
  // volumetric law does not enter and the closed form is exact.
  const Material m = OgdenOnly(OgdenConvention::kClassic, 52.0);
  const auto& o = std::get<Ogden>(m.parts[0]);
  for (double l : {0.6, 0.7, 0.8, 1.2, 1.45}) {
    for (DeformationPath p : AllDeformationPaths()) {
      MaterialPointInput in;
      in.F = PathDeformation(p, l);
      Vec3 sigma = Vec3::Zero();  // deviatoric-free parts cancel in the differences
      for (int a = 0; a < 3; ++a)
        for (std::size_t k = 0; k < o.mu.size(); ++k) sigma(a) += o.mu[k] * std::pow(in.F(a, a), o.alpha[k]);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          if (i == j) continue;
          const double li = in.F(i, i), lj = in.F(j, j);
          if (std::abs(li - lj) < 1e-9) continue;
          const double expected = (sigma(i) - sigma(j)) / (li * li - lj * lj);
          const Mat3 Q = AcousticTensor(m, in, Vec3::Unit(j));
          EXPECT_NEAR(Q(i, i), expected, 1e-9 * std::abs(expected) + 1e-12)
              << ToString(p) << " l " << l << " i " << i << " j " << j;
        }
    }
  }
}

TEST(Ellipticity, ActiveFiberLongitudinalEntryIsNominalStressSlope) {
  Material m;
  ActiveFiber act;
  act.law.tau_max = 0.336;
  m.parts.push_back(act);  // no matrix, K = 0: only the active stress
  for (double l : {0.9, 1.0, 1.2, 1.5}) {
    MaterialPointInput in;
    in.F = PathDeformation(DeformationPath::kUniaxialAlongFiber, l);
    in.a0 = Vec3::UnitZ();
    in.activation = 1.0;
    const double h = 1e-6;
    auto nominal = [&](double x) { return act.law.StressFromActivation(1.0, x) / x; };
    const double slope = (nominal(l + h) - nominal(l - h)) / (2 * h);
    const Mat3 Q = AcousticTensor(m, in, Vec3::UnitZ());
    EXPECT_NEAR(Q(2, 2), slope, 1e-6 * std::abs(slope) + 1e-9) << "l " << l;
  }
}

// Root of the plane-strain shear entry e2 . Q(e3) e2 = (sigma_2 - sigma_3)/(1 - l^2)
// for Table 1 read classically: sum mu_k (1 - l^a_k) = 0, found by bisection.
double ClassicPlaneStrainRoot() {
  auto g = [](double l) {
    double s = 0;
    for (std::size_t k = 0; k < kTable1MuscleMu.size(); ++k)
      s += kTable1MuscleMu[k] * (1 - std::pow(l, kTable1Alpha[k]));
    return s;
  };
  double lo = 0.6, hi = 0.8;  // g(lo) < 0 < g(hi)
  EXPECT_LT(g(lo), 0);
  EXPECT_GT(g(hi), 0);
  for (int it = 0; it < 60; ++it) (g(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

TEST(Ellipticity, Table1ClassicReadingLosesEllipticityFebioReadingDoesNot) {
  const double root = ClassicPlaneStrainRoot();
  EXPECT_NEAR(root, 0.72, 0.01);
  const Material classic = OgdenOnly(OgdenConvention::kClassic, 52.0);
  const EllipticityScan ps =
      ScanEllipticity(classic, DeformationPath::kPlaneStrainAlongFiber, 0.6, 0.8, 11);
  ASSERT_EQ(ps.boundaries.size(), 1u);
  // The minimum over all directions can only turn negative at or before the
  // axis-aligned entry does.
  EXPECT_GE(ps.boundaries[0], root - 2e-4);
  EXPECT_LT(ps.boundaries[0], root + 0.02);

  // The whole presets (Ogden + HGO fibres): classic loses ellipticity in
  // uniaxial tension along the fibre too. There the two lateral stretches
  // l^-1/2 are equal and the shear entry between them tends to
  // f'(x)/(2x) with f(x) = sum mu_k x^a_k, x = l^-1/2: negative once
  // f'(l^-1/2) < 0.
  auto fprime = [](double x) {
    double s = 0;
    for (std::size_t k = 0; k < kTable1MuscleMu.size(); ++k)
      s += kTable1MuscleMu[k] * kTable1Alpha[k] * std::pow(x, kTable1Alpha[k] - 1);
    return s;
  };
  double lo = 1.0, hi = 1.6;  // f'(1) > 0 > f'(1.6^-1/2)
  ASSERT_GT(fprime(1.0), 0);
  ASSERT_LT(fprime(1 / std::sqrt(1.6)), 0);
  for (int it = 0; it < 60; ++it) (fprime(1 / std::sqrt(0.5 * (lo + hi))) > 0 ? lo : hi) = 0.5 * (lo + hi);
  const EllipticityScan ut =
      ScanEllipticity(MusclePreset(0.336), DeformationPath::kUniaxialAlongFiber, 1.0, 1.5, 11);
  ASSERT_EQ(ut.boundaries.size(), 1u);
  EXPECT_NEAR(ut.boundaries[0], 0.5 * (lo + hi), 2e-3);  // ~1.356: the fibres do not help laterally

  // The FEBio and Abaqus readings are strongly elliptic over 0.5-1.5 on the
  // three paths that keep the fibre stretch <= 1.5 ...
  for (OgdenConvention reading : {OgdenConvention::kFebio, OgdenConvention::kAbaqus})
    for (const Material& m : {MusclePreset(0.336, reading), TendonPreset(reading)}) {
      for (DeformationPath p : {DeformationPath::kUniaxialAlongFiber, DeformationPath::kPlaneStrainAlongFiber,
                                DeformationPath::kUniaxialAcrossFiber})
        EXPECT_TRUE(ScanEllipticity(m, p, 0.5, 1.5, 21).elliptic_everywhere())
            << m.name << " " << ToString(reading) << " " << ToString(p);
      // ... and equibiaxially across the fibre they lose it only once the
      // fibre stretch l^-2 is past the stress peak of the k2 < 0 HGO law,
      // I4 - 1 = 1/sqrt(2 |k2|) (a softening fibre: the study's choice).
      const double i4_peak = 1 + 1 / std::sqrt(2 * 0.16091);
      const double l_peak = std::pow(i4_peak, -0.25);  // l^-2 = sqrt(I4)
      const EllipticityScan eb =
          ScanEllipticity(m, DeformationPath::kEquibiaxialAcrossFiber, 0.5, 1.5, 21);
      // (The muscle's soft matrix cannot carry the softening fibre: it loses
      // ellipticity there; the tendon's ten times stiffer matrix can.)
      if (m.name == "muscle") {
        EXPECT_FALSE(eb.boundaries.empty()) << ToString(reading);
      }
      if (!eb.boundaries.empty()) {
        EXPECT_LT(eb.boundaries.back(), l_peak) << m.name << " " << ToString(reading);
      }
      EXPECT_TRUE(ScanEllipticity(m, DeformationPath::kEquibiaxialAcrossFiber, l_peak, 1.5, 21)
                      .elliptic_everywhere());
    }
}

// A homogeneous plane-strain state on a Tet10 box: every element sees the
// same F, so the model check must equal the point check everywhere.
TEST(Ellipticity, ModelCheckOfHomogeneousStateMatchesPointCheck) {
  const Mesh mesh = UpgradeToTet10(MakeBox(2, 2, 2, 1.0, 1.0, 1.0));
  const Material mat = OgdenOnly(OgdenConvention::kClassic, 52.0);
  const Model model = test_models::MakeModel(mesh, mat);
  const Solver solver(model);
  for (double l : {0.65, 0.8}) {
    const Mat3 F = PathDeformation(DeformationPath::kPlaneStrainAlongFiber, l);
    State st = State::Zero(model);
    for (int a = 0; a < model.mesh.NumNodes(); ++a)
      st.u.segment<3>(3 * a) = (F - Mat3::Identity()) * model.mesh.nodes[a];
    MaterialPointInput in;
    in.F = F;
    const double point = CheckEllipticity(mat, in, 200).min_eigenvalue;
    const ModelEllipticity r = CheckModelEllipticity(solver, st, 200);
    EXPECT_EQ(r.elements, model.mesh.NumElements());
    EXPECT_EQ(r.inverted, 0);
    EXPECT_NEAR(r.worst, point, 1e-9);
    EXPECT_NEAR(r.worst_relative, point / InitialShearModulus(mat), 1e-9);
    EXPECT_EQ(r.non_elliptic, l < 0.72 ? r.elements : 0) << "l " << l;
    EXPECT_EQ(r.non_elliptic_per_region.at(0), r.non_elliptic);
    EXPECT_NE(r.Describe(model.mesh.region_names).find(std::to_string(r.non_elliptic) + " of "), std::string::npos);
  }
}

TEST(Ellipticity, BadInputThrows) {
  const Material m = MusclePreset(0.3);
  MaterialPointInput in;
  EXPECT_THROW(CheckEllipticity(m, in, 4), std::invalid_argument);
  EXPECT_THROW(ScanEllipticity(m, DeformationPath::kUniaxialAlongFiber, 1.5, 0.5), std::invalid_argument);
  EXPECT_THROW(PathDeformation(DeformationPath::kUniaxialAlongFiber, -1.0), std::invalid_argument);
  in.F(0, 0) = -1;  // det F < 0
  EXPECT_ANY_THROW(CheckEllipticity(m, in));
}

}  // namespace
}  // namespace cosim::fem
