#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "fem/io/vtu_writer.h"
#include "report/report_test_util.h"
#include "report/trial_output.h"
#include "report/trial_report.h"
#include "tests/cli_test_util.h"

namespace cosim::report {
namespace {

namespace fs = std::filesystem;
using cosim::test::ScratchDir;
using cosim::test::Slurp;

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// The first line exactly as coupling/trial_run.cc writes it (see its "Summary." block).
const char* kCompleted =
    "box_lift: completed, 17 steps over 0.425 s simulated, 2 cut-backs, 88 Newton iterations, 30 factorisations; "
    "612.3 s wall (skeleton 1.21, EMG 0.334, activation 0.0123, poses 0.0456, FE 598.1 [assembly 201.5, "
    "factorisation 250.7, solves 88.12], outputs 9.87)\ncycle: times 0.6-3.1 s\nmesh: 9000 elements\n";

TEST(Summary, ParsesTheRunnersFirstLineAndKeepsTheRest) {
  const TrialSummary s = ParseSummary(kCompleted, "summary.txt");
  EXPECT_TRUE(s.parsed);
  EXPECT_EQ(s.name, "box_lift");
  EXPECT_EQ(s.status, "completed");
  EXPECT_FALSE(s.failed());
  ASSERT_EQ(s.numbers.size(), 15u);
  EXPECT_EQ(s.numbers[0], (std::pair<std::string, std::string>{"steps", "17"}));
  EXPECT_EQ(s.numbers[1].second, "0.425");
  EXPECT_EQ(s.numbers[5], (std::pair<std::string, std::string>{"wall [s]", "612.3"}));
  EXPECT_EQ(s.numbers[10], (std::pair<std::string, std::string>{"FE [s]", "598.1"}));
  EXPECT_EQ(s.numbers[13].second, "88.12");
  EXPECT_EQ(s.numbers[14].second, "9.87");
  EXPECT_EQ(s.lines, (std::vector<std::string>{"cycle: times 0.6-3.1 s", "mesh: 9000 elements"}));
}

TEST(Summary, FailedKeepsTheReasonWithItsCommasDryRunAndUnknownFormats) {
  const TrialSummary f = ParseSummary(
      "t: FAILED at t = 0.59 s: no convergence, residual 0.3 N, dt 1e-6, 0 steps over 2.5 s simulated, 9 cut-backs, "
      "70 Newton iterations, 70 factorisations; 55 s wall (skeleton 1, EMG 0.3, activation 0.01, poses 0.04, FE 50 "
      "[assembly 20, factorisation 20, solves 5], outputs 1)\n",
      "s.txt");
  EXPECT_TRUE(f.parsed);
  EXPECT_EQ(f.status, "FAILED");
  EXPECT_TRUE(f.failed());
  EXPECT_EQ(f.reason, "at t = 0.59 s: no convergence, residual 0.3 N, dt 1e-6");
  EXPECT_EQ(f.numbers[0].second, "0");
  const TrialSummary d = ParseSummary("box_lift: dry run (skeleton, cycle and EMG only; no FE steps)\nx\n", "s");
  EXPECT_EQ(d.status, "dry run");
  const TrialSummary u = ParseSummary("something else entirely\n", "s");
  EXPECT_FALSE(u.parsed);
  EXPECT_EQ(u.status, "unknown");
  EXPECT_EQ(u.first_line, "something else entirely");
}

TEST(Csv, ReadsByColumnNameAndNamesFileLineAndColumnOfABadValue) {
  const ScratchDir d;
  std::ofstream(d / "m.csv") << "# c\ntime,muscle,activation,mtu_length,mtu_stretch,Fx,Fy,Fz,Mx,My,Mz\n"
                             << "0.5,supra,0.25,60,1.01,1,2,3,4,5,6\n";
  std::vector<std::string> w;
  const std::vector<MuscleRow> r = ReadMuscles(d / "m.csv", &w);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].muscle, "supra");
  EXPECT_DOUBLE_EQ(r[0].mtu_stretch, 1.01);
  EXPECT_EQ(r[0].moment, Eigen::Vector3d(4, 5, 6));
  EXPECT_TRUE(w.empty());
  // Columns in another order are found by name.
  std::ofstream(d / "f.csv") << "region,time,max,min,p5,p50,p95\nbelly,1,2,0.5,0.7,1,1.5\n";
  const std::vector<FibreRow> f = ReadFibreStretch(d / "f.csv", &w);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_DOUBLE_EQ(f[0].max, 2);
  EXPECT_DOUBLE_EQ(f[0].min, 0.5);
  // A bad value in the middle is an error naming file, line and column.
  std::ofstream(d / "bad.csv") << "time,region,min,p5,p50,p95,max\n1,a,1,1,1,1,1\n2,a,1,x1,1,1,1\n3,a,1,1,1,1,1\n";
  const std::string e = ErrorOf([&] { ReadFibreStretch(d / "bad.csv", &w); });
  EXPECT_NE(e.find("bad.csv:3: column 'p5': expected a number, got 'x1'"), std::string::npos) << e;
  // A missing column names the header line.
  std::ofstream(d / "nocol.csv") << "# c\ntime,region,min,p5,p50,p95\n";
  const std::string e2 = ErrorOf([&] { ReadFibreStretch(d / "nocol.csv", &w); });
  EXPECT_NE(e2.find("nocol.csv:2: the header has no column 'max'"), std::string::npos) << e2;
  // Too few fields.
  std::ofstream(d / "short.csv") << "time,region,min,p5,p50,p95,max\n1,a,1,1\n2,a,1,1,1,1,1\n";
  EXPECT_NE(ErrorOf([&] { ReadFibreStretch(d / "short.csv", &w); }).find("short.csv:2: 4 fields, the header has 7"),
            std::string::npos);
  // An unfinished last line (a killed run) is left out with a warning.
  std::ofstream(d / "cut.csv") << "time,region,min,p5,p50,p95,max\n1,a,1,1,1,1,1\n2,a,1,1";
  w.clear();
  EXPECT_EQ(ReadFibreStretch(d / "cut.csv", &w).size(), 1u);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("cut.csv:3"), std::string::npos) << w[0];
  EXPECT_NE(ErrorOf([&] { ReadMuscles(d / "none.csv", &w); }).find("none.csv: cannot open"), std::string::npos);
  // An empty file (the runner writes the header with the first step's rows) has no rows; a
  // file with only comments has no header: an error.
  std::ofstream(d / "empty.csv") << "";
  w.clear();
  EXPECT_TRUE(ReadMuscles(d / "empty.csv", &w).empty());
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("empty.csv: empty"), std::string::npos);
  std::ofstream(d / "comments.csv") << "# only a comment\n";
  EXPECT_NE(ErrorOf([&] { ReadMuscles(d / "comments.csv", &w); }).find("comments.csv: no header line"), std::string::npos);
}

TEST(Csv, LinesOfActionAreGroupedAndMustBeInOrder) {
  const ScratchDir d;
  std::ofstream(d / "l.csv") << "time,muscle,bundle,point,x,y,z\n0,a,-1,0,0,0,0\n0,a,-1,1,1,0,0\n0,a,0,0,0,1,0\n"
                             << "0,a,0,1,1,1,0\n0,a,0,2,2,1,0\n";
  const std::vector<LineOfAction> l = ReadLinesOfAction(d / "l.csv", nullptr);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].bundle, -1);
  EXPECT_EQ(l[0].points.size(), 2u);
  EXPECT_EQ(l[1].points.size(), 3u);
  EXPECT_EQ(l[1].points[2], Eigen::Vector3d(2, 1, 0));
  std::ofstream(d / "gap.csv") << "time,muscle,bundle,point,x,y,z\n0,a,-1,0,0,0,0\n0,a,-1,2,1,0,0\n";
  EXPECT_NE(ErrorOf([&] { ReadLinesOfAction(d / "gap.csv", nullptr); }).find("gap.csv:3: point 2 follows point 0"),
            std::string::npos);
}

// The bone surfaces come back as written, in every format the VTU writer has.
TEST(SurfaceVtu, ReadsWhatTheWriterWritesInEveryFormat) {
  const ScratchDir d;
  const fem::TriSurface box = test::SynBox({0, 0, 0}, {1, 2, 3}, "b");
  for (auto f : {fem::io::VtuFormat::kAppendedRaw, fem::io::VtuFormat::kBinary, fem::io::VtuFormat::kBinaryZlib,
                 fem::io::VtuFormat::kAscii}) {
    const std::string p = d / ("b" + std::to_string(static_cast<int>(f)) + ".vtu");
    fem::io::WriteSurfaceVtu(p, box, f, 0.5);
    const fem::TriSurface s = ReadSurfaceVtu(p);
    ASSERT_EQ(s.vertices.size(), 8u) << p;
    ASSERT_EQ(s.triangles.size(), 12u) << p;
    for (size_t i = 0; i < 8; ++i) EXPECT_EQ(s.vertices[i], box.vertices[i]) << p;
    for (size_t i = 0; i < 12; ++i) EXPECT_EQ(s.triangles[i], box.triangles[i]) << p;
  }
  // A tetrahedral VTU is not a bone surface: the error names the file and the cell.
  const fem::Mesh m = fem::MakeBox(1, 1, 1, 1, 1, 1);
  fem::io::WriteVtu(d / "tets.vtu", m, {}, {}, {});
  const std::string e = ErrorOf([&] { ReadSurfaceVtu(d / "tets.vtu"); });
  EXPECT_NE(e.find("tets.vtu"), std::string::npos) << e;
  EXPECT_NE(e.find("VTK type 10"), std::string::npos) << e;
}

TEST(Pvd, ListsTheMeshAndTheBonesPerTime) {
  const ScratchDir d;
  test::SyntheticTrial c;
  test::WriteSyntheticTrial(d.path(), c);
  const std::vector<PvdFrame> f = ReadPvd(d / "syn.pvd");
  ASSERT_EQ(f.size(), 5u);  // steps 0, 2, 4, 6, 8
  EXPECT_DOUBLE_EQ(f[1].time, 0.65);
  EXPECT_EQ(f[1].mesh_file, "syn_000001.vtu");
  ASSERT_EQ(f[1].bones.size(), 2u);
  EXPECT_EQ(f[1].bones[0].first, "scapula");
  EXPECT_EQ(f[1].bones[1].first, "humerus");
  EXPECT_EQ(f[1].bones[1].second, "syn_humerus_000001.vtu");
  std::ofstream(d / "bad.pvd") << "<VTKFile><Collection>\n<DataSet timestep=\"x\" file=\"a.vtu\"/>\n</Collection></VTKFile>\n";
  EXPECT_NE(ErrorOf([&] { ReadPvd(d / "bad.pvd"); }).find("bad.pvd:2: <DataSet>: missing or bad 'timestep'"),
            std::string::npos);
}

TEST(CompareLines, DistancesOfShiftedAndResampledLines) {
  std::vector<LineOfAction> a, b;
  for (int k = 0; k < 3; ++k) {
    a.push_back({0.1 * k, "m", 0, {{0, 0, 0}, {10, 0, 0}, {20, 0, 0}}});
    // Shifted by 0.3 mm in y at the first point, growing to 0.9 at the last.
    b.push_back({0.1 * k, "m", 0, {{0, 0.3, 0}, {10, 0.6, 0}, {20, 0.9, 0}}});
  }
  b.pop_back();                                                    // time 0.2 only in a: not compared
  a.push_back({0.0, "m", -1, {{0, 0, 0}, {20, 0, 0}}});            // 2 points against 3:
  b.push_back({0.0, "m", -1, {{0, 0, 1}, {10, 0, 1}, {20, 0, 1}}});  // resampled, all 1 mm apart
  const std::vector<LineDifference> d = CompareLines(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].bundle, -1);
  EXPECT_NEAR(d[0].max, 1, 1e-12);
  EXPECT_NEAR(d[0].mean, 1, 1e-12);
  EXPECT_EQ(d[1].bundle, 0);
  ASSERT_EQ(d[1].time.size(), 2u);
  EXPECT_NEAR(d[1].max, 0.9, 1e-12);
  EXPECT_NEAR(d[1].mean, 0.6, 1e-12);
  EXPECT_NEAR(d[1].mean_distance[1], 0.6, 1e-12);
}

TEST(KeyMoments, StartPeakMiddleEnd) {
  TrialOutput o;
  for (int i = 0; i <= 10; ++i) o.frames.push_back({0.1 * i, "f.vtu", {}});
  for (int i = 0; i <= 20; ++i) o.muscles.push_back({0.05 * i, "m", i == 6 ? 0.9 : 0.1});  // peak at t = 0.3
  std::vector<std::string> labels;
  const std::vector<int> k = KeyMoments(o, &labels);
  EXPECT_EQ(k, (std::vector<int>{0, 3, 5, 10}));
  ASSERT_EQ(labels.size(), 4u);
  EXPECT_NE(labels[1].find("peak activation"), std::string::npos);
  EXPECT_NE(labels[2].find("middle"), std::string::npos);
  // The peak at the start: the next nearest output is taken instead.
  o.muscles[6].activation = 0.1;
  o.muscles[0].activation = 0.9;
  EXPECT_EQ(KeyMoments(o, &labels), (std::vector<int>{0, 1, 5, 10}));
  o.frames.resize(2);
  EXPECT_EQ(KeyMoments(o, &labels), (std::vector<int>{0, 1}));
}

// The numbers in the page equal the inputs: the summary table and the key numbers are read
// back from the HTML and compared with the closed forms the CSVs were written from.
TEST(Report, SummaryAndKeyNumbersEqualTheInputs) {
  const ScratchDir d;
  test::SyntheticTrial c;
  test::WriteSyntheticTrial(d / "run", c);
  const ReportResult r = WriteTrialReport(d / "run", {});
  EXPECT_EQ(r.html_path, d / "run/report/report.html");
  ASSERT_EQ(r.png_paths.size(), 4u);
  for (const std::string& p : r.png_paths) EXPECT_TRUE(fs::exists(p)) << p;
  const std::string html = Slurp(r.html_path);
  for (const char* id : {"id=\"plot-emg\"", "id=\"plot-joints\"", "id=\"plot-mtu-stretch\"", "id=\"plot-fibre-stretch\"",
                         "id=\"plot-forces\"", "id=\"plot-moments\"", "id=\"summary-table\"", "id=\"snapshots\"",
                         "id=\"key-muscles\"", "id=\"key-regions\"", "class=\"status ok\""})
    EXPECT_NE(html.find(id), std::string::npos) << id;
  EXPECT_EQ(html.find("id=\"compare\""), std::string::npos);
  auto cell = [&](const std::string& key) {
    std::smatch m;
    const std::regex re("<tr data-key=\"" + std::regex_replace(key, std::regex(R"([\[\]])"), R"(\$&)") +
                        "\"><th>[^<]*</th><td>([^<]*)</td>");
    return std::regex_search(html, m, re) ? m[1].str() : std::string("(none)");
  };
  EXPECT_EQ(cell("status"), "completed");
  EXPECT_EQ(cell("steps"), "8");
  EXPECT_EQ(cell("simulated [s]"), "0.2");
  EXPECT_EQ(cell("cut-backs"), "3");
  EXPECT_EQ(cell("Newton iterations"), "41");
  EXPECT_EQ(cell("factorisations"), "12");
  EXPECT_EQ(cell("wall [s]"), "12.53");
  EXPECT_EQ(cell("FE [s]"), "11.27");
  EXPECT_EQ(cell("factorisation [s]"), "3.302");
  EXPECT_EQ(cell("outputs [s]"), "0.604");
  // Key numbers per muscle: from the closed forms at the written times.
  for (int m = 0; m < 2; ++m) {
    double amax = -1, tmax = 0, smin = 1e9, smax = -1e9, fmax = 0;
    for (int k = 0; k <= c.steps; ++k) {
      const double t = c.t0 + k * c.dt, s = test::SynPhase(c, t);
      if (test::SynActivation(m, s) > amax) amax = test::SynActivation(m, s), tmax = t;
      smin = std::min(smin, test::SynStretch(m, s));
      smax = std::max(smax, test::SynStretch(m, s));
      fmax = std::max(fmax, test::SynForce(m, s).norm());
    }
    std::smatch mt;
    const std::regex re("<tr data-muscle=\"" + test::SyntheticMuscles()[m] +
                        "\"><th>[^<]*</th><td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td>");
    ASSERT_TRUE(std::regex_search(html, mt, re)) << m;
    EXPECT_NEAR(std::stod(mt[1]), amax, 1e-5 * amax);
    EXPECT_NEAR(std::stod(mt[2]), tmax, 1e-6);
    EXPECT_NEAR(std::stod(mt[3]), smin, 1e-5);
    EXPECT_NEAR(std::stod(mt[4]), smax, 1e-5);
    EXPECT_NEAR(std::stod(mt[5]), fmax, 1e-5 * fmax);
  }
  // Fibre stretch per region: min of min and max of max.
  for (int r = 0; r < 2; ++r) {
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k <= c.steps; ++k) {
      const double p50 = test::SynMedian(r, test::SynPhase(c, c.t0 + k * c.dt));
      lo = std::min(lo, p50 - 0.2), hi = std::max(hi, p50 + 0.3);
    }
    std::smatch mt;
    const std::regex re("<tr data-region=\"" + test::SyntheticRegions()[r] +
                        "\"><th>[^<]*</th><td>([^<]*)</td>(?:<td>[^<]*</td>){4}<td>([^<]*)</td>");
    ASSERT_TRUE(std::regex_search(html, mt, re)) << r;
    EXPECT_NEAR(std::stod(mt[1]), lo, 1e-5);
    EXPECT_NEAR(std::stod(mt[2]), hi, 1e-5);
  }
  // The MTU stretch plot has the study's corridor; the fibre plots bands.
  const size_t mtu = html.find("id=\"plot-mtu-stretch\"");
  EXPECT_NE(html.find("study range 0.9-1.2", mtu), std::string::npos);
  EXPECT_NE(html.find("<polygon", html.find("id=\"plot-fibre-stretch\"")), std::string::npos);
  // Four snapshots, in time order: start 0.6, peak (mean activation: s = 0.5, t = 0.7), and
  // the middle (0.7 taken: the nearest unused, 0.65 or 0.75), end 0.8.
  std::vector<double> times;
  const std::regex snap("<figure class=\"snapshot\" data-time=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), snap); it != std::sregex_iterator(); ++it)
    times.push_back(std::stod((*it)[1]));
  ASSERT_EQ(times.size(), 4u);
  EXPECT_DOUBLE_EQ(times[0], 0.6);
  EXPECT_DOUBLE_EQ(times[3], 0.8);
  EXPECT_TRUE(std::count(times.begin(), times.end(), 0.7) == 1) << html;
}

TEST(Report, CompareGivesTheLineAndStretchDifferences) {
  const ScratchDir d;
  test::SyntheticTrial c;
  test::WriteSyntheticTrial(d / "active", c);
  c.line_offset = 0.25;
  c.stretch_offset = -0.002;
  test::WriteSyntheticTrial(d / "passive", c);
  ReportOptions o;
  o.compare_dir = d / "passive";
  o.snapshots = false;
  o.out_html = d / "out/r.html";
  const ReportResult r = WriteTrialReport(d / "active", o);
  const std::string html = Slurp(r.html_path);
  EXPECT_NE(html.find("id=\"plot-compare-lines\""), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-compare-stretch\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"snapshots\""), std::string::npos);
  // Every muscle and bundle: 9 common times, max = mean = 0.25 mm.
  const std::regex row("<tr data-muscle=\"([a-z]+)\" data-bundle=\"(-?[0-9])\"><td>[^<]*</td><td>[^<]*</td><td>([0-9]+)</td><td>([^<]*)</td><td>([^<]*)</td>");
  int n = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator(); ++it, ++n) {
    EXPECT_EQ((*it)[3].str(), "9");
    EXPECT_NEAR(std::stod((*it)[4]), 0.25, 1e-9);
    EXPECT_NEAR(std::stod((*it)[5]), 0.25, 1e-9);
  }
  EXPECT_EQ(n, 6);  // 2 muscles x 3 bundles
  const std::regex srow("<tr data-muscle=\"[a-z]+\"><td>[^<]*</td><td>9</td><td>([^<]*)</td>");
  int m = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), srow); it != std::sregex_iterator(); ++it, ++m)
    EXPECT_NEAR(std::stod((*it)[1]), 0.002, 1e-8);
  EXPECT_EQ(m, 2);
}

TEST(Report, AFailedRunStatesTheFailureFirstAndShowsWhatItComputed) {
  const ScratchDir d;
  test::SyntheticTrial c;
  c.status = "FAILED";
  c.steps = 3;
  test::WriteSyntheticTrial(d / "run", c);
  const ReportResult r = WriteTrialReport(d / "run", {});
  const std::string html = Slurp(r.html_path);
  const size_t banner = html.find("<div id=\"status\" class=\"status failed\">FAILED: " + c.reason);
  ASSERT_NE(banner, std::string::npos) << html.substr(0, 2000);
  EXPECT_LT(banner, html.find("<section"));  // before everything else
  EXPECT_NE(html.find("(3 steps of the cycle)"), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-mtu-stretch\""), std::string::npos);
  EXPECT_NE(html.find("end: the last converged state"), std::string::npos);
}

TEST(Report, AnInterruptedRunWithoutSummaryStillGetsAPage) {
  const ScratchDir d;
  test::WriteSyntheticTrial(d / "run", {});
  fs::remove(d / "run/summary.txt");
  const std::string html = Slurp(WriteTrialReport(d / "run", {}).html_path);
  EXPECT_NE(html.find("INTERRUPTED: no summary.txt"), std::string::npos);
}

TEST(Report, MissingOrBadInputsNameTheFile) {
  const ScratchDir d;
  test::WriteSyntheticTrial(d / "run", {});
  for (const char* f : {"muscles.csv", "fiber_stretch.csv", "lines_of_action.csv", "ik.mot", "excitation.sto",
                        "syn_000002.vtu", "syn_humerus_000004.vtu"}) {
    test::WriteSyntheticTrial(d / "run", {});
    fs::remove(d / ("run/" + std::string(f)));
    const std::string e = ErrorOf([&] { WriteTrialReport(d / "run", {}); });
    EXPECT_NE(e.find(d / ("run/" + std::string(f)) + ": missing"), std::string::npos) << f << ": " << e;
  }
  test::WriteSyntheticTrial(d / "run", {});
  std::ofstream(d / "run/muscles.csv", std::ios::app) << "0.9,supraspinatus,zero,1,1,1,1,1,1,1,1\n0.95,x,1,1,1,1,1,1,1,1,1\n";
  const std::string e = ErrorOf([&] { WriteTrialReport(d / "run", {}); });
  EXPECT_NE(e.find("muscles.csv:21: column 'activation': expected a number, got 'zero'"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([&] { WriteTrialReport(d / "nothing", {}); }).find("nothing: not a folder"), std::string::npos);
  fs::create_directories(d / "empty");
  EXPECT_NE(ErrorOf([&] { WriteTrialReport(d / "empty", {}); }).find("empty/summary.txt: missing"), std::string::npos);
}

}  // namespace
}  // namespace cosim::report
