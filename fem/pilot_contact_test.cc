// PilotContact (a rigid surface translated by a pilot node): the tangent,
// including the pilot coupling blocks, against central finite differences;
// a load-controlled rigid plate compressing a block, whose contact force must
// equal the applied load and whose compression must match the closed-form
// uniaxial neo-Hookean solution; and bad input.
#include "fem/pilot_contact.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fem/mesh_gen.h"
#include "fem/reference_solutions.h"
#include "fem/solver.h"
#include "fem/test_models.h"
#include "fem/tangent_check.h"

namespace cosim::fem {
namespace {

using test_models::MakeModel;
using test_models::NeoHookeanMaterial;

// A 2 x 2 x 1 mm block, a pilot node above it at (1, 1, 1.5), a rigid plane
// (normal -z, towards the block) through the pilot.
struct PlateBlock {
  Model model;
  int pilot = -1;
  std::unique_ptr<Contact> contact;
  std::unique_ptr<PilotContact> pilot_contact;
};

// The plane is `gap` [mm] above the block top; the pilot sits on it.
void MakePlateBlock(PlateBlock* b, ElementType type, int n, double gap = 0.0) {
  Mesh mesh = MakeBox(n, n, n, 2.0, 2.0, 1.0);
  if (type == ElementType::kTet10) mesh = UpgradeToTet10(mesh);
  b->pilot = mesh.NumNodes();
  mesh.nodes.push_back(Eigen::Vector3d(1.0, 1.0, 1.0 + gap));
  mesh.node_sets["plate"] = {b->pilot};
  b->model.mesh = std::move(mesh);
  b->model.materials = {NeoHookeanMaterial(1.0, 1000.0)};
  b->model.region_material = {0};
  b->model.curves.push_back(LoadCurve{"ramp", {0.0, 1.0}, {0.0, 1.0}});
  b->contact = std::make_unique<Contact>(b->model);
  const int s = b->contact->AddRigidSurface(MakePlaneSurface({1.0, 1.0, 1.0 + gap}, -Eigen::Vector3d::UnitZ(), 3.0, 2));
  ContactPairParams p;
  p.name = "plate";
  p.slave_facet_set = "zmax";
  p.master_rigid = s;
  p.augmented = true;
  p.tolerance = 1e-8;
  p.penalty_factor = 100.0;
  b->contact->AddPair(p);
  b->pilot_contact = std::make_unique<PilotContact>(b->model, b->contact.get(), b->pilot,
                                                    std::vector<std::string>{"zmax"}, 1e-3);
}

TEST(PilotContact, TangentMatchesFiniteDifferencesIncludingThePilot) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    PlateBlock b;
    MakePlateBlock(&b, type, 2);
    const int nn = b.model.mesh.NumNodes();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(-0.02, 0.02);
    Eigen::VectorXd u(3 * nn);
    for (int i = 0; i < u.size(); ++i) u(i) = d(rng);
    // The plate moved down by 0.05 and tilted by nothing: part of the top in contact.
    u.segment<3>(3 * b.pilot) = Eigen::Vector3d(0.01, -0.02, -0.05);
    const TangentCheck tc = CheckTangent(b.pilot_contact.get(), u, 1.0);
    const Eigen::MatrixXd& Kfd = tc.K_fd;
    const Eigen::VectorXd& f0 = tc.f;
    // The stabilization is in the tangent only, by design.
    Eigen::MatrixXd K = tc.K;
    K.block<3, 3>(3 * b.pilot, 3 * b.pilot) -= 1e-3 * Eigen::Matrix3d::Identity();
    ASSERT_GT(b.contact->PairReports().size(), 0u);
    EXPECT_GT((K.block<3, 3>(3 * b.pilot, 3 * b.pilot).norm()), 0.0) << "no pilot stiffness";
    EXPECT_LT((Kfd - K).norm() / K.norm(), 1e-6) << int(type);
    // Action and reaction: the plate force balances the block forces.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int n = 0; n < nn; ++n) sum += f0.segment<3>(3 * n);
    EXPECT_LT(sum.norm(), 1e-12 * f0.norm());
    // f_int = dE/du: pushing the plate further down (-z) raises the energy.
    EXPECT_LT(f0.segment<3>(3 * b.pilot).z(), 0.0);
  }
}

// Load control: a downward force F on the pilot presses the plate on the block
// (base on rollers). The contact force equals F, and the block is in uniaxial
// compression: its top moves as the closed form for nominal stress F / A0.
TEST(PilotContact, LoadControlledPlateCompressesBlockAsClosedForm) {
  for (ElementType type : {ElementType::kTet4, ElementType::kTet10}) {
    PlateBlock b;
    // Plate starts 0.01 mm above the block: out of contact until loaded.
    MakePlateBlock(&b, type, 2, 0.01);
    Model& m = b.model;
    m.fixed = {{"xmin", {true, false, false}}, {"ymin", {false, true, false}},
               {"zmin", {false, false, true}}, {"plate", {true, true, false}}};
    const double F = 1.2;  // [N] on 4 mm^2: nominal stress 0.3 MPa (mu = 1)
    m.nodal_loads.push_back(NodalLoad{"plate", Eigen::Vector3d(0, 0, -F), 0});
    SolverOptions options;
    options.step.dt = options.step.dt_max = 0.25;
    options.step.end_time = 1.0;
    // Stabilization ~1e-3 of the penalty stiffness x area.
    PilotContact pc(m, b.contact.get(), b.pilot, {"zmax"}, 1e-3 * 100.0 * 3.0 / 0.5 * 4.0);
    Solver solver(m, options);
    solver.AddContributor(&pc);
    State state = State::Zero(m);
    const RunResult r = solver.Run(&state);
    ASSERT_TRUE(r.completed) << r.reason;
    const ContactPairReport rep = b.contact->PairReports()[0];
    EXPECT_NEAR(rep.force.z(), -F, 1e-6 * F) << int(type);
    // ReactionOn: f_int - f_ext on the set, i.e. the force the block exerts on its support.
    EXPECT_NEAR(solver.ReactionOn("zmin", state).force.z(), F, 1e-6 * F);
    // The pilot's internal force balances the applied load.
    EXPECT_NEAR(solver.internal_force()(3 * b.pilot + 2), -F, 1e-6 * F);
    EXPECT_LT(rep.max_penetration, 1e-6);
    // Closed form: find the stretch l whose nominal force is -F.
    double lo = 0.5, hi = 1.0;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (reference::SolveUniaxialNeoHookean(1.0, 1000.0, mid).Force(4.0) < -F ? lo : hi) = mid;
    }
    const double top = -(1.0 - 0.5 * (lo + hi));  // top displacement [mm]
    for (int n : m.mesh.node_sets.at("zmax")) EXPECT_NEAR(state.u(3 * n + 2), top, 1e-6) << n;
    // The plate sits on the block: its displacement = top - 0.01 gap (+ penetration).
    EXPECT_NEAR(state.u(3 * b.pilot + 2), top - 0.01, 1e-6);
  }
}

TEST(PilotContact, RejectsAPilotThatBelongsToAnElement) {
  PlateBlock b;
  MakePlateBlock(&b, ElementType::kTet4, 1);
  EXPECT_THROW(PilotContact(b.model, b.contact.get(), 0, {"zmax"}), std::invalid_argument);
  EXPECT_THROW(PilotContact(b.model, b.contact.get(), b.model.mesh.NumNodes(), {"zmax"}),
               std::invalid_argument);
  EXPECT_THROW(PilotContact(b.model, b.contact.get(), b.pilot, {"nope"}), std::invalid_argument);
  EXPECT_THROW(PilotContact(b.model, b.contact.get(), b.pilot, {"zmax"}, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace cosim::fem
