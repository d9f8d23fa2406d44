// Problem files: a cosim XML problem (format in fem/io/PROBLEM_FORMAT.md) or
// an FEBio .feb (4.0 subset, fem/io/feb_reader.h) read into a fem::Model plus
// what to write (fields, reactions, FEBio logfiles).
//
// Every input error is a ProblemError whose message names the file, the XML
// line and the element / attribute and value ("block.xml:12: <fixed>
// attribute 'node_set': node set 'xmn' is not in the mesh (have: xmax, xmin,
// ...)"). Things that are read but not honoured exactly are listed in
// Problem::warnings (the CLI prints them).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/io/problem_error.h"
#include "fem/contact.h"
#include "fem/model.h"
#include "fem/solver_options.h"

namespace cosim::fem::io {

// Output fields (names as in the problem file):
//   displacement (point, 3)    J (cell)              stress (cell, Cauchy, 6 Voigt) [MPa]
//   von_mises (cell, of the isotropic matrix stress) [MPa]
//   fiber_stretch (cell)       fiber_stress (cell) [MPa]
//   activation (cell)          region (cell, region id)
//   fiber (cell, 3, reference fiber direction)
//   contact_pressure (point) [MPa], with a <contact> section
struct OutputSpec {
  int every = 1;  // write every n-th converged step (the final step always)
  std::vector<std::string> fields = {"displacement", "J", "stress", "von_mises", "region"};
  bool vtu = true;
};
// The list of accepted field names.
const std::vector<std::string>& KnownOutputFields();

// Reaction on a node set, written to <out>/<file> as CSV per converged step:
//   time,Fx,Fy,Fz,Mx,My,Mz   [s, N, N mm], moment about `point` [mm].
struct ReactionSpec {
  std::string node_set;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::string file;  // default "reactions_<node_set>.csv"
};

// An FEBio logfile data record (node_data / element_data).
struct LogRecord {
  enum class Kind { kNode, kElement };
  Kind kind = Kind::kNode;
  std::vector<std::string> data;  // variable names, e.g. {"ux", "uy", "uz"}
  std::string name;               // "*Data  = " text (default: the data expression)
  std::string file;               // "" = the main logfile
  std::string delim = " ";
  std::vector<int> items;         // 0-based node / element indices (empty: all)
};

struct Problem {
  std::string source;  // the problem file path
  Model model;
  SolverOptions options;  // <step> and <linear_solver> (FEBio: <Control>)
  OutputSpec output;
  std::vector<ReactionSpec> reactions;
  // FEBio only: logfile records, main logfile name, and the file's node /
  // element ids (index -> id) to label logfile rows.
  std::vector<LogRecord> log_records;
  std::string logfile;
  std::vector<long> node_ids;
  std::vector<long> element_ids;
  std::vector<std::string> warnings;
  // Contact (<contact> section): rigid surfaces and pairs; a pair's
  // master_rigid indexes rigid_surfaces.
  std::vector<RigidSurface> rigid_surfaces;
  std::vector<ContactPairParams> contact_pairs;
};

// Reads a problem by extension: ".xml" cosim problem, ".feb" FEBio.
// Relative mesh paths are relative to the problem file's folder. Validates
// the model (Model::Validate, ValidateMesh) and reports errors as ProblemError.
Problem ReadProblem(const std::string& path);

// cosim XML problem from a file / from text (`base_dir` resolves mesh files).
Problem ReadCosimProblem(const std::string& path);
Problem ParseCosimProblem(const std::string& text, const std::string& source,
                          const std::string& base_dir);

}  // namespace cosim::fem::io
