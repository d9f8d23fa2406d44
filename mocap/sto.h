// OpenSim motion / storage tables (.mot, .sto).
//
// Read: both header styles, ended by a line `endheader`:
//  - OpenSim 4 / 3 ("version=1"): optional name line, key=value lines (nRows=, nColumns=,
//    inDegrees=yes|no, version=, DataType=, ...), free text lines.
//  - OpenSim 1.x: name line, `datarows N`, `datacolumns N`, `range a b` (space separated).
// Then a column label line whose first column is time ("time"/"Time"), then numeric rows
// (tab or space separated; "nan"/"NaN"/"inf" accepted).
// nRows / nColumns (or datarows / datacolumns) are checked against the data when present.
//
// Write: OpenSim Storage header (name, version=1, nRows, nColumns, inDegrees, extra key=value
// header lines, endheader), tab separated, numbers in shortest round-trip form. OpenSim 3 and
// 4 load it.
#pragma once

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mocap/marker_data.h"

namespace cosim::mocap {

struct Table {
  std::string name;                 // first header line (e.g. "Coordinates"); may be empty
  std::vector<std::string> labels;  // column labels, excluding the time column
  std::vector<double> time;         // first column [s]
  Eigen::MatrixXd data;             // rows = time samples, cols = labels (angles as in file)
  bool in_degrees = false;          // header inDegrees=yes: rotational columns are in degrees
  // key=value header lines other than nRows/nColumns/inDegrees/datarows/datacolumns, in order
  // (e.g. {"version","1"}, {"range","0 19"}); WriteSto writes them back.
  std::vector<std::pair<std::string, std::string>> header;
  std::vector<std::string> comments;  // free-text header lines (not key=value), in order

  int NumRows() const { return static_cast<int>(time.size()); }
  int NumColumns() const { return static_cast<int>(labels.size()); }
  // Index into labels / data columns, -1 if absent.
  int ColumnIndex(const std::string& label) const {
    for (int i = 0; i < NumColumns(); ++i)
      if (labels[i] == label) return i;
    return -1;
  }
  // Value of a header key ("" if absent).
  std::string HeaderValue(const std::string& key) const {
    for (const auto& kv : header)
      if (kv.first == key) return kv.second;
    return {};
  }
};

// Reads a .mot or .sto file. Throws MocapError (file, line, field, value) on malformed input.
Table ReadSto(const std::string& path);

// Same from a stream; `source_name` names the source in error messages.
Table ParseSto(std::istream& in, const std::string& source_name);

// Writes `t` in OpenSim Storage format (see above). Throws MocapError if the file cannot be
// written (nothing is left then: mocap/file_output.h), data.rows() != time.size(),
// data.cols() != labels.size(), a value or time is not finite (naming column and row: no NaN
// is ever written), or a label is empty or contains a tab / newline (spaces are allowed:
// the label line is tab separated).
void WriteSto(const std::string& path, const Table& t);

}  // namespace cosim::mocap
