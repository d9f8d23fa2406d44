#include "experiments/activation_protocol.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fem/ellipticity.h"
#include "fem/solver.h"

namespace cosim::experiments {
namespace {

void Require(bool ok, const char* field, double v) {
  if (ok) return;
  std::ostringstream s;
  s << "DynamicActivation: invalid " << field << " = " << v;
  throw std::invalid_argument(s.str());
}

// The model with the activation of `regions` following `curve` (replacing
// the model's own activations).
fem::Model WithActivation(const fem::Model& model, const std::vector<std::string>& regions,
                          const fem::LoadCurve& curve) {
  fem::Model m = model;
  const int c = static_cast<int>(m.curves.size());
  m.curves.push_back(curve);
  m.activations.clear();
  for (const std::string& r : regions) m.activations.push_back(fem::RegionActivation{r, 1.0, c});
  return m;
}

}  // namespace

void DynamicActivation::Validate() const {
  Require(std::isfinite(density) && density > 0, "density [tonne/mm^3]", density);
  Require(std::isfinite(ramp) && ramp > 0, "ramp [s]", ramp);
  Require(std::isfinite(hold_max) && hold_max > 0, "hold_max [s]", hold_max);
  Require(std::isfinite(dt) && dt > 0 && dt <= ramp, "dt [s] (0 < dt <= ramp)", dt);
  Require(std::isfinite(gamma) && gamma >= 0.5 && gamma <= 1.0, "gamma (0.5 ... 1)", gamma);
  Require(std::isfinite(settle_tol) && settle_tol > 0, "settle_tol", settle_tol);
}

ActivationOutcome ActivateDynamically(const fem::Model& model,
                                      const std::vector<fem::ForceContributor*>& contributors,
                                      const fem::State& start, const std::vector<std::string>& regions,
                                      double activation, const std::vector<std::string>& reaction_sets,
                                      const DynamicActivation& p, const fem::NewtonOptions& newton) {
  p.Validate();
  if (!(activation >= 0 && activation <= 1))
    throw std::invalid_argument("ActivateDynamically: activation must be in [0, 1], got " +
                                std::to_string(activation));
  const double t0 = start.time;
  fem::Model md = WithActivation(model, regions, fem::LoadCurve{"activation", {t0, t0 + p.ramp}, {0.0, activation}});
  for (fem::Material& m : md.materials)
    if (!(m.density > 0)) m.density = p.density;
  md.Validate();
  fem::SolverOptions od;
  od.analysis = fem::Analysis::kDynamic;
  od.newton = newton;
  od.newmark.gamma = p.gamma;
  od.newmark.beta = 0.25 * (p.gamma + 0.5) * (p.gamma + 0.5);
  od.step.end_time = t0 + p.ramp + p.hold_max;
  od.step.dt = od.step.dt_max = p.dt;
  od.step.dt_min = 1e-4 * p.dt;

  fem::Solver sd(md, od);
  for (fem::ForceContributor* c : contributors) sd.AddContributor(c);
  ActivationOutcome out;
  fem::State& st = out.state;
  st = start;
  st.v = Eigen::VectorXd::Zero(start.u.size());
  st.a = Eigen::VectorXd::Zero(start.u.size());  // a static equilibrium: at rest
  double dt = p.dt;
  const double dt_min = 1e-4 * p.dt;
  const double ramp_end = t0 + p.ramp;
  fem::SparseMatrix M;
  // Steps until kinetic / stored energy < tol (after the ramp) or until t_end.
  auto hold_until = [&](double tol, double t_end) {
    while (st.time < t_end - 1e-12) {
      double h = dt;
      if (st.time < ramp_end - 1e-12) h = std::min(h, ramp_end - st.time);  // land on the ramp's end
      const fem::StepReport rep = sd.Step(&st, h);
      if (!rep.converged) {
        dt *= 0.5;
        if (dt < dt_min) {
          std::ostringstream s;
          s << "dynamic activation failed at t = " << st.time << " s (activation "
            << activation * std::min(1.0, (st.time - t0) / p.ramp) << "): " << rep.reason
            << "; at the last converged state (t = " << st.time << " s): "
            << fem::CheckModelEllipticity(sd, st).Describe(md.mesh.region_names);
          throw std::runtime_error(s.str());
        }
        continue;
      }
      ++out.steps;
      if (rep.iterations <= od.step.easy_iterations) dt = std::min(p.dt, dt * 1.5);
      if (st.time >= ramp_end - 1e-12) {
        if (M.rows() != st.v.size()) M = sd.assembler().Mass();
        const double ke = 0.5 * st.v.dot(M * st.v);
        out.kinetic_ratio = ke / std::max(std::abs(rep.energy), 1e-300);
        if (out.kinetic_ratio < tol && st.time >= ramp_end + 5 * p.dt) return true;
      }
    }
    return false;
  };
  const bool settled = hold_until(p.settle_tol, ramp_end + p.hold_max);
  out.settle_time = st.time - t0;
  if (!settled) {
    std::ostringstream s;
    s << "not settled after a hold of " << p.hold_max << " s (kinetic / stored energy "
      << out.kinetic_ratio << "); ";
    out.note = s.str();
  }

  // Static polish at the final activation. If Newton fails from the settled
  // state (nearly unstable states have an indefinite tangent), hold longer
  // with a 1e4 times tighter settling tolerance and try once more.
  fem::Model ms = WithActivation(model, regions, fem::LoadCurve{"activation", {0.0, 1.0}, {activation, activation}});
  ms.Validate();
  fem::SolverOptions os;
  os.newton = newton;
  fem::Solver ss(ms, os);
  for (fem::ForceContributor* c : contributors) ss.AddContributor(c);
  const fem::Solver* reacting = &sd;
  std::string why;
  for (int attempt = 0; attempt < 2; ++attempt) {
    fem::State polished = st;
    const fem::StepReport rep = ss.Step(&polished, p.dt);
    if (rep.converged) {
      out.polished = true;
      st = polished;
      reacting = &ss;
      break;
    }
    why = rep.reason;
    if (attempt == 0) {
      hold_until(1e-4 * p.settle_tol, st.time + p.hold_max);
      out.settle_time = st.time - t0;
    }
  }
  if (!out.polished)
    out.note += "static polish did not converge (" + why + "); forces from the settled dynamic state "
                "(kinetic / stored energy " + std::to_string(out.kinetic_ratio) + ")";
  for (const std::string& set : reaction_sets) out.reactions.push_back(reacting->ReactionOn(set, st).force);
  return out;
}

}  // namespace cosim::experiments
