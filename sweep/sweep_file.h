// Parameter sweeps: the sweep file (format in sweep/SWEEP_FORMAT.md).
//
// A sweep file names a base file (a cosim problem .xml or .feb, an experiment
// file or a trial file), the parameters to vary and where each goes in the base
// file (an XPath-like path to an attribute or an element's text), the cases
// (a grid or zip of value lists and ranges, or the rows of a CSV) and the
// outputs to join into one summary CSV (a cell of a CSV output, or a number
// from a text output such as summary.txt).
//
// Every input error throws SweepError naming the file, the line and the
// element / attribute ("act.xml:7: <parameter name='a'> attribute 'count':
// expected an integer >= 1, got 'x'").
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosim::sweep {

class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Parameter {
  std::string name;
  std::vector<std::string> paths;   // one or more targets in the base file (";"-separated in the file)
  std::vector<std::string> values;  // empty when the values come from <cases file>
  int line = 0;                     // in the sweep file
};

// One output column of the summary.
struct Output {
  std::string name;  // column name
  std::string file;  // relative to the case folder
  // CSV outputs (lines starting with '#' are skipped; the first other line is the header):
  std::string column;  // header name of the column
  std::string row = "last";  // "last", "first", or a 1-based data row number
  std::string where_column;  // row selection by value: where="stretch=1" (the row whose value is
  double where_value = 0;    // closest, within 1e-9 relative; else an error)
  std::string reduce;        // "", "min", "max", "mean": over every data row instead of one row
  // Text outputs: the first number after the first occurrence of `after`.
  std::string after;
  int line = 0;
};

struct SweepSpec {
  std::string path;       // the sweep file
  std::string name;       // <cosim_sweep name>, default the file's stem
  std::string base;       // absolute path of the base file
  std::string base_kind;  // "problem", "feb", "experiment", "trial"
  bool absolutize = true; // relative paths to existing files in the base are made absolute
  std::string combine = "grid";  // "grid" or "zip" (or "cases" for a CSV of cases)
  std::vector<Parameter> parameters;
  std::vector<std::string> extra_args;  // <run args="...">: appended to the case's command
  int threads = 0;                      // <run threads>: OMP_NUM_THREADS of each case (0: unset)
  double timeout_s = 0;                 // <run timeout>: a case running longer is killed (0: none)
  std::vector<Output> outputs;
  // The cases: values[case][parameter], in parameter order.
  std::vector<std::vector<std::string>> cases;
};

SweepSpec ReadSweepFile(const std::string& path);
SweepSpec ParseSweep(const std::string& xml, const std::string& source, const std::string& base_dir);

// The base file with the values of case `index` put in (and relative paths made
// absolute); throws SweepError naming the sweep file's parameter line and the path
// when a path does not match exactly one element of the base file.
std::string CaseInput(const SweepSpec& spec, int index);

// Sets the node a path names in an XML text: "a/b[@name='x']/c[2]/@attr" or ".../c" (the
// element's text). The first step may name the root element; every step must match.
// Throws SweepError with `where` in front of the message.
std::string SetXmlValue(const std::string& xml, const std::string& source, const std::string& path,
                        const std::string& value, const std::string& where);

// "case_0007".
std::string CaseName(int index);

// One CSV line split at commas, each field trimmed of blanks (no quoting).
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace cosim::sweep
