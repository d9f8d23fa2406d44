// A Simbody custom mobilizer for an OpenSim-style SpatialTransform (internal header;
// Simbody types, C++17 only). Same kinematics as SimTK::MobilizedBody::FunctionBased with
// OpenSim's convention (body-fixed rotations about the three axes in order, then
// translations along the three axes in F), but evaluated without heap allocation:
//   X_FM(q) = [R1(f1) R2(f2) R3(f3),  sum_j f_{3+j} b_j],
//   H(q) columns: angular = sum_k (R1..R_{k-1} a_k) df_k/dq_i, linear = sum_j b_j df_{3+j}/dq_i.
// Rotation axes need not be independent (a constant rotation about any axis is exact).
#pragma once

#include <array>

#include <Eigen/Geometry>
#include <Simbody.h>

#include "multibody/model.h"

namespace cosim::multibody {

class SpatialTransformMobilizer : public SimTK::MobilizedBody::Custom::Implementation {
 public:
  // `joint` must be of a SpatialTransform type with 1..6 coordinates.
  SpatialTransformMobilizer(SimTK::SimbodyMatterSubsystem& matter, const Joint& joint);

  SimTK::MobilizedBody::Custom::Implementation* clone() const override {
    return new SpatialTransformMobilizer(*this);
  }
  SimTK::Transform calcMobilizerTransformFromQ(const SimTK::State& s, int nq,
                                               const SimTK::Real* q) const override;
  SimTK::SpatialVec multiplyByHMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
  void multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                            SimTK::Real* f) const override;
  SimTK::SpatialVec multiplyByHDotMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
  void multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                               SimTK::Real* f) const override;

  // X_FM and the H columns at q (nq_ entries).
  void Evaluate(const SimTK::Real* q, SimTK::Transform& X, std::array<SimTK::SpatialVec, 6>& H) const;

 private:
  void HDot(const SimTK::State& s, std::array<SimTK::SpatialVec, 6>& Hd) const;

  int nq_;
  std::array<Eigen::Vector3d, 6> axis_;  // unit vectors in F
  std::array<ScalarFunction, 6> function_;
  std::array<int, 6> coord_;  // coordinate index within the joint, -1 for a constant
  // H at the q of the last calcMobilizerTransformFromQ: Simbody evaluates H for a body
  // right after X_FM during realizePosition, for the same q.
  mutable std::array<SimTK::SpatialVec, 6> h_;
};

}  // namespace cosim::multibody
