#include "experiments/transverse.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "emg/svg_plot.h"
#include "experiments/csv_output.h"
#include "fem/contact.h"
#include "fem/pilot_contact.h"
#include "fem/solver.h"
#include "mocap/file_output.h"

namespace cosim::experiments {
namespace {

constexpr const char* kTransverseCsvHeader =
    "load_fraction,load_N,indentation_mm,passive_N,f_loaded_N,dF,lift_mm,contact_force_N,max_penetration_mm";

void WriteTransverseRow(std::ostream& f, const TransversePoint& p, const std::string& path, std::size_t row) {
  CheckFiniteRow(path, kTransverseCsvHeader, row,
                 {p.load_fraction, p.load, p.indentation, p.passive_force, p.f_loaded, p.dF, p.lift,
                  p.contact_force, p.max_penetration});
  f << std::setprecision(8) << p.load_fraction << ',' << p.load << ',' << p.indentation << ','
    << p.passive_force << ',' << p.f_loaded << ',' << p.dF << ',' << p.lift << ',' << p.contact_force
    << ',' << p.max_penetration << '\n';
}


constexpr double kSymmetry = 2.0;  // full muscle / half model

void Require(bool ok, const char* field, double v) {
  if (ok) return;
  std::ostringstream s;
  s << "TransverseSetup: invalid " << field << " = " << v;
  throw std::invalid_argument(s.str());
}

// The half model with both ends clamped and a pilot node (the indenter) at
// the cylinder's axis, with its x and z fixed.
struct HalfModel {
  fem::Model model;
  int pilot = -1;
  Eigen::Vector3d axis_point;  // indenter axis in the reference [mm]
};

// Static solver options of every phase: relative residual 1e-6 (see
// ForceLengthSetup::residual_tol).
fem::SolverOptions StaticOptions() {
  fem::SolverOptions o;
  o.newton.tol.residual_tol = 1e-6;
  return o;
}

HalfModel MakeHalfModel(const TransverseSetup& s) {
  HalfModel h;
  fem::Model& m = h.model;
  m.mesh = MakeSpindleHalf(s.geometry);
  m.materials = {fem::MusclePreset(s.tau_max, s.table1_reading), fem::TendonPreset(s.table1_reading)};
  m.region_material = {0, 1};
  h.axis_point = Eigen::Vector3d(0.0, s.geometry.belly_radius + s.indenter_radius, s.geometry.length / 2);
  h.pilot = m.mesh.NumNodes();
  m.mesh.nodes.push_back(h.axis_point);
  m.mesh.node_sets["indenter"] = {h.pilot};
  m.fixed = {{"sym_x", {true, false, false}},
             {"origin", {true, true, true}},
             {"insertion", {true, true, true}},
             {"indenter", {true, false, true}}};
  return h;
}

std::unique_ptr<fem::Contact> MakeIndenterContact(const TransverseSetup& s, const HalfModel& h) {
  auto c = std::make_unique<fem::Contact>(h.model);
  const double length = 2 * (s.geometry.belly_radius + s.indenter_radius);
  const int surf = c->AddRigidSurface(fem::MakeCylinderSurface(h.axis_point, Eigen::Vector3d::UnitX(),
                                                               s.indenter_radius, length, 96, 8));
  fem::ContactPairParams p;
  p.name = "indenter";
  p.slave_facet_set = "lateral";
  p.master_rigid = surf;
  p.penalty_factor = s.penalty_factor;
  p.augmented = true;
  p.tolerance = s.penetration_tol;
  c->AddPair(p);
  return c;
}

void Say(const TransverseSetup& s, const std::string& line) {
  if (!s.progress) return;
  *s.progress << line << '\n';
  s.progress->flush();
}

}  // namespace

void TransverseSetup::Validate() const {
  geometry.Validate();
  Require(std::isfinite(tau_max) && tau_max > 0, "tau_max [MPa]", tau_max);
  Require(std::isfinite(indenter_radius) && indenter_radius > 0, "indenter_radius [mm]", indenter_radius);
  Require(!load_fractions.empty(), "load_fractions (count)", 0);
  for (double f : load_fractions) Require(std::isfinite(f) && f > 0 && f < 1, "load fraction", f);
  Require(std::isfinite(penalty_factor) && penalty_factor > 0, "penalty_factor", penalty_factor);
  Require(std::isfinite(penetration_tol) && penetration_tol > 0, "penetration_tol [mm]", penetration_tol);
  Require(std::isfinite(indent_step) && indent_step > 0, "indent_step [mm]", indent_step);
  activation.Validate();
}

TransverseResult RunTransverse(const TransverseSetup& s) {
  s.Validate();
  const auto wall0 = std::chrono::steady_clock::now();
  TransverseResult res;
  const std::vector<std::string> regions = {"muscle"};

  // F_iso: no indenter.
  {
    const HalfModel h = MakeHalfModel(s);
    fem::Model m = h.model;
    fem::State rest = fem::State::Zero(m);
    // The pilot has no element and no contact here: fix it entirely.
    m.fixed.back().dofs = {true, true, true};
    const ActivationOutcome a = ActivateDynamically(m, {}, rest, regions, 1.0, {"insertion"}, s.activation,
                                                    StaticOptions().newton);
    res.f_iso = kSymmetry * a.reactions[0].z();
    if (s.point_log) {
      *s.point_log << std::setprecision(8) << "# F_iso = " << res.f_iso << " N (fully activated, no indenter)\n"
                   << kTransverseCsvHeader << '\n';
      s.point_log->flush();
    }
    res.nodes = m.mesh.NumNodes() - 1;
    res.elements = m.mesh.NumElements();
    res.dofs = 3 * res.nodes;
    std::ostringstream o;
    o << "F_iso = " << res.f_iso << " N (" << a.steps << " dynamic steps, settled after "
      << a.settle_time << " s" << (a.polished ? ", polished" : "") << ")";
    Say(s, o.str());
    if (!(res.f_iso > 0)) throw std::runtime_error("transverse: no active force without the indenter");
  }

  for (double frac : s.load_fractions) {
    TransversePoint pt;
    pt.load_fraction = frac;
    pt.load = frac * res.f_iso;
    const double half_load = pt.load / kSymmetry;
    try {
      HalfModel h = MakeHalfModel(s);
      std::unique_ptr<fem::Contact> contact = MakeIndenterContact(s, h);
      // Phase 1a: displacement control of the indenter until the contact
      // force reaches the load (the pilot's y prescribed).
      fem::Model md = h.model;
      const double travel = 2.5 * s.geometry.belly_radius;  // largest approach [mm]
      md.curves.push_back(fem::LoadCurve{"approach", {0.0, 1.0}, {0.0, -travel}});
      md.prescribed.push_back(fem::PrescribedBc{"indenter", 1, 1.0, static_cast<int>(md.curves.size()) - 1, {}});
      md.Validate();
      fem::PilotContact pilot_d(md, contact.get(), h.pilot, {"lateral"});
      fem::Solver sd(md, StaticOptions());
      sd.AddContributor(&pilot_d);
      fem::State st = fem::State::Zero(md);
      // Approach increments: indent_step until the indenter bears load, then
      // secant steps towards the load (at most 4 indent_step, at least 1/10).
      double step = s.indent_step, force = 0.0, f_prev = 0.0, d_prev = 0.0;
      int approach_steps = 0;
      while (force < half_load) {
        const double d = st.time * travel;
        if (d >= travel - 1e-9)
          throw std::runtime_error("the indenter travelled " + std::to_string(travel) +
                                   " mm without reaching the load");
        const double next = std::min(d + step, travel);
        fem::State trial = st;
        const fem::StepReport rep = sd.Step(&trial, next / travel - st.time);
        if (!rep.converged) {
          step *= 0.5;
          if (step < 1e-3 * s.indent_step)
            throw std::runtime_error("indentation failed at " + std::to_string(d) + " mm: " + rep.reason);
          continue;
        }
        st = trial;
        ++approach_steps;
        f_prev = force;
        force = -contact->PairReports()[0].force.y();  // pushed down: force on the muscle along -y
        const double slope = (force - f_prev) / (next - d_prev);
        d_prev = next;
        if (force > 0 && slope > 0)
          step = std::clamp(1.02 * (half_load - force) / slope, 0.1 * s.indent_step, 4 * s.indent_step);
        else
          step = s.indent_step;
      }
      // Phase 1b: force control from here on (load held).
      fem::Model mf = h.model;
      mf.curves.push_back(fem::LoadCurve{"hold", {0.0, 1.0}, {1.0, 1.0}});
      mf.nodal_loads.push_back(fem::NodalLoad{"indenter", Eigen::Vector3d(0, -half_load, 0),
                                              static_cast<int>(mf.curves.size()) - 1});
      mf.Validate();
      fem::PilotContact pilot_f(mf, contact.get(), h.pilot, {"lateral"});
      {
        fem::Solver sf(mf, StaticOptions());
        sf.AddContributor(&pilot_f);
        const fem::StepReport rep = sf.Step(&st, 0.01);
        if (!rep.converged) throw std::runtime_error("switch to force control failed: " + rep.reason);
        pt.passive_force = kSymmetry * sf.ReactionOn("insertion", st).force.z();
      }
      const double y_before = st.u(3 * h.pilot + 1);
      pt.indentation = -y_before;
      // Phase 2: full activation, load held.
      const ActivationOutcome a =
          ActivateDynamically(mf, {&pilot_f}, st, regions, 1.0, {"insertion"}, s.activation,
                              StaticOptions().newton);
      pt.f_loaded = kSymmetry * a.reactions[0].z();
      pt.dF = (pt.f_loaded - res.f_iso) / res.f_iso;
      pt.lift = a.state.u(3 * h.pilot + 1) - y_before;
      const fem::ContactPairReport cr = contact->PairReports()[0];
      pt.contact_force = -kSymmetry * cr.force.y();
      pt.max_penetration = cr.max_penetration;
      pt.contact_area = cr.area;
      pt.note = a.note;
      std::ostringstream o;
      o << "load " << 100 * frac << " % F_iso = " << pt.load << " N: indentation " << pt.indentation
        << " mm, passive " << pt.passive_force << " N, activated " << pt.f_loaded << " N, dF "
        << 100 * pt.dF << " %, lift " << pt.lift << " mm (" << approach_steps << " approach steps, "
        << a.steps << " dynamic steps, settled after " << a.settle_time << " s"
        << (a.polished ? ", polished" : ", NOT polished") << ")";
      Say(s, o.str());
      // A non-finite result is a failed point (a note below), never a row of the CSVs.
      CheckFiniteRow("load point", kTransverseCsvHeader, res.points.size(),
                     {pt.load_fraction, pt.load, pt.indentation, pt.passive_force, pt.f_loaded, pt.dF, pt.lift,
                      pt.contact_force, pt.max_penetration});
      res.points.push_back(pt);
      if (s.point_log) {
        WriteTransverseRow(*s.point_log, pt, "the point log", res.points.size() - 1);
        s.point_log->flush();
      }
    } catch (const std::exception& e) {
      std::ostringstream o;
      o << "load " << 100 * frac << " % F_iso NOT CONVERGED: " << e.what();
      res.notes.push_back(o.str());
      Say(s, o.str());
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

void WriteTransverseCsv(const std::string& path, const TransverseResult& r) {
  CheckFiniteRow(path, "F_iso", 0, {r.f_iso});
  mocap::WriteFileAtomically(path, "CSV", [&](std::ostream& f) {
    f << std::setprecision(8);
    f << "# F_iso = " << r.f_iso << " N (fully activated, no indenter)\n";
    f << kTransverseCsvHeader << '\n';
    for (std::size_t i = 0; i < r.points.size(); ++i) WriteTransverseRow(f, r.points[i], path, i);
  });
}

void WriteTransversePlots(const std::string& df_path, const std::string& lift_path,
                          const TransverseResult& r) {
  emg::PlotSeries df{"cosim dF = (F_loaded - F_iso) / F_iso", {0.0}, {0.0}};
  emg::PlotSeries lift{"cosim indenter lift during activation", {0.0}, {0.0}};
  for (const TransversePoint& p : r.points) {
    df.x.push_back(100 * p.load_fraction), df.y.push_back(100 * p.dF);
    lift.x.push_back(100 * p.load_fraction), lift.y.push_back(p.lift);
  }
  emg::PlotSeries study{"study (LS-DYNA): about -15 % at 24 %", {0.0, 24.0}, {0.0, -15.0}};
  emg::PlotOptions o;
  o.title = "Transverse loading: longitudinal force change";
  o.x_label = "indenter load [% F_iso]";
  o.y_label = "dF [%]";
  emg::WriteSvgLinePlot(df_path, {df, study}, o);
  o.title = "Transverse loading: indenter lift during full activation";
  o.y_label = "lift [mm]";
  emg::WriteSvgLinePlot(lift_path, {lift}, o);
}

}  // namespace cosim::experiments
