// cosim.coupling: a trial end to end (as `cosim trial run`), and the co-simulation loop
// stepped from Python with bone motions and muscle activations supplied per step (the
// embedding API of coupling/co_simulation.h: SuppliedPoses, SuppliedActivation).
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "coupling/co_simulation.h"
#include "coupling/trial_file.h"
#include "coupling/trial_run.h"
#include "fem/io/problem.h"
#include "fem/io/problem_run.h"
#include "python/py_common.h"

namespace cosim::py {

using namespace pybind11::literals;
namespace fs = std::filesystem;

namespace {

// The loop over a problem's <rigid> attachments (bones) and regions (muscles).
class CoSim {
 public:
  CoSim(const fem::io::Problem& problem, std::string out_dir,
        std::map<std::string, std::vector<std::string>> bones,
        std::map<std::string, std::vector<std::string>> muscles)
      : problem_(std::make_unique<fem::io::Problem>(problem)) {
    problem_->output.vtu = false;
    fs::create_directories(out_dir);
    fem::io::RunOptions ro;
    ro.out_dir = out_dir;
    ro.quiet = true;
    options_ = problem_->options;
    fe_ = std::make_unique<fem::io::FeSession>(*problem_, ro, &options_);
    const fem::Model& model = problem_->model;
    std::vector<coupling::BoneChannel> bc;
    for (const auto& [name, rigid] : bones) {
      coupling::BoneChannel b{name, {}, {}};
      for (const std::string& r : rigid) {
        int idx = -1;
        for (size_t i = 0; i < model.rigid.size(); ++i)
          if (model.rigid[i].name == r) idx = static_cast<int>(i);
        const int surf = fe_->RigidSurfaceIndex(r);
        if (idx < 0 && surf < 0)
          throw std::invalid_argument("bone '" + name + "': no <rigid> attachment or rigid contact surface '" + r +
                                      "' in " + problem_->source);
        if (idx >= 0) b.attachments.push_back(idx);
        if (surf >= 0) b.surfaces.push_back(surf);
      }
      bone_names_.push_back(name);
      bc.push_back(std::move(b));
    }
    std::vector<coupling::MuscleChannel> mc;
    for (const auto& [name, regions] : muscles) {
      coupling::MuscleChannel c{name, {}};
      for (const std::string& r : regions) {
        const int id = model.mesh.RegionId(r);
        if (id < 0) throw std::invalid_argument("muscle '" + name + "': no region '" + r + "' in " + problem_->source);
        c.regions.push_back(id);
      }
      muscle_names_.push_back(name);
      mc.push_back(std::move(c));
    }
    poses_ = std::make_unique<coupling::SuppliedPoses>(static_cast<int>(bc.size()), 0.0);
    act_ = std::make_unique<coupling::SuppliedActivation>(static_cast<int>(mc.size()), 0.0);
    loop_ = std::make_unique<coupling::CoSimulation>(&fe_->solver(), fe_->contact(), bc, mc, poses_.get(), act_.get(),
                                                     fem::State::Zero(model));
  }

  coupling::CoStepReport Advance(double t1, std::map<std::string, Eigen::Matrix4d> motions,
                                 std::map<std::string, double> activation) {
    std::vector<Eigen::Isometry3d> m;
    for (const std::string& b : bone_names_) {
      auto it = motions.find(b);
      if (it == motions.end()) throw std::invalid_argument("advance: no motion for bone '" + b + "'");
      m.push_back(ToIsometry(it->second, "bone '" + b + "'"));
    }
    if (motions.size() != bone_names_.size()) throw std::invalid_argument("advance: motions for unknown bones");
    std::vector<double> a;
    for (const std::string& n : muscle_names_) {
      auto it = activation.find(n);
      if (it == activation.end()) throw std::invalid_argument("advance: no activation for muscle '" + n + "'");
      a.push_back(it->second);
    }
    if (activation.size() != muscle_names_.size()) throw std::invalid_argument("advance: activation for unknown muscles");
    poses_->Set(t1, m);
    act_->Set(t1, a);
    coupling::CoStepReport r;
    {
      pyb::gil_scoped_release release;
      r = loop_->Advance(t1);
    }
    if (r.converged) {
      ++steps_;
      fe_->Write(loop_->state(), steps_, false);
    }
    return r;
  }

  const fem::State& state() const { return loop_->state(); }
  fem::io::FeSession& fe() { return *fe_; }
  const std::vector<std::string>& bones() const { return bone_names_; }
  const std::vector<std::string>& muscles() const { return muscle_names_; }
  std::vector<double> activation() const { return loop_->activation(); }

 private:
  std::unique_ptr<fem::io::Problem> problem_;
  fem::SolverOptions options_;
  std::unique_ptr<fem::io::FeSession> fe_;
  std::unique_ptr<coupling::SuppliedPoses> poses_;
  std::unique_ptr<coupling::SuppliedActivation> act_;
  std::unique_ptr<coupling::CoSimulation> loop_;
  std::vector<std::string> bone_names_, muscle_names_;
  int steps_ = 0;
};

}  // namespace

void BindCoupling(pyb::module_& m) {
  pyb::class_<coupling::TrialRunResult>(m, "TrialRunResult")
      .def_readonly("completed", &coupling::TrialRunResult::completed)
      .def_readonly("reason", &coupling::TrialRunResult::reason)
      .def_readonly("steps", &coupling::TrialRunResult::steps)
      .def_readonly("failed_attempts", &coupling::TrialRunResult::failed_attempts)
      .def_readonly("simulated_s", &coupling::TrialRunResult::simulated_s)
      .def_readonly("wall_s", &coupling::TrialRunResult::wall_s)
      .def_readonly("cycle_start", &coupling::TrialRunResult::cycle_start)
      .def_readonly("cycle_end", &coupling::TrialRunResult::cycle_end)
      .def_readonly("files", &coupling::TrialRunResult::files);
  m.def("run_trial",
        [](const std::string& path, const std::string& out_dir, bool passive, std::optional<double> isometric,
           int max_steps, int threads, bool dry_run, bool quiet) {
          const coupling::TrialSpec spec = coupling::ReadTrialFile(path);
          coupling::TrialRunOptions o;
          o.out_dir = out_dir;
          o.passive = passive;
          o.isometric_activation = isometric;
          o.max_steps = max_steps;
          o.threads = threads;
          o.dry_run = dry_run;
          o.quiet = quiet;
          std::ostringstream sink;
          pyb::gil_scoped_release release;
          return coupling::RunTrial(spec, o, quiet ? static_cast<std::ostream&>(sink) : std::cout);
        },
        "path"_a, "out_dir"_a, "passive"_a = false, "isometric"_a = pyb::none(), "max_steps"_a = -1, "threads"_a = 0,
        "dry_run"_a = false, "quiet"_a = true,
        "a trial file end to end (as `cosim trial run`; coupling/TRIAL_FORMAT.md); outputs in out_dir");

  pyb::class_<coupling::CoStepReport>(m, "CoStepReport")
      .def_readonly("converged", &coupling::CoStepReport::converged)
      .def_readonly("t0", &coupling::CoStepReport::t0)
      .def_readonly("t1", &coupling::CoStepReport::t1)
      .def_readonly("substeps", &coupling::CoStepReport::substeps)
      .def_readonly("failed_attempts", &coupling::CoStepReport::failed_attempts)
      .def_readonly("iterations", &coupling::CoStepReport::iterations)
      .def_readonly("activation", &coupling::CoStepReport::activation)
      .def_readonly("reason", &coupling::CoStepReport::reason);

  pyb::class_<CoSim>(m, "CoSimulation",
                     "the co-simulation loop over a problem with bone motions and activations supplied per step: "
                     "bones={'name': [rigid attachment or rigid contact surface names]}, "
                     "muscles={'name': [region names]}; outputs (reactions, contact) in out_dir")
      .def(pyb::init<const fem::io::Problem&, std::string, std::map<std::string, std::vector<std::string>>,
                     std::map<std::string, std::vector<std::string>>>(),
           "problem"_a, "out_dir"_a, "bones"_a, "muscles"_a)
      .def("advance", &CoSim::Advance, "t1"_a, "motions"_a, "activation"_a,
           "one step to t1 [s] with each bone's motion from its reference pose (4x4, mm) and each muscle's "
           "activation at t1 (interpolated inside the step; cut back on failure)")
      .def_property_readonly("state", [](const CoSim& c) { return fem::State(c.state()); })
      .def_property_readonly("time", [](const CoSim& c) { return c.state().time; })
      .def_property_readonly("bones", &CoSim::bones)
      .def_property_readonly("muscles", &CoSim::muscles)
      .def_property_readonly("activation", &CoSim::activation)
      .def("reaction", [](CoSim& c, const std::string& set, Eigen::Vector3d point) {
             const fem::Reaction r = c.fe().solver().ReactionOn(set, c.state(), point);
             return std::make_pair(Eigen::Vector3d(r.force), Eigen::Vector3d(r.moment));
           },
           "node_set"_a, "point"_a = Eigen::Vector3d::Zero(),
           "(force [N], moment [N mm]): what the attachment exerts on the tissue");
}

}  // namespace cosim::py
