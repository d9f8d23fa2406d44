// Motion-capture data shared by the readers (C3D, TRC) and their users
// (multibody IK, EMG processing). No dependency other than the standard library.
//
// Marker positions are always stored in metres, whatever the file's units
// (the readers convert and record the original unit in `source_units`).
// A missing or invalid sample is NaN in all three components.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cosim::mocap {

struct MarkerTrajectories {
  double rate_hz = 0.0;                   // sampling rate of the marker frames [Hz]
  std::vector<double> time_s;             // time of each frame [s]
  std::vector<std::string> names;         // marker labels
  // positions[f][m]: marker m at frame f [m] in the lab frame of the file; NaN if missing.
  std::vector<std::vector<Eigen::Vector3d>> positions;
  std::string source_units = "m";         // units found in the file ("mm", "m", ...)
  // Quirks of the file that were read anyway, each naming the file and what was odd and
  // assumed (e.g. TRC marker names without data columns). Callers print them.
  std::vector<std::string> warnings;

  int NumFrames() const { return static_cast<int>(time_s.size()); }
  int NumMarkers() const { return static_cast<int>(names.size()); }
  int MarkerIndex(const std::string& name) const {  // -1 if absent
    for (int i = 0; i < NumMarkers(); ++i)
      if (names[i] == name) return i;
    return -1;
  }
};

// Analog channels (EMG, force plates, wheel torque), already scaled to physical units:
// value = (raw - offset) * channel_scale * general_scale.
struct AnalogData {
  double rate_hz = 0.0;                     // analog sampling rate [Hz]
  double start_time_s = 0.0;                // time of sample 0 [s]
  std::vector<std::string> names;           // channel labels
  std::vector<std::string> units;           // per channel ("V", "N", ...), may be empty strings
  std::vector<std::vector<double>> samples; // samples[channel][i]
  std::vector<std::string> warnings;        // quirks read anyway (see MarkerTrajectories)

  int NumChannels() const { return static_cast<int>(names.size()); }
  int ChannelIndex(const std::string& name) const {
    for (int i = 0; i < NumChannels(); ++i)
      if (names[i] == name) return i;
    return -1;
  }
};

// Error in a motion file; what() names the file and, where known, the line,
// byte offset, parameter or frame.
class MocapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cosim::mocap
