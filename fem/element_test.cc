// Element kernel verification: the internal force is the derivative of the
// element energy and the tangent the derivative of the internal force (central
// finite differences), for Tet4 and Tet10, plus rigid-motion invariance and
// the exact mass integrals.
#include "fem/element.h"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "fem/shape.h"

namespace cosim::fem {
namespace {

struct Fixture {
  ElementType type;
  std::vector<Eigen::Vector3d> X, u;
  Material mat;
};

Fixture MakeElement(ElementType type, double K, unsigned seed) {
  Fixture f;
  f.type = type;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.1, 0.1);
  const Eigen::Vector3d c[4] = {{0, 0, 0}, {1.2, 0.1, 0}, {0.2, 0.9, 0.1}, {0.1, 0.2, 1.1}};
  for (const auto& p : c) f.X.push_back(p);
  if (type == ElementType::kTet10) {
    const int e[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    for (const auto& ed : e) f.X.push_back(0.5 * (c[ed[0]] + c[ed[1]]) + 0.02 * Eigen::Vector3d(d(rng), d(rng), d(rng)));
  }
  for (size_t a = 0; a < f.X.size(); ++a) f.u.push_back(Eigen::Vector3d(d(rng), d(rng), d(rng)));
  f.mat.parts = {NeoHookean{0.5}};
  f.mat.volumetric.K = K;
  return f;
}

ElementOutput RunElement(const Fixture& f, const std::vector<Eigen::Vector3d>& u, bool tangent) {
  ElementInput in;
  in.type = f.type;
  in.X = f.X.data();
  in.u = u.data();
  in.material = &f.mat;
  ElementOutput out;
  ComputeElement(in, tangent, &out);
  EXPECT_EQ(out.status, ElementStatus::kOk);
  return out;
}

void ExpectForceIsEnergyGradient(const Fixture& f) {
  const ElementOutput base = RunElement(f, f.u, false);
  const double h = 1e-6;
  for (size_t a = 0; a < f.u.size(); ++a)
    for (int i = 0; i < 3; ++i) {
      auto up = f.u, um = f.u;
      up[a](i) += h;
      um[a](i) -= h;
      const double fd = (RunElement(f, up, false).energy - RunElement(f, um, false).energy) / (2 * h);
      EXPECT_NEAR(base.f_int(3 * a + i), fd, 1e-6 * (1 + base.f_int.norm()))
          << "node " << a << " dof " << i;
    }
}

void ExpectTangentIsForceDerivative(const Fixture& f) {
  const ElementOutput base = RunElement(f, f.u, true);
  const double h = 1e-6;
  const int nd = 3 * static_cast<int>(f.u.size());
  Eigen::MatrixXd fd(nd, nd);
  for (size_t b = 0; b < f.u.size(); ++b)
    for (int j = 0; j < 3; ++j) {
      auto up = f.u, um = f.u;
      up[b](j) += h;
      um[b](j) -= h;
      fd.col(3 * b + j) = (RunElement(f, up, false).f_int - RunElement(f, um, false).f_int) / (2 * h);
    }
  const double err = (Eigen::MatrixXd(base.K) - fd).norm() / fd.norm();
  EXPECT_LT(err, 1e-6);
  EXPECT_LT((Eigen::MatrixXd(base.K) - Eigen::MatrixXd(base.K).transpose()).norm(), 1e-9 * fd.norm());
}

class ElementFdTest : public ::testing::TestWithParam<std::tuple<ElementType, double>> {};

TEST_P(ElementFdTest, InternalForceIsEnergyGradient) {
  const auto [type, K] = GetParam();
  ExpectForceIsEnergyGradient(MakeElement(type, K, 7));
}

TEST_P(ElementFdTest, TangentIsInternalForceDerivative) {
  const auto [type, K] = GetParam();
  ExpectTangentIsForceDerivative(MakeElement(type, K, 11));
}

INSTANTIATE_TEST_SUITE_P(Tet4AndTet10, ElementFdTest,
                         ::testing::Combine(::testing::Values(ElementType::kTet4, ElementType::kTet10),
                                            ::testing::Values(5.0, 5000.0)));

// The coupled laws (FEBio neo-Hookean, isotropic elastic) with K = 0: the
// plain displacement element, each quadrature point at its own F.
class CoupledElementFdTest : public ::testing::TestWithParam<std::tuple<ElementType, bool>> {
 protected:
  static Fixture Make(unsigned seed) {
    const auto [type, svk] = GetParam();
    Fixture f = MakeElement(type, 0.0, seed);
    const Lame l = LameFromYoungPoisson(1.0, 0.45);
    if (svk) f.mat.parts = {StVenantKirchhoff{l.mu, l.lambda}};
    else f.mat.parts = {CoupledNeoHookean{l.mu, l.lambda}};
    return f;
  }
};

TEST_P(CoupledElementFdTest, InternalForceIsEnergyGradient) { ExpectForceIsEnergyGradient(Make(7)); }
TEST_P(CoupledElementFdTest, TangentIsInternalForceDerivative) { ExpectTangentIsForceDerivative(Make(11)); }

INSTANTIATE_TEST_SUITE_P(Tet4AndTet10, CoupledElementFdTest,
                         ::testing::Combine(::testing::Values(ElementType::kTet4, ElementType::kTet10),
                                            ::testing::Bool()));

TEST(ElementTest, RigidRotationGivesNoForce) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    Fixture f = MakeElement(type, 1e3, 3);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    for (size_t a = 0; a < f.X.size(); ++a) f.u[a] = R * f.X[a] + Eigen::Vector3d(3, -2, 1) - f.X[a];
    const ElementOutput out = RunElement(f, f.u, false);
    EXPECT_LT(out.f_int.norm(), 1e-10);
    EXPECT_NEAR(out.energy, 0.0, 1e-12);
    EXPECT_NEAR(out.dilatation, 1.0, 1e-12);
  }
}

TEST(ElementTest, InvertedElementIsReported) {
  Fixture f = MakeElement(ElementType::kTet4, 1e3, 3);
  for (auto& u : f.u) u.setZero();
  f.u[3] = Eigen::Vector3d(0, 0, -2.5);  // push apex through the base
  ElementInput in;
  in.type = f.type;
  in.X = f.X.data();
  in.u = f.u.data();
  in.material = &f.mat;
  ElementOutput out;
  ComputeElement(in, true, &out);
  EXPECT_EQ(out.status, ElementStatus::kInverted);
}

// A Tet10 whose mid-edge node sits closer than a quarter of the edge to a
// corner folds at that corner (dx/dxi changes sign) even though the
// quadrature points may still see J > 0: it must be reported as inverted.
TEST(ElementTest, FoldedTet10CornerIsReported) {
  Fixture f = MakeElement(ElementType::kTet10, 1e3, 5);
  for (auto& u : f.u) u.setZero();
  const Eigen::Vector3d target = f.X[0] + 0.1 * (f.X[1] - f.X[0]);
  f.u[4] = target - f.X[4];
  ElementInput in;
  in.type = f.type;
  in.X = f.X.data();
  in.u = f.u.data();
  in.material = &f.mat;
  ElementOutput out;
  ComputeElement(in, false, &out);
  EXPECT_EQ(out.status, ElementStatus::kInverted);
}

// The vertex Jacobian ratio: 1 for an undeformed straight Tet10, the uniform
// stretch's det F (= J, exactly) under a homogeneous deformation, <= 0 for the
// corner folded as above; with the vertex check off, that element is judged by
// its quadrature points only, as FEBio does.
TEST(ElementTest, VertexJacobianRatioAndQuadratureOnlyCheck) {
  Fixture f = MakeElement(ElementType::kTet10, 1e3, 5);
  for (auto& u : f.u) u.setZero();
  ElementInput in;
  in.type = f.type;
  in.X = f.X.data();
  in.u = f.u.data();
  in.material = &f.mat;
  EXPECT_NEAR(MinVertexJacobianRatio(in), 1.0, 1e-12);
  for (size_t a = 0; a < f.u.size(); ++a) f.u[a] = Eigen::Vector3d(0.2 * f.X[a](0), -0.1 * f.X[a](1), 0.05 * f.X[a](2));
  EXPECT_NEAR(MinVertexJacobianRatio(in), 1.2 * 0.9 * 1.05, 1e-12);
  for (auto& u : f.u) u.setZero();
  f.u[4] = f.X[0] + 0.1 * (f.X[1] - f.X[0]) - f.X[4];
  EXPECT_LE(MinVertexJacobianRatio(in), 0.0);
  in.vertex_check = false;
  ElementOutput out;
  ComputeElement(in, false, &out);
  // The 4-point rule's points see a positive J here (checked directly).
  ASSERT_GT(out.min_J, 0.0);
  EXPECT_EQ(out.status, ElementStatus::kOk);
  in.vertex_check = true;
  ComputeElement(in, false, &out);
  EXPECT_EQ(out.status, ElementStatus::kInverted);
}

// Homogeneous isochoric stretch lambda along the fiber of an active muscle
// element: the active part of the fiber stress is the GWM law's T(Ca, lambda)
// (Kirchhoff measure, J = 1), and the passive part is the fiber stress of the
// same state at zero activation.
TEST(ElementTest, FiberStressSplitsIntoTheActiveLawAndThePassiveRest) {
  Material mat;
  mat.parts = {NeoHookean{0.05}, HgoFiber{0.18, 5.0}};
  ActiveFiber act;
  act.law.tau_max = 0.3;
  mat.parts.push_back(act);
  mat.volumetric.K = 100;
  const Eigen::Vector3d X[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Eigen::Vector3d fibers[4] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(),
                                     Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX()};
  for (double lambda : {0.9, 1.0, 1.15}) {
    const Eigen::Matrix3d F = Eigen::Vector3d(lambda, 1 / std::sqrt(lambda), 1 / std::sqrt(lambda)).asDiagonal();
    Eigen::Vector3d u[4];
    for (int a = 0; a < 4; ++a) u[a] = F * X[a] - X[a];
    ElementInput in;
    in.type = ElementType::kTet4;
    in.X = X;
    in.u = u;
    in.material = &mat;
    in.fibers = fibers;
    in.activation = 0.6;
    const ElementFields f = ComputeElementFields(in);
    in.activation = 0.0;
    const ElementFields f0 = ComputeElementFields(in);
    EXPECT_NEAR(f.fiber_stress_active, act.law.StressFromActivation(0.6, lambda), 1e-12) << lambda;
    EXPECT_NEAR(f.fiber_stress_passive, f0.fiber_stress, 1e-12) << lambda;
    EXPECT_NEAR(f.fiber_stress_active + f.fiber_stress_passive, f.fiber_stress, 1e-14);
    EXPECT_DOUBLE_EQ(f0.fiber_stress_active, 0.0);
  }
}

TEST(ShapeTest, MassIntegralsAreExact) {
  // Tet4: V/20 (1 + delta_ab) with V = 1/6.
  const Eigen::MatrixXd M4 = ReferenceMassIntegrals(ElementType::kTet4);
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) EXPECT_NEAR(M4(a, b), (a == b ? 2.0 : 1.0) / 120.0, 1e-15);
  // Tet10: the sum of all entries is the volume; corner-corner diagonal V/70
  // (Zienkiewicz): 6/420 * (1/6) = 1/420; mid-edge diagonal 32 V/420.
  const Eigen::MatrixXd M10 = ReferenceMassIntegrals(ElementType::kTet10);
  EXPECT_NEAR(M10.sum(), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(M10(0, 0), 6.0 / 420.0 / 6.0, 1e-15);
  EXPECT_NEAR(M10(4, 4), 32.0 / 420.0 / 6.0, 1e-15);
}

TEST(ShapeTest, PartitionOfUnityAndQuadrature) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    double wsum = 0;
    for (const auto& qp : StiffnessRule(type)) {
      double N[10];
      Eigen::Matrix<double, Eigen::Dynamic, 3> dN;
      ShapeFunctions(type, qp.xi, N, &dN);
      double s = 0;
      for (int a = 0; a < NodesPerElement(type); ++a) s += N[a];
      EXPECT_NEAR(s, 1.0, 1e-14);
      EXPECT_LT(dN.colwise().sum().norm(), 1e-14);
      wsum += qp.weight;
    }
    EXPECT_NEAR(wsum, 1.0 / 6.0, 1e-15);
  }
}

}  // namespace
}  // namespace cosim::fem
