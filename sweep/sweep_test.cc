// The sweep file: paths into the base file, case expansion (grid, zip, CSV), output
// extraction, and the errors (file, line, element). Each expected value is worked out
// by hand from the small inputs written here.
#include <fstream>

#include <gtest/gtest.h>

#include "sweep/sweep_file.h"
#include "sweep/sweep_run.h"
#include "tests/cli_test_util.h"

namespace cosim::sweep {
namespace {

using cosim::test::ScratchDir;

void Write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

const char* kBase = R"(<cosim_problem version="1">
  <materials>
    <material name="a"><neo_hookean mu="1"/></material>
    <material name="b"><neo_hookean mu="2"/></material>
  </materials>
  <curve name="c">0,0; 1,1</curve>
  <mesh file="mesh.vtu"/>
</cosim_problem>
)";

std::string Sweep(const std::string& params, const std::string& extra = "") {
  return "<cosim_sweep version=\"1\">\n<base file=\"base.xml\"/>\n<parameters" + params +
         "</parameters>\n" + extra + "<outputs><output name=\"F\" file=\"r.csv\" column=\"Fz\"/></outputs>\n</cosim_sweep>\n";
}

class SweepFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Write(dir_ / "base.xml", kBase);
    Write(dir_ / "mesh.vtu", "");
  }
  SweepSpec Parse(const std::string& xml) { return ParseSweep(xml, dir_ / "s.xml", dir_.path()); }
  std::string Error(const std::string& xml) {
    try {
      Parse(xml);
    } catch (const SweepError& e) {
      return e.what();
    }
    return "(no error)";
  }
  ScratchDir dir_;
};

TEST_F(SweepFileTest, GridIsTheProductWithTheFirstParameterSlowest) {
  const SweepSpec s = Parse(Sweep(">\n<parameter name=\"mu\" path=\"materials/material[@name='b']/neo_hookean/@mu\" "
                                  "values=\"1, 2\"/>\n<parameter name=\"k\" path=\"curve\" from=\"0\" to=\"1\" count=\"3\"/>\n"));
  ASSERT_EQ(s.cases.size(), 6u);
  EXPECT_EQ(s.base_kind, "problem");
  const std::vector<std::vector<std::string>> want = {{"1", "0"}, {"1", "0.5"}, {"1", "1"},
                                                      {"2", "0"}, {"2", "0.5"}, {"2", "1"}};
  EXPECT_EQ(s.cases, want);
  const std::string in = CaseInput(s, 4);  // mu = 2, curve text "0.5"
  EXPECT_NE(in.find("<neo_hookean mu=\"2\"/>"), std::string::npos) << in;
  EXPECT_NE(in.find("<curve name=\"c\">0.5</curve>"), std::string::npos) << in;
  EXPECT_NE(in.find("<neo_hookean mu=\"1\"/>"), std::string::npos) << "material a is untouched: " << in;
  // The mesh file next to the base is made absolute (the case runs in another folder).
  EXPECT_NE(in.find("file=\"" + dir_.path() + "/mesh.vtu\""), std::string::npos) << in;
}

TEST_F(SweepFileTest, ZipStepRangesAndIndexPredicates) {
  const SweepSpec s = Parse(Sweep(" combine=\"zip\">\n<parameter name=\"m\" path=\"/cosim_problem/materials/material[2]/neo_hookean/@mu\" "
                                  "from=\"0.5\" to=\"1.5\" step=\"0.5\"/>\n<parameter name=\"n\" path=\"materials/material[1]/@name\" values=\"x y z\"/>\n"));
  const std::vector<std::vector<std::string>> want = {{"0.5", "x"}, {"1", "y"}, {"1.5", "z"}};
  EXPECT_EQ(s.cases, want);
  const std::string in = CaseInput(s, 2);
  EXPECT_NE(in.find("<material name=\"z\">"), std::string::npos) << in;
  EXPECT_NE(in.find("<neo_hookean mu=\"1.5\"/>"), std::string::npos) << in;
}

TEST_F(SweepFileTest, CasesFromACsv) {
  Write(dir_ / "cases.csv", "# two cases\nk,mu\n0.1, 3\n\n0.2,4\n");
  const SweepSpec s = Parse(Sweep(">\n<parameter name=\"mu\" path=\"materials/material[@name='a']/neo_hookean/@mu\"/>"
                                  "<parameter name=\"k\" path=\"curve\"/>\n",
                                  "<cases file=\"cases.csv\"/>\n"));
  const std::vector<std::vector<std::string>> want = {{"3", "0.1"}, {"4", "0.2"}};
  EXPECT_EQ(s.cases, want);
  Write(dir_ / "bad.csv", "k,mu\n0.1\n");
  const std::string e = Error(Sweep(">\n<parameter name=\"mu\" path=\"curve\"/>\n", "<cases file=\"bad.csv\"/>\n"));
  EXPECT_NE(e.find("bad.csv:2: 1 fields, the header has 2"), std::string::npos) << e;
}

TEST_F(SweepFileTest, ErrorsNameTheFileLineAndWhatIsWrong) {
  // A path that matches nothing: the sweep line, the base file and what is there.
  std::string e = Error(Sweep(">\n<parameter name=\"mu\" path=\"materials/material[@name='q']/@mu\" values=\"1\"/>\n"));
  EXPECT_NE(e.find("s.xml:4: <parameter name='mu'>: path 'materials/material[@name='q']/@mu': no element "
                   "material[@name='q'] under <cosim_problem/materials>"), std::string::npos) << e;
  // Ambiguous: two <material> elements.
  e = Error(Sweep(">\n<parameter name=\"mu\" path=\"materials/material/@name\" values=\"1\"/>\n"));
  EXPECT_NE(e.find("2 elements material under <cosim_problem/materials> (lines 3, 4, ...)"), std::string::npos) << e;
  // A missing attribute is not added.
  e = Error(Sweep(">\n<parameter name=\"mu\" path=\"curve/@scale\" values=\"1\"/>\n"));
  EXPECT_NE(e.find("has no attribute 'scale'"), std::string::npos) << e;
  // Bad numbers and unknown attributes name the line and the attribute.
  e = Error(Sweep(">\n<parameter name=\"mu\" path=\"curve\" from=\"0\" to=\"1\" count=\"x\"/>\n"));
  EXPECT_NE(e.find("s.xml:4: <parameter> attribute 'count': expected an integer >= 1, got 'x'"), std::string::npos) << e;
  e = Error(Sweep(">\n<parameter name=\"mu\" path=\"curve\" valuez=\"1\"/>\n"));
  EXPECT_NE(e.find("s.xml:4: <parameter> unknown attribute 'valuez'"), std::string::npos) << e;
  e = Error(Sweep(" combine=\"zip\">\n<parameter name=\"a\" path=\"curve\" values=\"1 2\"/>\n"
                  "<parameter name=\"b\" path=\"curve\" values=\"1\"/>\n"));
  EXPECT_NE(e.find("s.xml:5: <parameter name='b'>: combine=\"zip\" needs equally many values (1 here, 2 for 'a')"),
            std::string::npos) << e;
  e = Error("<cosim_sweep version=\"1\">\n<base file=\"nope.xml\"/>\n</cosim_sweep>\n");
  EXPECT_NE(e.find("s.xml:2: <base> attribute 'file': no such file"), std::string::npos) << e;
}

TEST_F(SweepFileTest, OutputValuesFromCsvAndTextFiles) {
  Write(dir_ / "r.csv", "# comment\ntime,Fx,Fz\n0,0,0\n0.5,1,10\n1,2,30\n");
  Write(dir_ / "summary.txt", "completed: 12 steps to t = 1 s\nF_iso = 398.8 N\n");
  auto value = [&](Output o) {
    o.name = "x";
    return ReadOutputValue(o, dir_.path());
  };
  Output o;
  o.file = "r.csv";
  o.column = "Fz";
  EXPECT_EQ(value(o), "30");  // row="last"
  o.row = "first";
  EXPECT_EQ(value(o), "0");
  o.row = "2";
  EXPECT_EQ(value(o), "10");
  o.row = "last";
  o.where_column = "time";
  o.where_value = 0.5;
  EXPECT_EQ(value(o), "10");
  o.where_column.clear();
  o.reduce = "mean";
  EXPECT_EQ(std::stod(value(o)), (0 + 10 + 30) / 3.0);
  o.reduce = "max";
  EXPECT_EQ(value(o), "30");
  Output t;
  t.file = "summary.txt";
  t.after = "completed:";
  EXPECT_EQ(value(t), "12");
  t.after = "F_iso =";
  EXPECT_EQ(value(t), "398.8");
  o.reduce.clear();
  o.column = "Fy";
  try {
    value(o);
    FAIL() << "no error";
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'Fy' (output 'x'; columns: time, Fx, Fz)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::sweep
