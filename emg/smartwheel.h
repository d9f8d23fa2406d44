// The raw CSV export of a SmartWheel instrumented wheel (Three Rivers
// Holdings / Out-Front), as the wheel writes it: no header, ';'-separated, one
// row per sample at 240 Hz, 25 numeric fields. Columns (0-based, as read by
// Kinetics Toolkit's pushrimkinetics.read_file(..., file_type="smartwheel")):
//   0 sample index, 3 wheel angle [deg], 6-11 the six raw strain channels,
//   18-20 Fx Fy Fz [N], 21-23 Mx My Mz [N m] (hand-rim forces and moments in
//   the wheel frame; Mz is the propulsive torque about the axle).
// The other columns are kept as raw channels "col<k>".
#pragma once

#include <string>

#include "mocap/marker_data.h"

namespace cosim::emg {

constexpr double kSmartWheelRateHz = 240.0;

// True if the first non-empty line of `text` looks like a SmartWheel row
// (';'-separated, at least 24 numeric fields, no label).
bool LooksLikeSmartWheel(const std::string& text);

// Channels "index", "angle" [deg], "raw1".."raw6", "Fx" "Fy" "Fz" [N],
// "Mx" "My" "Mz" [N m], rate 240 Hz (or rate_hz), time 0 at the first row.
// Throws mocap::MocapError naming the source and line for a short row, a
// non-numeric field or a sample index that does not increase by one.
mocap::AnalogData ParseSmartWheelCsv(const std::string& text, const std::string& source_name,
                                     double rate_hz = kSmartWheelRateHz);
mocap::AnalogData ReadSmartWheelCsv(const std::string& path, double rate_hz = kSmartWheelRateHz);

}  // namespace cosim::emg
