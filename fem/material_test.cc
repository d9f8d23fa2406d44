// Conformance suite for every isochoric material part (one parameterised
// suite), closed-form incompressible homogeneous tests per law, and the
// presets / conventions.
//
// Independent references: central finite differences of W (for S and P) and
// of S (for CC); hand-derived closed forms for the Cauchy stress of
// incompressible uniaxial, equibiaxial and simple-shear deformations.
#include "fem/material.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace cosim::fem {
namespace {

// ---------------------------------------------------------------------------
// Helpers

Mat3 SqrtSym(const Mat3& C) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(C);
  return es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

Mat3 RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  // One draw per statement (argument evaluation order is unspecified: the same samples with
  // every compiler).
  const double w = n(rng), x = n(rng), y = n(rng), z = n(rng);
  Eigen::Quaterniond q(w, x, y, z);
  q.normalize();
  return q.toRotationMatrix();
}

Vec3 RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

IsochoricResponse Eval(const Material& m, const Mat3& F, const Vec3& a0, double act,
                       double fiber_stretch_start = 0.0, double dt = 0.0) {
  MaterialPointInput in;
  in.F = F;
  in.a0 = a0;
  in.activation = act;
  in.fiber_stretch_start = fiber_stretch_start;
  in.dt = dt;
  return EvaluateIsochoric(m, in);
}

double RelErr(const Mat3& a, const Mat3& ref) { return (a - ref).norm() / ref.norm(); }
double RelErr(const Mat6& a, const Mat6& ref) { return (a - ref).norm() / ref.norm(); }

// ---------------------------------------------------------------------------
// Parameterised conformance suite

struct MaterialCase {
  std::string name;
  Material material;
  Vec3 a0 = Vec3::Zero();
  double activation = 0.0;
  bool has_energy = true;   // false: active stress present (no W)
  bool deviatoric = true;   // S : C = 0 and W(sF) = W(F)
  double bulk0 = 0.0;       // coupled parts: initial bulk modulus (the tangent at F = I adds bulk0 I (x) I)
  // Rate-dependent parts (force-velocity): the fibre stretch at the start of
  // the step and its size (dt = 0: static).
  double fiber_stretch_start = 0.0;
  double dt = 0.0;
};

std::ostream& operator<<(std::ostream& os, const MaterialCase& c) { return os << c.name; }

Material One(std::string name, IsochoricPart part) {
  Material m;
  m.name = std::move(name);
  m.parts.push_back(std::move(part));
  return m;
}

Vec3 CaseFiber() { return Vec3(0.48, -0.6, 0.64).normalized(); }

std::vector<MaterialCase> AllCases() {
  std::vector<MaterialCase> c;
  const Vec3 a0 = CaseFiber();
  const Ogden muscle_ogden{{0.01522, 0.03846, 0.0376, -2e-5}, {2, -2, 4, -4}};
  const Ogden tendon_ogden{{0.1522, 0.3846, 0.376, -2e-3}, {2, -2, 4, -4}};
  c.push_back({"NeoHookean", One("nh", NeoHookean{0.3})});
  c.push_back({"MooneyRivlin", One("mr", MooneyRivlin{0.2, 0.05})});
  c.push_back({"YeohAponeurosis", One("yeoh", Yeoh{0.3, 0.8, 8.0})});
  c.push_back({"OgdenMuscle", One("ogden", muscle_ogden)});
  c.push_back({"OgdenTendon", One("ogden", tendon_ogden)});
  c.push_back({"OgdenFractional", One("ogden", Ogden{{0.05, -0.002}, {1.3, -7.5}})});
  c.push_back({"HgoSoftening", One("hgo", HgoFiber{0.17763, -0.16091}), a0});
  c.push_back({"HgoZeroK2", One("hgo", HgoFiber{0.17763, 0.0}), a0});
  c.push_back({"HgoTinyK2", One("hgo", HgoFiber{0.17763, 1e-13}), a0});
  c.push_back({"HgoStiffening", One("hgo", HgoFiber{0.05, 3.0}), a0});
  {
    Material m = One("nh+hgo", NeoHookean{0.05});
    m.parts.push_back(HgoFiber{0.17763, -0.16091});
    c.push_back({"NeoHookeanPlusHgo", m, a0});
  }
  c.push_back({"VerondaWestmann", One("vw", VerondaWestmann{0.1, 2.0})});
  // FEBio "trans iso Mooney-Rivlin" fibers: a toe with a kink at lam_max, the
  // C1 form (c3 = 0), and FEBio's ligament constants (c4 = 116: the Ei branch
  // of the energy and a stiff linear part).
  c.push_back({"ExpLinearFiber", One("el", ExpLinearFiber{0.02, 15.0, 3.0, 1.12}), a0});
  c.push_back({"ExpLinearFiberC1", One("el", ExpLinearFiber{0.0, 20.0, 2.0, 1.1}), a0});
  c.push_back({"ExpLinearFiberLigament", One("el", ExpLinearFiber{0.0139, 116.22, 535.039, 1.046}), a0});
  {
    Material m = One("timr", MooneyRivlin{0.1, 0.02});
    m.parts.push_back(ExpLinearFiber{0.02, 15.0, 3.0, 1.12});
    c.push_back({"TransIsoMooneyRivlin", m, a0});
  }
  // Coupled laws (full C, not projected): FEBio's neo-Hookean and isotropic
  // elastic, from E = 1, v = 0.3 and a nearly incompressible v = 0.49.
  for (double v : {0.3, 0.49}) {
    const Lame l = LameFromYoungPoisson(1.0, v);
    const std::string tag = v < 0.4 ? "" : "NearlyIncompressible";
    c.push_back({"CoupledNeoHookean" + tag, One("cnh", CoupledNeoHookean{l.mu, l.lambda}), Vec3::Zero(), 0.0,
                 true, false, l.lambda + 2 * l.mu / 3});
    c.push_back({"StVenantKirchhoff" + tag, One("svk", StVenantKirchhoff{l.mu, l.lambda}), Vec3::Zero(), 0.0,
                 true, false, l.lambda + 2 * l.mu / 3});
  }
  c.push_back({"MusclePresetPassive", MusclePreset(0.3), a0, 0.0});
  c.push_back({"MusclePresetActive", MusclePreset(0.3), a0, 0.7, false, false});
  c.push_back({"TendonPreset", TendonPreset(), a0});
  c.push_back({"AponeurosisPreset", AponeurosisPreset()});
  {
    ActiveFiber k;
    k.law.tau_max = 0.3;
    c.push_back({"ActiveKirchhoff", One("act", k), a0, 0.6, false, false});
    ActiveFiber s = k;
    s.measure = ActiveFiber::Measure::kCauchy;
    c.push_back({"ActiveCauchy", One("act", s), a0, 1.0, false, false});
    ActiveFiber d = k;
    d.measure = ActiveFiber::Measure::kKirchhoffDeviatoric;
    c.push_back({"ActiveKirchhoffDeviatoric", One("act", d), a0, 0.9, false, false});
    // Hill's force-velocity factor: from a start stretch of 1.05 over 50 ms the
    // deformations below shorten and lengthen the fibre at up to ~6 /s (both
    // branches of f, x = r / v_max within (-0.6, 0.6)).
    ActiveFiber kv = k;
    kv.force_velocity.enabled = true;
    c.push_back({"ActiveKirchhoffForceVelocity", One("act", kv), a0, 0.8, false, false, 0.0, 1.05, 0.05});
    ActiveFiber cv = s;
    cv.force_velocity = kv.force_velocity;
    c.push_back({"ActiveCauchyForceVelocity", One("act", cv), a0, 1.0, false, false, 0.0, 0.95, 0.02});
    ActiveFiber dv = d;
    dv.force_velocity = kv.force_velocity;
    dv.force_velocity.eccentric_max = 1.8;
    c.push_back({"ActiveKirchhoffDeviatoricForceVelocity", One("act", dv), a0, 0.9, false, false, 0.0, 1.0, 0.1});
    Material mv = MusclePreset(0.3);
    for (IsochoricPart& part : mv.parts)
      if (auto* a = std::get_if<ActiveFiber>(&part)) a->force_velocity.enabled = true;
    c.push_back({"MusclePresetActiveForceVelocity", mv, a0, 0.7, false, false, 0.0, 1.1, 0.025});
  }
  return c;
}

class MaterialConformance : public ::testing::TestWithParam<MaterialCase> {
 protected:
  // Deformations: random (stretches 0.75..1.35, J != 1), two exactly equal and
  // two nearly equal principal stretches, and fiber-aligned stretches.
  static std::vector<Mat3> Deformations() {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> u(0.75, 1.35);
    std::vector<Mat3> Fs;
    for (int s = 0; s < 8; ++s)
      Fs.push_back(RandomRotation(rng) * Vec3(u(rng), u(rng), u(rng)).asDiagonal() *
                   RandomRotation(rng));
    const Mat3 R = RandomRotation(rng), Q = RandomRotation(rng);
    Fs.push_back(R * Vec3(1.25, 1.25, 0.64).asDiagonal() * Q.transpose());
    Fs.push_back(R * Vec3(1.3, 1.3 * (1 + 1e-9), 0.7).asDiagonal() * Q.transpose());
    Fs.push_back(R * Vec3(0.8, 0.8 * (1 + 1e-7), 1.5).asDiagonal() * Q.transpose());
    const Vec3 a0 = CaseFiber();
    Fs.push_back(R * (Mat3::Identity() + 0.25 * a0 * a0.transpose()));
    Fs.push_back(Mat3::Identity() + 0.4 * a0 * a0.transpose() +
                 0.2 * a0 * RandomUnit(rng).transpose());
    Fs.push_back(R * (Mat3::Identity() + 0.15 * a0 * a0.transpose()) *
                 Vec3(1.1, 1.1 * (1 + 1e-9), 1.1 * (1 + 2e-9)).asDiagonal());
    return Fs;
  }
  // Fiber parts have a tangent jump at I4_bar = 1: finite differences across
  // it are meaningless, so deformations within 1e-3 of it are skipped.
  bool NearKink(const Mat3& F) const {
    const Vec3& a0 = GetParam().a0;
    if (a0.squaredNorm() == 0) return false;
    const Mat3 C = F.transpose() * F;
    const double J = F.determinant();
    const double i4 = std::pow(J, -2.0 / 3.0) * a0.dot(C * a0);
    return std::abs(i4 - 1) < 1e-3 || std::abs(a0.dot(C * a0) - 1) < 1e-3;
  }
  IsochoricResponse At(const Mat3& F) const {
    const MaterialCase& c = GetParam();
    return Eval(c.material, F, c.a0, c.activation, c.fiber_stretch_start, c.dt);
  }
};

TEST_P(MaterialConformance, ZeroStressAtIdentity) {
  const IsochoricResponse r = At(Mat3::Identity());
  EXPECT_EQ(r.W, 0.0);
  if (GetParam().activation > 0) {
    // Passive parts are stress free; the active stress is a prestress
    // T(1) along the fiber (plus -T/3 I for the deviatoric measure).
    MaterialPointInput in;
    in.a0 = GetParam().a0;
    in.activation = GetParam().activation;
    in.fiber_stretch_start = GetParam().fiber_stretch_start;
    in.dt = GetParam().dt;
    const Material& m = GetParam().material;
    EXPECT_LT(EvaluateIsochoric(m, in, PartSelection::kIsotropicMatrix).S.norm(), 1e-15);
    EXPECT_LT(EvaluateIsochoric(m, in, PartSelection::kPassiveFibers).S.norm(), 1e-15);
    const Vec3 a0 = in.a0;
    const Vec3 b1 = a0.unitOrthogonal(), b2 = a0.cross(b1);
    double T1 = 0;
    for (const auto& part : m.parts) {
      if (const auto* act = std::get_if<ActiveFiber>(&part)) {
        const double f = act->force_velocity.enabled && in.dt > 0
                             ? act->force_velocity.Factor((1.0 - in.fiber_stretch_start) / in.dt)
                             : 1.0;
        T1 += act->law.StressFromActivation(in.activation, 1.0) * f;
      }
    }
    ASSERT_GT(T1, 0);
    EXPECT_LT((r.S * a0 - a0.dot(r.S * a0) * a0).norm(), 1e-15 * T1);
    EXPECT_NEAR(b1.dot(r.S * b1), b2.dot(r.S * b2), 1e-15 * T1);
    EXPECT_NEAR(b1.dot(r.S * b2), 0, 1e-15 * T1);
    EXPECT_NEAR(a0.dot(r.S * a0) - b1.dot(r.S * b1), T1, 1e-14 * T1);
  } else {
    EXPECT_LT(r.S.norm(), 1e-15) << r.S;
  }
}

TEST_P(MaterialConformance, StressIsTwiceEnergyDerivativeWrtC) {
  if (!GetParam().has_energy) GTEST_SKIP() << "no strain energy (active stress)";
  int checked = 0;
  for (const Mat3& F : Deformations()) {
    if (NearKink(F)) continue;
    const Mat3 C = F.transpose() * F;
    const Mat3 S = At(F).S;
    if (S.norm() < 1e-6 * std::max(1e-3, InitialShearModulus(GetParam().material)))
      continue;  // fibers slack, matrix absent: nothing to compare
    Mat3 Sfd;
    const double h = 1e-5;
    for (int k = 0; k < 3; ++k)
      for (int l = k; l < 3; ++l) {
        Mat3 dC = Mat3::Zero();
        dC(k, l) += h;
        dC(l, k) += (k == l) ? 0 : h;  // symmetric perturbation
        const double Wp = At(SqrtSym(C + dC)).W, Wm = At(SqrtSym(C - dC)).W;
        const double d = (Wp - Wm) / (2 * h);
        Sfd(k, l) = Sfd(l, k) = (k == l) ? 2 * d : d;
      }
    EXPECT_LT(RelErr(S, Sfd), 1e-6) << "F =\n" << F << "\nS =\n" << S << "\nS_fd =\n" << Sfd;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST_P(MaterialConformance, FirstPiolaIsEnergyDerivativeWrtF) {
  if (!GetParam().has_energy) GTEST_SKIP() << "no strain energy (active stress)";
  int checked = 0;
  for (const Mat3& F : Deformations()) {
    if (NearKink(F)) continue;
    const Mat3 P = F * At(F).S;
    if (P.norm() < 1e-6 * std::max(1e-3, InitialShearModulus(GetParam().material))) continue;
    Mat3 Pfd;
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Mat3 dF = Mat3::Zero();
        dF(i, j) = h;
        Pfd(i, j) = (At(F + dF).W - At(F - dF).W) / (2 * h);
      }
    EXPECT_LT(RelErr(P, Pfd), 1e-6) << "F =\n" << F;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST_P(MaterialConformance, TangentIsStressDerivativeWrtE) {
  int checked = 0;
  std::vector<Mat3> Fs = Deformations();
  // Exactly three nearly-equal stretches around the identity.
  std::mt19937 rng(77);
  const Mat3 Q = RandomRotation(rng);
  Fs.push_back(Q * Vec3(1, 1 + 1e-9, 1 + 2e-9).asDiagonal() * Q.transpose());
  Fs.push_back(Mat3::Identity());
  for (const Mat3& F : Fs) {
    if (NearKink(F)) continue;
    const Mat3 C = F.transpose() * F;
    const Mat6 CC = At(F).CC;
    if (CC.norm() == 0) continue;  // slack fibers only
    Mat6 CCfd;
    const double h = 1e-6;
    for (int b = 0; b < 6; ++b) {
      // Engineering strain component b by h: dC = 2 dE.
      Mat3 dC = Mat3::Zero();
      const int k = b < 3 ? b : (b == 3 ? 0 : (b == 4 ? 1 : 0));
      const int l = b < 3 ? b : (b == 3 ? 1 : 2);
      if (k == l) dC(k, k) = 2 * h;
      else dC(k, l) = dC(l, k) = h;
      CCfd.col(b) = (ToVoigt(At(SqrtSym(C + dC)).S) - ToVoigt(At(SqrtSym(C - dC)).S)) / (2 * h);
    }
    EXPECT_LT(RelErr(CC, CCfd), 1e-6) << "F =\n" << F << "\nCC =\n" << CC << "\nfd =\n" << CCfd;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST_P(MaterialConformance, ObjectiveUnderRotation) {
  std::mt19937 rng(99);
  for (const Mat3& F : Deformations()) {
    const Mat3 Q = RandomRotation(rng);
    const IsochoricResponse r = At(F), rq = At(Q * F);
    EXPECT_NEAR(rq.W, r.W, 1e-13 * (std::abs(r.W) + 1e-3));
    if (r.S.norm() > 0) {
      EXPECT_LT(RelErr(rq.S, r.S), 1e-12);
    }
    // 1e-11: the active tangent T'/lambda^3 - 2 T/lambda^4 loses ~3 digits
    // to cancellation where the two terms nearly balance.
    if (r.CC.norm() > 0) {
      EXPECT_LT(RelErr(rq.CC, r.CC), 1e-11);
    }
  }
}

TEST_P(MaterialConformance, IsochoricStressIsDeviatoricAndEnergyScaleInvariant) {
  if (!GetParam().deviatoric) GTEST_SKIP() << "active stress or coupled law: not projected (documented)";
  for (const Mat3& F : Deformations()) {
    const Mat3 C = F.transpose() * F;
    const IsochoricResponse r = At(F);
    const double scale = r.S.norm() * C.norm() + 1e-300;
    EXPECT_LT(std::abs((r.S.array() * C.array()).sum()) / scale, 1e-13);
    for (double s : {0.8, 1.3}) {
      const IsochoricResponse rs = At(s * F);
      EXPECT_NEAR(rs.W, r.W, 1e-12 * (std::abs(r.W) + 1e-6));
      // S = 2 dW/dC is homogeneous of degree -1 in C.
      if (r.S.norm() > 0) {
        EXPECT_LT(RelErr(rs.S * s * s, r.S), 1e-12);
      }
    }
  }
}

TEST_P(MaterialConformance, SmoothThroughEqualStretches) {
  // (1, 1+1e-9, 1+2e-9) and the exact identity must agree to O(1e-9) (for the
  // isotropic parts: fibers have their tension-only kink at the identity); and
  // the full material the same near a non-trivial double stretch.
  std::mt19937 rng(5);
  const Mat3 Q = RandomRotation(rng);
  MaterialPointInput in0, in1;
  in1.F = Q * Vec3(1, 1 + 1e-9, 1 + 2e-9).asDiagonal() * Q.transpose();
  const Material& m = GetParam().material;
  const IsochoricResponse r0 = EvaluateIsochoric(m, in0, PartSelection::kIsotropicMatrix);
  const IsochoricResponse r1 = EvaluateIsochoric(m, in1, PartSelection::kIsotropicMatrix);
  // The perturbation's strain is ~1e-9; a coupled law also feels its volume
  // change, through its bulk modulus.
  const double mu = std::max({InitialShearModulus(m), GetParam().bulk0, 1e-2});
  EXPECT_LT((r1.S - r0.S).norm(), 1e-7 * mu);
  if (r0.CC.norm() > 0) {
    EXPECT_LT(RelErr(r1.CC, r0.CC), 1e-7);
  }
  const Mat3 F2 = Q * Vec3(1.3, 1.3, 0.8).asDiagonal();
  const Mat3 F3 = Q * Vec3(1.3, 1.3 * (1 + 1e-10), 0.8).asDiagonal();
  ASSERT_FALSE(NearKink(F2));
  const IsochoricResponse r2 = At(F2), r3 = At(F3);
  if (r2.S.norm() > 0) {
    EXPECT_LT(RelErr(r3.S, r2.S), 1e-8);
  }
  if (r2.CC.norm() > 0) {
    EXPECT_LT(RelErr(r3.CC, r2.CC), 1e-8);
  }
}

TEST_P(MaterialConformance, SmallStrainTangentIsIsotropicShearPlusFibers) {
  // At the identity the matrix tangent is 2 mu0 (II - 1/3 I (x) I), i.e. the
  // initial shear modulus reported by InitialShearModulus (coupled laws add
  // their bulk modulus: lambda I (x) I + 2 mu II).
  const Material& m = GetParam().material;
  MaterialPointInput in;
  const IsochoricResponse r = EvaluateIsochoric(m, in, PartSelection::kIsotropicMatrix);
  Mat6 ref = Mat6::Zero();
  const double mu0 = InitialShearModulus(m);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) ref(i, j) = -2.0 / 3.0 * mu0;
    ref(i, i) = 4.0 / 3.0 * mu0;
    ref(i + 3, i + 3) = mu0;
  }
  ref.topLeftCorner<3, 3>().array() += GetParam().bulk0;
  EXPECT_LT((r.CC - ref).norm(), 1e-12 * (mu0 + GetParam().bulk0 + 1e-300) + 1e-300);
}

INSTANTIATE_TEST_SUITE_P(AllMaterials, MaterialConformance, ::testing::ValuesIn(AllCases()),
                         [](const auto& info) { return info.param.name; });

// ---------------------------------------------------------------------------
// Closed-form incompressible homogeneous deformations (J = 1).
//
// For an isotropic W(I1, I2) the incompressible Cauchy stress is
//   sigma = -p I + 2 W1 B - 2 W2 B^-1,
// and for Ogden, in principal axes, sigma_a = sum_i mu_i lambda_a^alpha_i - p.
// A fiber family adds 2 W4 (F a0) (x) (F a0) (W4 = dW/dI4), an active
// Kirchhoff stress T a (x) a (J = 1: Cauchy = Kirchhoff).
// The implementation's isochoric Cauchy stress sigma_iso = F S F^T / J is
// deviatoric; the pressure p is fixed by the traction-free faces:
//   uniaxial     F = diag(l, l^-1/2, l^-1/2):  sigma11 = s11 - s22  (sigma22 = 0)
//   equibiaxial  F = diag(l, l, l^-2):         sigma11 = s11 - s33  (sigma33 = 0)
//   simple shear F = I + g e1 (x) e2:           sigma12 = s12, and with sigma33 = 0
//                                               sigma11 = s11 - s33, sigma22 = s22 - s33.
// Closed forms (B = F F^T):
//  uniaxial: B = diag(l^2, 1/l, 1/l), I1 = l^2 + 2/l, I2 = 2 l + 1/l^2
//    sigma = 2 W1 (l^2 - 1/l) + 2 W2 (l - 1/l^2) = 2 (l^2 - 1/l)(W1 + W2/l)
//    NH: mu (l^2 - 1/l);  MR: 2 (l^2 - 1/l)(c1 + c2/l);  Yeoh: 2 W1(I1) (l^2 - 1/l)
//    Ogden: sum mu_i (l^a_i - l^(-a_i/2));  fiber along e1 (I4 = l^2): + 2 W4 l^2
//  equibiaxial: B = diag(l^2, l^2, l^-4), I1 = 2 l^2 + l^-4, I2 = l^4 + 2 l^-2
//    sigma = 2 W1 (l^2 - l^-4) + 2 W2 (l^4 - l^-2) = 2 (l^2 - l^-4)(W1 + l^2 W2)
//    Ogden: sum mu_i (l^a_i - l^(-2 a_i));  fiber along e1: sigma11 += 2 W4 l^2
//  simple shear: B = [1+g^2 g 0; g 1 0; 0 0 1], B^-1 = [1 -g 0; -g 1+g^2 0; 0 0 1],
//    I1 = I2 = 3 + g^2:  sigma12 = 2 g (W1 + W2), sigma11 = 2 W1 g^2, sigma22 = -2 W2 g^2
//    Ogden: principal stretches l1 = g/2 + sqrt(1 + g^2/4), l2 = 1/l1, l3 = 1; in the
//    1-2 plane sigma = alpha I + beta B with beta = (sigma_1 - sigma_2)/(l1^2 - l2^2)
//    and l1^2 - l2^2 = g sqrt(4 + g^2), so sigma12 = beta g =
//    sum mu_i (l1^a_i - l1^-a_i) / sqrt(4 + g^2), and sigma11 - sigma22 = g sigma12.
//    fiber along e2 (F a0 = (g, 1, 0), I4 = 1 + g^2): sigma12 += 2 W4 g,
//    sigma11 += 2 W4 g^2, sigma22 += 2 W4.

Mat3 IsoCauchy(const Material& m, const Mat3& F, const Vec3& a0 = Vec3::Zero(),
               double act = 0) {
  return F * Eval(m, F, a0, act).S * F.transpose() / F.determinant();
}
Mat3 Uniaxial(double l) { return Vec3(l, 1 / std::sqrt(l), 1 / std::sqrt(l)).asDiagonal(); }
Mat3 Equibiaxial(double l) { return Vec3(l, l, 1 / (l * l)).asDiagonal(); }
Mat3 Shear(double g) {
  Mat3 F = Mat3::Identity();
  F(0, 1) = g;
  return F;
}

// W4 of the HGO fiber.
double HgoW4(const HgoFiber& f, double i4) {
  return i4 > 1 ? f.k1 * (i4 - 1) * std::exp(f.k2 * (i4 - 1) * (i4 - 1)) : 0.0;
}

void ExpectRel(double value, double ref, double tol, const std::string& what) {
  EXPECT_LE(std::abs(value - ref), tol * std::abs(ref)) << what << ": " << value << " vs " << ref;
}

constexpr double kClosedFormTol = 1e-10;
const std::vector<double> kStretches = {0.6, 0.8, 0.95, 1.05, 1.2, 1.5, 1.9};
const std::vector<double> kShears = {0.05, 0.3, 0.8, 1.5};

// Checks the three deformations for an isotropic material given the closed-form
// uniaxial/equibiaxial stress and the simple-shear (sigma12, sigma11, sigma22).
template <class Uni, class Equi, class Sh>
void CheckIsotropicClosedForms(const Material& m, Uni uni, Equi equi, Sh shear) {
  for (double l : kStretches) {
    const Mat3 su = IsoCauchy(m, Uniaxial(l));
    ExpectRel(su(0, 0) - su(1, 1), uni(l), kClosedFormTol, "uniaxial l=" + std::to_string(l));
    EXPECT_NEAR(su(1, 1), su(2, 2), 1e-14 * su.norm());
    const Mat3 se = IsoCauchy(m, Equibiaxial(l));
    ExpectRel(se(0, 0) - se(2, 2), equi(l), kClosedFormTol, "equibiaxial l=" + std::to_string(l));
    ExpectRel(se(1, 1) - se(2, 2), equi(l), kClosedFormTol, "equibiaxial 22");
  }
  for (double g : kShears) {
    const Mat3 ss = IsoCauchy(m, Shear(g));
    const Vec3 ref = shear(g);  // sigma12, sigma11, sigma22 (sigma33 = 0)
    ExpectRel(ss(0, 1), ref(0), kClosedFormTol, "shear12 g=" + std::to_string(g));
    if (ref(1) != 0) ExpectRel(ss(0, 0) - ss(2, 2), ref(1), kClosedFormTol, "shear11");
    else EXPECT_NEAR(ss(0, 0) - ss(2, 2), 0, 1e-14 * ss.norm());
    if (ref(2) != 0) ExpectRel(ss(1, 1) - ss(2, 2), ref(2), kClosedFormTol, "shear22");
    else EXPECT_NEAR(ss(1, 1) - ss(2, 2), 0, 1e-14 * ss.norm());
    // Rivlin's universal relation for isotropic materials.
    ExpectRel(ss(0, 0) - ss(1, 1), g * ss(0, 1), kClosedFormTol, "universal relation");
  }
}

TEST(NeoHookeanTest, IncompressibleClosedForms) {
  const double mu = 0.3;
  CheckIsotropicClosedForms(
      One("nh", NeoHookean{mu}), [&](double l) { return mu * (l * l - 1 / l); },
      [&](double l) { return mu * (l * l - std::pow(l, -4)); },
      [&](double g) { return Vec3(mu * g, mu * g * g, 0); });
}

TEST(MooneyRivlinTest, IncompressibleClosedForms) {
  const double c1 = 0.2, c2 = 0.05;
  CheckIsotropicClosedForms(
      One("mr", MooneyRivlin{c1, c2}),
      [&](double l) { return 2 * (l * l - 1 / l) * (c1 + c2 / l); },
      [&](double l) { return 2 * (l * l - std::pow(l, -4)) * (c1 + c2 * l * l); },
      [&](double g) { return Vec3(2 * g * (c1 + c2), 2 * c1 * g * g, -2 * c2 * g * g); });
}

TEST(YeohTest, IncompressibleClosedFormsWithAponeurosisConstants) {
  const Yeoh y{0.3, 0.8, 8.0};
  auto W1 = [&](double I1) {
    const double d = I1 - 3;
    return y.c10 + 2 * y.c20 * d + 3 * y.c30 * d * d;
  };
  CheckIsotropicClosedForms(
      One("yeoh", y), [&](double l) { return 2 * W1(l * l + 2 / l) * (l * l - 1 / l); },
      [&](double l) {
        return 2 * W1(2 * l * l + std::pow(l, -4)) * (l * l - std::pow(l, -4));
      },
      [&](double g) {
        const double w1 = W1(3 + g * g);
        return Vec3(2 * g * w1, 2 * w1 * g * g, 0);
      });
}

void CheckOgdenClosedForms(const Ogden& o) {
  auto sum = [&](auto term) {
    double s = 0;
    for (size_t i = 0; i < o.mu.size(); ++i) s += term(o.mu[i], o.alpha[i]);
    return s;
  };
  CheckIsotropicClosedForms(
      One("ogden", o),
      [&](double l) {
        return sum([&](double mu, double a) { return mu * (std::pow(l, a) - std::pow(l, -a / 2)); });
      },
      [&](double l) {
        return sum([&](double mu, double a) { return mu * (std::pow(l, a) - std::pow(l, -2 * a)); });
      },
      [&](double g) {
        const double l1 = g / 2 + std::sqrt(1 + g * g / 4);
        const double s12 = sum([&](double mu, double a) {
                             return mu * (std::pow(l1, a) - std::pow(l1, -a));
                           }) / std::sqrt(4 + g * g);
        // sigma_1 - sigma_3 and sigma_2 - sigma_3 rotated into the 1-2 frame:
        // sigma = alpha I + beta B in-plane, beta = s12/g, sigma_22 = alpha + beta,
        // alpha + beta l2^2 = sigma_2 (relative to sigma_3).
        const double l2 = 1 / l1, beta = s12 / g;
        const double sig2 = sum([&](double mu, double a) { return mu * (std::pow(l2, a) - 1); });
        const double alpha = sig2 - beta * l2 * l2;
        return Vec3(s12, alpha + beta * (1 + g * g), alpha + beta);
      });
}

TEST(OgdenTest, IncompressibleClosedFormsWithMuscleConstants) {
  CheckOgdenClosedForms(Ogden{{0.01522, 0.03846, 0.0376, -2e-5}, {2, -2, 4, -4}});
}
TEST(OgdenTest, IncompressibleClosedFormsWithTendonConstants) {
  CheckOgdenClosedForms(Ogden{{0.1522, 0.3846, 0.376, -2e-3}, {2, -2, 4, -4}});
}
TEST(OgdenTest, IncompressibleClosedFormsWithFractionalExponents) {
  CheckOgdenClosedForms(Ogden{{0.05, -0.002, 0.01}, {1.3, -7.5, 0.5}});
}

TEST(OgdenTest, TwoTermOgdenEqualsMooneyRivlinAndOneTermEqualsNeoHookean) {
  // alpha = 2: sum lbar^2 = I1_bar; alpha = -2: sum lbar^-2 = I2_bar (det C_bar = 1).
  const double c1 = 0.2, c2 = 0.05;
  const Material og = One("o", Ogden{{2 * c1, -2 * c2}, {2, -2}});
  const Material mr = One("mr", MooneyRivlin{c1, c2});
  const Material og1 = One("o1", Ogden{{0.3}, {2}});
  const Material nh = One("nh", NeoHookean{0.3});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.7, 1.4);
  for (int s = 0; s < 10; ++s) {
    const Mat3 F = RandomRotation(rng) * Vec3(u(rng), u(rng), u(rng)).asDiagonal() *
                   RandomRotation(rng);
    const IsochoricResponse a = Eval(og, F, Vec3::Zero(), 0), b = Eval(mr, F, Vec3::Zero(), 0);
    EXPECT_NEAR(a.W, b.W, 1e-13);
    EXPECT_LT(RelErr(a.S, b.S), 1e-12);
    EXPECT_LT(RelErr(a.CC, b.CC), 1e-12);
    const IsochoricResponse c = Eval(og1, F, Vec3::Zero(), 0), d = Eval(nh, F, Vec3::Zero(), 0);
    EXPECT_NEAR(c.W, d.W, 1e-13);
    EXPECT_LT(RelErr(c.S, d.S), 1e-12);
    EXPECT_LT(RelErr(c.CC, d.CC), 1e-12);
  }
}

TEST(OgdenTest, ExactAtEqualAndNearlyEqualStretches) {
  // Uniaxial stretch has two exactly equal stretches; perturbing them by 1e-9
  // (relative) must change the stress by O(1e-9) only, and the stress must
  // match the closed form at both.
  const Ogden o{{0.1522, 0.3846, 0.376, -2e-3}, {2, -2, 4, -4}};
  const Material m = One("o", o);
  const double l = 1.3;
  double ref = 0;
  for (size_t i = 0; i < o.mu.size(); ++i)
    ref += o.mu[i] * (std::pow(l, o.alpha[i]) - std::pow(l, -o.alpha[i] / 2));
  const Mat3 s0 = IsoCauchy(m, Uniaxial(l));
  const Mat3 F1 = Vec3(l, (1 + 1e-9) / std::sqrt(l), 1 / ((1 + 1e-9) * std::sqrt(l))).asDiagonal();
  const Mat3 s1 = IsoCauchy(m, F1);
  ExpectRel(s0(0, 0) - s0(1, 1), ref, kClosedFormTol, "equal");
  ExpectRel(s1(0, 0) - 0.5 * (s1(1, 1) + s1(2, 2)), ref, 1e-8, "nearly equal");
}

// Transversely isotropic: matrix + a fiber family along the loading
// direction, w4(I4) = dW/dI4 of the fiber in closed form.
template <class W4>
void CheckFiberClosedForms(const IsochoricPart& f, W4 w4, double mu) {
  Material m = One("nh+fiber", NeoHookean{mu});
  m.parts.push_back(f);
  const Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY();
  for (double l : kStretches) {
    const Mat3 su = IsoCauchy(m, Uniaxial(l), e1);
    const double fiber = 2 * w4(l * l) * l * l;
    ExpectRel(su(0, 0) - su(1, 1), mu * (l * l - 1 / l) + fiber, kClosedFormTol,
              "uniaxial l=" + std::to_string(l));
    const Mat3 se = IsoCauchy(m, Equibiaxial(l), e1);
    const double matrix = mu * (l * l - std::pow(l, -4));
    ExpectRel(se(0, 0) - se(2, 2), matrix + fiber, kClosedFormTol, "equibiaxial 11");
    // sigma22 - sigma33 is the matrix part alone, a small difference of two
    // entries that both carry -1/3 of the (up to 1e6 times larger) fiber
    // stress: rounding is relative to the fiber stress there.
    EXPECT_LE(std::abs(se(1, 1) - se(2, 2) - matrix),
              kClosedFormTol * std::max(std::abs(matrix), fiber))
        << "equibiaxial 22";
  }
  for (double g : kShears) {
    const Mat3 ss = IsoCauchy(m, Shear(g), e2);
    const double w4g = w4(1 + g * g);
    ExpectRel(ss(0, 1), mu * g + 2 * w4g * g, kClosedFormTol, "shear12");
    ExpectRel(ss(0, 0) - ss(2, 2), mu * g * g + 2 * w4g * g * g, kClosedFormTol, "shear11");
    ExpectRel(ss(1, 1) - ss(2, 2), 2 * w4g, kClosedFormTol, "shear22");
    // Fiber along e1 is not stretched by this shear (F e1 = e1): matrix only.
    const Mat3 s1 = IsoCauchy(m, Shear(g), e1);
    ExpectRel(s1(0, 1), mu * g, kClosedFormTol, "shear12, unstretched fiber");
  }
}

void CheckFiberClosedForms(const HgoFiber& f, double mu) {
  CheckFiberClosedForms(f, [&](double i4) { return HgoW4(f, i4); }, mu);
}

TEST(HgoFiberTest, IncompressibleClosedFormsStudySofteningK2) {
  CheckFiberClosedForms(HgoFiber{0.17763, -0.16091}, 0.05);
}
TEST(HgoFiberTest, IncompressibleClosedFormsZeroK2) {
  CheckFiberClosedForms(HgoFiber{0.17763, 0.0}, 0.05);
}
TEST(HgoFiberTest, IncompressibleClosedFormsStiffeningK2) {
  CheckFiberClosedForms(HgoFiber{0.05, 2.0}, 0.05);
}

// ---------------------------------------------------------------------------
// FEBio's Veronda-Westmann and trans iso Mooney-Rivlin (exp-linear fiber)

// W1 = c1 c2 exp(c2 (I1 - 3)), W2 = -c1 c2 / 2 in the closed forms above.
TEST(VerondaWestmannTest, IncompressibleClosedForms) {
  const double c1 = 0.1, c2 = 2.0;
  auto w1 = [&](double I1) { return c1 * c2 * std::exp(c2 * (I1 - 3)); };
  const double w2 = -0.5 * c1 * c2;
  CheckIsotropicClosedForms(
      One("vw", VerondaWestmann{c1, c2}),
      [&](double l) { return 2 * (l * l - 1 / l) * (w1(l * l + 2 / l) + w2 / l); },
      [&](double l) {
        return 2 * (l * l - std::pow(l, -4)) * (w1(2 * l * l + std::pow(l, -4)) + l * l * w2);
      },
      [&](double g) {
        const double W1 = w1(3 + g * g);
        return Vec3(2 * g * (W1 + w2), 2 * W1 * g * g, -2 * w2 * g * g);
      });
  EXPECT_DOUBLE_EQ(InitialShearModulus(One("vw", VerondaWestmann{c1, c2})), c1 * c2);
}

// FEBio's fiber stress sn(lbar) = lbar dW/dlbar of FEFiberExpLinearUC, written
// out independently of the implementation; dW/dI4 = sn / (2 I4).
double ExpLinearSn(const ExpLinearFiber& f, double lam) {
  if (lam < 1) return 0;
  const double c3 = f.c3 == 0 ? f.c5 / f.c4 * std::exp(-f.c4 * (f.lam_max - 1)) : f.c3;
  if (lam < f.lam_max) return c3 * (std::exp(f.c4 * (lam - 1)) - 1);
  return f.c5 * lam + c3 * (std::exp(f.c4 * (f.lam_max - 1)) - 1) - f.c5 * f.lam_max;
}

TEST(ExpLinearFiberTest, IncompressibleClosedForms) {
  // The stretches 0.6 ... 1.9 and shears cover the slack, toe and linear parts.
  for (const ExpLinearFiber& f : {ExpLinearFiber{0.02, 15.0, 3.0, 1.12}, ExpLinearFiber{0.0, 20.0, 2.0, 1.1},
                                  ExpLinearFiber{0.0139, 116.22, 535.039, 1.046}}) {
    CheckFiberClosedForms(f, [&](double i4) { return ExpLinearSn(f, std::sqrt(i4)) / (2 * i4); }, 0.05);
  }
}

// FEBio writes the trans iso Mooney-Rivlin Cauchy stress spatially
// (FETransIsoMooneyRivlin::DevStress): with Bbar = J^-2/3 F F^T,
//   sigma = 2/J dev[(c1 + c2 I1bar) Bbar - c2 Bbar^2] + dev(sn(lbar)/J a (x) a),
// a = F a0 / |F a0|, lbar = J^-1/3 |F a0|. cosim's material-form S pushed
// forward must equal it at compressible (J != 1) deformations too.
TEST(ExpLinearFiberTest, TransIsoMooneyRivlinEqualsFebiosSpatialStress) {
  const double c1 = 0.1, c2 = 0.02;
  const ExpLinearFiber f{0.02, 15.0, 3.0, 1.12};
  Material m = One("timr", MooneyRivlin{c1, c2});
  m.parts.push_back(f);
  std::mt19937 rng(4321);
  std::uniform_real_distribution<double> u(0.8, 1.3);
  const Vec3 a0 = CaseFiber();
  auto dev = [](const Mat3& A) { return Mat3(A - A.trace() / 3 * Mat3::Identity()); };
  int toe = 0, linear = 0;
  auto check = [&](const Mat3& F) {
    const double J = F.determinant();
    const Mat3 Bb = std::pow(J, -2.0 / 3.0) * F * F.transpose();
    const double I1 = Bb.trace();
    const Vec3 fa = F * a0;
    const double lbar = fa.norm() / std::cbrt(J);
    const Vec3 a = fa.normalized();
    const Mat3 ref = 2 / J * dev((c1 + c2 * I1) * Bb - c2 * Bb * Bb) +
                     dev(ExpLinearSn(f, lbar) / J * a * a.transpose());
    const Mat3 sigma = IsoCauchy(m, F, a0);
    EXPECT_LT(RelErr(sigma, ref), 1e-13) << "F =\n" << F << "\nlbar = " << lbar;
    toe += lbar > 1 && lbar < f.lam_max;
    linear += lbar >= f.lam_max;
  };
  for (int s = 0; s < 40; ++s) {
    // One draw per statement: the order of evaluation of function arguments is unspecified
    // (GCC and Clang differ), and the deformations must be the same with every compiler.
    const Mat3 Q1 = RandomRotation(rng);
    const double d0 = u(rng), d1 = u(rng), d2 = u(rng);
    const Mat3 Q2 = RandomRotation(rng);
    check(Q1 * Vec3(d0, d1, d2).asDiagonal() * Q2);
  }
  // Stretches along the fiber (J = 1.01^3 lam, lbar = lam^(2/3)) that reach both the toe
  // (lam 1.08, 1.15) and the linear part (1.3 ... 1.8), whatever the random draws gave.
  for (double lam : {1.08, 1.15, 1.3, 1.45, 1.6, 1.8}) {
    const Mat3 F = 1.01 * (Mat3::Identity() + (lam - 1) * a0 * a0.transpose());
    check(F);
    check(RandomRotation(rng) * F);
  }
  EXPECT_GE(toe, 3);
  EXPECT_GE(linear, 3);
}

// The toe energy c3 [exp(-c4) (Ei(c4 lbar) - Ei(c4)) - ln lbar] (FEBio's
// DevFiberStrainEnergyDensity) is integrated by Gauss-Legendre where that
// form cancels (c4 (lbar - 1) <= 1): both agree where the form is still
// accurate, the energy is continuous at lam_max, and it stays finite where
// Ei(c4 lbar) alone would overflow (c4 lbar > 710).
TEST(ExpLinearFiberTest, EnergyMatchesFebiosClosedFormAndStaysFinite) {
  auto W = [](const ExpLinearFiber& f, double lbar) {
    MaterialPointInput in;
    in.F = Uniaxial(lbar);  // J = 1: lbar is the fiber stretch along e1
    in.a0 = Vec3::UnitX();
    return Evaluate(f, in).W;
  };
  const ExpLinearFiber f{0.02, 10.0, 3.0, 1.5};
  for (double lbar : {1.02, 1.05, 1.099, 1.1, 1.101, 1.2, 1.45}) {
    const double closed = f.c3 * (std::exp(-f.c4) * (std::expint(f.c4 * lbar) - std::expint(f.c4)) - std::log(lbar));
    // The closed form itself loses ~log10(1/(c4 (lbar - 1))^2) digits to cancellation.
    EXPECT_NEAR(W(f, lbar), closed, 1e-13 * f.c3 / f.c4) << lbar;
  }
  // Across lam_max the energy is continuous with slope sn / lbar from both sides.
  const double h = 1e-6, slope = ExpLinearSn(f, 1.5) / 1.5;
  EXPECT_NEAR((W(f, 1.5 + h) - W(f, 1.5)) / h, slope, 1e-5 * slope);
  EXPECT_NEAR((W(f, 1.5) - W(f, 1.5 - h)) / h, slope, 1e-5 * slope);
  // Small strain: W ~ c3 c4 (lbar - 1)^2 / 2 (1 + O(lbar - 1)).
  const double d = 1e-5;
  EXPECT_NEAR(W(f, 1 + d), 0.5 * f.c3 * f.c4 * d * d, 1e-4 * 0.5 * f.c3 * f.c4 * d * d);
  // c4 = 800: exp(-c4) Ei(c4 lbar) is finite (1.3e10 at lbar = 1.03), Ei alone is not.
  const ExpLinearFiber stiff{1e-3, 800.0, 50.0, 1.05};
  const double ws = W(stiff, 1.03);
  EXPECT_TRUE(std::isfinite(ws));
  EXPECT_GT(ws, 0);
  // Against the toe integral by the trapezoidal rule on a fine grid.
  double trap = 0;
  const int n = 200000;
  for (int i = 0; i <= n; ++i) {
    const double s = 1 + 0.03 * i / n;
    trap += (i == 0 || i == n ? 0.5 : 1.0) * std::expm1(800.0 * (s - 1)) / s;
  }
  trap *= 0.03 / n * stiff.c3;
  EXPECT_NEAR(ws, trap, 1e-8 * trap);
}

TEST(HgoFiberTest, SmallK2LimitIsQuadratic) {
  // k2 -> 0: W -> k1/2 (I4_bar - 1)^2 continuously (no 0/0).
  const HgoFiber f0{0.2, 0.0}, f1{0.2, 1e-14}, fm{0.2, -1e-14};
  const Vec3 a0 = Vec3::UnitX();
  const Mat3 F = Uniaxial(1.3);
  const double i4 = 1.3 * 1.3;
  const double w0 = Eval(One("h", f0), F, a0, 0).W;
  EXPECT_NEAR(w0, 0.5 * 0.2 * (i4 - 1) * (i4 - 1), 1e-15);
  EXPECT_NEAR(Eval(One("h", f1), F, a0, 0).W, w0, 1e-13 * w0);
  EXPECT_NEAR(Eval(One("h", fm), F, a0, 0).W, w0, 1e-13 * w0);
}

TEST(HgoFiberTest, NoContributionInCompressionOrWithoutFiber) {
  const Material m = One("h", HgoFiber{0.17763, -0.16091});
  const IsochoricResponse rc = Eval(m, Uniaxial(0.9), Vec3::UnitX(), 0);
  EXPECT_EQ(rc.W, 0.0);
  EXPECT_EQ(rc.S.norm(), 0.0);
  EXPECT_EQ(rc.CC.norm(), 0.0);
  const IsochoricResponse rn = Eval(m, Uniaxial(1.3), Vec3::Zero(), 0);
  EXPECT_EQ(rn.S.norm(), 0.0);
  // Softening k2 < 0: dW/dI4 peaks at I4 - 1 = 1/sqrt(2 |k2|) (= 1.763).
  const HgoFiber f{0.17763, -0.16091};
  const double e_peak = 1 / std::sqrt(2 * 0.16091);
  EXPECT_GT(HgoW4(f, 1 + e_peak), HgoW4(f, 1 + 0.99 * e_peak));
  EXPECT_GT(HgoW4(f, 1 + e_peak), HgoW4(f, 1 + 1.01 * e_peak));
}

TEST(HgoFiberTest, NonUnitFiberDirectionIsNormalised) {
  const Material m = One("h", HgoFiber{0.17763, -0.16091});
  const Mat3 F = Uniaxial(1.2);
  const IsochoricResponse a = Eval(m, F, Vec3(1, 0, 0), 0), b = Eval(m, F, Vec3(3, 0, 0), 0);
  EXPECT_LT(RelErr(b.S, a.S), 1e-15);
}

// ---------------------------------------------------------------------------
// Coupled laws: FEBio's neo-Hookean and isotropic elastic (St Venant-Kirchhoff)

// Uniaxial stress, compressible and exact: F = diag(l, t, t), J = l t^2, the
// lateral stress zero.
//  neo-Hookean: J sigma = mu (B - I) + lambda ln J I, so sigma22 = 0 is
//    mu (t^2 - 1) + lambda ln(l t^2) = 0 (solved for t by bisection) and
//    sigma11 = mu (l^2 - t^2) / J.
//  St Venant-Kirchhoff: S = lambda tr E I + 2 mu E, E = diag(l^2 - 1, t^2 - 1, t^2 - 1)/2,
//    S22 = 0 gives t^2 - 1 = -lambda (l^2 - 1) / (2 (lambda + mu)) and
//    S11 = lambda tr E + mu (l^2 - 1), sigma11 = l^2 S11 / J.
// Simple shear F = I + g e1 (x) e2 (J = 1): neo-Hookean sigma = mu (B - I):
//    sigma12 = mu g, sigma11 = mu g^2, sigma22 = sigma33 = 0; SVK: E12 = g/2,
//    E22 = g^2/2, tr E = g^2/2, sigma = F S F^T.
double NeoHookeanLateral(const Lame& lm, double l) {
  auto g = [&](double t) { return lm.mu * (t * t - 1) + lm.lambda * std::log(l * t * t); };
  double a = 0.2, b = 3.0;
  EXPECT_NE(g(a) < 0, g(b) < 0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (a + b);
    if ((g(a) < 0) == (g(mid) < 0)) a = mid;
    else b = mid;
  }
  return 0.5 * (a + b);
}

TEST(CoupledNeoHookeanTest, UniaxialAndSimpleShearClosedForms) {
  for (double v : {0.0, 0.3, 0.49}) {
    const Lame lm = LameFromYoungPoisson(2.0, v);
    EXPECT_NEAR(lm.mu, 2.0 / (2 * (1 + v)), 1e-15);
    EXPECT_NEAR(lm.lambda, v * 2.0 / ((1 + v) * (1 - 2 * v)), 1e-13);
    const Material m = One("cnh", CoupledNeoHookean{lm.mu, lm.lambda});
    for (double l : kStretches) {
      const double t = NeoHookeanLateral(lm, l), J = l * t * t;
      const Mat3 s = IsoCauchy(m, Vec3(l, t, t).asDiagonal());
      EXPECT_NEAR(s(1, 1), 0, 1e-12 * lm.mu) << "v " << v << " l " << l;
      EXPECT_NEAR(s(2, 2), 0, 1e-12 * lm.mu);
      ExpectRel(s(0, 0), lm.mu * (l * l - t * t) / J, kClosedFormTol, "uniaxial l=" + std::to_string(l));
      // Small strain: the lateral contraction is v (l - 1).
      if (std::abs(l - 1) < 0.1) EXPECT_NEAR(1 - t, v * (l - 1), 0.5 * std::abs(l - 1) * std::abs(l - 1) + 1e-12);
    }
    for (double g : kShears) {
      const Mat3 s = IsoCauchy(m, Shear(g));
      ExpectRel(s(0, 1), lm.mu * g, kClosedFormTol, "shear12");
      ExpectRel(s(0, 0), lm.mu * g * g, kClosedFormTol, "shear11");
      EXPECT_NEAR(s(1, 1), 0, 1e-13 * lm.mu);
      EXPECT_NEAR(s(2, 2), 0, 1e-13 * lm.mu);
    }
    // FEBio's energy mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2 at a compressible F.
    const Mat3 F = Vec3(1.2, 0.9, 0.8).asDiagonal();
    const double lnJ = std::log(F.determinant()), I1 = (F.transpose() * F).trace();
    EXPECT_NEAR(Eval(m, F, Vec3::Zero(), 0).W, lm.mu * ((I1 - 3) / 2 - lnJ) + lm.lambda * lnJ * lnJ / 2, 1e-14);
  }
}

TEST(StVenantKirchhoffTest, UniaxialAndSimpleShearClosedForms) {
  for (double v : {0.0, 0.3, 0.49}) {
    const Lame lm = LameFromYoungPoisson(2.0, v);
    const Material m = One("svk", StVenantKirchhoff{lm.mu, lm.lambda});
    for (double l : kStretches) {
      const double t2 = 1 - lm.lambda * (l * l - 1) / (2 * (lm.lambda + lm.mu));  // = 1 - v (l^2 - 1)
      // SVK's known pathology: the lateral stretch vanishes at l^2 = 1 + 1/v
      // (l = 1.73 for v = 0.49); the stretches beyond have no uniaxial state.
      if (t2 < 0.1) continue;
      const double t = std::sqrt(t2), J = l * t2;
      const double trE = 0.5 * (l * l - 1) + (t2 - 1);
      const Mat3 s = IsoCauchy(m, Vec3(l, t, t).asDiagonal());
      EXPECT_NEAR(s(1, 1), 0, 1e-12 * lm.mu) << "v " << v << " l " << l;
      ExpectRel(s(0, 0), l * l * (lm.lambda * trE + lm.mu * (l * l - 1)) / J, kClosedFormTol,
                "uniaxial l=" + std::to_string(l));
      // SVK's uniaxial nominal stress l S11 = E (l^2 - 1) l / 2: Young's modulus times the Green strain.
      ExpectRel(l * (lm.lambda * trE + lm.mu * (l * l - 1)), 2.0 * (l * l - 1) / 2 * l, 1e-12, "E * E11");
    }
    for (double g : kShears) {
      // S = lambda g^2/2 I + mu [0 g 0; g g^2 0; 0 0 0], sigma = F S F^T.
      Mat3 S = lm.lambda * g * g / 2 * Mat3::Identity();
      S(0, 1) += lm.mu * g;
      S(1, 0) += lm.mu * g;
      S(1, 1) += lm.mu * g * g;
      const Mat3 ref = Shear(g) * S * Shear(g).transpose();
      EXPECT_LT(RelErr(IsoCauchy(m, Shear(g)), ref), kClosedFormTol) << g;
    }
  }
}

TEST(CoupledLawTest, ValidationAndModuli) {
  const Lame lm = LameFromYoungPoisson(3.0, 0.25);
  EXPECT_DOUBLE_EQ(InitialShearModulus(One("c", CoupledNeoHookean{lm.mu, lm.lambda})), lm.mu);
  EXPECT_DOUBLE_EQ(InitialShearModulus(One("s", StVenantKirchhoff{lm.mu, lm.lambda})), lm.mu);
  // No volumetric law needed (K = 0); a negative bulk modulus lambda + 2 mu / 3 is refused.
  EXPECT_NO_THROW(ValidateMaterial(One("c", CoupledNeoHookean{lm.mu, lm.lambda})));
  EXPECT_THROW(ValidateMaterial(One("c", CoupledNeoHookean{1.0, -1.0})), std::invalid_argument);
  EXPECT_THROW(ValidateMaterial(One("s", StVenantKirchhoff{0.0, 1.0})), std::invalid_argument);
  EXPECT_THROW(LameFromYoungPoisson(1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(LameFromYoungPoisson(-1.0, 0.2), std::invalid_argument);
  EXPECT_TRUE(IsCoupled(CoupledNeoHookean{}));
  EXPECT_FALSE(IsCoupled(NeoHookean{}));
}

// ---------------------------------------------------------------------------
// Active fiber part

TEST(ActiveFiberTest, UniaxialAlongFiberGivesTheActiveStress) {
  // J = 1, fiber e1 stretched by l: tau = sigma = T(l) e1 (x) e1 exactly
  // (deviatoric measure: T (e1 (x) e1 - I/3), the same after the lateral
  // traction-free pressure).
  for (auto measure : {ActiveFiber::Measure::kKirchhoff, ActiveFiber::Measure::kCauchy,
                       ActiveFiber::Measure::kKirchhoffDeviatoric}) {
    ActiveFiber a;
    a.law.tau_max = 0.3;
    a.measure = measure;
    const Material m = One("a", a);
    for (double l : {0.6, 0.8, 1.0, 1.3}) {
      for (double act : {0.3, 1.0}) {
        const Mat3 s = IsoCauchy(m, Uniaxial(l), Vec3::UnitX(), act);
        const double T = a.law.StressFromActivation(act, l);
        ExpectRel(s(0, 0) - s(1, 1), T, 1e-13, "sigma11");
        EXPECT_NEAR(s(1, 1), s(2, 2), 1e-16);
        EXPECT_NEAR(s(0, 1), 0, 1e-16);
        if (measure != ActiveFiber::Measure::kKirchhoffDeviatoric) {
          EXPECT_NEAR(s(1, 1), 0, 1e-16);
        }
      }
    }
  }
}

TEST(ActiveFiberTest, KirchhoffAndCauchyMeasuresDifferByJ) {
  ActiveFiber k;
  k.law.tau_max = 0.3;
  ActiveFiber c = k;
  c.measure = ActiveFiber::Measure::kCauchy;
  const Vec3 a0 = Vec3(1, 2, 2) / 3.0;
  const Mat3 F = Vec3(1.1, 0.97, 0.95).asDiagonal();  // J != 1
  const double J = F.determinant();
  const Vec3 fa = F * a0;
  const double lam = fa.norm();
  const Mat3 aa = fa * fa.transpose() / (lam * lam);
  const double T = k.law.StressFromActivation(0.8, lam);
  const Mat3 sk = IsoCauchy(One("k", k), F, a0, 0.8);
  const Mat3 sc = IsoCauchy(One("c", c), F, a0, 0.8);
  EXPECT_LT(RelErr(Mat3(sk * J), Mat3(T * aa)), 1e-14);  // Kirchhoff tau = J sigma = T a (x) a
  EXPECT_LT(RelErr(sc, Mat3(T * aa)), 1e-14);      // Cauchy sigma = T a (x) a
  // FEBio "uncoupled active_contraction": sigma = dev(T/J a (x) a).
  ActiveFiber d = k;
  d.measure = ActiveFiber::Measure::kKirchhoffDeviatoric;
  const Mat3 sd = IsoCauchy(One("d", d), F, a0, 0.8);
  const Mat3 ref = T / J * (aa - Mat3::Identity() / 3);
  EXPECT_LT(RelErr(sd, ref), 1e-14);
  EXPECT_LT(std::abs(sd.trace()), 1e-15);
}

TEST(ActiveFiberTest, ZeroWithoutActivationOrFiber) {
  ActiveFiber a;
  a.law.tau_max = 0.3;
  const Material m = One("a", a);
  EXPECT_EQ(Eval(m, Uniaxial(1.1), Vec3::UnitX(), 0).S.norm(), 0.0);
  EXPECT_EQ(Eval(m, Uniaxial(1.1), Vec3::Zero(), 1).S.norm(), 0.0);
  EXPECT_EQ(Eval(m, Uniaxial(0.5), Vec3::UnitX(), 1).S.norm(), 0.0);  // lambda L < l0
}

// ---------------------------------------------------------------------------
// Conventions, presets, selection, bad input

TEST(OgdenConventionTest, AbaqusAndFebioMapToClassic) {
  const std::vector<double> alpha = {2, -2, 4, -4};
  const Ogden classic{{0.01522, 0.03846, 0.0376, -2e-5}, alpha};
  // FEBio c_i = mu_i alpha_i; Abaqus mu_i = mu_i alpha_i / 2 (mu0 = sum mu_i).
  const std::vector<double> c = OgdenCoefficients(classic, OgdenConvention::kFebio);
  const std::vector<double> ab = OgdenCoefficients(classic, OgdenConvention::kAbaqus);
  const Ogden from_febio = FromFebio(c, alpha), from_abaqus = FromAbaqus(ab, alpha);
  double abaqus_mu0 = 0, febio_mu0 = 0;
  for (size_t i = 0; i < alpha.size(); ++i) {
    EXPECT_NEAR(from_febio.mu[i], classic.mu[i], 1e-17);
    EXPECT_NEAR(from_abaqus.mu[i], classic.mu[i], 1e-17);
    abaqus_mu0 += ab[i];
    febio_mu0 += 0.5 * c[i];
  }
  const double mu0 = InitialShearModulus(One("o", classic));
  EXPECT_NEAR(mu0, 0.052, 1e-12);  // REFERENCE: 0.052 MPa
  EXPECT_NEAR(abaqus_mu0, mu0, 1e-15);
  EXPECT_NEAR(febio_mu0, mu0, 1e-15);
  // The energies written in each code's own form agree at a deformation with
  // known principal stretches.
  const Vec3 l(1.3, 0.9, 1 / (1.3 * 0.9));
  double w_febio = 0, w_abaqus = 0;
  for (size_t i = 0; i < alpha.size(); ++i) {
    const double s = std::pow(l(0), alpha[i]) + std::pow(l(1), alpha[i]) +
                     std::pow(l(2), alpha[i]) - 3;
    w_febio += c[i] / (alpha[i] * alpha[i]) * s;
    w_abaqus += 2 * ab[i] / (alpha[i] * alpha[i]) * s;
  }
  const double w = Eval(One("o", from_febio), Mat3(l.asDiagonal()), Vec3::Zero(), 0).W;
  EXPECT_NEAR(w, w_febio, 1e-15);
  EXPECT_NEAR(w, w_abaqus, 1e-15);
  EXPECT_STREQ(ToString(OgdenConvention::kFebio), "febio");
}

TEST(PresetTest, Table1ConstantsAndBulkModulus) {
  const Material muscle = MusclePreset(0.25), tendon = TendonPreset(),
                 apo = AponeurosisPreset();
  EXPECT_NEAR(InitialShearModulus(muscle), 0.052, 1e-12);
  EXPECT_NEAR(InitialShearModulus(tendon), 0.5236, 1e-12);
  EXPECT_NEAR(InitialShearModulus(apo), 0.6, 1e-12);  // 2 C10 = 2 x 30 N/cm^2
  for (const Material* m : {&muscle, &tendon, &apo}) {
    EXPECT_NEAR(m->volumetric.K, kPresetBulkToShear * InitialShearModulus(*m), 1e-9);
    EXPECT_EQ(m->volumetric.form, Volumetric::Form::kSimo1985);
    EXPECT_GT(m->density, 0);
  }
  ASSERT_EQ(muscle.parts.size(), 3u);
  const auto& f = std::get<HgoFiber>(muscle.parts[1]);
  EXPECT_EQ(f.k1, 0.17763);
  EXPECT_EQ(f.k2, -0.16091);
  EXPECT_EQ(std::get<ActiveFiber>(muscle.parts[2]).law.tau_max, 0.25);
  const auto& y = std::get<Yeoh>(apo.parts[0]);
  EXPECT_NEAR(y.c20, 0.8, 1e-15);
  EXPECT_NEAR(y.c30, 8.0, 1e-15);
  EXPECT_THROW(MusclePreset(-1), std::invalid_argument);
}

TEST(PartSelectionTest, MatrixPlusFibersIsTheWhole) {
  const Material m = MusclePreset(0.3);
  MaterialPointInput in;
  in.F = Uniaxial(1.15);
  in.a0 = Vec3::UnitX();
  in.activation = 0.6;
  const IsochoricResponse all = EvaluateIsochoric(m, in);
  const IsochoricResponse iso = EvaluateIsochoric(m, in, PartSelection::kIsotropicMatrix);
  const IsochoricResponse pas = EvaluateIsochoric(m, in, PartSelection::kPassiveFibers);
  const IsochoricResponse act = EvaluateIsochoric(m, in, PartSelection::kActiveFibers);
  const IsochoricResponse fib = EvaluateIsochoric(m, in, PartSelection::kFibers);
  EXPECT_LT((iso.S + fib.S - all.S).norm(), 1e-15);
  EXPECT_LT((pas.S + act.S - fib.S).norm(), 1e-15);
  EXPECT_LT((iso.CC + pas.CC + act.CC - all.CC).norm(), 1e-13);
  EXPECT_GT(iso.S.norm(), 0);
  EXPECT_GT(pas.S.norm(), 0);
  EXPECT_GT(act.S.norm(), 0);
  // Matrix = the response without fiber direction (what element.cc relies on).
  MaterialPointInput nofib = in;
  nofib.a0.setZero();
  EXPECT_LT((EvaluateIsochoric(m, nofib).S - iso.S).norm(), 1e-16);
  EXPECT_EQ(KindOf(m.parts[0]), PartKind::kIsotropic);
}

TEST(MaterialInputTest, BadInputThrowsWithAMessage) {
  const Material m = TendonPreset();
  MaterialPointInput in;
  in.F = Vec3(1, 1, -1).asDiagonal();
  try {
    EvaluateIsochoric(m, in);
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("det F"), std::string::npos) << e.what();
  }
  in.F = Mat3::Identity();
  in.F(0, 1) = std::nan("");
  EXPECT_THROW(EvaluateIsochoric(m, in), std::domain_error);
  in.F = Mat3::Identity();
  try {
    Evaluate(Ogden{{0.1, 0.2}, {2}}, in);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Ogden"), std::string::npos) << e.what();
  }
  try {
    FromFebio({0.1, 0.2}, {2, 0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("alpha[1]"), std::string::npos) << e.what();
  }
  // Whole-material validation names material, part and field.
  for (const Material& ok : {MusclePreset(), TendonPreset(), AponeurosisPreset()}) {
    EXPECT_NO_THROW(ValidateMaterial(ok));
  }
  Material bad = TendonPreset();
  std::get<HgoFiber>(bad.parts[1]).k1 = -1;
  try {
    ValidateMaterial(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'tendon' part 1 (HgoFiber): k1 = -1"), std::string::npos) << msg;
  }
  bad = MusclePreset();
  std::get<ActiveFiber>(bad.parts[2]).law.n = 0;
  EXPECT_THROW(ValidateMaterial(bad), std::invalid_argument);
  bad = AponeurosisPreset();
  bad.volumetric.K = std::nan("");
  EXPECT_THROW(ValidateMaterial(bad), std::invalid_argument);
  MaterialPointInput act_in;
  act_in.a0 = Vec3::UnitX();
  act_in.activation = std::nan("");
  EXPECT_THROW(EvaluateIsochoric(MusclePreset(), act_in), std::domain_error);
  for (const ExpLinearFiber& e : {ExpLinearFiber{-1, 1, 1, 1.1}, ExpLinearFiber{0, 0, 1, 1.1},
                                  ExpLinearFiber{1, 1, 1, 0.9}}) {
    EXPECT_THROW(ValidateMaterial(One("el", e)), std::invalid_argument);
  }
  EXPECT_THROW(ValidateMaterial(One("vw", VerondaWestmann{0.1, 0.0})), std::invalid_argument);
  // Overflowing stiffening fiber: an exception, never inf / NaN.
  in.F = Uniaxial(6.0);
  in.a0 = Vec3::UnitX();
  EXPECT_THROW(Evaluate(HgoFiber{1.0, 1000.0}, in), std::domain_error);
}

}  // namespace
}  // namespace cosim::fem
