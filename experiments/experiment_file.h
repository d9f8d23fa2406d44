// Experiment files: the simple-muscle experiments described in XML, so that
// each runs from a file in examples/ with one command
// (`cosim experiment run FILE --out DIR`). Format (units mm, MPa, N, s):
//
//   <cosim_experiment type="force-length">        <!-- or "transverse" -->
//     <spindle length="100" tendon_length="8" belly_radius="20" tendon_radius="18"
//              n_cross="2" n_tendon="1" n_belly="8"/>
//     <muscle calibrate_force="410.7"/>           <!-- or tau_max="0.3356" [MPa] -->
//     <!-- optional on <muscle>: ogden_convention="classic|febio|abaqus": how Table 1's
//          Ogden numbers (muscle and tendon) are read; default classic (fem/material.h) -->
//     <stretches from="0.5" to="1.5" step="0.05"/> <!-- or values="0.8 0.9 1" (force-length) -->
//     <max_stretch_step value="0.0125"/>           <!-- force-length, optional -->
//     <cylinder radius="10" length="40" n_cross="2" n_axial="4"/>  <!-- force-length, optional -->
//     <indenter radius="10" penalty_factor="10" penetration_tol="0.02" indent_step="1"/>
//     <loads percent="6 12 18 24"/>                <!-- transverse -->
//     <activation dt="0.001" ramp="0.03" gamma="0.7" settle_tol="1e-4" hold_max="0.5"
//                 density="1.06e-9"/>
//   </cosim_experiment>
//
// Every element but the root is optional (defaults: experiments/*.h). An
// unknown element or attribute, a value that is not a number, or a value the
// experiment rejects is an error naming the file, the line and the field.
#pragma once

#include <string>
#include <vector>

#include "experiments/activation_protocol.h"
#include "experiments/muscle_geometry.h"
#include "fem/material.h"

namespace cosim::experiments {

struct ExperimentFile {
  std::string path;
  std::string type;                 // "force-length" or "transverse"
  SpindleGeometry spindle;
  double tau_max = -1.0;            // [MPa]; <= 0: calibrate for calibrate_force
  double calibrate_force = 410.7;   // [N] (Wu model SUPSP)
  fem::OgdenConvention table1_reading = fem::OgdenConvention::kClassic;
  std::vector<double> stretches;    // force-length; empty = 0.5, 0.55, ..., 1.5
  double max_stretch_step = 0.0125; // [-]
  bool has_cylinder = false;        // also run the homogeneous cylinder (force-length)
  CylinderGeometry cylinder;
  double indenter_radius = 10.0;    // [mm]
  double penalty_factor = 10.0;     // [-]
  double penetration_tol = 0.02;    // [mm]
  double indent_step = 1.0;         // [mm]
  std::vector<double> load_fractions = {0.06, 0.12, 0.18, 0.24};  // of F_iso
  DynamicActivation activation;
};

// Throws std::runtime_error "FILE:LINE: message" on any problem.
ExperimentFile ReadExperimentFile(const std::string& path);

}  // namespace cosim::experiments
