// The <contact> section of cosim XML problems: a rigid plane pressing a block
// through `cosim run`'s RunProblem reproduces uniaxial compression (contact
// force = base reaction, and equal to the closed form at the stretch the
// block actually reaches), writes contact.csv and the contact_pressure field;
// bad contact input names the line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

#include "fem/io/problem.h"
#include "fem/io/problem_run.h"
#include "fem/reference_solutions.h"

namespace cosim::fem::io {
namespace {

namespace fs = std::filesystem;

std::string PlaneProblem(const std::string& pair_extra) {
  return R"(<?xml version="1.0"?>
<cosim_problem version="1">
  <generate type="box" nx="2" ny="2" nz="2" lx="1" ly="1" lz="1"/>
  <materials>
    <material name="m" density="1e-9"><neo_hookean mu="1"/><volumetric K="1000" form="log"/></material>
  </materials>
  <load_curves><curve name="ramp">0,0; 1,1</curve></load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="x"/><fixed node_set="ymin" dofs="y"/><fixed node_set="zmin" dofs="z"/>
  </boundary>
  <contact>
    <rigid_surface name="plate" shape="plane" center="0.5 0.5 1.0" normal="0 0 -1" half_size="2" cells="2">
      <translation value="0 0 -0.1" curve="ramp"/>
    </rigid_surface>
    <pair name="plate-top" slave="zmax" )" + pair_extra + R"(/>
  </contact>
  <step analysis="static" end_time="1" dt="0.5" dt_max="0.5"/>
  <output fields="displacement,J,contact_pressure"/>
  <reactions node_set="zmin"/>
</cosim_problem>
)";
}

TEST(ProblemContactTest, RigidPlateCompressionMatchesUniaxialClosedForm) {
  const Problem p = ParseCosimProblem(
      PlaneProblem(R"(master_surface="plate" penalty_factor="100" augmented="true" tolerance="1e-7")"),
      "plate.xml", "");
  ASSERT_EQ(p.rigid_surfaces.size(), 1u);
  ASSERT_EQ(p.contact_pairs.size(), 1u);
  const cosim::test::ScratchDir scratch;
  const std::string out = scratch / "problem_contact_test";
  fs::remove_all(out);
  RunOptions opt;
  opt.out_dir = out;
  opt.quiet = true;
  std::ostringstream log;
  const RunSummary s = RunProblem(p, opt, log);
  ASSERT_TRUE(s.result.completed) << log.str();
  ASSERT_EQ(s.final_contact.size(), 1u);
  const ContactPairReport& c = s.final_contact[0];
  const double base = s.final_reactions.at(0).force.z();
  // The plate pushes down on the block; the base pushes up.
  EXPECT_NEAR(c.force.z(), -base, 1e-6 * std::abs(base));
  EXPECT_LT(c.max_penetration, 1e-6);
  // Stretch reached: the plate went 0.1 down, minus what it still penetrates.
  const double l = 1.0 - (0.1 - c.max_penetration);
  const double closed = reference::SolveUniaxialNeoHookean(1.0, 1000.0, l).Force(1.0);  // < 0
  EXPECT_NEAR(base / -closed, 1.0, 2e-3) << "base " << base << " closed " << closed;
  EXPECT_TRUE(fs::exists(out + "/contact.csv"));
  std::ifstream vtu(out + "/plate_000002.vtu");
  std::stringstream ss;
  ss << vtu.rdbuf();
  EXPECT_NE(ss.str().find("contact_pressure"), std::string::npos);
}

TEST(ProblemContactTest, UnknownMasterSurfaceNamesTheLine) {
  try {
    ParseCosimProblem(PlaneProblem(R"(master_surface="plat")"), "plate.xml", "");
    FAIL() << "no error";
  } catch (const ProblemError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plate.xml:15"), std::string::npos) << m;
    EXPECT_NE(m.find("plat'"), std::string::npos) << m;
  }
}

TEST(ProblemContactTest, PressureFieldWithoutContactIsAnError) {
  std::string text = PlaneProblem(R"(master_surface="plate")");
  const size_t a = text.find("  <contact>"), b = text.find("</contact>") + 11;
  text.erase(a, b - a);
  EXPECT_THROW(ParseCosimProblem(text, "plate.xml", ""), ProblemError);
}

}  // namespace
}  // namespace cosim::fem::io
