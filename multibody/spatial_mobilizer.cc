#include "multibody/spatial_mobilizer_internal.h"

#include <cmath>

namespace cosim::multibody {
namespace {

SimTK::Vec3 ToSim(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

}  // namespace

SpatialTransformMobilizer::SpatialTransformMobilizer(SimTK::SimbodyMatterSubsystem& matter, const Joint& j)
    : Implementation(matter, static_cast<int>(j.coordinates.size()), static_cast<int>(j.coordinates.size()), 0),
      nq_(static_cast<int>(j.coordinates.size())) {
  for (int k = 0; k < 6; ++k) {
    const TransformAxis& ax = j.spatial[k];
    axis_[k] = ax.axis.normalized();
    function_[k] = ax.function;
    coord_[k] = -1;
    for (int i = 0; i < nq_; ++i)
      if (j.coordinates[i].name == ax.coordinate) coord_[k] = i;
  }
  for (auto& h : h_) h = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
}

void SpatialTransformMobilizer::Evaluate(const SimTK::Real* q, SimTK::Transform& X,
                                         std::array<SimTK::SpatialVec, 6>& H) const {
  for (int i = 0; i < nq_; ++i) H[i] = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) {
    const int c = coord_[k];
    const double x = c >= 0 ? q[c] : 0.0;
    if (c >= 0) H[c][0] += ToSim(R * axis_[k] * function_[k].Eval(x, 1));
    R = R * Eigen::AngleAxisd(function_[k].Eval(x, 0), axis_[k]).toRotationMatrix();
  }
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 3; k < 6; ++k) {
    const int c = coord_[k];
    const double x = c >= 0 ? q[c] : 0.0;
    p += function_[k].Eval(x, 0) * axis_[k];
    if (c >= 0) H[c][1] += ToSim(function_[k].Eval(x, 1) * axis_[k]);
  }
  SimTK::Mat33 Rs;
  for (int r = 0; r < 3; ++r)
    for (int cc = 0; cc < 3; ++cc) Rs(r, cc) = R(r, cc);
  X = SimTK::Transform(SimTK::Rotation(Rs, true), ToSim(p));
}

SimTK::Transform SpatialTransformMobilizer::calcMobilizerTransformFromQ(const SimTK::State&, int,
                                                                        const SimTK::Real* q) const {
  SimTK::Transform X;
  Evaluate(q, X, h_);
  return X;
}

SimTK::SpatialVec SpatialTransformMobilizer::multiplyByHMatrix(const SimTK::State&, int nu,
                                                               const SimTK::Real* u) const {
  SimTK::SpatialVec v(SimTK::Vec3(0), SimTK::Vec3(0));
  for (int i = 0; i < nu; ++i) v += h_[i] * u[i];
  return v;
}

void SpatialTransformMobilizer::multiplyByHTranspose(const SimTK::State&, const SimTK::SpatialVec& F, int nu,
                                                     SimTK::Real* f) const {
  for (int i = 0; i < nu; ++i) f[i] = SimTK::dot(h_[i][0], F[0]) + SimTK::dot(h_[i][1], F[1]);
}

// dH/dt = sum_i dH/dq_i qdot_i (qdot = u), by a central difference along qdot. Only used for
// accelerations (not by IK).
void SpatialTransformMobilizer::HDot(const SimTK::State& s, std::array<SimTK::SpatialVec, 6>& Hd) const {
  const SimTK::Vector q = getQ(s), u = getU(s);
  const double h = 1e-6;
  std::array<double, 6> qp{}, qm{};
  for (int i = 0; i < nq_; ++i) {
    qp[i] = q[i] + h * u[i];
    qm[i] = q[i] - h * u[i];
  }
  SimTK::Transform X;
  std::array<SimTK::SpatialVec, 6> Hp, Hm;
  Evaluate(qp.data(), X, Hp);
  Evaluate(qm.data(), X, Hm);
  for (int i = 0; i < nq_; ++i) Hd[i] = (Hp[i] - Hm[i]) / (2 * h);
}

SimTK::SpatialVec SpatialTransformMobilizer::multiplyByHDotMatrix(const SimTK::State& s, int nu,
                                                                  const SimTK::Real* u) const {
  std::array<SimTK::SpatialVec, 6> Hd;
  HDot(s, Hd);
  SimTK::SpatialVec v(SimTK::Vec3(0), SimTK::Vec3(0));
  for (int i = 0; i < nu; ++i) v += Hd[i] * u[i];
  return v;
}

void SpatialTransformMobilizer::multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                                                        SimTK::Real* f) const {
  std::array<SimTK::SpatialVec, 6> Hd;
  HDot(s, Hd);
  for (int i = 0; i < nu; ++i) f[i] = SimTK::dot(Hd[i][0], F[0]) + SimTK::dot(Hd[i][1], F[1]);
}

}  // namespace cosim::multibody
