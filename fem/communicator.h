// The processes of a distributed run, as the solver sees them.
//
// Every process holds the whole mesh and the whole state vector (they are
// small next to the matrix). Process r owns the nodes [NodeBegin(r),
// NodeBegin(r + 1)) and their 3 dofs each: it assembles every element that
// touches one of its nodes, so that its rows of the internal force and the
// tangent are complete, and the linear backend (fem/petsc/) keeps only the
// owned rows. GatherOwned then gives every process the owner's values of all
// dofs, so the Newton iteration runs identically on all of them.
//
// This base class is the single-process case: it owns everything and its
// collective operations do nothing. An MPI implementation lives beside the
// PETSc backend, so that cosim::fem needs no MPI.
#pragma once

#include <Eigen/Core>

namespace cosim::fem {

class Communicator {
 public:
  explicit Communicator(int num_nodes = 0) : num_nodes_(num_nodes) {}
  virtual ~Communicator() = default;
  virtual int Rank() const { return 0; }
  virtual int Size() const { return 1; }
  // First node owned by `rank` (NodeBegin(Size()) = number of nodes).
  virtual int NodeBegin(int rank) const { return rank <= 0 ? 0 : num_nodes_; }
  // In-place reductions over all processes (same result on every process).
  virtual void Sum(double* /*values*/, int /*n*/) const {}
  virtual void Min(double* /*values*/, int /*n*/) const {}
  // Replaces every dof (3 per node) of v by the value of the node's owner.
  virtual void GatherOwned(Eigen::VectorXd* /*v*/) const {}

  bool Owns(int node) const { return node >= NodeBegin(Rank()) && node < NodeBegin(Rank() + 1); }
  int OwnerOf(int node) const {
    int r = 0;
    while (r + 1 < Size() && node >= NodeBegin(r + 1)) ++r;
    return r;
  }
  double Sum(double v) const {
    Sum(&v, 1);
    return v;
  }
  double Min(double v) const {
    Min(&v, 1);
    return v;
  }

 protected:
  int num_nodes_;
};

}  // namespace cosim::fem
