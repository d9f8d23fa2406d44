#include "fem/element.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "fem/ellipticity.h"
#include "fem/shape.h"

namespace cosim::fem {

namespace {

struct PointKinematics {
  Eigen::Matrix<double, kMaxElementNodes, 3> G;  // dN/dX, rows = nodes
  Mat3 F;
  Mat3 F_start;  // at the start of the step (rate-dependent materials; else identity)
  double J;
  double dV;  // weight * det(dX/dxi)
};

// Returns false if the reference mapping is not positive at the point.
bool Kinematics(const ElementInput& in, const QuadraturePoint& qp, PointKinematics* k) {
  const int n = NodesPerElement(in.type);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN;
  ShapeFunctions(in.type, qp.xi, nullptr, &dN);
  Mat3 J0 = Mat3::Zero();  // J0_ij = dX_i/dxi_j
  for (int a = 0; a < n; ++a) J0 += in.X[a] * dN.row(a);
  const double det0 = J0.determinant();
  if (!(det0 > 0)) return false;
  const Mat3 J0inv = J0.inverse();
  k->F = Mat3::Identity();
  k->F_start = Mat3::Identity();
  for (int a = 0; a < n; ++a) {
    k->G.row(a) = dN.row(a) * J0inv;  // dN/dX = dN/dxi * dxi/dX
    k->F += in.u[a] * k->G.row(a);
    if (in.u_start) k->F_start += in.u_start[a] * k->G.row(a);
  }
  k->J = k->F.determinant();
  k->dV = qp.weight * det0;
  return true;
}

// Strain-displacement matrix B_a (6 x 3), Voigt [11,22,33,12,23,13], engineering shear.
Eigen::Matrix<double, 6, 3> BMatrix(const Mat3& F, const Eigen::RowVector3d& G) {
  Eigen::Matrix<double, 6, 3> B;
  for (int i = 0; i < 3; ++i) {
    B(0, i) = F(i, 0) * G(0);
    B(1, i) = F(i, 1) * G(1);
    B(2, i) = F(i, 2) * G(2);
    B(3, i) = F(i, 0) * G(1) + F(i, 1) * G(0);
    B(4, i) = F(i, 1) * G(2) + F(i, 2) * G(1);
    B(5, i) = F(i, 0) * G(2) + F(i, 2) * G(0);
  }
  return B;
}

// The material point's inputs at quadrature point q.
MaterialPointInput PointInput(const ElementInput& in, const PointKinematics& k, int q) {
  MaterialPointInput mp;
  mp.F = k.F;
  mp.activation = in.activation;
  if (in.fibers) mp.a0 = in.fibers[q];
  if (in.u_start && in.dt > 0 && mp.a0.squaredNorm() > 0) {
    mp.fiber_stretch_start = (k.F_start * mp.a0.normalized()).norm();
    mp.dt = in.dt;
  }
  return mp;
}

}  // namespace

double MinVertexJacobianRatio(const ElementInput& in) {
  if (in.type != ElementType::kTet10) return 1.0;
  static const Eigen::Vector3d kCorners[4] = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                              Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
  const int n = NodesPerElement(in.type);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN;
  double r = 1e300;
  for (const Eigen::Vector3d& xi : kCorners) {
    ShapeFunctions(in.type, xi, nullptr, &dN);
    Mat3 Jx = Mat3::Zero(), JX = Mat3::Zero();  // d x / d xi, d X / d xi
    for (int a = 0; a < n; ++a) {
      Jx += (in.X[a] + in.u[a]) * dN.row(a);
      JX += in.X[a] * dN.row(a);
    }
    r = std::min(r, Jx.determinant() / std::abs(JX.determinant()));
  }
  return r;
}

void ComputeElement(const ElementInput& in, bool want_tangent, ElementOutput* out) {
  const int n = NodesPerElement(in.type);
  const int nd = 3 * n;
  const auto& rule = StiffnessRule(in.type);
  const int nq = static_cast<int>(rule.size());
  out->status = ElementStatus::kOk;
  out->energy = 0;
  out->f_int.setZero(nd);
  if (want_tangent) out->K.setZero(nd, nd);
  out->min_J = 1e300;

  PointKinematics pk[kMaxQuadraturePoints];
  double V = 0, v = 0;
  for (int q = 0; q < nq; ++q) {
    if (!Kinematics(in, rule[q], &pk[q])) {
      out->status = ElementStatus::kInvertedReference;
      return;
    }
    out->min_J = std::min(out->min_J, pk[q].J);
    V += pk[q].dV;
    v += pk[q].J * pk[q].dV;
  }
  out->ref_volume = V;
  if (!(out->min_J > 0) || !(v > 0)) {
    out->status = ElementStatus::kInverted;
    return;
  }
  // A quadratic element can fold between its quadrature points: also require
  // a positive current mapping at the four corners.
  if (in.type == ElementType::kTet10 && in.vertex_check && !(MinVertexJacobianRatio(in) > 0)) {
    out->status = ElementStatus::kInverted;
    out->min_J = std::min(out->min_J, 0.0);
    return;
  }
  const double theta = v / V;
  out->dilatation = theta;
  const Volumetric& vol = in.material->volumetric;
  const double p = vol.dU(theta);
  out->energy = V * vol.U(theta);

  ElementVector dvdx = ElementVector::Zero(nd);
  for (int q = 0; q < nq; ++q) {
    const PointKinematics& k = pk[q];
    const MaterialPointInput mp = PointInput(in, k, q);
    const IsochoricResponse r = EvaluateIsochoric(*in.material, mp);
    if (!std::isfinite(r.W) || !r.S.allFinite() || (want_tangent && !r.CC.allFinite())) {
      out->status = ElementStatus::kNotFinite;
      return;
    }
    out->energy += r.W * k.dV;
    const Mat3 Finv_T = k.F.inverse().transpose();
    const Mat3 FS = k.F * r.S;
    Eigen::Matrix<double, kMaxElementNodes, 3> g;  // spatial gradients
    for (int a = 0; a < n; ++a) {
      g.row(a) = (Finv_T * k.G.row(a).transpose()).transpose();
      out->f_int.segment<3>(3 * a) += k.dV * FS * k.G.row(a).transpose();
      dvdx.segment<3>(3 * a) += k.J * k.dV * g.row(a).transpose();
    }
    if (!want_tangent) continue;
    Eigen::Matrix<double, 6, 3> B[kMaxElementNodes];
    Eigen::Matrix<double, 6, 3> CB[kMaxElementNodes];
    for (int a = 0; a < n; ++a) {
      B[a] = BMatrix(k.F, k.G.row(a));
      CB[a] = r.CC * B[a];
    }
    const double pJ = p * k.J * k.dV;
    for (int a = 0; a < n; ++a) {
      const Eigen::RowVector3d GS = k.G.row(a) * r.S;
      for (int b = 0; b < n; ++b) {
        Mat3 Kab = B[a].transpose() * CB[b];
        Kab.diagonal().array() += GS.dot(k.G.row(b));
        out->K.block<3, 3>(3 * a, 3 * b) +=
            k.dV * Kab + pJ * (g.row(a).transpose() * g.row(b) - g.row(b).transpose() * g.row(a));
      }
    }
  }
  out->f_int += p * dvdx;
  if (want_tangent) out->K += (vol.d2U(theta) / V) * dvdx * dvdx.transpose();
}

}  // namespace cosim::fem

namespace cosim::fem {

ElementFields ComputeElementFields(const ElementInput& in) {
  ElementFields f;
  const int n = NodesPerElement(in.type);
  const auto& rule = StiffnessRule(in.type);
  double V = 0, v = 0;
  PointKinematics pk[kMaxQuadraturePoints];
  const int nq = static_cast<int>(rule.size());
  for (int q = 0; q < nq; ++q) {
    if (!Kinematics(in, rule[q], &pk[q])) return f;
    V += pk[q].dV;
    v += pk[q].J * pk[q].dV;
  }
  (void)n;
  f.J = v / V;
  const double p = in.material->volumetric.dU(f.J);
  Mat3 sigma_matrix = Mat3::Zero();
  double fiber_stretch = 0, fiber_stress = 0, fiber_active = 0;
  for (int q = 0; q < nq; ++q) {
    const PointKinematics& k = pk[q];
    const MaterialPointInput mp = PointInput(in, k, q);
    const double w = k.dV / V;
    // The isotropic matrix is the response without a fiber direction (fiber
    // and active parts vanish for a0 = 0); the fiber stress is the rest.
    const Mat3 S_total = EvaluateIsochoric(*in.material, mp).S;
    MaterialPointInput no_fiber = mp;
    no_fiber.a0.setZero();
    const Mat3 S_matrix = EvaluateIsochoric(*in.material, no_fiber).S;
    const Mat3 S_fiber = S_total - S_matrix;
    const Mat3 sm = k.F * S_matrix * k.F.transpose() / k.J;
    const Mat3 sf = k.F * S_fiber * k.F.transpose() / k.J;
    f.cauchy += w * (sm + sf);
    sigma_matrix += w * sm;
    if (mp.a0.squaredNorm() > 0) {
      const Vec3 fa = k.F * mp.a0;
      const double lam = fa.norm();
      fiber_stretch += w * lam;
      fiber_stress += w * (fa.dot(sf * fa) / (lam * lam));
      if (in.activation > 0) {
        MaterialPointInput passive = mp;
        passive.activation = 0;
        const Mat3 S_active = S_total - EvaluateIsochoric(*in.material, passive).S;
        const Mat3 sa = k.F * S_active * k.F.transpose() / k.J;
        fiber_active += w * (fa.dot(sa * fa) / (lam * lam));
      }
    } else {
      fiber_stretch += w;
    }
  }
  f.cauchy += p * Mat3::Identity();
  const Mat3 dev = sigma_matrix - sigma_matrix.trace() / 3 * Mat3::Identity();
  f.von_mises_matrix = std::sqrt(1.5 * (dev.array() * dev.array()).sum());
  f.fiber_stretch = fiber_stretch;
  f.fiber_stress = fiber_stress;
  f.fiber_stress_active = fiber_active;
  f.fiber_stress_passive = fiber_stress - fiber_active;
  return f;
}

double ElementMinAcousticEigenvalue(const ElementInput& in, int directions) {
  const auto& rule = StiffnessRule(in.type);
  double worst = std::numeric_limits<double>::infinity();
  for (const QuadraturePoint& qp : rule) {
    PointKinematics k;
    if (!Kinematics(in, qp, &k) || !(k.J > 0)) return std::nan("");
    const MaterialPointInput mp = PointInput(in, k, static_cast<int>(&qp - rule.data()));
    worst = std::min(worst, CheckEllipticity(*in.material, mp, directions).min_eigenvalue);
  }
  return worst;
}

}  // namespace cosim::fem
