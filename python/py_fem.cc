// cosim.fem: problems (read a file, parse a text, or build from numpy arrays), a
// Simulation run step by step or to the end with a callback, fields at nodes,
// elements and integration points, reactions. Units mm, N, MPa, s.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <sstream>

#include "fem/element.h"
#include "fem/io/problem.h"
#include "fem/io/problem_run.h"
#include "fem/io/vtu_reader.h"
#include "fem/io/vtu_writer.h"
#include "fem/shape.h"
#include "fem/solver.h"
#include "python/py_common.h"

namespace cosim::py {

using namespace pybind11::literals;
namespace fs = std::filesystem;
using fem::io::Problem;

namespace {

// A folder under the system temp dir, removed with this object.
struct TempDir {
  std::string path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "cosim_py_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary folder in " + tmpl);
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

pyb::dict FieldsDict(std::vector<fem::io::Field>&& fields, pyb::ssize_t items) {
  pyb::dict d;
  for (fem::io::Field& f : fields) {
    const int c = f.components;
    const std::string name = f.name;
    if (c == 1) d[pyb::str(name)] = Own(std::move(f.values), {items});
    else d[pyb::str(name)] = Own(std::move(f.values), {items, c});
  }
  return d;
}

// The run of a problem, with the outputs of `cosim run` (fem/io FeSession).
class Simulation {
 public:
  Simulation(const Problem& problem, std::optional<std::string> out_dir, int threads, bool quiet)
      : problem_(std::make_unique<Problem>(problem)) {
    if (!out_dir) {
      tmp_ = std::make_unique<TempDir>();
      problem_->output.vtu = false;
    }
    opt_.out_dir = out_dir ? *out_dir : tmp_->path;
    opt_.threads = threads;
    opt_.quiet = quiet;
    fs::create_directories(opt_.out_dir);
    session_ = std::make_unique<fem::io::FeSession>(*problem_, opt_);
    state_ = fem::State::Zero(problem_->model);
    session_->Write(state_, 0, true);
    start_ = std::chrono::steady_clock::now();
  }

  const Problem& problem() const { return *problem_; }
  fem::Solver& solver() { return session_->solver(); }
  const fem::State& state() const { return state_; }
  fem::io::FeSession& session() { return *session_; }
  std::string out_dir() const { return tmp_ ? "" : opt_.out_dir; }

  fem::StepInputs Inputs(std::optional<std::vector<double>> activation,
                         std::optional<std::vector<Eigen::Matrix4d>> poses) const {
    fem::StepInputs in;
    if (activation) {
      if (activation->size() != problem_->model.mesh.region_names.size())
        throw std::invalid_argument("activation: one value per region (" +
                                    std::to_string(problem_->model.mesh.region_names.size()) + "), got " +
                                    std::to_string(activation->size()));
      in.region_activation = *activation;
    }
    if (poses) {
      if (poses->size() != problem_->model.rigid.size())
        throw std::invalid_argument("poses: one 4x4 pose per <rigid> attachment (" +
                                    std::to_string(problem_->model.rigid.size()) + "), got " +
                                    std::to_string(poses->size()));
      for (size_t i = 0; i < poses->size(); ++i)
        in.rigid_poses.push_back(ToIsometry((*poses)[i], "poses[" + std::to_string(i) + "]"));
    }
    return in;
  }

  fem::StepReport Step(double dt, std::optional<std::vector<double>> activation,
                       std::optional<std::vector<Eigen::Matrix4d>> poses) {
    const fem::StepInputs in = Inputs(activation, poses);
    fem::StepReport r;
    {
      pyb::gil_scoped_release release;
      r = session_->solver().Step(&state_, dt, in);
    }
    if (r.converged) {
      ++steps_;
      session_->Write(state_, steps_, session_->IsOutputStep(state_, steps_));
    }
    return r;
  }

  fem::RunResult Run(std::optional<pyb::function> callback) {
    auto observer = [&](const fem::State& s, const fem::StepReport& rep) {
      ++steps_;
      session_->Write(s, steps_, session_->IsOutputStep(s, steps_));
      if (callback) {  // a snapshot of the state; a Python exception stops the run and propagates
        pyb::gil_scoped_acquire acquire;
        (*callback)(fem::State(s), rep);
      }
    };
    fem::RunResult result;
    {
      pyb::gil_scoped_release release;
      result = session_->solver().Run(&state_, observer, nullptr);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    session_->WriteSummary(session_->Summary(result, state_, wall));
    return result;
  }

  pyb::dict Fields(std::optional<std::vector<std::string>> names, const fem::State* state) {
    const fem::State& s = state ? *state : state_;
    std::vector<std::string> keep = problem_->output.fields;
    if (names) {
      for (const std::string& n : *names) {
        const auto& known = fem::io::KnownOutputFields();
        if (std::find(known.begin(), known.end(), n) == known.end())
          throw std::invalid_argument("unknown field '" + n + "'");
      }
      problem_->output.fields = *names;
    }
    std::vector<fem::io::Field> pf, cf;
    try {
      fem::io::ComputeFields(*problem_, session_->solver(), s, &pf, &cf, session_->contact());
    } catch (...) {
      problem_->output.fields = keep;
      throw;
    }
    const std::vector<std::string>& asked = names ? *names : keep;
    problem_->output.fields = keep;
    if (std::find(asked.begin(), asked.end(), "displacement") != asked.end()) {
      // written by the VTU writer itself, not by ComputeFields
      fem::io::Field u{"displacement", 3, std::vector<double>(s.u.data(), s.u.data() + s.u.size())};
      pf.insert(pf.begin(), std::move(u));
    }
    pyb::dict d = FieldsDict(std::move(pf), problem_->model.mesh.NumNodes());
    pyb::dict c = FieldsDict(std::move(cf), problem_->model.mesh.NumElements());
    for (auto kv : c) d[kv.first] = kv.second;
    return d;
  }

 private:
  std::unique_ptr<TempDir> tmp_;
  std::unique_ptr<Problem> problem_;
  fem::io::RunOptions opt_;
  std::unique_ptr<fem::io::FeSession> session_;
  fem::State state_;
  int steps_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// Integration points of the stiffness rule: reference position, weight (reference volume),
// deformation gradient F, J = det F and fibre stretch |F a0| (1 without fibres).
pyb::dict IntegrationPoints(const fem::Solver& solver, const fem::State& state) {
  const fem::Mesh& mesh = solver.model().mesh;
  const auto& rule = fem::StiffnessRule(mesh.element_type);
  const int ne = mesh.NumElements(), nq = static_cast<int>(rule.size()), npe = mesh.NodesPerElem();
  if (state.u.size() != 3 * mesh.NumNodes()) throw std::invalid_argument("the state does not fit the mesh");
  std::vector<double> X(static_cast<size_t>(ne) * nq * 3), W(static_cast<size_t>(ne) * nq),
      F(static_cast<size_t>(ne) * nq * 9), J(static_cast<size_t>(ne) * nq), L(static_cast<size_t>(ne) * nq);
  std::vector<double> N(npe);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(npe, 3);
  for (int e = 0; e < ne; ++e) {
    const auto nodes = mesh.Element(e);
    const Eigen::Vector3d* fibers = solver.assembler().ElementFibers(e);
    for (int q = 0; q < nq; ++q) {
      fem::ShapeFunctions(mesh.element_type, rule[q].xi, N.data(), &dN);
      Eigen::Matrix3d dXdxi = Eigen::Matrix3d::Zero(), dudxi = Eigen::Matrix3d::Zero();
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int a = 0; a < npe; ++a) {
        const Eigen::Vector3d& Xa = mesh.nodes[nodes[a]];
        const Eigen::Vector3d ua = state.u.segment<3>(3 * nodes[a]);
        x += N[a] * Xa;
        dXdxi += Xa * dN.row(a);
        dudxi += ua * dN.row(a);
      }
      const double detJ0 = dXdxi.determinant();
      const Eigen::Matrix3d Fq = Eigen::Matrix3d::Identity() + dudxi * dXdxi.inverse();
      const size_t k = static_cast<size_t>(e) * nq + q;
      for (int i = 0; i < 3; ++i) X[3 * k + i] = x[i];
      W[k] = rule[q].weight * detJ0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) F[9 * k + 3 * i + j] = Fq(i, j);
      J[k] = Fq.determinant();
      L[k] = fibers ? (Fq * fibers[q].normalized()).norm() : 1.0;
    }
  }
  pyb::dict d;
  d["position"] = Own(std::move(X), {ne, nq, 3});
  d["weight"] = Own(std::move(W), {ne, nq});
  d["F"] = Own(std::move(F), {ne, nq, 3, 3});
  d["J"] = Own(std::move(J), {ne, nq});
  d["fiber_stretch"] = Own(std::move(L), {ne, nq});
  return d;
}

Problem BuildProblem(pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast> nodes,
                     pyb::array_t<int, pyb::array::c_style | pyb::array::forcecast> elements,
                     std::optional<std::vector<int>> regions, std::vector<std::string> region_names,
                     std::map<std::string, std::vector<int>> node_sets,
                     std::map<std::string, std::vector<int>> facet_sets, const std::string& body,
                     std::optional<pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>> fibers) {
  if (nodes.ndim() != 2 || nodes.shape(1) != 3) throw std::invalid_argument("nodes must be an (n, 3) array [mm]");
  if (elements.ndim() != 2 || (elements.shape(1) != 4 && elements.shape(1) != 10))
    throw std::invalid_argument("elements must be an (m, 4) or (m, 10) array of 0-based node indices (VTK order)");
  fem::Mesh mesh;
  mesh.element_type = elements.shape(1) == 4 ? fem::ElementType::kTet4 : fem::ElementType::kTet10;
  auto X = nodes.unchecked<2>();
  for (pyb::ssize_t i = 0; i < nodes.shape(0); ++i) mesh.nodes.emplace_back(X(i, 0), X(i, 1), X(i, 2));
  auto E = elements.unchecked<2>();
  for (pyb::ssize_t e = 0; e < elements.shape(0); ++e)
    for (pyb::ssize_t a = 0; a < elements.shape(1); ++a) {
      const int n = E(e, a);
      if (n < 0 || n >= mesh.NumNodes())
        throw std::invalid_argument("elements[" + std::to_string(e) + ", " + std::to_string(a) + "] = " +
                                    std::to_string(n) + ": no such node (0.." + std::to_string(mesh.NumNodes() - 1) + ")");
      mesh.connectivity.push_back(n);
    }
  const int ne = mesh.NumElements();
  if (regions) {
    if (static_cast<int>(regions->size()) != ne) throw std::invalid_argument("regions: one region id per element");
    mesh.element_region = *regions;
    int mx = 0;
    for (int r : *regions) {
      if (r < 0) throw std::invalid_argument("regions: ids must be >= 0");
      mx = std::max(mx, r);
    }
    if (region_names.empty())
      for (int r = 0; r <= mx; ++r) region_names.push_back("region_" + std::to_string(r));
    if (static_cast<int>(region_names.size()) <= mx)
      throw std::invalid_argument("region_names: fewer names than region ids");
  } else {
    mesh.element_region.assign(ne, 0);
    if (region_names.empty()) region_names = {"solid"};
  }
  mesh.region_names = region_names;
  if (fibers) {
    if (fibers->ndim() != 2 || fibers->shape(0) != ne || fibers->shape(1) != 3)
      throw std::invalid_argument("fibers: an (elements, 3) array of reference directions");
    auto f = fibers->unchecked<2>();
    for (int e = 0; e < ne; ++e) mesh.element_fiber.push_back(Eigen::Vector3d(f(e, 0), f(e, 1), f(e, 2)).normalized());
  }
  // Through the problem reader, so that the model is checked exactly as a file would be:
  // the mesh as a VTU in a temporary folder, the sets and the rest of the problem as XML.
  TempDir tmp;
  const std::string vtu = tmp.path + "/mesh.vtu";
  std::vector<fem::io::Field> cell;
  if (fibers) {
    fem::io::Field f{"fiber", 3, {}};
    for (const auto& v : mesh.element_fiber) f.values.insert(f.values.end(), {v.x(), v.y(), v.z()});
    cell.push_back(std::move(f));
  }
  fem::io::WriteVtu(vtu, mesh, Eigen::MatrixXd(), {}, cell, fem::io::VtuFormat::kAppendedRaw);
  std::ostringstream x;
  x << "<cosim_problem version=\"1\" title=\"built from Python\">\n  <mesh file=\"mesh.vtu\">\n";
  auto list = [](const std::vector<int>& v) {
    std::string s;
    for (int i : v) s += (s.empty() ? "" : " ") + std::to_string(i);
    return s;
  };
  for (const auto& [n, v] : node_sets) x << "    <node_set name=\"" << n << "\" nodes=\"" << list(v) << "\"/>\n";
  for (const auto& [n, v] : facet_sets) x << "    <facet_set name=\"" << n << "\" nodes=\"" << list(v) << "\"/>\n";
  x << "  </mesh>\n  <element formulation=\"" << (mesh.element_type == fem::ElementType::kTet4 ? "tet4" : "tet10")
    << "\"/>\n"
    << body << "\n</cosim_problem>\n";
  const std::string text = x.str();
  Problem p = fem::io::ParseCosimProblem(text, "<build_problem>", tmp.path);
  p.source = "<build_problem>";
  return p;
}

}  // namespace

void BindFem(pyb::module_& m) {
  pyb::class_<fem::State>(m, "State", "a solution state (a snapshot: its arrays are views of it)")
      .def_readonly("time", &fem::State::time)
      .def_property_readonly("displacement", [](pyb::object self) {
        const auto& s = self.cast<const fem::State&>();
        return View<double>(self, s.u.data(), {s.u.size() / 3, 3});
      }, "(nodes, 3) [mm]")
      .def_property_readonly("velocity", [](pyb::object self) {
        const auto& s = self.cast<const fem::State&>();
        return View<double>(self, s.v.data(), {s.v.size() / 3, 3});
      }, "(nodes, 3) [mm/s] (dynamic runs; zeros otherwise)");

  pyb::class_<fem::StepReport>(m, "StepReport")
      .def_readonly("converged", &fem::StepReport::converged)
      .def_readonly("time", &fem::StepReport::time)
      .def_readonly("dt", &fem::StepReport::dt)
      .def_readonly("iterations", &fem::StepReport::iterations)
      .def_readonly("reason", &fem::StepReport::reason)
      .def_readonly("element", &fem::StepReport::element)
      .def_readonly("min_J", &fem::StepReport::min_J)
      .def_readonly("residual_history", &fem::StepReport::residual_history)
      .def_readonly("energy", &fem::StepReport::energy)
      .def_readonly("region_activation", &fem::StepReport::region_activation);

  pyb::class_<fem::RunResult>(m, "RunResult")
      .def_readonly("completed", &fem::RunResult::completed)
      .def_readonly("final_time", &fem::RunResult::final_time)
      .def_readonly("steps", &fem::RunResult::steps)
      .def_readonly("failed_attempts", &fem::RunResult::failed_attempts)
      .def_readonly("reason", &fem::RunResult::reason)
      .def_readonly("iterations", &fem::RunResult::iterations)
      .def_readonly("wall_seconds", &fem::RunResult::wall_seconds);

  pyb::class_<Problem>(m, "Problem", "a cosim problem: model, solver options, outputs")
      .def_readonly("source", &Problem::source)
      .def_readonly("warnings", &Problem::warnings)
      .def_property_readonly("num_nodes", [](const Problem& p) { return p.model.mesh.NumNodes(); })
      .def_property_readonly("num_elements", [](const Problem& p) { return p.model.mesh.NumElements(); })
      .def_property_readonly("element_type", [](const Problem& p) {
        return p.model.mesh.element_type == fem::ElementType::kTet4 ? "tet4" : "tet10";
      })
      .def_property_readonly("nodes", [](pyb::object self) {
        const auto& mesh = self.cast<const Problem&>().model.mesh;
        return View<double>(self, mesh.nodes.empty() ? nullptr : mesh.nodes[0].data(), {mesh.NumNodes(), 3},
                            {static_cast<pyb::ssize_t>(sizeof(Eigen::Vector3d)), sizeof(double)});
      }, "(nodes, 3) reference positions [mm] (a read-only view)")
      .def_property_readonly("elements", [](pyb::object self) {
        const auto& mesh = self.cast<const Problem&>().model.mesh;
        return View<int>(self, mesh.connectivity.data(), {mesh.NumElements(), mesh.NodesPerElem()});
      }, "(elements, 4 or 10) 0-based node indices, VTK order (a read-only view)")
      .def_property_readonly("element_region", [](pyb::object self) {
        const auto& mesh = self.cast<const Problem&>().model.mesh;
        return View<int>(self, mesh.element_region.data(), {mesh.NumElements()});
      })
      .def_property_readonly("regions", [](const Problem& p) { return p.model.mesh.region_names; })
      .def_property_readonly("node_sets", [](const Problem& p) { return p.model.mesh.node_sets; })
      .def_property_readonly("materials", [](const Problem& p) {
        std::vector<std::string> n;
        for (const auto& mat : p.model.materials) n.push_back(mat.name);
        return n;
      })
      .def_property_readonly("rigid", [](const Problem& p) {
        std::vector<std::string> n;
        for (const auto& r : p.model.rigid) n.push_back(r.name);
        return n;
      }, "names of the <rigid> attachments (the order of Simulation.step(poses=...))")
      .def_property("end_time", [](const Problem& p) { return p.options.step.end_time; },
                    [](Problem& p, double v) {
                      if (!(v > 0)) throw std::invalid_argument("end_time must be > 0");
                      p.options.step.end_time = v;
                    })
      .def_property("dt", [](const Problem& p) { return p.options.step.dt; },
                    [](Problem& p, double v) {
                      if (!(v > 0)) throw std::invalid_argument("dt must be > 0");
                      p.options.step.dt = v;
                    })
      .def_property("output_fields", [](const Problem& p) { return p.output.fields; },
                    [](Problem& p, std::vector<std::string> f) { p.output.fields = std::move(f); })
      .def("__repr__", [](const Problem& p) {
        return "<cosim.fem.Problem '" + p.source + "' " + std::to_string(p.model.mesh.NumElements()) +
               " elements, " + std::to_string(p.model.mesh.NumNodes()) + " nodes>";
      });

  m.def("read_problem", &fem::io::ReadProblem, "path"_a, "a cosim .xml problem or an FEBio .feb (subset)");
  m.def("parse_problem", &fem::io::ParseCosimProblem, "text"_a, "source"_a = "<string>", "base_dir"_a = ".",
        "a cosim XML problem from a string (base_dir resolves mesh files)");
  m.def("build_problem", &BuildProblem, "nodes"_a, "elements"_a, "regions"_a = pyb::none(),
        "region_names"_a = std::vector<std::string>{}, "node_sets"_a = std::map<std::string, std::vector<int>>{},
        "facet_sets"_a = std::map<std::string, std::vector<int>>{}, "body"_a, "fibers"_a = pyb::none(),
        "a problem from numpy arrays: nodes (n, 3) [mm], elements (m, 4|10), optional region ids and names, "
        "node sets and facet sets (node index lists), element fibres (m, 3), and `body`: the problem file's "
        "other sections as XML text (<materials>, <regions>, <boundary>, <step>, ...), checked like a file");
  m.def("read_vtu", [](const std::string& path) {
          fem::io::VtuData d = fem::io::ReadVtuData(path);
          pyb::dict out;
          out["points"] = Points(d.mesh.nodes);
          out["point_data"] = FieldsDict(std::move(d.point_data), d.mesh.NumNodes());
          out["cell_data"] = FieldsDict(std::move(d.cell_data), d.mesh.NumElements());
          return out;
        },
        "path"_a, "a .vtu file: {'points', 'point_data': {name: array}, 'cell_data': {name: array}}");

  pyb::class_<Simulation>(m, "Simulation",
                          "a run of a problem (the outputs of `cosim run` go to out_dir; none if out_dir is None)")
      .def(pyb::init<const Problem&, std::optional<std::string>, int, bool>(), "problem"_a, "out_dir"_a = pyb::none(),
           "threads"_a = 0, "quiet"_a = true)
      .def_property_readonly("problem", &Simulation::problem, pyb::return_value_policy::reference_internal)
      .def_property_readonly("state", [](const Simulation& s) { return fem::State(s.state()); },
                             "a snapshot of the current state")
      .def_property_readonly("time", [](const Simulation& s) { return s.state().time; })
      .def("step", &Simulation::Step, "dt"_a, "activation"_a = pyb::none(), "poses"_a = pyb::none(),
           "one time step of dt [s]; activation: one value per region at the step end (NaN: the file's curves); "
           "poses: one 4x4 reference-to-current pose [mm] per <rigid> attachment. On failure the state is unchanged.")
      .def("run", &Simulation::Run, "callback"_a = pyb::none(),
           "the problem's analysis to end_time (cut-back and growth as `cosim run`), calling callback(state, "
           "report) after every converged step; writes summary.txt")
      .def("reaction", [](Simulation& s, const std::string& set, Eigen::Vector3d point) {
             const fem::Reaction r = s.solver().ReactionOn(set, s.state(), point);
             return std::make_pair(Eigen::Vector3d(r.force), Eigen::Vector3d(r.moment));
           },
           "node_set"_a, "point"_a = Eigen::Vector3d::Zero(), "(force [N], moment about point [N mm]) on a node set")
      .def("fields", [](Simulation& s, std::optional<std::vector<std::string>> names) { return s.Fields(names, nullptr); },
           "names"_a = pyb::none(),
           "output fields at the current state: point fields (nodes, k), cell fields (elements[, k]); default the "
           "problem's <output fields>")
      .def("integration_points", [](Simulation& s) { return IntegrationPoints(s.solver(), s.state()); },
           "per element and integration point of the stiffness rule: position (reference), weight (reference "
           "volume), F, J, fiber_stretch")
      .def("internal_force", [](pyb::object self) {
        auto& s = self.cast<Simulation&>();
        const Eigen::VectorXd& f = s.solver().internal_force();
        return View<double>(self, f.data(), {f.size() / 3, 3});
      }, "(nodes, 3) internal force at the last converged state [N]")
      .def_property_readonly("out_dir", &Simulation::out_dir);
}

}  // namespace cosim::py
