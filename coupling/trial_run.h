// One co-simulation trial from its file (coupling/trial_file.h), end to end:
//   1. the FE model (cosim problem file) and its registration to the skeleton
//      (frames.txt of `cosim model build`: X_GF and each bone's pose at q_ref);
//   2. the skeleton: the .osim model, the marker trial (renamed, rotated to
//      ground), scaled on a static window, cluster markers placed, IK; bone
//      poses over time by spline (multibody::Skeleton);
//   3. the cycle to simulate (given times, a marker's periodic motion, or the
//      wheel torque), and the wheel's own cycles when a wheel file is given;
//   4. the EMG: read (or first synthesised after Mulroy 1996 and written,
//      labelled synthetic), processed by the study's chain, one excitation
//      per muscle (the deltoid: the mean of its three heads);
//   5. the loop (coupling/co_simulation.h): the bones moved from q_ref to the
//      cycle's first pose over a short positioning phase, then the cycle, with
//      CVODE activation and the FE steps;
//   6. outputs, written as each step converges: VTU/PVD fields with the bones
//      as moving surfaces, muscles.csv (per muscle: activation, MTU length and
//      stretch, insertion force and moment about the glenohumeral centre),
//      fiber_stretch.csv (per region: min, 5/50/95 %, max), lines_of_action.csv
//      (per muscle and bundle: the points of the line), summary.txt; and a
//      checkpoint every N steps so that --resume continues a killed run.
// Units: SI in the skeleton and EMG, mm N MPa s in the FE model.
#pragma once

#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "coupling/trial_file.h"

namespace cosim::coupling {

// frames.txt: "R r00 .. r22", "t tx ty tz" (ground <- FE frame after mm -> m),
// "<bone> <9 rotation entries> <3 translation>" per bone: X_GB(q_ref) [m];
// optional "q_ref <name>=<value> ...". Throws std::runtime_error naming the line.
struct Registration {
  Eigen::Isometry3d X_GF = Eigen::Isometry3d::Identity();
  std::map<std::string, Eigen::Isometry3d> X_GB_ref;
  std::map<std::string, double> q_ref;  // if the file gives it
};
Registration ReadRegistration(const std::string& path);

struct TrialRunOptions {
  std::string out_dir;
  bool passive = false;          // activation held at zero (the passive twin of a run)
  // Isometric activation at a fixed pose instead of the cycle: the bones at
  // the cycle's first pose, every muscle's activation ramped to this value.
  std::optional<double> isometric_activation;
  // With isometric_activation: hold the model's reference pose q_ref instead of moving to the
  // cycle's first pose (no positioning motion: the study's activation sweep at a fixed pose).
  bool at_reference = false;
  // With isometric_activation: how long the activation is held after its ramp [s]
  // (the ramp takes the cycle's positioning time); < 0: as long as the ramp.
  double isometric_hold = -1.0;
  // The cycle's motion with every muscle at this constant activation instead of the EMG's
  // (ramped from 0 over the positioning): e.g. taut muscles through a prescribed motion.
  std::optional<double> constant_activation;
  int threads = 0;
  bool quiet = false;
  bool verbose = false;          // every FE attempt's residual history
  bool dry_run = false;          // skeleton, cycle and EMG only (ik.mot, excitation.sto), no FE
  int max_steps = -1;            // stop after this many cycle steps (tests; -1 = all)
  bool no_contact = false;       // drop the problem's contact pairs (the bones still move)
  // Continue the run in out_dir from its checkpoint (out_dir/checkpoint.bin):
  // the same trial file and options (checked), the outputs cut back to the
  // checkpoint, then the remaining steps; the result is bitwise the
  // uninterrupted run's for the same thread count.
  bool resume = false;
  // With resume: accept a trial file or FE model changed since the checkpoint (e.g. other
  // <step> settings to pass a hard phase); the run then continues from the checkpoint with the
  // new settings, no longer bitwise the original, and the summary says so.
  bool allow_changes = false;
  int checkpoint_every = -1;     // steps between checkpoints; -1: the trial file's <output checkpoint>
};

struct TrialRunResult {
  bool completed = false;
  std::string reason;
  int steps = 0, failed_attempts = 0, iterations = 0, factorizations = 0;
  double simulated_s = 0, wall_s = 0;
  // Per phase [s]: skeleton (IK and poses), EMG and activation, FE (assembly,
  // factorisation, solves, other), outputs.
  double skeleton_s = 0, emg_s = 0, activation_s = 0, poses_s = 0, assemble_s = 0, factor_s = 0,
         solve_s = 0, fe_s = 0, output_s = 0;
  double cycle_start = 0, cycle_end = 0, push_end = 0;  // the simulated cycle [s]
  // Tet10 elements folded at a vertex (det(dx/dxi) <= 0 there) in an output
  // state, most over the run (0 unless inversion_check="quadrature").
  int max_vertex_folded = 0;
  // Energy dissipated by viscous stabilisation (<step stabilization>) over the run,
  // and the largest stored (strain) energy of a converged state [mJ].
  double stabilization_energy = 0, max_strain_energy = 0;
  // On a failure: strong ellipticity at the last converged state (fem::CheckModelEllipticity).
  std::string ellipticity;
  std::vector<std::string> files;
};

TrialRunResult RunTrial(const TrialSpec& spec, const TrialRunOptions& options, std::ostream& log);

}  // namespace cosim::coupling
