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
    Eigen::Vector3d X[kMaxElementNodes], ue[kMaxElementNodes], u0[kMaxElementNodes];
    const ElementInput in = solver.assembler().MakeInput(e, state.u, act[e], X, ue, RateOf(state), u0);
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
    else if (name == "fiber_stress_active")
      scalar("fiber_stress_active", [&](int e) { return ef[e].fiber_stress_active; });
    else if (name == "fiber_stress_passive")
      scalar("fiber_stress_passive", [&](int e) { return ef[e].fiber_stress_passive; });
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

// ---------------------------------------------------------------- FeSession

FeSession::FeSession(const Problem& problem, const RunOptions& options, const SolverOptions* solver_options)
    : problem_(problem),
      options_(options),
      root_(!options.comm || options.comm->Rank() == 0),
      solver_(problem.model, solver_options ? *solver_options : problem.options, options.comm) {
  if (options.out_dir.empty()) throw std::runtime_error("run: no output folder (--out DIR)");
  if (root_) fs::create_directories(options.out_dir);
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const Model& model = problem.model;
  const Mesh& mesh = model.mesh;
  // Contact: one Contact for all pairs (surfaces and pairs from <contact>).
  if (!problem.contact_pairs.empty()) {
    contact_ = std::make_unique<Contact>(model);
    for (const RigidSurface& r : problem.rigid_surfaces) contact_->AddRigidSurface(r);
    for (const ContactPairParams& cp : problem.contact_pairs) contact_->AddPair(cp);
    solver_.AddContributor(contact_.get());
  }
  if (!root_) return;  // only process 0 writes
  if (contact_) {
    const std::string path = (fs::path(options.out_dir) / "contact.csv").string();
    contact_csv_ = std::make_unique<std::ofstream>(path, options.resume ? std::ios::app : std::ios::trunc);
    contact_csv_path_ = path;
    if (!*contact_csv_) throw std::runtime_error(path + ": cannot create the contact file");
    if (!options.resume)
      *contact_csv_ << "# per contact pair and converged step: force on the slave body [N], sum of "
                       "nodal normal forces [N], max penetration [mm], contact area [mm^2], "
                       "energy [mJ], active points\n"
                    << "time,pair,Fx,Fy,Fz,normal_force,max_penetration,area,energy,active_points\n";
    contact_csv_->flush();
    summary_.files.push_back(path);
  }
  const std::string base = options.basename.empty() ? fs::path(problem.source).stem().string()
                                                    : options.basename;
  if (problem.output.vtu) {
    vtu_ = std::make_unique<VtuSeriesWriter>(options.out_dir, base);
    summary_.pvd_path = vtu_->pvd_path();
  }
  for (const std::string& f : problem.output.fields) want_disp_ |= f == "displacement";
  for (const ReactionSpec& r : problem.reactions) {
    const std::string path = (fs::path(options.out_dir) / r.file).string();
    auto out = std::make_unique<std::ofstream>(path, options.resume ? std::ios::app : std::ios::trunc);
    if (!*out) throw std::runtime_error(path + ": cannot create the reaction file");
    if (!options.resume)
      *out << "# reaction on node set '" << r.node_set << "' [N], moment about (" << Fmt(r.point(0))
           << ", " << Fmt(r.point(1)) << ", " << Fmt(r.point(2)) << ") mm [N mm]\n"
           << "time,Fx,Fy,Fz,Mx,My,Mz\n";
    out->flush();
    if (!*out) throw std::runtime_error(path + ": write failed (disk full?)");
    summary_.files.push_back(path);
    reaction_csv_.push_back(std::move(out));
    reaction_csv_path_.push_back(path);
  }
  if (!problem.log_records.empty()) {
    logfile_ = std::make_unique<LogfileWriter>(problem.log_records, options.out_dir, problem.logfile,
                                               problem.node_ids, problem.element_ids, mesh.NumNodes(),
                                               mesh.NumElements(), options.resume);
    for (const std::string& p : logfile_->paths()) summary_.files.push_back(p);
  }
}

FeSession::~FeSession() = default;

void FeSession::SaveOutputs(Checkpoint* c) const {
  if (!root_) return;
  std::vector<std::string> names;  // the text outputs that grow row by row
  if (contact_csv_) names.push_back(fs::path(contact_csv_path_).filename().string());
  for (const std::string& p : reaction_csv_path_) names.push_back(fs::path(p).filename().string());
  if (logfile_)
    for (const std::string& p : logfile_->paths()) names.push_back(fs::path(p).filename().string());
  SaveFileSizes("outputs", options_.out_dir, names, c);
  std::vector<double> times;
  std::string files, surfaces;
  if (vtu_) {
    for (size_t i = 0; i < vtu_->entries().size(); ++i) {
      times.push_back(vtu_->entries()[i].first);
      files += vtu_->entries()[i].second + "\n";
      for (const std::string& f : vtu_->surface_files()[i]) surfaces += f + "\t";
      surfaces += "\n";
    }
  }
  c->SetDoubles("outputs.series.times", times);
  c->SetString("outputs.series.files", files);
  c->SetString("outputs.series.surfaces", surfaces);
}

void FeSession::RestoreOutputs(const Checkpoint& c) {
  if (!root_) return;
  TruncateToCheckpoint(c, "outputs", options_.out_dir);
  const std::vector<double>& times = c.Doubles("outputs.series.times");
  auto split = [](const std::string& s, char sep) {
    std::vector<std::string> out;
    for (size_t a = 0, b; a < s.size(); a = b + 1) {
      b = s.find(sep, a);
      if (b == std::string::npos) b = s.size();
      out.push_back(s.substr(a, b - a));
    }
    return out;
  };
  const std::vector<std::string> files = split(c.String("outputs.series.files"), '\n');
  const std::vector<std::string> lines = split(c.String("outputs.series.surfaces"), '\n');
  if (files.size() != times.size() || lines.size() != times.size())
    throw std::runtime_error(c.source() + ": checkpoint VTU series has " + std::to_string(times.size()) + " times, " +
                             std::to_string(files.size()) + " files and " + std::to_string(lines.size()) +
                             " surface lists");
  if (!vtu_) {
    if (!times.empty()) throw std::runtime_error(c.source() + ": checkpoint has a VTU series, the problem writes none");
    return;
  }
  std::vector<std::pair<double, std::string>> entries;
  std::vector<std::vector<std::string>> surf;
  for (size_t i = 0; i < times.size(); ++i) {
    entries.emplace_back(times[i], files[i]);
    std::vector<std::string> s = split(lines[i], '\t');
    surf.push_back(std::move(s));
  }
  for (const auto& e : entries) summary_.files.push_back((fs::path(options_.out_dir) / e.second).string());
  summary_.outputs_written = static_cast<int>(entries.size());
  vtu_->Restore(std::move(entries), std::move(surf));
}

void FeSession::SaveSolverHistory(Checkpoint* c) const {
  if (contact_) c->SetDoubles("contact", contact_->SaveCommitted());
  std::vector<std::int64_t> pairs;
  for (const auto& [a, b] : solver_.PatternPairs()) pairs.insert(pairs.end(), {a, b});
  c->SetInts("pattern", pairs);
}

void FeSession::RestoreSolverHistory(const Checkpoint& c) {
  const std::vector<std::int64_t>& pairs = c.Ints("pattern");
  const int nn = problem_.model.mesh.NumNodes();
  if (pairs.size() % 2) throw std::runtime_error(c.source() + ": the checkpoint's sparsity pattern is malformed");
  std::vector<std::pair<int, int>> pp;
  for (size_t k = 0; k < pairs.size(); k += 2) {
    if (pairs[k] < 0 || pairs[k + 1] < 0 || pairs[k] >= nn || pairs[k + 1] >= nn)
      throw std::runtime_error(c.source() + ": the checkpoint's sparsity pattern names a node outside the mesh");
    pp.emplace_back(static_cast<int>(pairs[k]), static_cast<int>(pairs[k + 1]));
  }
  solver_.RestorePattern(pp);
  if (contact_) contact_->LoadCommitted(c.Doubles("contact"));
}

int FeSession::RigidSurfaceIndex(const std::string& name) const {
  for (size_t i = 0; i < problem_.rigid_surfaces.size(); ++i)
    if (problem_.rigid_surfaces[i].name == name) return static_cast<int>(i);
  return -1;
}

bool FeSession::IsOutputStep(const State& s, int step) const {
  const StepControl& c = problem_.options.step;
  const bool last = s.time >= c.end_time - 1e-12 * std::max(1.0, c.end_time);
  bool must = false;
  for (double t : c.must_points) must |= std::abs(t - s.time) <= 1e-12 * std::max(1.0, t);
  return step == 0 || last || must || step % problem_.output.every == 0;
}

void FeSession::Write(const State& s, int step, bool fields, const std::vector<TriSurface>& surfaces) {
  const Mesh& mesh = problem_.model.mesh;
  // Reactions.
  summary_.final_reactions.clear();
  for (size_t i = 0; i < problem_.reactions.size(); ++i) {
    const Reaction r = solver_.ReactionOn(problem_.reactions[i].node_set, s, problem_.reactions[i].point);
    if (!r.force.allFinite() || !r.moment.allFinite())
      throw std::runtime_error("output: non-finite reaction on node set '" + problem_.reactions[i].node_set +
                               "' at t = " + Fmt(s.time));
    summary_.final_reactions.push_back(r);
    if (i >= reaction_csv_.size()) continue;  // not the writing process
    *reaction_csv_[i] << Fmt(s.time) << "," << Fmt(r.force(0)) << "," << Fmt(r.force(1)) << ","
                      << Fmt(r.force(2)) << "," << Fmt(r.moment(0)) << "," << Fmt(r.moment(1)) << ","
                      << Fmt(r.moment(2)) << "\n";
    reaction_csv_[i]->flush();
    // A row that did not reach the disk (disk full, quota) stops the run rather than
    // leaving a table that ends early without a word.
    if (!*reaction_csv_[i]) throw std::runtime_error(reaction_csv_path_[i] + ": write failed at t = " + Fmt(s.time) + " (disk full?)");
  }
  if (contact_ && contact_csv_) {
    summary_.final_contact = contact_->PairReports();
    for (const ContactPairReport& c : summary_.final_contact)
      *contact_csv_ << Fmt(s.time) << "," << c.name << "," << Fmt(c.force(0)) << "," << Fmt(c.force(1))
                    << "," << Fmt(c.force(2)) << "," << Fmt(c.normal_force) << ","
                    << Fmt(c.max_penetration) << "," << Fmt(c.area) << "," << Fmt(c.energy) << ","
                    << c.active_points << "\n";
    contact_csv_->flush();
    if (!*contact_csv_) throw std::runtime_error(contact_csv_path_ + ": write failed at t = " + Fmt(s.time) + " (disk full?)");
  }
  if (!fields) return;
  if (vtu_) {
    std::vector<Field> pf, cf;
    ComputeFields(problem_, solver_, s, &pf, &cf, contact_.get());
    Eigen::MatrixXd disp;
    if (want_disp_) {
      if (!s.u.allFinite()) throw std::runtime_error("output: non-finite displacement");
      disp = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(s.u.data(),
                                                                                         mesh.NumNodes(), 3);
    }
    const std::string path = vtu_->Write(s.time, mesh, disp, pf, cf, surfaces);
    summary_.files.push_back(path);
    ++summary_.outputs_written;
  }
  if (logfile_ && step > 0) {
    std::vector<ElementFields> ef;
    bool need_elem = false;
    for (const LogRecord& r : problem_.log_records) need_elem |= r.kind == LogRecord::Kind::kElement;
    if (need_elem) ef = AllElementFields(solver_, s);
    const Eigen::VectorXd& fi = solver_.internal_force();
    const Eigen::VectorXd& fe = solver_.external_force();
    logfile_->Write(step, s.time, [&](LogRecord::Kind kind, int i, const std::string& v) -> double {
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
}

std::string FeSession::Summary(const RunResult& result, const State& state, double wall) const {
  const Problem& problem = problem_;
  const Mesh& mesh = problem.model.mesh;
  const Solver& solver = solver_;
  const RunSummary& sum = summary_;
  std::ostringstream s;
  if (result.completed) {
    s << "completed: " << result.steps << " steps to t = " << Fmt(result.final_time)
      << " s (" << result.failed_attempts << " failed attempts, cut back), " << Fmt(wall)
      << " s wall, " << mesh.NumElements() << " elements, " << mesh.NumNodes() << " nodes\n";
    const RunResult& r = result;
    s << "solver: " << Name(solver.options().newton.method) << ", predictor "
      << Name(solver.options().newton.predictor) << ", linear " << solver.linear().Name() << "; "
      << r.iterations << " Newton iterations, " << r.factorizations << " factorisations";
    if (r.linear_iterations) s << ", " << r.linear_iterations << " Krylov iterations";
    s << "; assembly " << Fmt(r.assemble_seconds) << " s, factorisation " << Fmt(r.factor_seconds)
      << " s, solves " << Fmt(r.solve_seconds) << " s, symbolic analysis " << Fmt(r.analyze_seconds)
      << " s\n";
  } else {
    const StepReport& f = result.last_failure;
    s << "FAILED at t = " << Fmt(result.final_time) << " s after " << result.steps
      << " converged steps: " << result.reason << "\n";
    s << "  last failed step: t = " << Fmt(f.time) << ", dt = " << Fmt(f.dt);
    if (f.element >= 0) s << ", element " << f.element + 1 << " (1-based)";
    s << ", min J = " << Fmt(f.min_J) << "\n  residual history [N]:";
    for (double r : f.residual_history) s << " " << Fmt(r);
    s << "\n  the output of the last converged step (t = " << Fmt(result.final_time)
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
  return s.str();
}

void FeSession::WriteSummary(const std::string& text) {
  if (!root_) return;
  const std::string path = (fs::path(options_.out_dir) / "summary.txt").string();
  std::ofstream f(path);
  f << text;
  f.close();
  if (!f) throw std::runtime_error(path + ": cannot write the summary");
  summary_.files.push_back(path);
}

// --------------------------------------------------------------- RunProblem

RunSummary RunProblem(const Problem& problem, const RunOptions& options, std::ostream& log) {
  const auto t_start = std::chrono::steady_clock::now();
  FeSession session(problem, options);
  Solver& solver = session.solver();
  State state = State::Zero(problem.model);
  int step = 0;
  // Checkpoints: the state, the contact multipliers, the sparsity pattern, the
  // step controller's totals and step size, and the sizes of the outputs.
  const bool distributed = options.comm && options.comm->Size() > 1;
  if (distributed && options.resume)
    throw std::runtime_error("run: --resume is for single-process runs");
  const std::string ckpt_path = (fs::path(options.out_dir) / "checkpoint.bin").string();
  // The problem file's bytes (a problem made in memory, e.g. by a test or the Python module,
  // has no file: nothing to compare on resume).
  const std::string fingerprint =
      problem.source.empty() || !fs::is_regular_file(problem.source) ? std::string() : FingerprintFiles({problem.source});
  RunCheckpointing ck;
  ck.every = distributed ? 0 : options.checkpoint_every;
  ck.save = [&](const State& s, const RunResult& totals, double dt_next) {
    Checkpoint c;
    c.SetString("kind", "cosim run");
    c.SetString("fingerprint", fingerprint);
    c.SetString("settings", options.settings);
    c.SetInt("threads", omp_get_max_threads());
    c.SetInt("step", step);
    c.SetDouble("dt_next", dt_next);
    c.SetInts("totals", {totals.steps, totals.failed_attempts, totals.iterations, totals.factorizations,
                         totals.linear_iterations});
    c.SetDoubles("times", {totals.assemble_seconds, totals.factor_seconds, totals.solve_seconds,
                           totals.analyze_seconds, totals.wall_seconds});
    SaveState(s, "state", &c);
    session.SaveSolverHistory(&c);
    session.SaveOutputs(&c);
    c.WriteAtomic(ckpt_path);
    solver.ForgetFactorization();  // the next step starts as a resumed run's does
  };
  if (options.resume) {
    const Checkpoint c = Checkpoint::Read(ckpt_path);
    auto refuse = [&](const std::string& why) { throw std::runtime_error(ckpt_path + ": cannot resume: " + why); };
    if (c.String("kind") != "cosim run") refuse("it is a checkpoint of a '" + c.String("kind") + "' run");
    if (c.String("fingerprint") != fingerprint)
      refuse("the problem file changed since the checkpoint was written (" + problem.source + ")");
    if (c.String("settings") != options.settings)
      refuse("the run was started with the solver flags '" + c.String("settings") + "', this one has '" +
             options.settings + "'");
    if (c.Int("threads") != omp_get_max_threads() && session.root())
      log << "resume: the checkpoint was written with " << c.Int("threads") << " threads, this run has "
          << omp_get_max_threads() << ": results agree to the solver tolerance, not bitwise\n";
    session.RestoreOutputs(c);
    session.RestoreSolverHistory(c);
    state = LoadState(c, "state", problem.model);
    const std::vector<std::int64_t>& k = c.Ints("totals");
    const std::vector<double>& t = c.Doubles("times");
    if (k.size() != 5 || t.size() != 5) refuse("its totals are malformed");
    ck.resume = true;
    ck.resume_totals.steps = static_cast<int>(k[0]);
    ck.resume_totals.failed_attempts = static_cast<int>(k[1]);
    ck.resume_totals.iterations = static_cast<int>(k[2]);
    ck.resume_totals.factorizations = static_cast<int>(k[3]);
    ck.resume_totals.linear_iterations = k[4];
    ck.resume_totals.assemble_seconds = t[0];
    ck.resume_totals.factor_seconds = t[1];
    ck.resume_totals.solve_seconds = t[2];
    ck.resume_totals.analyze_seconds = t[3];
    ck.resume_totals.wall_seconds = t[4];
    ck.resume_dt = c.Double("dt_next");
    if (!(ck.resume_dt > 0)) refuse("its step size is not positive");
    step = static_cast<int>(c.Int("step"));
    if (session.root())
      log << "resumed from " << ckpt_path << " at t = " << Fmt(state.time) << " s (step " << step << ")\n";
  } else {
    session.Write(state, 0, true);
  }
  auto observer = [&](const State& s, const StepReport& rep) {
    ++step;
    if (options.verbose && session.root()) {
      log << "  residual history [N]:";
      for (double r : rep.residual_history) log << " " << Fmt(r);
      log << "\n";
    }
    session.Write(s, step, session.IsOutputStep(s, step));
    KillPoint("step");
  };
  RunResult result =
      solver.Run(&state, observer, options.quiet || !session.root() ? nullptr : &log, {}, &ck);
  RunSummary sum = session.summary();
  sum.result = result;
  if (!session.root()) return sum;  // process 0 reports
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const std::string text = session.Summary(result, state, wall);
  log << text;
  log.flush();
  session.WriteSummary(text);
  sum.files = session.summary().files;
  return sum;
}

}  // namespace cosim::fem::io
