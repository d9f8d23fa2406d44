// FEBio-style logfile data records (the text FEBio writes for <Output>
// <logfile> <node_data> / <element_data>), so scripts written for FEBio
// output read cosim's.
//
// A record with its own `file` gets, per converged step:
//   *Step  = <n>
//   *Time  = <t, %.9g>
//   *Data  = <name>
//   <id><delim><v1><delim><v2>...        (one line per item, 12 significant digits)
// Records without a file go into the main logfile, each output preceded by
//   Data Record #<k>
//   ===========================================================================
//   Step = <n>
//   Time = <t>
//   Data = <name>
// as in FEBio's own log. Files are flushed after every step.
//
// Variables (FEBio names): node_data ux uy uz [mm] (displacement), x y z [mm]
// (current position), Rx Ry Rz [N] (reaction force: internal minus external
// force at the node, non-zero on constrained nodes); element_data sx sy sz
// sxy syz sxz [MPa] (element-averaged Cauchy stress), J (element dilatation).
#pragma once

#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fem/io/problem.h"

namespace cosim::fem::io {

bool IsKnownLogVariable(LogRecord::Kind kind, const std::string& name);
const std::vector<std::string>& KnownLogVariables(LogRecord::Kind kind);

class LogfileWriter {
 public:
  // value(kind, index, variable): the value for 0-based node / element index.
  using Evaluator = std::function<double(LogRecord::Kind, int, const std::string&)>;

  // Opens (truncates; append: appends to, for a resumed run) the files in out_dir. main_file "" -> records without a
  // file are written to "<out_dir>/cosim.log". ids: index -> printed id for
  // nodes / elements (empty: index + 1). num_nodes / num_elements give "all".
  LogfileWriter(const std::vector<LogRecord>& records, const std::string& out_dir,
                const std::string& main_file, std::vector<long> node_ids,
                std::vector<long> element_ids, int num_nodes, int num_elements, bool append = false);

  void Write(int step, double time, const Evaluator& value);
  // Paths of the files written (main first if used).
  std::vector<std::string> paths() const;

 private:
  struct Stream {
    std::string path;
    std::unique_ptr<std::ofstream> out;
  };
  std::ofstream& Open(const std::string& path, bool append);
  std::vector<LogRecord> records_;
  std::vector<int> record_stream_;  // index into streams_
  std::vector<Stream> streams_;
  int main_stream_ = -1;
  std::vector<long> node_ids_, element_ids_;
  int num_nodes_, num_elements_;
};

}  // namespace cosim::fem::io
