// Finite-difference check of a ForceContributor's tangent (for tests): the
// assembled tangent as a dense matrix and the central-difference derivative
// of its internal force, both at displacement u and time t. The active set is
// fixed by one Update(u, t) first, as inside Newton.
#pragma once

#include <algorithm>

#include <Eigen/Core>

#include "fem/force_contributor.h"

namespace cosim::fem {

class DenseBlockSink : public BlockSink {
 public:
  explicit DenseBlockSink(int num_nodes) : K(Eigen::MatrixXd::Zero(3 * num_nodes, 3 * num_nodes)) {}
  void Add(int a, int b, const Eigen::Matrix3d& block) override { K.block<3, 3>(3 * a, 3 * b) += block; }
  Eigen::MatrixXd K;
};

struct TangentCheck {
  Eigen::MatrixXd K;     // assembled
  Eigen::MatrixXd K_fd;  // central differences of f_int
  Eigen::VectorXd f;     // internal force at u
  double RelativeError() const { return (K_fd - K).norm() / std::max(K.norm(), 1e-300); }
};

inline TangentCheck CheckTangent(ForceContributor* c, const Eigen::VectorXd& u, double t, double h = 1e-7) {
  const int n = static_cast<int>(u.size());
  TangentCheck r;
  c->Update(u, t);
  DenseBlockSink sink(n / 3);
  r.f = Eigen::VectorXd::Zero(n);
  c->Assemble(u, t, &r.f, &sink);
  r.K = std::move(sink.K);
  r.K_fd.resize(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd up = u, um = u;
    up(j) += h;
    um(j) -= h;
    Eigen::VectorXd fp = Eigen::VectorXd::Zero(n), fm = fp;
    c->Assemble(up, t, &fp, nullptr);
    c->Assemble(um, t, &fm, nullptr);
    r.K_fd.col(j) = (fp - fm) / (2 * h);
  }
  return r;
}

}  // namespace cosim::fem
