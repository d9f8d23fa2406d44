// The per-run HTML report of a trial (`cosim trial report DIR`): one page with the run's
// status and summary table, SVG plots (excitation and activation, joint angles, MTU stretch
// against the study's corridor, fibre stretch percentiles per region, insertion forces and
// GH moments, and with a second run the line-of-action and MTU stretch differences) and PNG
// snapshots of the deformed model at four moments of the cycle. See
// coupling/TRIAL_FORMAT.md, "Report".
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "report/trial_output.h"

namespace cosim::report {

struct ReportOptions {
  std::string out_html;     // default: DIR/report/report.html; the PNGs go beside it
  std::string compare_dir;  // a second run of the same trial (e.g. the passive twin); empty: none
  // FE frame -> OpenSim ground rotation for the snapshot views. Default: the shipped shoulder
  // model's (BodyParts3D: x left, y posterior, z up); frames_path (a frames.txt written by
  // `cosim model build`) overrides it.
  std::string frames_path;
  bool snapshots = true;
  int snapshot_width = 1500, snapshot_height = 520;
};

struct ReportResult {
  std::string html_path;
  std::vector<std::string> png_paths;
  std::vector<std::string> warnings;
};

// The four key moments among the PVD output times (indices into `frames`, in time order):
// the first output (cycle start), the output nearest to the peak of the mean activation
// over the muscles, the output nearest to the middle of the computed time span, and the
// last output (for a failed run the last converged state). Coinciding choices take the
// nearest unused output; fewer outputs than four give them all. `labels` gets one per index.
std::vector<int> KeyMoments(const TrialOutput& o, std::vector<std::string>* labels);

// Per muscle and bundle, the distances between the lines of action of two runs at the
// times both have (equal within 1e-9 s): point by point when both polylines have the same
// number of points, else after resampling both by arc length to the larger number.
struct LineDifference {
  std::string muscle;
  int bundle = -1;
  std::vector<double> time, max_distance, mean_distance;  // per common time [mm]
  double max = 0, mean = 0;  // over all common times and points [mm]
};
std::vector<LineDifference> CompareLines(const std::vector<LineOfAction>& a, const std::vector<LineOfAction>& b);

// Writes the page (and its PNGs); throws ReportError (or the readers' errors) naming the
// file on bad or missing input.
ReportResult WriteTrialReport(const std::string& dir, const ReportOptions& options);

}  // namespace cosim::report
