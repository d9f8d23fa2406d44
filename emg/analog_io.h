// Reading analog recordings for EMG processing and writing envelopes.
//
// Inputs (by file extension, case-insensitive):
//  - .c3d: the analog channels of a C3D file (mocap::ReadC3d; labels from ANALOG:LABELS,
//    values scaled to physical units, time of sample 0 = 0 s).
//  - .csv / .txt: a header row, then one row per sample. First column: time [s]; other
//    columns: one channel each, named by the header. Separator ',', ';' or tab (detected
//    from the header row); blank lines and lines starting with '#' are ignored; surrounding
//    quotes and blanks are stripped from labels.
//  - .sto / .mot: an OpenSim storage table (mocap::ReadSto); columns are channels.
//  - .csv whose first row is a SmartWheel sample (no header, ';', >= 24 numbers): the
//    instrumented wheel's own export (emg/smartwheel.h), channels Fx..Mz at 240 Hz.
// The time column must be uniformly sampled (every step within 1 % of the mean step): EMG
// filters need a constant sampling rate. Errors name the file, line and offending value.
//
// Output: envelopes as an OpenSim .sto (mocap::WriteSto), one column per output channel.
#pragma once

#include <string>
#include <vector>

#include "emg/pipeline.h"
#include "mocap/marker_data.h"
#include "mocap/sto.h"

namespace cosim::emg {

// Parses a CSV text (see above). `source_name` names it in error messages.
mocap::AnalogData ParseAnalogCsv(const std::string& text, const std::string& source_name);
mocap::AnalogData ReadAnalogCsv(const std::string& path);

// Dispatches on the extension (.c3d, .csv, .txt, .sto, .mot).
mocap::AnalogData ReadAnalogFile(const std::string& path);

// Analog data from a time column + channel table; checks uniform sampling.
mocap::AnalogData AnalogFromTable(const std::vector<double>& time,
                                  const std::vector<std::string>& names,
                                  std::vector<std::vector<double>> samples,
                                  const std::string& source_name);

// Envelopes as a table (time + one column per output) and as an .sto file. The header
// records the processing (key=value lines).
mocap::Table EnvelopesToTable(const EnvelopeSet& env, const std::string& description);
void WriteEnvelopesSto(const std::string& path, const EnvelopeSet& env, const std::string& description);

}  // namespace cosim::emg
