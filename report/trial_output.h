// Readers for a trial output folder (`cosim trial run FILE --out DIR`,
// coupling/TRIAL_FORMAT.md "Outputs"): summary.txt, muscles.csv, fiber_stretch.csv,
// lines_of_action.csv, the PVD series (mesh VTU + one triangle VTU per bone and step),
// excitation.sto and ik.mot.
//
// The CSV readers take the columns by name from the header (lines starting with '#' are
// comments) and name the file, line and column of a bad value. A last line without its
// newline that does not parse (a run killed while writing it) is dropped with a warning;
// anywhere else a bad line is an error (ReportError).
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fem/mesh.h"
#include "fem/tri_surface.h"
#include "mocap/sto.h"

namespace cosim::report {

class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// summary.txt. Its first line is parsed (the runner's format, trial_run.cc); the other
// lines (cycle, skeleton notes, mesh and solver) are kept as text.
struct TrialSummary {
  std::string path;
  bool present = false;      // false: no summary.txt (status "interrupted")
  bool parsed = false;       // the first line is in the runner's format
  std::string name;          // trial name (before the first ": ")
  std::string status;        // "completed", "stopped", "FAILED", "dry run", "interrupted", "unknown"
  std::string reason;        // after "FAILED " (where and why)
  // The first line's numbers as written, in order: {"steps", "17"}, {"simulated [s]", "0.425"},
  // {"cut-backs", ...}, {"Newton iterations", ...}, {"factorisations", ...}, {"wall [s]", ...},
  // {"skeleton [s]", ...}, {"EMG [s]", ...}, {"activation [s]", ...}, {"poses [s]", ...},
  // {"FE [s]", ...}, {"assembly [s]", ...}, {"factorisation [s]", ...}, {"solves [s]", ...},
  // {"outputs [s]", ...}.
  std::vector<std::pair<std::string, std::string>> numbers;
  std::string first_line;
  std::vector<std::string> lines;  // the lines after the first
  bool failed() const { return status == "FAILED" || status == "interrupted"; }
};
TrialSummary ParseSummary(const std::string& text, const std::string& source);
// DIR/summary.txt; a missing file gives present = false, status "interrupted".
TrialSummary ReadSummary(const std::string& dir);

struct MuscleRow {
  double time = 0;
  std::string muscle;
  double activation = 0, mtu_length = 0, mtu_stretch = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // on the humerus at the insertion [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about the GH centre [N mm]
};
struct FibreRow {
  double time = 0;
  std::string region;
  double min = 0, p5 = 0, p50 = 0, p95 = 0, max = 0;
};
// One line of action at one time: the points in order.
struct LineOfAction {
  double time = 0;
  std::string muscle;
  int bundle = -1;  // -1: the whole MTU
  std::vector<Eigen::Vector3d> points;
};

std::vector<MuscleRow> ReadMuscles(const std::string& path, std::vector<std::string>* warnings);
std::vector<FibreRow> ReadFibreStretch(const std::string& path, std::vector<std::string>* warnings);
std::vector<LineOfAction> ReadLinesOfAction(const std::string& path, std::vector<std::string>* warnings);

// The PVD collection: per time, the mesh file (part 0) and the bone files (parts >= 1),
// paths relative to the PVD's folder; bone names from "<base>_<bone>_NNNNNN.vtu".
struct PvdFrame {
  double time = 0;
  std::string mesh_file;
  std::vector<std::pair<std::string, std::string>> bones;  // name, file
};
std::vector<PvdFrame> ReadPvd(const std::string& path);

// A triangle surface written as VTU (VTK_TRIANGLE cells, fem::io::WriteSurfaceVtu): all the
// DataArray encodings cosim writes (ascii, inline base64, appended raw or base64, zlib).
fem::TriSurface ReadSurfaceVtu(const std::string& path);

// Everything a report reads from one folder. Files that a run of its kind must have are
// required (ReportError naming the missing file): summary.txt (unless the FE files show an
// interrupted run), excitation.sto and ik.mot; for an FE run (not a dry run) also
// muscles.csv, fiber_stretch.csv, lines_of_action.csv and <name>.pvd (the PVD not for a
// failed or interrupted run: one that stopped before its first output has none).
struct TrialOutput {
  std::string dir;
  TrialSummary summary;
  mocap::Table excitation;
  mocap::Table ik;
  std::vector<MuscleRow> muscles;
  std::vector<FibreRow> fibres;
  std::vector<LineOfAction> lines;
  std::string pvd_path;  // empty for a dry run
  std::vector<PvdFrame> frames;
  std::vector<std::string> warnings;
  bool dry_run() const { return summary.status == "dry run"; }
};
TrialOutput ReadTrialOutput(const std::string& dir);

}  // namespace cosim::report
