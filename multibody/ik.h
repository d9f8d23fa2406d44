// Marker-based inverse kinematics with Simbody's SimTK::Assembler and its Markers
// assembly condition (weighted least squares of model-marker to observed-marker distances).
//
// Per frame: markers whose observation is NaN are skipped (weight 0 that frame); the solve is
// warm-started from the previous frame (a Gauss-Newton prediction on the same objective, then
// Assembler::track; see IkOptions::gauss_newton_predictor); locked coordinates are held at
// their default values; clamped coordinates are restricted to their ranges (OpenSim
// semantics); model constraints (PointConstraint) are enforced by a stiff penalty (see
// IkOptions::constraint_weight) or exactly. SolveIk can low-pass the markers first
// (IkOptions::marker_lowpass_hz).
// Units: positions [m], time [s], coordinates [rad | m].
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mocap/marker_data.h"
#include "mocap/sto.h"
#include "multibody/system.h"

namespace cosim::multibody {

struct IkOptions {
  // Per-marker weights; weight 0 excludes a marker. Markers not listed get default_weight.
  std::map<std::string, double> marker_weights;
  double default_weight = 1.0;
  double accuracy = 1e-5;  // Assembler accuracy (OpenSim's IK default 1e-5)
  double start_time = -std::numeric_limits<double>::infinity();  // [s]
  double end_time = std::numeric_limits<double>::infinity();     // [s]
  bool restrict_clamped_to_range = true;
  // Weight of model constraints (PointConstraint) relative to the marker cost. Infinity:
  // enforced exactly (Simbody then uses its interior-point optimizer and the predictor is
  // off: ~20 frames/s on the bone-pin trial instead of ~5,000). The
  // default penalty 1e4 leaves violations below 1 micrometre on the bone-pin trial; the
  // violation of every frame is reported (IkResult::constraint_error).
  double constraint_weight = 1e4;
  // Before the Assembler solves a frame, Levenberg-Marquardt (Gauss-Newton) steps on the
  // same objective (Markers goal + point-constraint penalty), started from the previous
  // frame's solution, predict the solution; the Assembler starts from that point and accepts
  // it when its own convergence test passes (else it continues with its L-BFGS). Same
  // objective, an optimum at least as good, 5-10x the throughput (L-BFGS alone needs ~120
  // gradient evaluations per frame on the stiff penalty). Not used with constraint_weight =
  // Infinity. false: the Assembler alone (tracking from the previous frame).
  bool gauss_newton_predictor = true;
  // Zero-phase low-pass of the marker trajectories before IK (SolveIk only; see
  // multibody/marker_filter.h: 2nd-order Butterworth forward and backward, gain 1/2 at the
  // cut-off) [Hz]; 0 = off (default). Typical: 6 Hz. It trades marker noise for attenuation of
  // motion above the cut-off: choose it well above the motion's bandwidth.
  double marker_lowpass_hz = 0.0;
  // Initial coordinates for the first frame (empty: model defaults) [rad | m].
  Eigen::VectorXd initial_coordinates;
};

// Reads an OpenSim InverseKinematicsTool setup file: IKMarkerTask weights (apply=false ->
// weight 0), <accuracy>, <time_range>. Throws ModelError (file, element, value).
IkOptions ReadIkSetup(const std::string& path);

struct IkResult {
  std::vector<std::string> coordinate_names;
  std::vector<bool> rotational;
  std::vector<double> time;          // [s]
  Eigen::MatrixXd q;                 // frames x coordinates [rad | m]
  std::vector<std::string> markers;  // markers used (in model and trial, weight > 0)
  std::vector<double> rms_error;     // per frame, over observed markers [m]
  std::vector<double> max_error;     // per frame [m]
  std::vector<std::string> max_error_marker;
  std::vector<int> markers_observed;  // per frame
  std::vector<double> constraint_error;  // per frame, largest point-constraint violation [m]
  std::vector<std::string> warnings;  // frames the assembler could not solve to accuracy

  // OpenSim-compatible coordinates table ("Coordinates", inDegrees=yes: rotational
  // coordinates in degrees, translations in metres).
  mocap::Table CoordinatesTable() const;
  // Per-frame errors: rms_error_m, max_error_m, markers_observed, constraint_error_m.
  mocap::Table ErrorsTable() const;
};

// Frame-by-frame solver (warm start from the previous frame). Not copyable.
class InverseKinematics {
 public:
  // observed_names: the marker labels of the trial, in the order positions will be given.
  InverseKinematics(const SkeletonSystem& system, const std::vector<std::string>& observed_names,
                    const IkOptions& options);
  ~InverseKinematics();
  InverseKinematics(const InverseKinematics&) = delete;
  InverseKinematics& operator=(const InverseKinematics&) = delete;

  // Solves one frame; observed[i] is trial marker i [m] (NaN = missing).
  // Returns the coordinates [rad | m]. Throws std::runtime_error if the assembler fails
  // outright (e.g. no marker observed at all); a solve that ends above the accuracy is
  // accepted and reported by last_warning().
  Eigen::VectorXd SolveFrame(double time, const std::vector<Eigen::Vector3d>& observed);
  // Errors of the last solve [m].
  double last_rms_error() const { return last_rms_; }
  double last_max_error() const { return last_max_; }
  const std::string& last_max_marker() const { return last_max_marker_; }
  int last_observed() const { return last_observed_; }
  // Largest point-constraint violation after the last solve [m].
  double last_constraint_error() const { return last_constraint_; }
  const std::string& last_warning() const { return last_warning_; }
  // Objective-gradient evaluations the Assembler needed in the last frame (1: it accepted
  // its starting point, e.g. the Gauss-Newton prediction, as converged).
  int last_gradient_evaluations() const { return last_gradient_evals_; }
  const std::vector<std::string>& used_markers() const { return used_names_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> used_names_;
  double last_rms_ = 0, last_max_ = 0, last_constraint_ = 0;
  std::string last_max_marker_, last_warning_;
  int last_observed_ = 0;
  int last_gradient_evals_ = 0;
};

// Solves all frames of `trial` within [start_time, end_time] (the whole trial low-passed
// first if options.marker_lowpass_hz > 0). Throws ModelError if fewer
// than 3 trial markers correspond to weighted model markers, or no frame is in range.
IkResult SolveIk(const SkeletonSystem& system, const mocap::MarkerTrajectories& trial,
                 const IkOptions& options);

}  // namespace cosim::multibody
