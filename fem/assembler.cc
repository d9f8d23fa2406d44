#include "fem/assembler.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "fem/shape.h"

namespace cosim::fem {

Assembler::Assembler(const Model& model)
    : model_(model),
      npe_(model.mesh.NodesPerElem()),
      nqp_(static_cast<int>(StiffnessRule(model.mesh.element_type).size())) {
  const Mesh& mesh = model.mesh;
  const int nn = mesh.NumNodes(), ne = mesh.NumElements();
  for (const Material& m : model.materials) rate_dependent_.push_back(IsRateDependent(m) ? 1 : 0);
  // Node graph.
  nbr_.assign(nn, {});
  // Every node has its diagonal block, also nodes no element uses (pilot
  // nodes of rigid bodies), so that constraining them is well posed.
  for (int n = 0; n < nn; ++n) nbr_[n].push_back(n);
  for (int e = 0; e < ne; ++e) {
    const auto conn = mesh.Element(e);
    for (int a : conn)
      for (int b : conn) nbr_[b].push_back(a);
  }
  for (auto& v : nbr_) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  BuildPattern();
  elements_.resize(ne);
  for (int e = 0; e < ne; ++e) elements_[e] = e;
  BuildColors();
  // Fibers per quadrature point.
  if (!mesh.point_fiber.empty()) {
    if (mesh.point_fiber.size() != static_cast<size_t>(ne) * nqp_)
      throw std::invalid_argument(
          "mesh has " + std::to_string(mesh.point_fiber.size()) +
          " integration-point fibers; the element rule needs " + std::to_string(nqp_) +
          " per element (" + std::to_string(static_cast<size_t>(ne) * nqp_) +
          "): use element_fiber for one direction per element");
    qp_fibers_ = mesh.point_fiber;
  } else if (!mesh.element_fiber.empty()) {
    qp_fibers_.resize(static_cast<size_t>(ne) * nqp_);
    for (int e = 0; e < ne; ++e)
      for (int q = 0; q < nqp_; ++q) qp_fibers_[static_cast<size_t>(e) * nqp_ + q] = mesh.element_fiber[e];
  }
}

void Assembler::BuildColors() {
  const Mesh& mesh = model_.mesh;
  const int nn = mesh.NumNodes();
  // Greedy colouring: element e gets the smallest colour not used by any
  // element sharing a node with it (node -> colours seen, as a bitset per node).
  std::vector<std::vector<char>> node_colors(nn);
  colors_.clear();
  for (int e : elements_) {
    const auto conn = mesh.Element(e);
    int c = 0;
    for (;; ++c) {
      bool used = false;
      for (int a : conn)
        if (c < static_cast<int>(node_colors[a].size()) && node_colors[a][c]) {
          used = true;
          break;
        }
      if (!used) break;
    }
    for (int a : conn) {
      if (static_cast<int>(node_colors[a].size()) <= c) node_colors[a].resize(c + 1, 0);
      node_colors[a][c] = 1;
    }
    if (static_cast<int>(colors_.size()) <= c) colors_.resize(c + 1);
    colors_[c].push_back(e);
  }
}

void Assembler::RestrictTo(const std::vector<int>& elements, const std::vector<char>& primary) {
  if (primary.size() != elements.size())
    throw std::invalid_argument("Assembler::RestrictTo: one primary flag per element needed");
  for (int e : elements)
    if (e < 0 || e >= model_.mesh.NumElements())
      throw std::invalid_argument("Assembler::RestrictTo: element " + std::to_string(e) +
                                  " is not in the mesh");
  elements_ = elements;
  primary_.assign(model_.mesh.NumElements(), 0);
  for (size_t k = 0; k < elements.size(); ++k) primary_[elements[k]] = primary[k];
  BuildColors();
}

void Assembler::BuildPattern() {
  const Mesh& mesh = model_.mesh;
  const int nn = mesh.NumNodes(), ne = mesh.NumElements();
  const auto& nbr = nbr_;
  // Column-major pattern: column 3b+j holds rows 3a+i for a in nbr[b].
  const int ndof = 3 * nn;
  std::vector<int> outer(ndof + 1, 0);
  for (int b = 0; b < nn; ++b)
    for (int j = 0; j < 3; ++j) outer[3 * b + j + 1] = 3 * static_cast<int>(nbr[b].size());
  for (int c = 0; c < ndof; ++c) outer[c + 1] += outer[c];
  std::vector<int> inner(outer[ndof]);
  for (int b = 0; b < nn; ++b)
    for (int j = 0; j < 3; ++j) {
      int k = outer[3 * b + j];
      for (int a : nbr[b])
        for (int i = 0; i < 3; ++i) inner[k++] = 3 * a + i;
    }
  std::vector<double> zeros(inner.size(), 0.0);
  pattern_ = Eigen::Map<const SparseMatrix>(ndof, ndof, static_cast<int>(inner.size()),
                                            outer.data(), inner.data(), zeros.data());
  pattern_.makeCompressed();
  block_offset_.resize(static_cast<size_t>(ne) * npe_ * npe_);
  for (int e = 0; e < ne; ++e) {
    const auto conn = mesh.Element(e);
    for (int a = 0; a < npe_; ++a)
      for (int b = 0; b < npe_; ++b) {
        const auto& nb = nbr[conn[b]];
        const int pos = static_cast<int>(std::lower_bound(nb.begin(), nb.end(), conn[a]) - nb.begin());
        block_offset_[(static_cast<size_t>(e) * npe_ + a) * npe_ + b] = 3 * pos;
      }
  }
}

bool Assembler::ExtendPattern(const std::vector<std::pair<int, int>>& pairs) {
  bool grew = false;
  for (const auto& [a, b] : pairs) {
    for (const auto& [r, c] : {std::pair{a, b}, std::pair{b, a}}) {
      auto& nb = nbr_[c];
      auto it = std::lower_bound(nb.begin(), nb.end(), r);
      if (it == nb.end() || *it != r) {
        nb.insert(it, r);
        grew = true;
      }
    }
  }
  if (grew) BuildPattern();
  return grew;
}

std::vector<std::pair<int, int>> Assembler::PatternPairs() const {
  std::vector<std::pair<int, int>> pairs;
  for (size_t c = 0; c < nbr_.size(); ++c)
    for (int r : nbr_[c])
      if (r > static_cast<int>(c)) pairs.emplace_back(static_cast<int>(c), r);
  return pairs;
}

void Assembler::AddBlock(SparseMatrix* K, int a, int b, const Eigen::Matrix3d& block) const {
  const auto& nb = nbr_[b];
  const auto it = std::lower_bound(nb.begin(), nb.end(), a);
  if (it == nb.end() || *it != a)
    throw std::logic_error("Assembler::AddBlock: node pair (" + std::to_string(a) + ", " +
                           std::to_string(b) + ") is not in the sparsity pattern");
  const int off = 3 * static_cast<int>(it - nb.begin());
  const int* outer = K->outerIndexPtr();
  double* values = K->valuePtr();
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) values[outer[3 * b + j] + off + i] += block(i, j);
}

const Eigen::Vector3d* Assembler::ElementFibers(int e) const {
  return qp_fibers_.empty() ? nullptr : &qp_fibers_[static_cast<size_t>(e) * nqp_];
}

StepRate RateOf(const State& state) {
  StepRate r;
  if (state.u_prev.size() == state.u.size() && state.u.size() > 0 && state.dt_prev > 0) {
    r.u_start = &state.u_prev;
    r.dt = state.dt_prev;
  }
  return r;
}

ElementInput Assembler::MakeInput(int e, const Eigen::VectorXd& u, double activation,
                                  Eigen::Vector3d* X, Eigen::Vector3d* ue, const StepRate& rate,
                                  Eigen::Vector3d* ue_start) const {
  const Mesh& mesh = model_.mesh;
  const auto conn = mesh.Element(e);
  for (int a = 0; a < npe_; ++a) {
    X[a] = mesh.nodes[conn[a]];
    ue[a] = u.segment<3>(3 * conn[a]);
  }
  const int mat = model_.region_material[mesh.element_region[e]];
  ElementInput in;
  in.type = mesh.element_type;
  in.X = X;
  in.u = ue;
  in.material = &model_.materials[mat];
  in.fibers = ElementFibers(e);
  in.activation = activation;
  in.vertex_check = model_.tet10_vertex_check;
  if (rate.u_start && rate.dt > 0 && ue_start && rate_dependent_[mat]) {
    if (rate.u_start->size() != u.size())
      throw std::invalid_argument("fem/assembler.cc: the step's start displacement has " +
                                  std::to_string(rate.u_start->size()) + " entries, u has " +
                                  std::to_string(u.size()));
    for (int a = 0; a < npe_; ++a) ue_start[a] = rate.u_start->segment<3>(3 * conn[a]);
    in.u_start = ue_start;
    in.dt = rate.dt;
  }
  return in;
}

AssemblyStatus Assembler::Assemble(const Eigen::VectorXd& u,
                                   const std::vector<double>& element_activation,
                                   Eigen::VectorXd* f_int, SparseMatrix* K,
                                   const StepRate& rate) const {
  const Mesh& mesh = model_.mesh;
  f_int->setZero(3 * mesh.NumNodes());
  if (K) {
    if (K->nonZeros() != pattern_.nonZeros()) *K = pattern_;
    std::fill(K->valuePtr(), K->valuePtr() + K->nonZeros(), 0.0);
  }
  AssemblyStatus st;
  st.min_J = 1e300;
  const int* outer = pattern_.outerIndexPtr();
  double* values = K ? K->valuePtr() : nullptr;
  int failed = -1;
  double energy = 0, min_J = 1e300;
  // One parallel region for the whole assembly (not one per colour): the
  // colours' implicit barriers are cheap, while forking a team per colour and
  // leaving idle workers spinning between regions is not. Elements of one
  // colour share no node, so each writes its own entries: the sums are
  // bitwise identical for any thread count. Small meshes run serially.
  const bool parallel = elements_.size() >= 2048;
#pragma omp parallel reduction(+ : energy) reduction(min : min_J) if (parallel)
  for (const std::vector<int>& color : colors_) {
    const int n = static_cast<int>(color.size());
#pragma omp for schedule(static)
    for (int k = 0; k < n; ++k) {
      const int e = color[k];
      Eigen::Vector3d X[kMaxElementNodes], ue[kMaxElementNodes], u0[kMaxElementNodes];
      const ElementInput in = MakeInput(e, u, element_activation[e], X, ue, rate, u0);
      ElementOutput out;
      try {
        ComputeElement(in, K != nullptr, &out);
      } catch (const std::exception&) {  // a material rejected the state: never leave the loop
        out.status = ElementStatus::kNotFinite;  // (the message is recovered below)
      }
      if (out.status != ElementStatus::kOk) {
#pragma omp critical
        {
          if (failed < 0 || e < failed) failed = e;
        }
        continue;
      }
      if (primary_.empty() || primary_[e]) energy += out.energy;
      min_J = std::min(min_J, out.min_J);
      const auto conn = mesh.Element(e);
      for (int a = 0; a < npe_; ++a) f_int->segment<3>(3 * conn[a]) += out.f_int.segment<3>(3 * a);
      if (!values) continue;
      const int* boff = &block_offset_[static_cast<size_t>(e) * npe_ * npe_];
      for (int b = 0; b < npe_; ++b)
        for (int j = 0; j < 3; ++j) {
          const int col = 3 * conn[b] + j;
          for (int a = 0; a < npe_; ++a) {
            double* dst = values + outer[col] + boff[a * npe_ + b];
            for (int i = 0; i < 3; ++i) dst[i] += out.K(3 * a + i, 3 * b + j);
          }
        }
    }
  }
  st.energy = energy;
  st.min_J = min_J;
  if (failed >= 0) {
    st.ok = false;
    st.element = failed;
    Eigen::Vector3d X[kMaxElementNodes], ue[kMaxElementNodes], u0[kMaxElementNodes];
    ElementOutput out;
    try {
      ComputeElement(MakeInput(failed, u, element_activation[failed], X, ue, rate, u0), false, &out);
    } catch (const std::exception& ex) {
      out.status = ElementStatus::kNotFinite;
      st.message = ex.what();
    }
    st.status = out.status;
    st.min_J = out.min_J;
  }
  return st;
}

SparseMatrix Assembler::Mass() const {
  const Mesh& mesh = model_.mesh;
  SparseMatrix M = pattern_;
  std::fill(M.valuePtr(), M.valuePtr() + M.nonZeros(), 0.0);
  const Eigen::MatrixXd Mref = ReferenceMassIntegrals(mesh.element_type);
  const int* outer = M.outerIndexPtr();
  double* values = M.valuePtr();
  for (int e : elements_) {
    const double rho = model_.materials[model_.region_material[mesh.element_region[e]]].density;
    // Affine-element volume (6 |V| = det of the corner map).
    const double scale = rho * 6.0 * std::abs(SignedVolume(mesh, e));
    const auto conn = mesh.Element(e);
    const int* boff = &block_offset_[static_cast<size_t>(e) * npe_ * npe_];
    for (int b = 0; b < npe_; ++b)
      for (int j = 0; j < 3; ++j) {
        const int col = 3 * conn[b] + j;
        for (int a = 0; a < npe_; ++a) values[outer[col] + boff[a * npe_ + b] + j] += scale * Mref(a, b);
      }
  }
  return M;
}

}  // namespace cosim::fem
