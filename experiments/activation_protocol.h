// Full activation of a muscle held in place, run as an implicit dynamic
// analysis that settles into the isometric equilibrium.
//
// Why not quasi-statically: with the study's Table 1 constants the matrix is
// soft (3 mu0 = 0.156 MPa) and the HGO fibers are slack below stretch 1,
// while the Kirchhoff active stress tau is nearly constant for fiber stretch
// >= 0.9, so the nominal active stress tau/lambda rises when a fiber shortens.
// When activation makes belly fibers shorten, the tangent along the fibers
// approaches 3 mu0 - tau/lambda^2 < 0 for tau_max above ~0.15 MPa and the
// static path loses stability (Newton fails at 60-75 % activation with the
// calibrated tau_max ~0.33 MPa; see examples/README.md). The muscle in the
// study was simulated dynamically (LS-DYNA); here too the activation ramp is
// dynamic: Newmark with numerical dissipation (gamma > 1/2, beta =
// (gamma + 1/2)^2 / 4), a physical density, an activation rise over `ramp`
// seconds, then held until the kinetic energy is below settle_tol times the
// stored energy. The settled state is then polished by one static Newton
// step at the same activation, so the reported forces are those of a static
// equilibrium (the polish is skipped, and said so, if it does not converge).
//
// Units: mm, N, MPa, s, tonne/mm^3.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/force_contributor.h"
#include "fem/model.h"
#include "fem/solver_options.h"

namespace cosim::experiments {

struct DynamicActivation {
  double density = 1.06e-9;  // muscle and tendon, 1060 kg/m^3 [tonne/mm^3] (used if a material has none)
  double ramp = 0.03;        // activation rise time [s]
  double hold_max = 0.5;     // longest hold after the ramp [s]
  double dt = 1e-3;          // time step [s]
  double gamma = 0.7;        // Newmark gamma (> 0.5 dissipates)
  double settle_tol = 1e-4;  // kinetic / stored energy at which the hold stops [-] (the
                             // static polish then removes the rest; 1e-4 and 1e-8 gave
                             // the same force to 1e-8 relative on the spindle)
  void Validate() const;     // throws std::invalid_argument naming the field
};

struct ActivationOutcome {
  fem::State state;                      // final (polished) state
  std::vector<Eigen::Vector3d> reactions;  // per requested node set [N]
  int steps = 0;                         // dynamic steps taken
  double settle_time = 0.0;              // time from the start of the ramp to settling [s]
  double kinetic_ratio = 0.0;            // kinetic / stored energy when the hold stopped [-]
  bool polished = false;                 // the static polish converged
  std::string note;                      // why the polish was skipped, if it was
};

// From a static equilibrium `start` of `model` (its own BCs/loads/curves must
// be constant from start.time on), ramps the activation of `regions` from 0
// to `activation` and settles. `contributors` (contact) are added to both
// solvers (not owned). Throws std::runtime_error naming the time and reason if
// the dynamic run fails. newton: the nonlinear solver's options (method,
// tolerances) for both the dynamic run and the static polish.
ActivationOutcome ActivateDynamically(const fem::Model& model,
                                      const std::vector<fem::ForceContributor*>& contributors,
                                      const fem::State& start, const std::vector<std::string>& regions,
                                      double activation, const std::vector<std::string>& reaction_sets,
                                      const DynamicActivation& p, const fem::NewtonOptions& newton = {});

}  // namespace cosim::experiments
