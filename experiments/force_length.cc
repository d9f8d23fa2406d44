#include "experiments/force_length.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "emg/svg_plot.h"
#include "experiments/csv_output.h"
#include "fem/ellipticity.h"
#include "fem/solver.h"
#include "mocap/file_output.h"

namespace cosim::experiments {
namespace {

// The setup's Newton tolerance (relative residual; see ForceLengthSetup::residual_tol).
fem::NewtonOptions Newton(const ForceLengthSetup& s) {
  fem::NewtonOptions n;
  n.tol.residual_tol = s.residual_tol;
  return n;
}

// One continuation run: t in [0,1] activation 0 -> `activation` at L0, then
// time 1 + k reaches targets[k]. Returns the full-muscle axial force [N] at
// t = 1 (lambda = 1) followed by one value per target.
std::vector<double> RunBranch(const ForceLengthSetup& s, double activation,
                              const std::vector<double>& targets, const char* branch, int* steps,
                              std::string* failure, std::vector<fem::State>* states = nullptr) {
  fem::Model m = s.model;
  const int n = static_cast<int>(targets.size());
  fem::LoadCurve disp{"length", {0.0, 1.0}, {0.0, 0.0}};
  double max_jump = 0, prev = 1.0;
  for (int k = 0; k < n; ++k) {
    disp.time.push_back(2.0 + k);
    disp.value.push_back((targets[k] - 1.0) * s.rest_length);
    max_jump = std::max(max_jump, std::abs(targets[k] - prev));
    prev = targets[k];
  }
  const int c_disp = static_cast<int>(m.curves.size());
  m.curves.push_back(disp);
  const int c_act = static_cast<int>(m.curves.size());
  m.curves.push_back(fem::LoadCurve{"activation", {0.0, 1.0}, {0.0, activation}});
  m.prescribed.push_back(fem::PrescribedBc{s.moving_set, 2, 1.0, c_disp, {}});
  if (activation > 0)
    for (const std::string& region : s.active_regions)
      m.activations.push_back(fem::RegionActivation{region, 1.0, c_act});
  fem::SolverOptions o;
  o.step.end_time = 1.0 + n;
  double dt = 0.25;
  if (max_jump > 0) dt = std::min(dt, s.max_stretch_step / max_jump);
  o.step.dt = o.step.dt_max = dt;
  o.step.dt_min = 1e-3 * dt;
  o.newton.tol.residual_tol = s.residual_tol;
  for (int k = 0; k <= n; ++k) o.step.must_points.push_back(1.0 + k);
  m.Validate();

  fem::Solver solver(m, o);
  fem::State state = fem::State::Zero(m);
  std::vector<double> force(n + 1, std::nan(""));
  if (states) states->assign(n + 1, fem::State{});
  const fem::RunResult r = solver.Run(&state, [&](const fem::State& st, const fem::StepReport&) {
    const double k = std::round(st.time);
    if (std::abs(st.time - k) > 1e-9 || k < 1 || k > n + 1) return;
    force[static_cast<int>(k) - 1] = s.symmetry_factor * solver.ReactionOn(s.moving_set, st).force.z();
    if (states) (*states)[static_cast<int>(k) - 1] = st;
  }, s.progress);
  *steps += r.steps;
  if (!r.completed) {
    std::ostringstream msg;
    msg << branch << " branch (activation " << activation << ") stopped at t = " << r.final_time
        << " (stretch " << 1.0 + m.curves[c_disp](r.final_time) / s.rest_length << "): " << r.reason
        << "; at the last converged state (t = " << state.time
        << "): " << fem::CheckModelEllipticity(solver, state).Describe(m.mesh.region_names);
    *failure = msg.str();
  }
  return force;
}

// The setup's model held at `stretch` (the moving end's z prescribed, constant).
fem::Model HeldAt(const ForceLengthSetup& s, double stretch) {
  fem::Model m = s.model;
  const int c = static_cast<int>(m.curves.size());
  m.curves.push_back(fem::LoadCurve{"length", {0.0, 1.0}, {1.0, 1.0}});
  m.prescribed.push_back(fem::PrescribedBc{s.moving_set, 2, (stretch - 1.0) * s.rest_length, c, {}});
  return m;
}

// Total force after dynamic full activation from a passive equilibrium at `stretch`.
double ActivatedForce(const ForceLengthSetup& s, double stretch, const fem::State& passive, int* steps,
                      std::string* note) {
  const fem::Model m = HeldAt(s, stretch);
  const ActivationOutcome a =
      ActivateDynamically(m, {}, passive, s.active_regions, 1.0, {s.moving_set}, s.activation, Newton(s));
  *steps += a.steps;
  if (!a.note.empty()) *note = a.note;
  return s.symmetry_factor * a.reactions[0].z();
}

double Interp(const std::vector<double>& x, const std::vector<double>& y, double v, bool flat_right) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return flat_right ? y.back() : 0.0;
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const size_t i = static_cast<size_t>(it - x.begin());
  const double t = (v - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

}  // namespace

std::vector<double> DefaultStretches() {
  std::vector<double> s;
  for (int i = 0; i <= 20; ++i) s.push_back(0.5 + 0.05 * i);
  return s;
}

ForceLengthResult RunForceLength(const ForceLengthSetup& setup, const std::vector<double>& stretches) {
  std::vector<double> down, up;
  bool has_one = false;
  for (double l : stretches) {
    if (!std::isfinite(l) || l <= 0)
      throw std::invalid_argument("RunForceLength: invalid stretch " + std::to_string(l));
    if (std::abs(l - 1.0) < 1e-12) has_one = true;
    else (l < 1 ? down : up).push_back(l);
  }
  if (!has_one) throw std::invalid_argument("RunForceLength: the stretches must contain 1 (normalisation)");
  std::sort(down.rbegin(), down.rend());
  std::sort(up.begin(), up.end());
  down.erase(std::unique(down.begin(), down.end()), down.end());
  up.erase(std::unique(up.begin(), up.end()), up.end());

  ForceLengthResult res;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t logged = 0;
  auto log_point = [&](double l, double p, double t) {
    if (!setup.point_log) return;
    // A non-finite force throws here: the callers turn it into a failed point (a note).
    CheckFiniteRow("the point log", "stretch,passive_N,total_N", logged, {l, p, t});
    *setup.point_log << std::setprecision(10) << l << ',' << p << ',' << t << '\n';
    setup.point_log->flush();
    ++logged;
  };
  std::string why[4];
  std::vector<fem::State> sd, su;  // passive states at each target (dynamic activation)
  const bool dyn = setup.dynamic_activation;
  const std::vector<double> pd =
      RunBranch(setup, 0.0, down, "passive shortening", &res.steps, &why[0], dyn ? &sd : nullptr);
  const std::vector<double> pu =
      RunBranch(setup, 0.0, up, "passive lengthening", &res.steps, &why[1], dyn ? &su : nullptr);
  std::vector<double> td(down.size() + 1, std::nan("")), tu(up.size() + 1, std::nan(""));
  if (dyn) {
    // Each length: dynamic full activation from the passive equilibrium.
    auto activate = [&](const std::vector<double>& targets, const std::vector<double>& passive,
                        const std::vector<fem::State>& states, std::vector<double>* total) {
      for (size_t k = 0; k <= targets.size(); ++k) {
        const double l = k == 0 ? 1.0 : targets[k - 1];
        if (k == 0 && total == &tu && std::isfinite(td[0])) {
          (*total)[0] = td[0];
          continue;
        }
        if (!std::isfinite(passive[k])) continue;  // fallback below
        try {
          std::string note;
          (*total)[k] = ActivatedForce(setup, l, states[k], &res.steps, &note);
          log_point(l, passive[k], (*total)[k]);
          if (!note.empty()) res.notes.push_back("stretch " + std::to_string(l) + ": " + note);
        } catch (const std::exception& e) {
          res.notes.push_back("stretch " + std::to_string(l) + ": activation failed: " + e.what());
        }
      }
    };
    activate(down, pd, sd, &td);
    activate(up, pu, su, &tu);
  } else {
    td = RunBranch(setup, 1.0, down, "active shortening", &res.steps, &why[2]);
    tu = RunBranch(setup, 1.0, up, "active lengthening", &res.steps, &why[3]);
  }
  for (const std::string& w : why)
    if (!w.empty()) res.notes.push_back(w);
  if (!std::isfinite(pu[0]) || !std::isfinite(tu[0]))
    throw std::runtime_error("force-length: no converged state at stretch 1: " +
                             (res.notes.empty() ? std::string("?") : res.notes.back()));

  auto add = [&](double l, double p, double t) {
    if (!std::isfinite(p) || !std::isfinite(t)) {
      // A branch stopped before this stretch: the literal protocol (stretch
      // passively, then activate at this length) as a fallback.
      try {
        const ForceLengthPoint q = RunIsometricPoint(setup, l);
        p = q.passive, t = q.total;
        if (!std::isfinite(p) || !std::isfinite(t)) throw std::runtime_error("non-finite force");
        log_point(l, p, t);
        std::ostringstream s;
        s << "stretch " << l << ": from the stretch-then-activate fallback run";
        res.notes.push_back(s.str());
      } catch (const std::exception& e) {
        res.failed_stretches.push_back(l);
        res.notes.push_back(std::string("stretch ") + std::to_string(l) + " NOT CONVERGED: " + e.what());
        return;
      }
    } else if (!dyn) {
      log_point(l, p, t);  // (dynamic points were logged as they were activated)
    }
    ForceLengthPoint q;
    q.stretch = l;
    q.passive = p;
    q.total = t;
    q.active = t - p;
    res.points.push_back(q);
  };
  for (size_t k = down.size(); k-- > 0;) add(down[k], pd[k + 1], td[k + 1]);
  add(1.0, pu[0], tu[0]);
  for (size_t k = 0; k < up.size(); ++k) add(up[k], pu[k + 1], tu[k + 1]);
  std::sort(res.points.begin(), res.points.end(),
            [](const ForceLengthPoint& a, const ForceLengthPoint& b) { return a.stretch < b.stretch; });
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.f_iso = tu[0] - pu[0];
  if (!(res.f_iso > 0)) throw std::runtime_error("force-length: no active force at stretch 1");
  double best = -1;
  for (ForceLengthPoint& q : res.points) {
    q.normalised = q.active / res.f_iso;
    q.passive_normalised = q.passive / res.f_iso;
    if (q.normalised > best) best = q.normalised, res.peak_stretch = q.stretch;
  }
  res.nodes = setup.model.mesh.NumNodes();
  res.elements = setup.model.mesh.NumElements();
  res.dofs = 3 * res.nodes;
  return res;
}

ForceLengthPoint RunIsometricPoint(const ForceLengthSetup& s, double stretch) {
  fem::Model m = s.model;
  const int c_disp = static_cast<int>(m.curves.size());
  m.curves.push_back(fem::LoadCurve{"length", {0.0, 1.0}, {0.0, (stretch - 1.0) * s.rest_length}});
  const int c_act = static_cast<int>(m.curves.size());
  m.curves.push_back(fem::LoadCurve{"activation", {0.0, 1.0, 2.0}, {0.0, 0.0, 1.0}});
  m.prescribed.push_back(fem::PrescribedBc{s.moving_set, 2, 1.0, c_disp, {}});
  if (!s.dynamic_activation)
    for (const std::string& region : s.active_regions)
      m.activations.push_back(fem::RegionActivation{region, 1.0, c_act});
  const double end = s.dynamic_activation ? 1.0 : 2.0;
  fem::SolverOptions o;
  o.step.end_time = end;
  double dt = 0.25;
  if (stretch != 1.0) dt = std::min(dt, s.max_stretch_step / std::abs(stretch - 1.0));
  o.step.dt = o.step.dt_max = dt;
  o.step.dt_min = 1e-3 * dt;
  o.newton.tol.residual_tol = s.residual_tol;
  o.step.must_points = {1.0, end};
  m.Validate();
  fem::Solver solver(m, o);
  fem::State state = fem::State::Zero(m);
  ForceLengthPoint p;
  p.stretch = stretch;
  const fem::RunResult r = solver.Run(&state, [&](const fem::State& st, const fem::StepReport&) {
    const double f = s.symmetry_factor * solver.ReactionOn(s.moving_set, st).force.z();
    if (std::abs(st.time - 1.0) < 1e-9) p.passive = f;
    if (std::abs(st.time - 2.0) < 1e-9) p.total = f;
  });
  if (!r.completed) {
    std::ostringstream msg;
    msg << "isometric point at stretch " << stretch << " stopped at t = " << r.final_time << ": "
        << r.reason;
    throw std::runtime_error(msg.str());
  }
  if (s.dynamic_activation) {
    int steps = 0;
    std::string note;
    p.total = ActivatedForce(s, stretch, state, &steps, &note);
  }
  p.active = p.total - p.passive;
  return p;
}

ForceLengthSetup SpindleSetup(const SpindleGeometry& g, double tau_max,
                              fem::OgdenConvention table1_reading) {
  ForceLengthSetup s;
  s.model.mesh = MakeSpindleQuarter(g);
  s.model.materials = {fem::MusclePreset(tau_max, table1_reading), fem::TendonPreset(table1_reading)};
  s.model.region_material = {0, 1};
  s.model.fixed = {{"sym_x", {true, false, false}},
                   {"sym_y", {false, true, false}},
                   {"origin", {true, true, true}},
                   {"insertion", {true, true, false}}};
  s.rest_length = g.length;
  s.dynamic_activation = true;
  return s;
}

ForceLengthSetup CylinderSetup(const CylinderGeometry& g, double tau_max,
                               fem::OgdenConvention table1_reading) {
  ForceLengthSetup s;
  s.model.mesh = MakeCylinderQuarter(g);
  s.model.materials = {fem::MusclePreset(tau_max, table1_reading)};
  s.model.region_material = {0};
  s.model.fixed = {{"sym_x", {true, false, false}},
                   {"sym_y", {false, true, false}},
                   {"origin", {false, false, true}}};
  s.rest_length = g.length;
  return s;
}

double CylinderNormalisedActive(const fem::GwmActive& law, double stretch) {
  return law.StressFromActivation(1.0, stretch) / stretch / law.StressFromActivation(1.0, 1.0);
}

double CalibrateTauMax(double f_max, double area, const fem::GwmActive& law) {
  if (!(std::isfinite(f_max) && f_max > 0))
    throw std::invalid_argument("CalibrateTauMax: invalid force [N] " + std::to_string(f_max));
  if (!(std::isfinite(area) && area > 0))
    throw std::invalid_argument("CalibrateTauMax: invalid area [mm^2] " + std::to_string(area));
  fem::GwmActive unit = law;
  unit.tau_max = 1.0;
  const double g1 = unit.StressFromActivation(1.0, 1.0);
  if (!(g1 > 0)) throw std::invalid_argument("CalibrateTauMax: the law gives no active stress at stretch 1");
  return f_max / area / g1;
}

// CEINMS TestData/unix/uncalibratedSubject.xml (via REFERENCE.md section 3).
const std::vector<double>& CeinmsActiveX() {
  static const std::vector<double> v = {0.401, 0.402, 0.4035, 0.52725, 0.62875, 0.71875,
                                        0.86125, 1.045, 1.2175, 1.43875, 1.61875, 1.62};
  return v;
}
const std::vector<double>& CeinmsActiveY() {
  static const std::vector<double> v = {0, 0, 0, 0.226667, 0.636667, 0.856667,
                                        0.95, 0.993333, 0.77, 0.246667, 0, 0};
  return v;
}
const std::vector<double>& CeinmsPassiveX() {
  static const std::vector<double> v = {1, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6};
  return v;
}
const std::vector<double>& CeinmsPassiveY() {
  static const std::vector<double> v = {0, 0.035, 0.12, 0.26, 0.55, 1.17, 2};
  return v;
}
double CeinmsActiveForceLength(double l) {
  if (l <= CeinmsActiveX().front() || l >= CeinmsActiveX().back()) return 0.0;
  return Interp(CeinmsActiveX(), CeinmsActiveY(), l, false);
}
double CeinmsPassiveForceLength(double l) {
  if (l <= 1.0) return 0.0;
  return Interp(CeinmsPassiveX(), CeinmsPassiveY(), l, true);
}

void WriteForceLengthCsv(const std::string& path, const ForceLengthResult& r) {
  const std::string header =
      "stretch,passive_N,total_N,active_N,active_normalised,passive_normalised,ceinms_active,ceinms_passive";
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const ForceLengthPoint& p = r.points[i];
    CheckFiniteRow(path, header, i,
                   {p.stretch, p.passive, p.total, p.active, p.normalised, p.passive_normalised,
                    CeinmsActiveForceLength(p.stretch), CeinmsPassiveForceLength(p.stretch)});
  }
  mocap::WriteFileAtomically(path, "CSV", [&](std::ostream& f) {
    f << header << '\n' << std::setprecision(8);
    for (const ForceLengthPoint& p : r.points)
      f << p.stretch << ',' << p.passive << ',' << p.total << ',' << p.active << ',' << p.normalised << ','
        << p.passive_normalised << ',' << CeinmsActiveForceLength(p.stretch) << ','
        << CeinmsPassiveForceLength(p.stretch) << '\n';
  });
}

void WriteForceLengthPlot(const std::string& path, const ForceLengthResult& r, const std::string& title) {
  emg::PlotSeries act{"cosim active (total - passive) / F_iso", {}, {}};
  // Passive values above kClip are left out so that the active curves stay
  // readable (the passive force normalised by F_iso grows to several F_iso;
  // all values are in the CSV).
  constexpr double kClip = 2.5;
  emg::PlotSeries pas{"cosim passive / F_iso (up to 2.5 shown, all in CSV)", {}, {}};
  for (const ForceLengthPoint& p : r.points) {
    act.x.push_back(p.stretch), act.y.push_back(p.normalised);
    if (p.passive_normalised <= kClip) pas.x.push_back(p.stretch), pas.y.push_back(p.passive_normalised);
  }
  emg::PlotSeries ca{"CEINMS Hill active", {}, {}}, cp{"CEINMS Hill passive", {}, {}};
  for (size_t i = 0; i < CeinmsActiveX().size(); ++i)
    if (CeinmsActiveX()[i] <= 1.55) ca.x.push_back(CeinmsActiveX()[i]), ca.y.push_back(CeinmsActiveY()[i]);
  cp.x = {0.5, 1.0};
  cp.y = {0.0, 0.0};
  for (size_t i = 1; i < CeinmsPassiveX().size(); ++i)
    if (CeinmsPassiveX()[i] <= 1.5) cp.x.push_back(CeinmsPassiveX()[i]), cp.y.push_back(CeinmsPassiveY()[i]);
  emg::PlotOptions o;
  o.title = title;
  o.x_label = "stretch L/L0 [-]";
  o.y_label = "force / F_iso (active force at L0) [-]";
  emg::WriteSvgLinePlot(path, {act, pas, ca, cp}, o);
}

}  // namespace cosim::experiments
