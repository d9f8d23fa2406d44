#include "fem/io/problem_run.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "fem/element.h"
#include "fem/ellipticity.h"
#include "fem/io/logfile.h"
#include "fem/io/vtu_writer.h"

namespace cosim::fem::io {

namespace {

namespace fs = std::filesystem;

std::vector<ElementFields> AllElementFields(const Solver& solver, const State& state) {
  const Mesh& mesh = solver.model().mesh;
  const int ne = mesh.NumElements();
  const std::vector<double> act = solver.AppliedElementActivation(state);
  std::vector<ElementFields> out(ne);
#pragma omp parallel for schedule(static)
  for (int e = 0; e < ne; ++e) {
    Eigen::Vector3d X[kMaxElementNodes], ue[kMaxElementNodes];
    const ElementInput in = solver.assembler().MakeInput(e, state.u, act[e], X, ue);
    out[e] = ComputeElementFields(in);
  }
  return out;
}

void CheckFinite(const Field& f, const char* kind) {
  for (size_t i = 0; i < f.values.size(); ++i)
    if (!std::isfinite(f.values[i]))
      throw std::runtime_error(std::string("output: non-finite value in ") + kind + " field '" +
                               f.name + "' at item " + std::to_string(i / f.components + 1) +
                               " (1-based), component " + std::to_string(i % f.components));
}

std::string Fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v == 0 ? 0.0 : v);
  return b;
}

}  // namespace

void ComputeFields(const Problem& problem, const Solver& solver, const State& state,
                   std::vector<Field>* point_fields, std::vector<Field>* cell_fields,
                   const Contact* contact) {
  const Mesh& mesh = solver.model().mesh;
  const int ne = mesh.NumElements();
  point_fields->clear();
  cell_fields->clear();
  bool need_elem = false;
  for (const std::string& f : problem.output.fields)
    if (f != "displacement" && f != "region" && f != "fiber" && f != "activation") need_elem = true;
  std::vector<ElementFields> ef;
  if (need_elem) ef = AllElementFields(solver, state);
  auto scalar = [&](const std::string& name, auto get) {
    Field f{name, 1, std::vector<double>(ne)};
    for (int e = 0; e < ne; ++e) f.values[e] = get(e);
    cell_fields->push_back(std::move(f));
  };
  for (const std::string& name : problem.output.fields) {
    if (name == "J") scalar("J", [&](int e) { return ef[e].J; });
    else if (name == "von_mises") scalar("von_mises", [&](int e) { return ef[e].von_mises_matrix; });
    else if (name == "fiber_stretch") scalar("fiber_stretch", [&](int e) { return ef[e].fiber_stretch; });
    else if (name == "fiber_stress") scalar("fiber_stress", [&](int e) { return ef[e].fiber_stress; });
    else if (name == "activation") {
      const std::vector<double> act = solver.AppliedElementActivation(state);
      scalar("activation", [&](int e) { return act[e]; });
    } else if (name == "stress") {
      Field f{"stress", 6, std::vector<double>(6 * static_cast<size_t>(ne))};
      for (int e = 0; e < ne; ++e) {
        const Mat3& s = ef[e].cauchy;
        const double v[6] = {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(1, 2), s(0, 2)};
        for (int c = 0; c < 6; ++c) f.values[6 * static_cast<size_t>(e) + c] = v[c];
      }
      cell_fields->push_back(std::move(f));
    }
    else if (name == "contact_pressure" && contact) {
      point_fields->push_back(Field{"contact_pressure", 1, contact->NodalPressure()});
    }
    // displacement: passed to the writer separately; region / fiber: the writer's own.
  }
  for (const Field& f : *cell_fields) CheckFinite(f, "cell");
  for (const Field& f : *point_fields) CheckFinite(f, "point");
}

RunSummary RunProblem(const Problem& problem, const RunOptions& options, std::ostream& log) {
  const auto t_start = std::chrono::steady_clock::now();
  RunSummary sum;
  if (options.out_dir.empty()) throw std::runtime_error("run: no output folder (--out DIR)");
  const bool root = !options.comm || options.comm->Rank() == 0;
  if (root) fs::create_directories(options.out_dir);
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const Model& model = problem.model;
  const Mesh& mesh = model.mesh;
  Solver solver(model, problem.options, options.comm);
  State state = State::Zero(model);
  // Contact: one Contact for all pairs (surfaces and pairs from <contact>).
  std::unique_ptr<Contact> contact;
  std::unique_ptr<std::ofstream> contact_csv;
  if (!problem.contact_pairs.empty()) {
    contact = std::make_unique<Contact>(model);
    for (const RigidSurface& r : problem.rigid_surfaces) contact->AddRigidSurface(r);
    for (const ContactPairParams& cp : problem.contact_pairs) contact->AddPair(cp);
    solver.AddContributor(contact.get());
  }
  if (contact && root) {
    const std::string path = (fs::path(options.out_dir) / "contact.csv").string();
    contact_csv = std::make_unique<std::ofstream>(path, std::ios::trunc);
    if (!*contact_csv) throw std::runtime_error(path + ": cannot create the contact file");
    *contact_csv << "# per contact pair and converged step: force on the slave body [N], sum of "
                    "nodal normal forces [N], max penetration [mm], contact area [mm^2], "
                    "energy [mJ], active points\n"
                 << "time,pair,Fx,Fy,Fz,normal_force,max_penetration,area,energy,active_points\n";
    contact_csv->flush();
    sum.files.push_back(path);
  }

  const std::string base = options.basename.empty()
                               ? fs::path(problem.source).stem().string()
                               : options.basename;
  std::unique_ptr<VtuSeriesWriter> vtu;
  if (problem.output.vtu && root) vtu = std::make_unique<VtuSeriesWriter>(options.out_dir, base);
  bool want_disp = false;
  for (const std::string& f : problem.output.fields) want_disp |= f == "displacement";

  // Reaction CSV files.
  std::vector<std::unique_ptr<std::ofstream>> csv;
  for (const ReactionSpec& r : problem.reactions) {
    if (!root) break;
    const std::string path = (fs::path(options.out_dir) / r.file).string();
    auto out = std::make_unique<std::ofstream>(path, std::ios::trunc);
    if (!*out) throw std::runtime_error(path + ": cannot create the reaction file");
    *out << "# reaction on node set '" << r.node_set << "' [N], moment about (" << Fmt(r.point(0))
         << ", " << Fmt(r.point(1)) << ", " << Fmt(r.point(2)) << ") mm [N mm]\n"
         << "time,Fx,Fy,Fz,Mx,My,Mz\n";
    out->flush();
    sum.files.push_back(path);
    csv.push_back(std::move(out));
  }
  std::unique_ptr<LogfileWriter> logw;
  if (!problem.log_records.empty() && root) {
    logw = std::make_unique<LogfileWriter>(problem.log_records, options.out_dir, problem.logfile,
                                           problem.node_ids, problem.element_ids,
                                           mesh.NumNodes(), mesh.NumElements());
    for (const std::string& p : logw->paths()) sum.files.push_back(p);
  }

  auto write_outputs = [&](const State& s, int step, bool fields) {
    // Reactions.
    sum.final_reactions.clear();
    for (size_t i = 0; i < problem.reactions.size(); ++i) {
      const Reaction r = solver.ReactionOn(problem.reactions[i].node_set, s,
                                           problem.reactions[i].point);
      if (!r.force.allFinite() || !r.moment.allFinite())
        throw std::runtime_error("output: non-finite reaction on node set '" +
                                 problem.reactions[i].node_set + "' at t = " + Fmt(s.time));
      if (i >= csv.size()) continue;  // not the writing process
      *csv[i] << Fmt(s.time) << "," << Fmt(r.force(0)) << "," << Fmt(r.force(1)) << ","
              << Fmt(r.force(2)) << "," << Fmt(r.moment(0)) << "," << Fmt(r.moment(1)) << ","
              << Fmt(r.moment(2)) << "\n";
      csv[i]->flush();
      sum.final_reactions.push_back(r);
    }
    if (contact && contact_csv) {
      sum.final_contact = contact->PairReports();
      for (const ContactPairReport& c : sum.final_contact)
        *contact_csv << Fmt(s.time) << "," << c.name << "," << Fmt(c.force(0)) << ","
                     << Fmt(c.force(1)) << "," << Fmt(c.force(2)) << "," << Fmt(c.normal_force)
                     << "," << Fmt(c.max_penetration) << "," << Fmt(c.area) << ","
                     << Fmt(c.energy) << "," << c.active_points << "\n";
      contact_csv->flush();
    }
    if (!fields) return;
    if (vtu) {
      std::vector<Field> pf, cf;
      ComputeFields(problem, solver, s, &pf, &cf, contact.get());
      Eigen::MatrixXd disp;
      if (want_disp) {
        if (!s.u.allFinite()) throw std::runtime_error("output: non-finite displacement");
        disp = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
            s.u.data(), mesh.NumNodes(), 3);
      }
      const std::string path = vtu->Write(s.time, mesh, disp, pf, cf);
      sum.files.push_back(path);
      ++sum.outputs_written;
    }
    if (logw && step > 0) {
      std::vector<ElementFields> ef;
      bool need_elem = false;
      for (const LogRecord& r : problem.log_records) need_elem |= r.kind == LogRecord::Kind::kElement;
      if (need_elem) ef = AllElementFields(solver, s);
      const Eigen::VectorXd& fi = solver.internal_force();
      const Eigen::VectorXd& fe = solver.external_force();
      logw->Write(step, s.time, [&](LogRecord::Kind kind, int i, const std::string& v) -> double {
        if (kind == LogRecord::Kind::kNode) {
          const char c = v.back();
          const int d = c == 'x' ? 0 : c == 'y' ? 1 : 2;
          if (v[0] == 'u') return s.u(3 * i + d);
          if (v[0] == 'R') return fi.size() ? fi(3 * i + d) - fe(3 * i + d) : 0.0;
          return mesh.nodes[i](d) + s.u(3 * i + d);  // x y z
        }
        const ElementFields& f = ef[i];
        if (v == "J") return f.J;
        if (v == "sx") return f.cauchy(0, 0);
        if (v == "sy") return f.cauchy(1, 1);
        if (v == "sz") return f.cauchy(2, 2);
        if (v == "sxy") return f.cauchy(0, 1);
        if (v == "syz") return f.cauchy(1, 2);
        return f.cauchy(0, 2);  // sxz
      });
    }
  };

  write_outputs(state, 0, true);
  if (vtu) sum.pvd_path = vtu->pvd_path();
  int step = 0;
  auto observer = [&](const State& s, const StepReport& rep) {
    ++step;
    if (options.verbose && root) {
      log << "  residual history [N]:";
      for (double r : rep.residual_history) log << " " << Fmt(r);
      log << "\n";
    }
    const bool last = s.time >= problem.options.step.end_time - 1e-12 * std::max(1.0, problem.options.step.end_time);
    bool must = false;
    for (double t : problem.options.step.must_points) must |= std::abs(t - s.time) <= 1e-12 * std::max(1.0, t);
    write_outputs(s, step, last || must || step % problem.output.every == 0);
  };
  sum.result = solver.Run(&state, observer, options.quiet || !root ? nullptr : &log);
  if (!root) return sum;  // process 0 reports

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::ostringstream s;
  if (sum.result.completed) {
    s << "completed: " << sum.result.steps << " steps to t = " << Fmt(sum.result.final_time)
      << " s (" << sum.result.failed_attempts << " failed attempts, cut back), " << Fmt(wall)
      << " s wall, " << mesh.NumElements() << " elements, " << mesh.NumNodes() << " nodes\n";
    const RunResult& r = sum.result;
    s << "solver: " << Name(problem.options.newton.method) << ", predictor "
      << Name(problem.options.newton.predictor) << ", linear " << solver.linear().Name() << "; "
      << r.iterations << " Newton iterations, " << r.factorizations << " factorisations";
    if (r.linear_iterations) s << ", " << r.linear_iterations << " Krylov iterations";
    s << "; assembly " << Fmt(r.assemble_seconds) << " s, factorisation " << Fmt(r.factor_seconds)
      << " s, solves " << Fmt(r.solve_seconds) << " s, symbolic analysis " << Fmt(r.analyze_seconds)
      << " s\n";
  } else {
    const StepReport& f = sum.result.last_failure;
    s << "FAILED at t = " << Fmt(sum.result.final_time) << " s after " << sum.result.steps
      << " converged steps: " << sum.result.reason << "\n";
    s << "  last failed step: t = " << Fmt(f.time) << ", dt = " << Fmt(f.dt);
    if (f.element >= 0) s << ", element " << f.element + 1 << " (1-based)";
    s << ", min J = " << Fmt(f.min_J) << "\n  residual history [N]:";
    for (double r : f.residual_history) s << " " << Fmt(r);
    s << "\n  the output of the last converged step (t = " << Fmt(sum.result.final_time)
      << " s) is kept\n";
    // Is the material still strongly elliptic there? (A failure that no step
    // size fixes is often a material or structural instability; see
    // fem/ellipticity.h.) Skipped for very large meshes (about 1.3 ms per
    // element here).
    constexpr int kMaxCheckedElements = 20000;
    if (state.u.allFinite() && mesh.NumElements() <= kMaxCheckedElements) {
      const ModelEllipticity e = CheckModelEllipticity(solver, state, 100);
      s << "  material at the last converged step: " << e.Describe(mesh.region_names) << "\n";
      if (e.non_elliptic > 0)
        s << "  (not strongly elliptic: the solution can localise whatever the step size; "
             "`cosim material check --problem FILE`, fem/MATERIALS.md)\n";
    }
  }
  if (mesh.NumNodes() > 0 && state.u.allFinite()) {
    int imax = 0;
    double umax = -1;
    for (int n = 0; n < mesh.NumNodes(); ++n) {
      const double un = state.u.segment<3>(3 * n).norm();
      if (un > umax) {
        umax = un;
        imax = n;
      }
    }
    const Eigen::Vector3d X = mesh.nodes[imax], u = state.u.segment<3>(3 * imax);
    s << "max |u| = " << Fmt(umax) << " mm at node " << imax + 1 << " (1-based), X = ("
      << Fmt(X(0)) << ", " << Fmt(X(1)) << ", " << Fmt(X(2)) << "), u = (" << Fmt(u(0)) << ", "
      << Fmt(u(1)) << ", " << Fmt(u(2)) << ")\n";
  }
  for (size_t i = 0; i < problem.reactions.size() && i < sum.final_reactions.size(); ++i) {
    const Reaction& r = sum.final_reactions[i];
    s << "reaction on '" << problem.reactions[i].node_set << "': F = (" << Fmt(r.force(0)) << ", "
      << Fmt(r.force(1)) << ", " << Fmt(r.force(2)) << ") N, M = (" << Fmt(r.moment(0)) << ", "
      << Fmt(r.moment(1)) << ", " << Fmt(r.moment(2)) << ") N mm\n";
  }
 for (const ContactPairReport& c : sum.final_contact)
    s << "contact '" << c.name << "': force = (" << Fmt(c.force(0)) << ", " << Fmt(c.force(1))
      << ", " << Fmt(c.force(2)) << ") N, max penetration " << Fmt(c.max_penetration)
      << " mm, area " << Fmt(c.area) << " mm^2, energy " << Fmt(c.energy) << " mJ\n";
  if (!sum.pvd_path.empty()) s << "fields: " << sum.pvd_path << " (" << sum.outputs_written << " outputs)\n";
  log << s.str();
  log.flush();
  const std::string summary_path = (fs::path(options.out_dir) / "summary.txt").string();
  std::ofstream(summary_path) << s.str();
  sum.files.push_back(summary_path);
  return sum;
}

}  // namespace cosim::fem::io
