// Zero-phase low-pass filtering of marker trajectories before inverse kinematics (the usual
// motion-capture preprocessing, e.g. 6 Hz for upper-limb motion).
//
// Filter: 2nd-order Butterworth low-pass (bilinear transform with pre-warped cut-off) run
// forward and then backward: zero phase lag, 4th-order roll-off, amplitude response
// 1 / (1 + (f/fc)^4) (gain 1/2 = -6 dB at the cut-off fc). Edges: the series is extended
// at both ends by odd reflection (point symmetry about the end sample) over
// min(n - 1, max(9, 3 fs/fc)) samples and the filter starts in its steady state for the
// first sample: a constant passes unchanged, a linear trend to ~1e-7 of its range (the
// decayed start-up transient); other signals show the usual edge effects over a few
// 1/fc. Missing samples (NaN) are not invented: leading and trailing ones are left out,
// interior gaps are bridged by straight lines for the filtering only and stay NaN in the
// output (samples next to a long gap feel the bridge). Fewer than 3 finite samples: unchanged.
// Units: rates and cut-offs [Hz], positions [m].
#pragma once

#include <vector>

#include "mocap/marker_data.h"

namespace cosim::multibody {

// Filters `x` (uniformly sampled at rate_hz; NaN = missing) in place. Throws
// std::invalid_argument unless 0 < cutoff_hz < rate_hz / 2.
void LowPassZeroPhase(std::vector<double>& x, double rate_hz, double cutoff_hz);

// Every coordinate of every marker low-passed. The sampling rate is derived from the time
// stamps (the trial's rate_hz if it has fewer than 2 frames); throws ModelError (naming the frame and times) if the
// time steps are not uniform to 1 %, or if the cut-off is not below half the rate.
mocap::MarkerTrajectories LowPassMarkers(const mocap::MarkerTrajectories& trial, double cutoff_hz);

}  // namespace cosim::multibody
