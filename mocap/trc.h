// TRC marker files (OpenSim / Motion Analysis dialect).
//
// Layout read and written:
//   PathFileType  4  (X/Y/Z)  <file name>
//   DataRate CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames
//   <values of the line above>
//   Frame#  Time  <marker 1>  <marker 2> ...      (names; empty fields between them are ignored)
//           X1 Y1 Z1 X2 Y2 Z2 ...
//   <optional blank line>
//   <frame> <time [s]> <x y z per marker>          (tab separated)
//
// Units "mm", "cm" or "m" (also "millimeters"/"meters", any case) are converted to metres.
// A missing marker may be empty fields or NaN in the file; either reads as NaN, and a
// marker with any missing coordinate is NaN in all three. Rows shorter than the header
// (trailing missing markers) read as NaN. More names than NumMarkers (virtual markers
// without columns) read when the names sit above their X columns; NumFrames other than the
// row count reads the rows present; both are reported in MarkerTrajectories::warnings.
#pragma once

#include <iosfwd>
#include <string>

#include "mocap/marker_data.h"

namespace cosim::mocap {

// Reads a TRC file. Positions in metres; m.source_units records the file's unit string;
// m.rate_hz is DataRate [Hz]; m.time_s is the file's Time column [s].
// Throws MocapError (file name, line number, offending field) on any malformed input,
// including fewer names than NumMarkers, or more names that are not in the X/Y/Z column
// layout. NumFrames is NOT enforced (like OpenSim, the data rows present are read, with a
// warning: OpenSim's abdbonepin.trc says 3514 frames and has 1991).
MarkerTrajectories ReadTrc(const std::string& path);

// Same as ReadTrc but from a stream; `source_name` is used in error messages.
MarkerTrajectories ParseTrc(std::istream& in, const std::string& source_name);

// Writes `m` (positions in metres) as an OpenSim-loadable TRC with the given `units`
// ("mm", "cm" or "m"; coordinates are scaled from metres accordingly). Missing markers
// (NaN in all three coordinates) are written as three empty fields; any other non-finite
// value throws MocapError naming the marker and frame (no NaN is ever written). The file is
// written through a temporary file renamed into place (mocap/file_output.h).
// Numbers are written with enough digits to round-trip exactly through ReadTrc (in metres;
// within 2 ulp through mm or cm). Throws MocapError if the file cannot be written or `m` is
// inconsistent (positions size != frames, row size != markers).
void WriteTrc(const std::string& path, const MarkerTrajectories& m,
              const std::string& units = "mm");

}  // namespace cosim::mocap
