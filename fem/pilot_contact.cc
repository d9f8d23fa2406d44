#include "fem/pilot_contact.h"

#include <algorithm>
#include <stdexcept>

namespace cosim::fem {
namespace {

// Forwards every block and accumulates the row sums, column sums and total
// needed for the pilot's coupling blocks.
class SummingSink : public BlockSink {
 public:
  SummingSink(BlockSink* out, int num_nodes) : out_(out), row_(num_nodes), col_(num_nodes),
                                               touched_(num_nodes, 0) {}
  void Add(int a, int b, const Eigen::Matrix3d& block) override {
    out_->Add(a, b, block);
    Touch(a);
    Touch(b);
    row_[a] += block;
    col_[b] += block;
    total_ += block;
  }
  void Flush(int pilot, double stabilization) {
    for (int n : list_) {
      out_->Add(n, pilot, -row_[n]);
      out_->Add(pilot, n, -col_[n]);
    }
    out_->Add(pilot, pilot, total_ + stabilization * Eigen::Matrix3d::Identity());
  }

 private:
  void Touch(int n) {
    if (touched_[n]) return;
    touched_[n] = 1;
    row_[n].setZero();
    col_[n].setZero();
    list_.push_back(n);
  }
  BlockSink* out_;
  std::vector<Eigen::Matrix3d> row_, col_;
  std::vector<char> touched_;
  std::vector<int> list_;
  Eigen::Matrix3d total_ = Eigen::Matrix3d::Zero();
};

}  // namespace

PilotContact::PilotContact(const Model& model, Contact* contact, int pilot_node,
                           const std::vector<std::string>& slave_facet_sets, double stabilization)
    : contact_(contact), pilot_(pilot_node), num_nodes_(model.mesh.NumNodes()),
      stabilization_(stabilization) {
  const Mesh& mesh = model.mesh;
  if (!contact) throw std::invalid_argument("PilotContact: no Contact given");
  if (pilot_node < 0 || pilot_node >= mesh.NumNodes())
    throw std::invalid_argument("PilotContact: pilot node " + std::to_string(pilot_node) +
                                " (0-based) is not a node of the mesh (" +
                                std::to_string(mesh.NumNodes()) + " nodes)");
  if (!(stabilization >= 0))
    throw std::invalid_argument("PilotContact: stabilization must be >= 0 [N/mm], got " +
                                std::to_string(stabilization));
  for (int e = 0; e < mesh.NumElements(); ++e)
    for (int n : mesh.Element(e))
      if (n == pilot_node)
        throw std::invalid_argument("PilotContact: pilot node " + std::to_string(pilot_node + 1) +
                                    " (1-based) belongs to element " + std::to_string(e + 1) +
                                    "; the pilot must be a free node that no element uses");
  for (const std::string& name : slave_facet_sets) {
    const auto it = mesh.facet_sets.find(name);
    if (it == mesh.facet_sets.end())
      throw std::invalid_argument("PilotContact: facet set '" + name + "' not in the mesh");
    for (const Facet& f : it->second)
      for (int k = 0; k < f.num_nodes; ++k) slave_nodes_.push_back(f.nodes[k]);
  }
  std::sort(slave_nodes_.begin(), slave_nodes_.end());
  slave_nodes_.erase(std::unique(slave_nodes_.begin(), slave_nodes_.end()), slave_nodes_.end());
}

Eigen::VectorXd PilotContact::Relative(const Eigen::VectorXd& u) const {
  Eigen::VectorXd r = u;
  const Eigen::Vector3d up = u.segment<3>(3 * pilot_);
  for (int n = 0; n < num_nodes_; ++n) r.segment<3>(3 * n) -= up;
  return r;
}

void PilotContact::Update(const Eigen::VectorXd& u, double t) { contact_->Update(Relative(u), t); }

std::vector<std::pair<int, int>> PilotContact::Couplings() const {
  std::vector<std::pair<int, int>> c = contact_->Couplings();
  c.reserve(c.size() + slave_nodes_.size() + 1);
  for (int n : slave_nodes_) c.emplace_back(n, pilot_);
  c.emplace_back(pilot_, pilot_);
  return c;
}

double PilotContact::Assemble(const Eigen::VectorXd& u, double t, Eigen::VectorXd* f_int,
                              BlockSink* K) {
  Eigen::VectorXd fc = Eigen::VectorXd::Zero(f_int->size());
  double energy = 0.0;
  if (K) {
    SummingSink sink(K, num_nodes_);
    energy = contact_->Assemble(Relative(u), t, &fc, &sink);
    sink.Flush(pilot_, stabilization_);
  } else {
    energy = contact_->Assemble(Relative(u), t, &fc, nullptr);
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int n = 0; n < num_nodes_; ++n) sum += fc.segment<3>(3 * n);
  fc.segment<3>(3 * pilot_) -= sum;
  *f_int += fc;
  return energy;
}

bool PilotContact::Augment(const Eigen::VectorXd& u, double t) {
  return contact_->Augment(Relative(u), t);
}

}  // namespace cosim::fem
