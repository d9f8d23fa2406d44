// Time-step growth with augmented-Lagrangian contact: each augmentation pass
// is a fresh Newton solve, so a step that needs a few iterations per pass is
// "easy" and the step grows (it used to stay at its initial size because the
// passes' iterations were summed).
#include <gtest/gtest.h>

#include "fem/contact.h"
#include "fem/mesh_gen.h"
#include "fem/solver.h"
#include "fem/test_models.h"

namespace cosim::fem {
namespace {

TEST(StepGrowth, AugmentedContactStepsGrow) {
  Model m = test_models::MakeModel(MakeBox(4, 4, 2, 2.0, 2.0, 1.0), test_models::NeoHookeanMaterial(1.0, 10.0));
  m.fixed.push_back(FixedBc{"zmin", {true, true, true}});
  SolverOptions options;
  options.step.dt = 0.05;
  options.step.dt_max = 1.0;
  options.step.end_time = 1.0;
  Contact contact(m);
  RigidSurface sphere = MakeSphereSurface({1.0, 1.0, 4.0}, 3.0, 3);
  sphere.motion.translation = Eigen::Vector3d(0, 0, -0.1);
  sphere.motion.translation_curve = {0, 0, 0};
  ContactPairParams p;
  p.name = "indenter";
  p.slave_facet_set = "zmax";
  p.master_rigid = contact.AddRigidSurface(sphere);
  p.augmented = true;
  p.tolerance = 1e-6;
  contact.AddPair(p);
  Solver solver(m, options);
  solver.AddContributor(&contact);
  State state = State::Zero(m);
  int augmented_steps = 0;
  double largest_dt = 0;
  const RunResult r = solver.Run(&state, [&](const State&, const StepReport& rep) {
    if (rep.augmentations > 0) ++augmented_steps;
    largest_dt = std::max(largest_dt, rep.dt);
  });
  ASSERT_TRUE(r.completed) << r.reason;
  EXPECT_GT(augmented_steps, 0);
  // 20 steps without growth; growth by 1.5 per easy step reaches the end in fewer.
  EXPECT_LT(r.steps, 12);
  EXPECT_GT(largest_dt, 0.1);
}

}  // namespace
}  // namespace cosim::fem
