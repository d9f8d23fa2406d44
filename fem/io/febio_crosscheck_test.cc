// cosim against FEBio 4 itself: the .feb files of testdata/febio (written by
// febio_make_cases.py) run through `cosim run`'s path (ReadProblem, RunProblem,
// the FEBio logfile writer), and every logged value (node ux uy uz, element
// sx ... sxz) is compared with the logfile FEBio 4 wrote for the same file
// (testdata/febio/NOTICE.md says how). The cases cover what is FEBio-specific
// in the reader: the load curves (LINEAR, SMOOTH, STEP, SMOOTH STEP with
// EXTRAPOLATE, REPEAT, REPEAT OFFSET, evaluated past the curves' ends), the coupled
// neo-Hookean and isotropic elastic laws, Veronda-Westmann, trans iso
// Mooney-Rivlin through its toe into the linear part, and a dead traction, on
// tet4 and (the materials) on tet10 with tri6 surfaces. On tet4 both codes use
// the same element (one point, J = the element's dilatation); the tet10 files
// ask FEBio for cosim's tet10 (elem_type TET10G4, three-field-solid for the
// uncoupled laws; FEBio's default is the 8-point displacement element). So
// they must agree to the solvers' tolerance: measured worst 4e-9 of the
// largest value of a step (FEBio prints 12 digits); the test asks 1e-6. (With LINEAR in place of STEP / SMOOTH the curves case differs
// by 0.86 / 0.1 of the largest displacement; with the reader's former
// uncoupled approximation of neo-Hookean, coupled_nh by 0.03.)
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fem/io/io_test_util.h"
#include "fem/io/problem.h"
#include "fem/io/problem_run.h"
#include "tests/cli_test_util.h"

namespace cosim::fem::io {
namespace {

struct LogBlock {
  double time = 0;
  std::map<long, std::vector<double>> rows;  // item id -> values
};

// FEBio's data-record file: "*Step = n", "*Time = t", "*Data = ...", then "id,v1,v2,...".
std::vector<LogBlock> ReadLog(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<LogBlock> blocks;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line.rfind("*Step", 0) == 0) {
      blocks.emplace_back();
    } else if (line.rfind("*Time", 0) == 0) {
      blocks.back().time = std::stod(line.substr(line.find('=') + 1));
    } else if (line[0] != '*') {
      for (char& c : line)
        if (c == ',') c = ' ';
      std::istringstream ss(line);
      long id;
      ss >> id;
      std::vector<double> v;
      for (double x; ss >> x;) v.push_back(x);
      blocks.back().rows[id] = v;
    }
  }
  return blocks;
}

// Every FEBio block against cosim's block at the same time: max |difference|
// over items and columns relative to the block's largest |value|.
double WorstRelativeDifference(const std::string& febio, const std::string& cosim) {
  const std::vector<LogBlock> ref = ReadLog(febio), got = ReadLog(cosim);
  EXPECT_FALSE(ref.empty()) << febio;
  double worst = 0;
  for (const LogBlock& r : ref) {
    // FEBio 4 also writes the initial state (*Step = 0, all zero here);
    // cosim's logfile starts at the first converged step.
    if (r.time == 0) continue;
    const LogBlock* g = nullptr;
    for (const LogBlock& b : got)
      if (std::abs(b.time - r.time) < 1e-9) g = &b;
    if (!g) {
      ADD_FAILURE() << cosim << ": no step at t = " << r.time;
      continue;
    }
    double scale = 0, diff = 0;
    for (const auto& [id, v] : r.rows) {
      const auto it = g->rows.find(id);
      if (it == g->rows.end() || it->second.size() != v.size()) {
        ADD_FAILURE() << cosim << ": item " << id << " missing at t = " << r.time;
        continue;
      }
      for (size_t k = 0; k < v.size(); ++k) {
        scale = std::max(scale, std::abs(v[k]));
        diff = std::max(diff, std::abs(v[k] - it->second[k]));
      }
    }
    EXPECT_GT(scale, 0) << febio << " t = " << r.time;
    worst = std::max(worst, diff / scale);
  }
  return worst;
}

class FebioCrossCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(FebioCrossCheck, LogfilesMatchFebio4) {
  const std::string name = GetParam();
  const cosim::test::ScratchDir scratch;
  const Problem p = ReadProblem(testing::TestData("febio/" + name + ".feb"));
  RunOptions options;
  options.out_dir = scratch.path();
  options.quiet = true;
  std::ostringstream log;
  const RunSummary s = RunProblem(p, options, log);
  ASSERT_TRUE(s.result.completed) << log.str();
  for (const char* kind : {"nodes", "elems"}) {
    const double worst = WorstRelativeDifference(testing::TestData("febio/" + name + "_" + kind + ".febio4.txt"),
                                                 scratch / (name + "_" + kind + ".txt"));
    EXPECT_LT(worst, 1e-6) << name << " " << kind;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, FebioCrossCheck,
                         ::testing::Values("curves", "curves2", "coupled_nh", "svk", "vw", "timr", "tet10_coupled_nh",
                                           "tet10_svk", "tet10_vw", "tet10_timr"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace cosim::fem::io
