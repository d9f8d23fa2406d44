// End-to-end `cosim run`: the uniaxial example through the executable gives
// the closed-form reaction in its CSV and leaves a PVD + VTU series; a bad
// file exits non-zero naming the line; a run the solver cannot finish exits 1
// and keeps the output of the last converged step; the .feb twin writes
// FEBio logfiles.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fem/reference_solutions.h"
#include "tests/cli_test_util.h"

namespace {

namespace fs = std::filesystem;

const std::string kSource = COSIM_SOURCE_DIR;
const std::string kExe = COSIM_EXE;

using cosim::test::Shell;
using cosim::test::Slurp;


std::vector<double> LastCsvRow(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') last = line;
  std::vector<double> v;
  std::stringstream ss(last);
  std::string cell;
  while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
  return v;
}

// Nearly incompressible uniaxial neo-Hookean, U = K/2 (ln J)^2 (see
// examples/uniaxial_block.xml): axial force on reference area A0.
double ClosedFormForce(double mu, double K, double l, double A0) {
  return cosim::fem::reference::SolveUniaxialNeoHookean(mu, K, l).Force(A0);
}

TEST(RunCliTest, UniaxialExampleGivesTheClosedFormReaction) {
  const cosim::test::ScratchDir scratch;
  const std::string out = scratch.path();
  const int rc = Shell(kExe + " run " + kSource + "/examples/uniaxial_block.xml --out " + out +
                     " --threads 1 > " + out + "/stdout.txt 2> " + out + "/stderr.txt");
  ASSERT_EQ(rc, 0) << Slurp(out + "/stderr.txt");
  EXPECT_TRUE(fs::exists(out + "/uniaxial_block.pvd"));
  EXPECT_TRUE(fs::exists(out + "/uniaxial_block_000000.vtu"));
  EXPECT_TRUE(fs::exists(out + "/uniaxial_block_000010.vtu"));
  const std::string pvd = Slurp(out + "/uniaxial_block.pvd");
  EXPECT_NE(pvd.find("uniaxial_block_000010.vtu"), std::string::npos);
  const std::vector<double> row = LastCsvRow(out + "/reactions_xmax.csv");
  ASSERT_EQ(row.size(), 7u);
  EXPECT_DOUBLE_EQ(row[0], 1.0);
  const double expected = ClosedFormForce(1.0, 1000.0, 1.5, 100.0);
  EXPECT_NEAR(row[1], expected, 1e-7 * expected);
  EXPECT_NEAR(row[2], 0.0, 1e-8);
  EXPECT_NE(Slurp(out + "/stdout.txt").find("completed: 10 steps"), std::string::npos);
  EXPECT_EQ(Slurp(out + "/stdout.txt").find("nan"), std::string::npos);
}

// A result file that cannot be written (here /dev/full: every write fails with
// "no space left on device") stops the run with its name, instead of leaving a
// table that ends early without a word.
TEST(RunCliTest, AFullDiskStopsTheRunNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const cosim::test::ScratchDir scratch;
  const std::string out = scratch.path();
  fs::create_symlink("/dev/full", out + "/reactions_xmax.csv");
  const int rc = Shell(kExe + " run " + kSource + "/examples/uniaxial_block.xml --out " + out +
                       " --threads 1 > " + out + "/stdout.txt 2> " + out + "/stderr.txt");
  EXPECT_NE(rc, 0);
  const std::string err = Slurp(out + "/stderr.txt");
  EXPECT_NE(err.find("reactions_xmax.csv: write failed"), std::string::npos) << err;
}

// Determinism on a contact problem (the sphere indentation example): the same
// input and thread count give byte-identical outputs (every file but
// summary.txt, which holds wall times); 1 and 2 threads agree to the solver
// tolerance (1e-6 of each column's largest value: the residual tolerance is
// 1e-8 of the force level, and round-off differs between thread counts only in
// the BLAS of the factorisation; the assembly is bitwise thread-independent,
// AssemblerTest.AssemblyIsBitwiseIdenticalForAnyThreadCount).
TEST(RunCliTest, ContactRunIsRepeatableBitwiseAndAgreesAcrossThreadCounts) {
  const cosim::test::ScratchDir scratch;
  const std::string base = scratch.path();
  auto run = [&](const std::string& name, int threads) {
    const std::string out = base + "/" + name;
    const int rc = Shell(kExe + " run " + kSource + "/examples/contact/sphere_indentation.xml --out " + out +
                         " --threads " + std::to_string(threads) + " > " + base + "/" + name + ".log 2>&1");
    EXPECT_EQ(rc, 0) << Slurp(base + "/" + name + ".log");
    return out;
  };
  const std::string a = run("a", 2), b = run("b", 2), c = run("c", 1);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    const std::string name = e.path().filename().string();
    if (name == "summary.txt") continue;
    ASSERT_TRUE(fs::exists(b + "/" + name)) << name;
    EXPECT_TRUE(Slurp(a + "/" + name) == Slurp(b + "/" + name)) << name << " differs between two identical runs";
    ++compared;
  }
  EXPECT_GE(compared, 7);  // the PVD, 5 VTU files, reactions and contact
  for (const char* csv : {"reactions_zmin.csv", "contact.csv"}) {
    std::ifstream fa(a + "/" + csv), fc(c + "/" + csv);
    std::string la, lc;
    std::vector<std::vector<double>> ra, rc;
    auto numbers = [](const std::string& line) {
      std::vector<double> v;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) {
        try {
          v.push_back(std::stod(cell));
        } catch (const std::exception&) {
          v.push_back(0.0);  // a name column
        }
      }
      return v;
    };
    while (std::getline(fa, la) && std::getline(fc, lc)) {
      if (la.empty() || la[0] == '#' || la.rfind("time", 0) == 0) continue;
      ra.push_back(numbers(la));
      rc.push_back(numbers(lc));
    }
    ASSERT_FALSE(ra.empty()) << csv;
    for (size_t j = 0; j < ra[0].size(); ++j) {
      double scale = 0;
      for (const auto& r : ra) scale = std::max(scale, std::abs(r[j]));
      for (size_t i = 0; i < ra.size(); ++i)
        EXPECT_LE(std::abs(ra[i][j] - rc[i][j]), 1e-6 * scale + 1e-300) << csv << " row " << i << " column " << j;
    }
  }
}

TEST(RunCliTest, BadFileExitsNonZeroNamingTheLine) {
  const cosim::test::ScratchDir scratch;
  const std::string out = scratch.path();
  const std::string file = out + "/bad.xml";
  std::ofstream(file) << "<cosim_problem version=\"1\">\n"
                         "  <generate type=\"box\"/>\n"
                         "  <materials><material name=\"m\"><neo_hookean mu=\"1\"/>"
                         "<volumetric K=\"10\"/></material></materials>\n"
                         "  <boundary>\n"
                         "    <fixed node_set=\"left\" dofs=\"xyz\"/>\n"
                         "  </boundary>\n"
                         "</cosim_problem>\n";
  const int rc = Shell(kExe + " run " + file + " --out " + out + "/o 2> " + out + "/stderr.txt");
  EXPECT_NE(rc, 0);
  const std::string err = Slurp(out + "/stderr.txt");
  EXPECT_NE(err.find("bad.xml:5:"), std::string::npos) << err;
  EXPECT_NE(err.find("'left'"), std::string::npos) << err;
  EXPECT_NE(Shell(kExe + " run " + file + " 2> /dev/null"), 0);  // no --out: usage error
}

TEST(RunCliTest, SolverFailureExitsOneAndKeepsTheLastConvergedOutput) {
  const cosim::test::ScratchDir scratch;
  const std::string out = scratch.path();
  const std::string file = out + "/crush.xml";
  // Pull one corner of a Tet4 cube through the clamped face x = 0: the tet
  // made of that corner and three clamped nodes must invert.
  std::ofstream(file) << R"(<cosim_problem version="1">
  <generate type="box" nx="1" ny="1" nz="1" lx="10" ly="10" lz="10">
    <node_set name="corner" box="10 10 10 10 10 10"/>
  </generate>
  <element formulation="tet4"/>
  <materials><material name="m"><neo_hookean mu="1"/><volumetric K="10"/></material></materials>
  <load_curves><curve name="ramp">0,0; 1,1</curve></load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="xyz"/>
    <prescribed node_set="corner" dof="x" scale="-25" curve="ramp"/>
  </boundary>
  <step end_time="1" dt="0.25" dt_min="0.01" dt_max="0.25"/>
  <reactions node_set="xmin"/>
</cosim_problem>
)";
  const int rc = Shell(kExe + " run " + file + " --out " + out + "/o --quiet > " + out +
                     "/stdout.txt 2> " + out + "/stderr.txt");
  EXPECT_EQ(rc, 1);
  const std::string summary = Slurp(out + "/o/summary.txt");
  EXPECT_NE(summary.find("FAILED"), std::string::npos) << summary;
  EXPECT_NE(summary.find("residual history"), std::string::npos) << summary;
  // neo-Hookean stays strongly elliptic: the report says so for every element.
  EXPECT_NE(summary.find("material at the last converged step: 0 of 6 elements not strongly elliptic"),
            std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(out + "/o/crush.pvd"));
  const std::vector<double> row = LastCsvRow(out + "/o/reactions_xmin.csv");
  ASSERT_EQ(row.size(), 7u);
  EXPECT_GT(row[0], 0.0);  // at least one converged step was written
  EXPECT_LT(row[0], 1.0);
  for (double v : row) EXPECT_TRUE(std::isfinite(v));
}

TEST(RunCliTest, FebExampleWritesFebioLogfiles) {
  const cosim::test::ScratchDir scratch;
  const std::string out = scratch.path();
  const int rc = Shell(kExe + " run " + kSource + "/examples/uniaxial_block.feb --out " + out +
                     " --quiet > " + out + "/stdout.txt 2> " + out + "/stderr.txt");
  ASSERT_EQ(rc, 0) << Slurp(out + "/stderr.txt");
  const std::string disp = Slurp(out + "/corner_displacement.txt");
  EXPECT_EQ(disp.rfind("*Step  = 1\n*Time  = 0.1\n*Data  = ux;uy;uz\n", 0), 0u) << disp;
  EXPECT_NE(disp.find("*Step  = 10\n*Time  = 1\n"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/element_stress.txt"));
  EXPECT_TRUE(fs::exists(out + "/uniaxial_block.log"));
  const std::vector<double> row = LastCsvRow(out + "/reactions_xmax.csv");
  ASSERT_EQ(row.size(), 7u);
  const double expected = ClosedFormForce(1.0, 1000.0, 1.5, 100.0);
  EXPECT_NEAR(row[1], expected, 1e-7 * expected);
  // The main log's last "Rx" record over the xmax nodes sums to the same force.
  const std::string log = Slurp(out + "/uniaxial_block.log");
  const size_t last = log.rfind("Data = reaction x on xmax\n");
  ASSERT_NE(last, std::string::npos);
  EXPECT_NE(log.rfind("Step = 10\nTime = 1\n", last), std::string::npos);
  std::stringstream ss(log.substr(last + std::string("Data = reaction x on xmax\n").size()));
  long id;
  double rx, sum = 0;
  int lines = 0;
  while (ss >> id >> rx) {
    sum += rx;
    ++lines;
  }
  EXPECT_EQ(lines, 25);  // 5 x 5 nodes of the Tet10 face
  EXPECT_NEAR(sum, expected, 1e-7 * expected);
}

}  // namespace

namespace resume {

// The contact example cut into 20 steps, fields every 3rd: reactions, contact rows, VTU files
// and the PVD all grow during the run.
std::string TwentyStepContactProblem(const std::string& dir) {
  std::string text = Slurp(kSource + "/examples/contact/sphere_indentation.xml");
  const std::string step = "dt=\"0.25\" dt_min=\"1e-3\" dt_max=\"0.25\"";
  const size_t at = text.find(step);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, step.size(), "dt=\"0.05\" dt_min=\"1e-3\" dt_max=\"0.05\"");
  const size_t every = text.find("every=\"1\"");
  EXPECT_NE(every, std::string::npos);
  text.replace(every, 9, "every=\"3\"");
  const std::string mesh = "nx=\"6\" ny=\"6\" nz=\"4\"";  // a coarser block: the test runs 11 processes
  const size_t m = text.find(mesh);
  EXPECT_NE(m, std::string::npos);
  text.replace(m, mesh.size(), "nx=\"3\" ny=\"3\" nz=\"3\"");
  const std::string path = dir + "/indent20.xml";
  std::ofstream(path) << text;
  return path;
}

// Every output of `ref` is in `out` with the same bytes (but the timed summary and the
// checkpoint, which holds wall times), and `out` has nothing else but a checkpoint.
void ExpectSameOutputs(const std::string& ref, const std::string& out, const std::string& what) {
  int compared = 0;
  for (const auto& e : fs::directory_iterator(ref)) {
    const std::string name = e.path().filename().string();
    if (name == "summary.txt" || name == "checkpoint.bin") continue;
    ASSERT_TRUE(fs::exists(out + "/" + name)) << what << ": " << name << " missing";
    EXPECT_TRUE(Slurp(ref + "/" + name) == Slurp(out + "/" + name)) << what << ": " << name << " differs";
    ++compared;
  }
  EXPECT_GE(compared, 10) << what;  // PVD, 8 VTU files, reactions, contact
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(fs::exists(ref + "/" + name) || name == "checkpoint.bin") << what << ": stray file " << name;
  }
}

}  // namespace resume

// kill -9 (SIGKILL, through the COSIM_KILL_AT test hook: no buffer flushed) while a checkpoint is
// being written, right after one, and between checkpoints, several times in one run; each time
// `--resume` continues, and the final outputs equal the uninterrupted run's byte for byte.
TEST(RunCliTest, KilledRunsResumeToTheUninterruptedResultBitwise) {
  const cosim::test::ScratchDir scratch;
  const std::string problem = resume::TwentyStepContactProblem(scratch.path());
  const std::string cmd = kExe + " run " + problem + " --checkpoint 3 --threads 2 --quiet";
  const std::string ref = scratch / "ref";
  ASSERT_EQ(Shell(cmd + " --out " + ref + " > " + ref + ".log 2>&1"), 0) << Slurp(ref + ".log");
  ASSERT_TRUE(fs::exists(ref + "/checkpoint.bin"));
  // Each chain: where each process of the run is killed, then a last resume that finishes.
  const std::vector<std::vector<std::string>> chains = {
      {"step:5", "checkpoint_tmp:1", "step:4"},  // mid-interval, during a write, mid-interval again
      {"checkpoint:2", "step:1", "checkpoint_tmp:2"},
      {"checkpoint_tmp:1"},  // before the first checkpoint exists: a fresh start is needed
  };
  int kills = 0;
  for (size_t c = 0; c < chains.size(); ++c) {
    const std::string out = scratch / ("chain" + std::to_string(c));
    const std::string log = out + ".log";
    bool started = false;
    for (const std::string& kill : chains[c]) {
      const bool can_resume = fs::exists(out + "/checkpoint.bin");
      const std::string how = started && can_resume ? " --resume " + out : " --out " + out;
      const int rc = Shell("COSIM_KILL_AT=" + kill + " " + cmd + how + " >> " + log + " 2>&1");
      ASSERT_EQ(rc, 128 + 9) << "not killed at " << kill << ": " << Slurp(log);
      ++kills;
      started = true;
    }
    const bool can_resume = fs::exists(out + "/checkpoint.bin");
    ASSERT_EQ(Shell(cmd + (can_resume ? " --resume " : " --out ") + out + " >> " + log + " 2>&1"), 0) << Slurp(log);
    if (can_resume) {
      EXPECT_NE(Slurp(log).find("resumed from"), std::string::npos);
    }
    resume::ExpectSameOutputs(ref, out, "chain " + std::to_string(c));
  }
  EXPECT_EQ(kills, 7);
}

TEST(RunCliTest, ResumeRefusesChangedInputsAndSettings) {
  const cosim::test::ScratchDir scratch;
  const std::string problem = resume::TwentyStepContactProblem(scratch.path());
  const std::string out = scratch / "out", log = scratch / "log";
  const std::string cmd = kExe + " run " + problem + " --checkpoint 3 --quiet";
  ASSERT_EQ(Shell("COSIM_KILL_AT=step:7 " + cmd + " --out " + out + " > " + log + " 2>&1"), 137) << Slurp(log);
  // Other solver flags than the run had: refused, naming both.
  EXPECT_EQ(Shell(cmd + " --method newton --resume " + out + " > " + log + " 2>&1"), 1);
  EXPECT_NE(Slurp(log).find("cannot resume: the run was started with the solver flags ''"), std::string::npos)
      << Slurp(log);
  // The problem file edited since: refused.
  std::ofstream(problem, std::ios::app) << "<!-- edited -->\n";
  EXPECT_EQ(Shell(cmd + " --resume " + out + " > " + log + " 2>&1"), 1);
  EXPECT_NE(Slurp(log).find("cannot resume: the problem file changed"), std::string::npos) << Slurp(log);
  // No checkpoint at all: a clear error naming the file.
  EXPECT_EQ(Shell(cmd + " --resume " + scratch.Sub("empty") + " > " + log + " 2>&1"), 1);
  EXPECT_NE(Slurp(log).find("checkpoint.bin: cannot open the checkpoint"), std::string::npos) << Slurp(log);
}
