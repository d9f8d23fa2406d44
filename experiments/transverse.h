// Transverse-loading experiment of the study (REFERENCE.md section 1 (b),
// after Siebert et al.): a rigid cylinder presses transversely on the belly
// of the fusiform muscle with a force of 6, 12, 18, 24 % of F_iso; with the
// load held, the muscle is fully activated; the longitudinal force drop is
// dF = (F_loaded - F_iso) / F_iso, and the indenter is lifted by the
// contracting muscle.
//
// Model: half spindle (fem MakeSpindleHalf: x >= 0, symmetry plane x = 0
// containing the axis and the load direction -y), origin and insertion
// clamped at the rest length. The indenter is a rigid cylinder of radius
// `indenter_radius` with its axis along x above the belly's midpoint,
// translated by a pilot node (fem/pilot_contact.h): its x and z are fixed,
// its y is first displacement-controlled until the contact force reaches the
// load, then force-controlled (a NodalLoad of half the load on the half
// model) for the rest of the run, so that the muscle can lift it.
// F_iso: the same muscle fully activated without the indenter. Activation is
// dynamic and settles (experiments/activation_protocol.h).
//
// Units: mm, N, MPa, s.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "experiments/activation_protocol.h"
#include "experiments/muscle_geometry.h"
#include "fem/material.h"

namespace cosim::experiments {

struct TransverseSetup {
  SpindleGeometry geometry;            // the half mesh is built from it
  double tau_max = 0.33;               // [MPa]
  // How Table 1's Ogden numbers are read (fem::MusclePreset).
  fem::OgdenConvention table1_reading = fem::OgdenConvention::kClassic;
  double indenter_radius = 10.0;       // [mm]
  std::vector<double> load_fractions = {0.06, 0.12, 0.18, 0.24};  // of F_iso [-]
  double penalty_factor = 10.0;        // contact penalty factor (fem/contact.h) [-]
  double penetration_tol = 0.02;       // augmented-Lagrangian tolerance [mm]
  double indent_step = 1.0;            // displacement-controlled approach increment [mm]
  DynamicActivation activation;
  std::ostream* progress = nullptr;    // one line per phase (not owned), or none
  // If set (not owned): a "# F_iso = ... N" line, then one CSV row per load
  // point as soon as it is solved (the columns of WriteTransverseCsv), flushed,
  // so an interrupted run keeps what it finished.
  std::ostream* point_log = nullptr;
  void Validate() const;               // throws std::invalid_argument naming the field
};

struct TransversePoint {
  double load_fraction = 0.0;  // indenter force / F_iso [-]
  double load = 0.0;           // indenter force on the full muscle [N]
  double indentation = 0.0;    // indenter travel from first touch to the loaded passive state [mm]
  double passive_force = 0.0;  // longitudinal force with the load, before activation [N]
  double f_loaded = 0.0;       // longitudinal force, loaded and fully activated [N]
  double dF = 0.0;             // (f_loaded - F_iso) / F_iso [-]
  double lift = 0.0;           // indenter rise during activation (+ = away from the muscle) [mm]
  double contact_force = 0.0;  // contact force at the end (full muscle) [N]
  double max_penetration = 0.0;  // at the end [mm]
  double contact_area = 0.0;   // active contact area at the end (half model, reference) [mm^2]
  std::string note;            // protocol remarks (polish skipped, ...)
};

struct TransverseResult {
  double f_iso = 0.0;          // longitudinal force of the fully activated, unloaded muscle [N]
  std::vector<TransversePoint> points;
  int nodes = 0, elements = 0, dofs = 0;
  double seconds = 0.0;        // wall time [s]
  std::vector<std::string> notes;  // loads that failed, with the reason
};

TransverseResult RunTransverse(const TransverseSetup& setup);

// CSV: load_fraction,load_N,indentation_mm,passive_N,f_loaded_N,dF,lift_mm,
// contact_force_N,max_penetration_mm (header first; F_iso in a comment line).
void WriteTransverseCsv(const std::string& path, const TransverseResult& r);
// SVG plots: dF [%] against load [% F_iso], with the study's -15 % at 24 %;
// and indenter lift [mm] against load.
void WriteTransversePlots(const std::string& df_path, const std::string& lift_path,
                          const TransverseResult& r);

}  // namespace cosim::experiments
