// Embedding cosim: another musculoskeletal tool (OpenSim, ArtiSynth, ...) owns the
// skeleton and the activation; at each of its steps it hands cosim the bones' motions
// and the muscle's activation, and reads back the tissue state and the attachment
// forces. No skeleton, EMG or CVODE inside: SuppliedPoses and SuppliedActivation.
//
//   embed block.xml OUT_DIR      (exit 0 when the checks at the end hold)
//
// Three phases on a muscle block between an "origin" bone (zmin) and an
// "insertion" bone (zmax), units mm, N, s:
//   1. both bones translate together by 5 mm: a rigid motion, so every node moves
//      by exactly that and no force arises;
//   2. the insertion bone stretches the block by 4 mm along its fibres;
//   3. the muscle activates to 0.5 at that length.
// The forces on the two bones are equal and opposite in every phase (the block is
// in equilibrium), and activation adds tension.
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include <Eigen/Geometry>

#include "coupling/co_simulation.h"
#include "fem/io/problem.h"
#include "fem/io/problem_run.h"

using namespace cosim;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: embed PROBLEM.xml OUT_DIR\n");
    return 2;
  }
  try {
    fem::io::Problem problem = fem::io::ReadProblem(argv[1]);
    problem.output.vtu = false;  // the host program writes what it wants
    fem::io::RunOptions ro;
    ro.out_dir = argv[2];
    ro.quiet = true;
    fem::SolverOptions so = problem.options;
    fem::io::FeSession fe(problem, ro, &so);
    const fem::Model& model = problem.model;
    auto rigid = [&](const char* name) {
      for (size_t i = 0; i < model.rigid.size(); ++i)
        if (model.rigid[i].name == name) return static_cast<int>(i);
      throw std::runtime_error(std::string("no rigid attachment '") + name + "'");
    };
    std::vector<coupling::BoneChannel> bones = {{"origin", {rigid("origin")}, {}},
                                                {"insertion", {rigid("insertion")}, {}}};
    std::vector<coupling::MuscleChannel> muscles = {{"muscle", {model.mesh.RegionId("solid")}}};
    coupling::SuppliedPoses poses(2, 0.0);
    coupling::SuppliedActivation act(1, 0.0);
    coupling::CoSimulation loop(&fe.solver(), fe.contact(), bones, muscles, &poses, &act,
                                fem::State::Zero(model));

    int failures = 0;
    auto check = [&](bool ok, const char* what) {
      std::printf("  %s: %s\n", ok ? "ok  " : "FAIL", what);
      if (!ok) ++failures;
    };
    auto step = [&](double t, const Eigen::Isometry3d& origin, const Eigen::Isometry3d& insertion, double a) {
      poses.Set(t, {origin, insertion});
      act.Set(t, {a});
      const coupling::CoStepReport r = loop.Advance(t);
      if (!r.converged) throw std::runtime_error("step to t = " + std::to_string(t) + " s: " + r.reason);
      // ReactionOn: the force the attachment exerts on the tissue; the tissue
      // pulls its bone with the opposite.
      const Eigen::Vector3d o = -fe.solver().ReactionOn("zmin", loop.state()).force;
      const Eigen::Vector3d i = -fe.solver().ReactionOn("zmax", loop.state()).force;
      std::printf("t = %.1f s: activation %.2f, the muscle pulls the insertion with (%.5f, %.5f, %.5f) N, "
                  "the origin with (%.5f, %.5f, %.5f) N\n",
                  t, loop.activation()[0], i.x(), i.y(), i.z(), o.x(), o.y(), o.z());
      return std::make_pair(o, i);
    };
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d shift(Eigen::Translation3d(5, -2, 1));

    // 1. rigid motion of the whole.
    const auto [o1, i1] = step(1.0, shift, shift, 0.0);
    double dev = 0;
    for (int n = 0; n < model.mesh.NumNodes(); ++n)
      dev = std::max(dev, (loop.state().u.segment<3>(3 * n) - shift.translation()).norm());
    std::printf("phase 1: largest node displacement error from the rigid shift %.3g mm\n", dev);
    check(dev < 1e-8, "a rigid motion of both bones moves every node rigidly");
    check(i1.norm() < 1e-8 && o1.norm() < 1e-8, "and no force arises");

    // 2. passive stretch by 4 mm (10 %) along the fibres.
    const Eigen::Isometry3d stretched = shift * Eigen::Isometry3d(Eigen::Translation3d(0, 0, 4));
    const auto [o2, i2] = step(2.0, shift, stretched, 0.0);
    check(i2.z() < 0, "the stretched block pulls the insertion back (force along -z)");
    check((o2 + i2).norm() < 1e-6 * i2.norm(), "the forces on the two bones balance");

    // 3. activation 0.5 at that length (ramped over the step).
    const auto [o3, i3] = step(3.0, shift, stretched, 0.5);
    check(std::abs(loop.activation()[0] - 0.5) < 1e-12, "the supplied activation is the one applied");
    check(i3.z() < i2.z(), "activation adds tension");
    check((o3 + i3).norm() < 1e-6 * i3.norm(), "the forces on the two bones balance");
    std::printf("%s\n", failures ? "embed: FAILED" : "embed: all checks hold");
    return failures ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed: error: %s\n", e.what());
    return 1;
  }
}
