#include "fem/fiber_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/SparseCore>

#include "fem/linear_solver.h"
#include "fem/shape.h"

namespace cosim::fem {
namespace {

// Physical gradients of the shape functions at xi: dN/dx = dN/dxi J^-1.
Eigen::Matrix<double, Eigen::Dynamic, 3> PhysicalGradients(const Mesh& mesh, std::span<const int> el,
                                                            const Eigen::Vector3d& xi, double* detJ) {
  const int n = mesh.NodesPerElem();
  std::vector<double> N(n);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(n, 3);
  ShapeFunctions(mesh.element_type, xi, N.data(), &dN);
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();  // J_ij = dx_i / dxi_j
  for (int a = 0; a < n; ++a) J += mesh.nodes[el[a]] * dN.row(a);
  *detJ = J.determinant();
  return dN * J.inverse();
}

}  // namespace

FiberField ComputeFiberField(const Mesh& mesh, const std::vector<int>& elements,
                             const std::vector<int>& inflow, const std::vector<int>& outflow,
                             const std::string& what) {
  const int nn = mesh.NumNodes();
  if (elements.empty()) throw std::invalid_argument(what + ": no elements");
  if (inflow.empty()) throw std::invalid_argument(what + ": the inflow (origin) node set is empty");
  if (outflow.empty()) throw std::invalid_argument(what + ": the outflow (insertion) node set is empty");
  // Dirichlet values: 0 inflow, 1 outflow, NaN free.
  std::vector<double> fixed(nn, std::numeric_limits<double>::quiet_NaN());
  for (int v : inflow) {
    if (v < 0 || v >= nn) throw std::invalid_argument(what + ": inflow node " + std::to_string(v) + " out of range");
    fixed[v] = 0.0;
  }
  for (int v : outflow) {
    if (v < 0 || v >= nn) throw std::invalid_argument(what + ": outflow node " + std::to_string(v) + " out of range");
    if (fixed[v] == 0.0)
      throw std::invalid_argument(what + ": node " + std::to_string(v) + " is in both the inflow and outflow sets");
    fixed[v] = 1.0;
  }
  // Number the free nodes of the volume.
  std::vector<int> dof(nn, -2);  // -2: not in volume, -1: fixed
  for (int e : elements) {
    if (e < 0 || e >= mesh.NumElements())
      throw std::invalid_argument(what + ": element " + std::to_string(e) + " out of range");
    for (int v : mesh.Element(e)) dof[v] = -1;
  }
  for (int v : inflow)
    if (dof[v] == -2) throw std::invalid_argument(what + ": inflow node " + std::to_string(v) + " is not in the volume");
  for (int v : outflow)
    if (dof[v] == -2) throw std::invalid_argument(what + ": outflow node " + std::to_string(v) + " is not in the volume");
  int nfree = 0;
  for (int v = 0; v < nn; ++v)
    if (dof[v] == -1 && std::isnan(fixed[v])) dof[v] = nfree++;
  // Assemble K_ab = int grad N_a . grad N_b dV (free rows), rhs = -K_fc phi_c.
  const auto& rule = StiffnessRule(mesh.element_type);
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nfree);
  const int npe = mesh.NodesPerElem();
  for (int e : elements) {
    const auto el = mesh.Element(e);
    Eigen::MatrixXd Ke = Eigen::MatrixXd::Zero(npe, npe);
    for (const QuadraturePoint& qp : rule) {
      double detJ = 0;
      const auto G = PhysicalGradients(mesh, el, qp.xi, &detJ);
      if (!(detJ > 0))
        throw std::invalid_argument(what + ": element " + std::to_string(e) + " is inverted or degenerate");
      Ke += qp.weight * detJ * (G * G.transpose());
    }
    for (int a = 0; a < npe; ++a) {
      const int ra = dof[el[a]];
      if (ra < 0) continue;
      for (int b = 0; b < npe; ++b) {
        const int cb = dof[el[b]];
        if (cb >= 0) trip.emplace_back(ra, cb, Ke(a, b));
        else rhs[ra] -= Ke(a, b) * fixed[el[b]];
      }
    }
  }
  Eigen::SparseMatrix<double> K(nfree, nfree);
  K.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nfree);
  if (nfree > 0) {
    LinearSolver solver;
    if (solver.Solve(K, rhs, &x) == LinearSolver::Method::kFailed)
      throw std::invalid_argument(what + ": the Laplace system could not be solved (a piece of the volume "
                                         "touches neither node set?)");
  }
  FiberField f;
  f.potential.assign(nn, std::numeric_limits<double>::quiet_NaN());
  for (int v = 0; v < nn; ++v) {
    if (dof[v] >= 0) f.potential[v] = x[dof[v]];
    else if (dof[v] == -1) f.potential[v] = fixed[v];
  }
  // Gradients; a point where grad phi vanishes gets a zero vector for now.
  f.min_gradient = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d centroid = Eigen::Vector3d::Constant(0.25);
  auto grad_at = [&](std::span<const int> el, const Eigen::Vector3d& xi) {
    double detJ = 0;
    const auto G = PhysicalGradients(mesh, el, xi, &detJ);
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int a = 0; a < npe; ++a) g += f.potential[el[a]] * G.row(a).transpose();
    const double n = g.norm();
    if (!(n > 1e-12) || !std::isfinite(n)) return Eigen::Vector3d(Eigen::Vector3d::Zero());
    f.min_gradient = std::min(f.min_gradient, n);
    return Eigen::Vector3d(g / n);
  };
  const size_t nq = rule.size();
  f.element_fiber.reserve(elements.size());
  f.point_fiber.reserve(elements.size() * nq);
  std::vector<size_t> empty;
  for (size_t i = 0; i < elements.size(); ++i) {
    const auto el = mesh.Element(elements[i]);
    f.element_fiber.push_back(grad_at(el, centroid));
    for (const QuadraturePoint& qp : rule) f.point_fiber.push_back(grad_at(el, qp.xi));
    bool zero = f.element_fiber.back().isZero();
    for (size_t q = 0; q < nq; ++q) zero = zero || f.point_fiber[i * nq + q].isZero();
    if (zero) empty.push_back(i);
  }
  // Fill zero-gradient elements from their node neighbours (a few sweeps).
  if (!empty.empty()) {
    std::vector<std::vector<size_t>> node_elems(nn);
    for (size_t i = 0; i < elements.size(); ++i)
      for (int v : mesh.Element(elements[i])) node_elems[v].push_back(i);
    std::vector<char> missing(elements.size(), 0);
    for (size_t i : empty) missing[i] = 1;
    f.filled_elements = static_cast<int>(empty.size());
    for (int sweep = 0; sweep < 10 && !empty.empty(); ++sweep) {
      std::vector<size_t> still;
      for (size_t i : empty) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int v : mesh.Element(elements[i]))
          for (size_t j : node_elems[v])
            if (!missing[j]) sum += f.element_fiber[j];
        if (sum.norm() > 1e-12) {
          const Eigen::Vector3d d = sum.normalized();
          f.element_fiber[i] = d;
          for (size_t q = 0; q < nq; ++q)
            if (f.point_fiber[i * nq + q].isZero()) f.point_fiber[i * nq + q] = d;
          missing[i] = 2;  // filled in this sweep; usable from the next
        } else {
          still.push_back(i);
        }
      }
      for (auto& m : missing)
        if (m == 2) m = 0;
      empty = still;
    }
    if (!empty.empty())
      throw std::invalid_argument(what + ": the potential gradient vanishes in element " +
                                  std::to_string(elements[empty.front()]) +
                                  " and its neighbours (is the volume connected to both node sets?)");
  }
  return f;
}

void AssignFibers(const FiberField& field, const std::vector<int>& elements, Mesh* mesh) {
  const int ne = mesh->NumElements();
  const size_t npts = StiffnessRule(mesh->element_type).size();
  if (mesh->element_fiber.size() != static_cast<size_t>(ne)) mesh->element_fiber.assign(ne, Eigen::Vector3d::UnitX());
  if (mesh->point_fiber.size() != ne * npts) {
    mesh->point_fiber.resize(ne * npts);
    for (int e = 0; e < ne; ++e)
      for (size_t q = 0; q < npts; ++q) mesh->point_fiber[e * npts + q] = mesh->element_fiber[e];
  }
  for (size_t i = 0; i < elements.size(); ++i) {
    const int e = elements[i];
    mesh->element_fiber[e] = field.element_fiber[i];
    for (size_t q = 0; q < npts; ++q) mesh->point_fiber[e * npts + q] = field.point_fiber[i * npts + q];
  }
}

}  // namespace cosim::fem
