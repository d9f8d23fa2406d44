#include "fem/residual_operator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cosim::fem {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class SparseBlockSink : public BlockSink {
 public:
  SparseBlockSink(const Assembler& a, SparseMatrix* K) : a_(a), K_(K) {}
  void Add(int node_a, int node_b, const Eigen::Matrix3d& block) override {
    a_.AddBlock(K_, node_a, node_b, block);
  }

 private:
  const Assembler& a_;
  SparseMatrix* K_;
};

}  // namespace

ResidualOperator::ResidualOperator(const Model& model, const Communicator* comm)
    : model_(model), serial_(model.mesh.NumNodes()), comm_(comm ? comm : &serial_), assembler_(model) {
  model_.Validate();
  for (const Material& m : model.materials) {
    ValidateMaterial(m);
    for (const IsochoricPart& p : m.parts)
      if (const auto* a = std::get_if<ActiveFiber>(&p))
        if (a->measure != ActiveFiber::Measure::kKirchhoff) symmetric_ = false;
  }
  const Mesh& mesh = model.mesh;
  constrained_.assign(3 * mesh.NumNodes(), 0);
  for (const FixedBc& b : model.fixed)
    for (int n : mesh.node_sets.at(b.node_set))
      for (int j = 0; j < 3; ++j)
        if (b.dofs[j]) constrained_[3 * n + j] = 1;
  for (const PrescribedBc& b : model.prescribed)
    for (int n : mesh.node_sets.at(b.node_set)) constrained_[3 * n + b.dof] = 1;
  for (const RigidAttachment& r : model.rigid)
    for (int n : mesh.node_sets.at(r.node_set))
      for (int j = 0; j < 3; ++j) constrained_[3 * n + j] = 1;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& x : mesh.nodes) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  double mu_max = 0;
  for (const Material& m : model.materials) mu_max = std::max(mu_max, InitialShearModulus(m));
  const double L = mesh.nodes.empty() ? 1.0 : (hi - lo).norm();
  force_floor_ = 1e-3 * std::max(mu_max, 1e-300) * L * L;
  length_floor_ = 1e-6 * L;
  if (comm_->Size() > 1) {
    // Elements touching an owned node; the energy of each element is counted
    // by the owner of its smallest node.
    std::vector<int> elems;
    std::vector<char> primary;
    for (int e = 0; e < mesh.NumElements(); ++e) {
      const auto conn = mesh.Element(e);
      bool touches = false;
      int first = conn[0];
      for (int a : conn) {
        touches |= comm_->Owns(a);
        first = std::min(first, a);
      }
      if (!touches) continue;
      elems.push_back(e);
      primary.push_back(comm_->Owns(first) ? 1 : 0);
    }
    assembler_.RestrictTo(elems, primary);
  }
}

std::vector<double> ResidualOperator::RegionActivation(double t, const StepInputs& inputs) const {
  const Mesh& mesh = model_.mesh;
  std::vector<double> region(mesh.region_names.size(), 0.0);
  for (const fem::RegionActivation& a : model_.activations)
    region[mesh.RegionId(a.region)] += a.scale * model_.Curve(a.curve, t);
  for (size_t r = 0; r < region.size() && r < inputs.region_activation.size(); ++r)
    if (std::isfinite(inputs.region_activation[r])) region[r] = inputs.region_activation[r];
  for (double& a : region) a = std::clamp(a, 0.0, 1.0);
  return region;
}

std::vector<double> ResidualOperator::ElementActivation(const std::vector<double>& region) const {
  const Mesh& mesh = model_.mesh;
  std::vector<double> out(mesh.NumElements());
  for (int e = 0; e < mesh.NumElements(); ++e) out[e] = region.at(mesh.element_region[e]);
  return out;
}

StepLoads ResidualOperator::Loads(double t, const StepInputs& inputs) const {
  const Mesh& mesh = model_.mesh;
  if (!inputs.rigid_poses.empty() && inputs.rigid_poses.size() != model_.rigid.size())
    throw std::invalid_argument("step inputs: " + std::to_string(inputs.rigid_poses.size()) +
                                " rigid poses for " + std::to_string(model_.rigid.size()) +
                                " rigid attachments (give one per attachment, or none)");
  if (!inputs.region_activation.empty() && inputs.region_activation.size() != mesh.region_names.size())
    throw std::invalid_argument("step inputs: " + std::to_string(inputs.region_activation.size()) +
                                " region activations for " +
                                std::to_string(mesh.region_names.size()) +
                                " regions (give one per region, NaN for the model's curve, or none)");
  for (size_t r = 0; r < inputs.rigid_poses.size(); ++r)
    if (inputs.rigid_poses[r] && !inputs.rigid_poses[r]->matrix().allFinite())
      throw std::invalid_argument("step inputs: the pose of rigid attachment '" + model_.rigid[r].name +
                                  "' is not finite at t = " + std::to_string(t));
  StepLoads L;
  L.time = t;
  // External force.
  L.f_ext = Eigen::VectorXd::Zero(3 * mesh.NumNodes());
  for (const NodalLoad& l : model_.nodal_loads) {
    const Eigen::Vector3d F = l.force * model_.Curve(l.curve, t);
    for (int n : mesh.node_sets.at(l.node_set)) L.f_ext.segment<3>(3 * n) += F;
  }
  for (const SurfaceLoad& l : model_.surface_loads) {
    const double c = model_.Curve(l.curve, t);
    for (const Facet& fc : mesh.facet_sets.at(l.facet_set)) {
      const Eigen::Vector3d &x0 = mesh.nodes[fc.nodes[0]], &x1 = mesh.nodes[fc.nodes[1]],
                            &x2 = mesh.nodes[fc.nodes[2]];
      const Eigen::Vector3d area_normal = 0.5 * (x1 - x0).cross(x2 - x0);  // |.| = area
      // Dead load per unit reference area: traction plus pressure along -N.
      const Eigen::Vector3d F = c * (l.traction * area_normal.norm() - l.pressure * area_normal);
      if (fc.num_nodes == 3) {
        for (int k = 0; k < 3; ++k) L.f_ext.segment<3>(3 * fc.nodes[k]) += F / 3.0;
      } else {
        // Quadratic triangle, uniform load: corners 0, mid-edge nodes 1/3 each.
        for (int k = 3; k < 6; ++k) L.f_ext.segment<3>(3 * fc.nodes[k]) += F / 3.0;
      }
    }
  }
  // Prescribed values.
  L.u_prescribed = Eigen::VectorXd::Constant(3 * mesh.NumNodes(), kNaN);
  Eigen::VectorXd& uc = L.u_prescribed;
  for (const FixedBc& b : model_.fixed)
    for (int n : mesh.node_sets.at(b.node_set))
      for (int j = 0; j < 3; ++j)
        if (b.dofs[j]) uc(3 * n + j) = 0.0;
  for (const PrescribedBc& b : model_.prescribed) {
    const double v = b.scale * model_.Curve(b.curve, t);
    const std::vector<int>& nodes = mesh.node_sets.at(b.node_set);
    for (size_t i = 0; i < nodes.size(); ++i)
      uc(3 * nodes[i] + b.dof) = b.node_values.empty() ? v : v * b.node_values[i];
  }
  for (size_t r = 0; r < model_.rigid.size(); ++r) {
    const RigidAttachment& ra = model_.rigid[r];
    const Eigen::Isometry3d X_WB = (r < inputs.rigid_poses.size() && inputs.rigid_poses[r])
                                       ? *inputs.rigid_poses[r]
                                       : RigidPoseAt(ra.motion, model_, t);
    for (int n : mesh.node_sets.at(ra.node_set))
      uc.segment<3>(3 * n) = X_WB * mesh.nodes[n] - mesh.nodes[n];
  }
  L.region_activation = RegionActivation(t, inputs);
  L.element_activation = ElementActivation(L.region_activation);
  return L;
}

AssemblyStatus ResidualOperator::Assemble(const Eigen::VectorXd& u, const StepLoads& loads,
                                          bool update_contributors, Eigen::VectorXd* f_int,
                                          SparseMatrix* K) {
  const double t = loads.time;
  if (update_contributors && !contributors_.empty()) {
    std::vector<std::pair<int, int>> pairs;
    for (ForceContributor* c : contributors_) {
      c->Update(u, t);
      const auto cp = c->Couplings();
      pairs.insert(pairs.end(), cp.begin(), cp.end());
    }
    if (assembler_.ExtendPattern(pairs)) ++pattern_version_;
  }
  AssemblyStatus as = assembler_.Assemble(u, loads.element_activation, f_int, K, StepRate{loads.u_start, loads.dt});
  if (as.ok) {
    SparseBlockSink sink(assembler_, K);
    double ce = 0;
    for (ForceContributor* c : contributors_) ce += c->Assemble(u, t, f_int, K ? &sink : nullptr);
    if (comm_->Rank() == 0) as.energy += ce;
  }
  if (comm_->Size() > 1) {
    // Agree on the outcome, then complete f_int from each dof's owner.
    double v[3] = {as.ok ? 0.0 : 1.0, as.ok ? std::numeric_limits<double>::infinity()
                                              : static_cast<double>(as.element),
                   as.min_J};
    comm_->Min(v + 1, 2);
    double failed = v[0];
    comm_->Sum(&failed, 1);
    as.energy = comm_->Sum(as.energy);
    if (failed > 0) {
      as.ok = false;
      if (std::isfinite(v[1])) as.element = static_cast<int>(v[1]);
    }
    as.min_J = v[2];
    if (as.ok) comm_->GatherOwned(f_int);
  }
  return as;
}

const SparseMatrix& ResidualOperator::Mass() {
  if (mass_version_ != pattern_version_) {
    M_ = assembler_.Mass();
    mass_version_ = pattern_version_;
  }
  return M_;
}

bool ResidualOperator::Augment(const Eigen::VectorXd& u, double t) {
  bool more = false;
  for (ForceContributor* c : contributors_) more = c->Augment(u, t) || more;
  return more;
}
void ResidualOperator::Commit() {
  for (ForceContributor* c : contributors_) c->Commit();
}
void ResidualOperator::Rollback() {
  for (ForceContributor* c : contributors_) c->Rollback();
}

}  // namespace cosim::fem
