// Force-length experiment of the study (REFERENCE.md section 1 (a)): a muscle
// held at stretches lambda = L/L0 (e.g. 0.5 ... 1.5), passive force first,
// then fully activated at that length (isometric); active = total - passive,
// normalised by the active force at lambda = 1.
//
// Protocol actually run (documented choice):
//   passive: a = 0, quasi-static continuation branches from L0 down to the
//            shortest and up to the longest stretch; the reaction and the
//            state are kept at each target length;
//   total:   with dynamic_activation (the spindle's default) the muscle is
//            fully activated at every length from that passive state by a
//            dynamic ramp that settles and is polished statically
//            (experiments/activation_protocol.h: the literal protocol, and
//            the only one that solves the calibrated tau_max); otherwise a
//            quasi-static continuation (a ramped 0 -> 1 at L0, then the same
//            length branches at a = 1), valid while the material stays
//            stable, e.g. for the homogeneous cylinder.
// RunIsometricPoint does the literal protocol for one length from scratch
// (the fallback when a passive branch stops early); the tests check that
// the protocols agree where both exist.
//
// Units: mm, N, MPa, s.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "experiments/activation_protocol.h"
#include "experiments/muscle_geometry.h"
#include "fem/model.h"

namespace cosim::experiments {

struct ForceLengthPoint {
  double stretch = 1.0;     // L / L0 [-]
  double passive = 0.0;     // axial force of the full (4 x quarter) muscle, a = 0 [N]
  double total = 0.0;       // the same fully activated [N]
  double active = 0.0;      // total - passive [N]
  double normalised = 0.0;  // active / active(lambda = 1) [-]
  double passive_normalised = 0.0;  // passive / active(lambda = 1) [-]
};

struct ForceLengthResult {
  std::vector<ForceLengthPoint> points;  // sorted by stretch
  double f_iso = 0.0;                    // active force at lambda = 1 [N]
  int nodes = 0, elements = 0, dofs = 0;
  int steps = 0;                         // converged steps over all runs
  double seconds = 0.0;                  // wall time of all runs [s]
  double peak_stretch = 1.0;             // stretch of the largest normalised active force [-]
  // Stretches at which neither the continuation branch nor the fallback
  // (RunIsometricPoint) converged; they are left out of `points`.
  std::vector<double> failed_stretches;
  std::vector<std::string> notes;        // why branches stopped, which points used the fallback
};

// What the sweep needs to know about a quarter model: a Model whose
// materials/regions/fixed BCs are set (symmetry planes, clamps), and the
// name of the end node set that moves along +z (a PrescribedBc on dof z is
// added there with the stretch), the rest length and the region(s) to activate.
struct ForceLengthSetup {
  fem::Model model;                  // without prescribed z motion and activations
  std::string moving_set = "insertion";
  double rest_length = 100.0;        // [mm]
  std::vector<std::string> active_regions = {"muscle"};
  double symmetry_factor = 4.0;      // full force / quarter-model reaction [-]
  // Largest stretch change per load step [-]. Larger steps (0.05 = 5 mm on
  // the 100 mm spindle) crush the first cell layer next to the moving clamp
  // in the first Newton iteration and the shortening branch fails.
  double max_stretch_step = 0.0125;
  // Newton tolerance on the relative force residual. 1e-6 instead of the
  // solver's 1e-8: near the activation-induced loss of stiffness (see
  // examples/README.md) Newton stalls at residuals ~1e-5 N, far below any
  // force reported here (>= 1 N), but above 1e-8 relative.
  double residual_tol = 1e-6;
  std::ostream* progress = nullptr;  // solver progress lines (not owned), or none
  // If set (not owned): one CSV row "stretch,passive_N,total_N" per point,
  // written and flushed as soon as that point is solved, so an interrupted
  // sweep keeps what it finished (the CLI: DIR/force_length_spindle.partial.csv).
  std::ostream* point_log = nullptr;
  // Activation protocol. false: quasi-static continuation (activation ramped
  // statically at L0, then the length branches at a = 1; fine while the
  // active stress is small against the matrix, e.g. the homogeneous cylinder
  // or tau_max <= 0.1 MPa). true: at every length, dynamic full activation
  // from the passive equilibrium, settled and polished statically
  // (experiments/activation_protocol.h) - needed for the calibrated tau_max.
  bool dynamic_activation = false;
  DynamicActivation activation;
};

// The default sweep: 0.5, 0.55, ..., 1.5 (21 points).
std::vector<double> DefaultStretches();

// Runs the passive and the active branches. Stretches must contain 1 (the
// normalisation). If a branch stops (solver failure), the stretches it did
// not reach are run with RunIsometricPoint; those that still fail are listed
// in failed_stretches with the reason in notes. Throws std::runtime_error
// only if stretch 1 itself does not converge.
ForceLengthResult RunForceLength(const ForceLengthSetup& setup, const std::vector<double>& stretches);

// The literal protocol at one stretch: t in [0,1] stretch passively (a = 0),
// t in [1,2] activation 0 -> 1 at fixed length. Returns passive and total
// (active and normalised left 0: no reference force here).
ForceLengthPoint RunIsometricPoint(const ForceLengthSetup& setup, double stretch);

// Models of the two bodies (fem/material.h presets):
// Spindle quarter: belly MusclePreset(tau_max), ends TendonPreset; symmetry
// planes sym_x (u_x = 0), sym_y (u_y = 0); origin clamped; insertion clamped
// laterally (u_x = u_y = 0), its z motion prescribed by the sweep.
// table1_reading: how Table 1's Ogden numbers are read (fem::MusclePreset).
ForceLengthSetup SpindleSetup(const SpindleGeometry& g, double tau_max,
                              fem::OgdenConvention table1_reading = fem::OgdenConvention::kClassic);
// Homogeneous cylinder quarter, muscle only, roller ends: sym_x, sym_y,
// origin u_z = 0, insertion u_z prescribed, lateral surface free.
ForceLengthSetup CylinderSetup(const CylinderGeometry& g, double tau_max,
                               fem::OgdenConvention table1_reading = fem::OgdenConvention::kClassic);

// Closed form for the homogeneous cylinder: with the Kirchhoff active stress
// tau(lambda) a (x) a the active part of the axial force is exactly
// tau(lambda) A0 / lambda for ANY lateral contraction (Cauchy tau/J on the
// current area J A0 / lambda), and it has no lateral component, so the
// lateral equilibrium (hence the passive part) is the same with and without
// activation: total - passive = tau(lambda) A0 / lambda.
// Returns [tau(lambda)/lambda] / tau(1) at full activation.
double CylinderNormalisedActive(const fem::GwmActive& law, double stretch);

// tau_max [MPa] such that a fully activated homogeneous bundle of reference
// cross-section area [mm^2] gives f_max [N] at lambda = 1:
//   tau_max = f_max / area / g(1),  g(1) = tau(a = 1, lambda = 1)/tau_max
// (0.9998 for the study's GWM constants). Throws std::invalid_argument for
// non-positive / non-finite input.
double CalibrateTauMax(double f_max, double area, const fem::GwmActive& law = {});

// CEINMS normalised Hill curves (REFERENCE.md section 3,
// CEINMS TestData uncalibratedSubject.xml), linearly interpolated, 0 outside.
double CeinmsActiveForceLength(double stretch);
double CeinmsPassiveForceLength(double stretch);  // 0 below 1, extrapolated flat above 1.6
const std::vector<double>& CeinmsActiveX();
const std::vector<double>& CeinmsActiveY();
const std::vector<double>& CeinmsPassiveX();
const std::vector<double>& CeinmsPassiveY();

// CSV: stretch,passive_N,total_N,active_N,active_normalised,passive_normalised,
// ceinms_active,ceinms_passive (header line first).
void WriteForceLengthCsv(const std::string& path, const ForceLengthResult& r);
// SVG plot of normalised active and passive force vs stretch with the CEINMS curves.
void WriteForceLengthPlot(const std::string& path, const ForceLengthResult& r,
                          const std::string& title);

}  // namespace cosim::experiments
