// Tests of the cosim XML problem reader: the examples parse into the model
// they describe, the uniaxial example solves to the closed form, and every
// input error names the file, the XML line and the offending value.
#include "fem/io/problem.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "fem/reference_solutions.h"
#include "fem/solver.h"

namespace cosim::fem::io {
namespace {

const std::string kExamples = std::string(COSIM_SOURCE_DIR) + "/examples/";

// Closed form of homogeneous uniaxial stress (fem/reference_solutions.h):
// axial force on reference area A0 [N] and the lateral stretch.
double UniaxialNeoHookeanForce(double mu, double K, double l, double A0, double* t_out) {
  const reference::UniaxialNeoHookean r = reference::SolveUniaxialNeoHookean(mu, K, l);
  if (t_out) *t_out = r.t;
  return r.Force(A0);
}

TEST(CosimProblemTest, UniaxialExampleParsesIntoTheDescribedModel) {
  const Problem p = ReadProblem(kExamples + "uniaxial_block.xml");
  const Model& m = p.model;
  EXPECT_EQ(m.mesh.element_type, ElementType::kTet10);  // upgraded from the Tet4 generator
  EXPECT_EQ(m.mesh.NumElements(), 2 * 2 * 2 * 6);
  EXPECT_EQ(m.mesh.NumNodes(), 5 * 5 * 5);
  ASSERT_EQ(m.materials.size(), 1u);
  ASSERT_EQ(m.materials[0].parts.size(), 1u);
  EXPECT_DOUBLE_EQ(std::get<NeoHookean>(m.materials[0].parts[0]).mu, 1.0);
  EXPECT_DOUBLE_EQ(m.materials[0].volumetric.K, 1000.0);
  EXPECT_EQ(m.materials[0].volumetric.form, Volumetric::Form::kLogSquared);
  EXPECT_DOUBLE_EQ(m.materials[0].density, 1e-9);
  ASSERT_EQ(m.fixed.size(), 3u);
  EXPECT_EQ(m.fixed[1].node_set, "ymin");
  EXPECT_EQ(m.fixed[1].dofs, (std::array<bool, 3>{false, true, false}));
  ASSERT_EQ(m.prescribed.size(), 1u);
  EXPECT_EQ(m.prescribed[0].dof, 0);
  EXPECT_DOUBLE_EQ(m.prescribed[0].scale, 5.0);
  ASSERT_EQ(m.curves.size(), 1u);
  EXPECT_DOUBLE_EQ(m.Curve(m.prescribed[0].curve, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(p.options.step.end_time, 1.0);
  EXPECT_DOUBLE_EQ(p.options.step.dt, 0.1);
  EXPECT_DOUBLE_EQ(p.options.step.dt_min, 1e-4);
  ASSERT_EQ(p.reactions.size(), 1u);
  EXPECT_EQ(p.reactions[0].file, "reactions_xmax.csv");
  EXPECT_TRUE(p.warnings.empty());
}

TEST(CosimProblemTest, CooksMembraneExampleHasTheDocumentedTotalLoad) {
  const Problem p = ReadProblem(kExamples + "cooks_membrane.xml");
  const Model& m = p.model;
  EXPECT_EQ(m.mesh.element_type, ElementType::kTet10);
  ASSERT_EQ(m.surface_loads.size(), 1u);
  // Total force = traction x reference area of the loaded face = 1/16 MPa x 16 mm x 10 mm.
  double area = 0;
  for (const Facet& f : m.mesh.facet_sets.at(m.surface_loads[0].facet_set)) {
    const auto &a = m.mesh.nodes[f.nodes[0]], &b = m.mesh.nodes[f.nodes[1]],
               &c = m.mesh.nodes[f.nodes[2]];
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  EXPECT_NEAR(area, 160.0, 1e-9);
  EXPECT_NEAR(area * m.surface_loads[0].traction.y(), 10.0, 1e-9);
  // Line (48, 60, z): 3 Tet4 nodes (z = 0, 5, 10) + 2 mid-edge nodes after the upgrade.
  EXPECT_EQ(m.mesh.node_sets.at("tip").size(), 5u);
  const double nu = (3 * 400889.8 - 2 * 80.194) / (2 * (3 * 400889.8 + 80.194));
  EXPECT_NEAR(nu, 0.4999, 1e-7);
}

TEST(CosimProblemTest, UniaxialExampleSolvesToTheClosedForm) {
  const Problem p = ReadProblem(kExamples + "uniaxial_block.xml");
  Solver solver(p.model, p.options);
  State s = State::Zero(p.model);
  const RunResult r = solver.Run(&s);
  ASSERT_TRUE(r.completed) << r.reason;
  double t = 0;
  const double expected = UniaxialNeoHookeanForce(1.0, 1000.0, 1.5, 100.0, &t);
  const Reaction rx = solver.ReactionOn("xmax", s);
  EXPECT_NEAR(rx.force.x(), expected, 1e-7 * expected);
  // Lateral contraction of the free corner (10, 10, 10): 10 (t - 1).
  int corner = -1;
  for (int n = 0; n < p.model.mesh.NumNodes(); ++n)
    if ((p.model.mesh.nodes[n] - Eigen::Vector3d(10, 10, 10)).norm() < 1e-12) corner = n;
  ASSERT_GE(corner, 0);
  EXPECT_NEAR(s.u(3 * corner + 1), 10 * (t - 1), 1e-8);
}

// A rigid translation of the xmax face is the same as prescribing its x and
// clamping its y, z; a rotation is read in radians about its unit axis.
TEST(CosimProblemTest, RigidTranslationEqualsPrescribedFace) {
  const std::string head = R"(<cosim_problem version="1">
  <generate type="box" nx="2" ny="1" nz="1" lx="2" ly="1" lz="1"/>
  <materials><material name="m"><neo_hookean mu="1"/><volumetric K="20"/></material></materials>
  <load_curves><curve name="ramp">0,0; 1,1</curve></load_curves>
  <step end_time="1" dt="0.5"/>
  <boundary><fixed node_set="xmin" dofs="xyz"/>)";
  const Problem a = ParseCosimProblem(head + R"(
    <rigid name="bone" node_set="xmax"><translation value="0.4 0 0" curve="ramp"/></rigid>
  </boundary></cosim_problem>)", "a.xml", "");
  const Problem b = ParseCosimProblem(head + R"(
    <prescribed node_set="xmax" dof="x" scale="0.4" curve="ramp"/>
    <fixed node_set="xmax" dofs="yz"/>
  </boundary></cosim_problem>)", "b.xml", "");
  ASSERT_EQ(a.model.rigid.size(), 1u);
  Solver sa(a.model, a.options), sb(b.model, b.options);
  State ua = State::Zero(a.model), ub = State::Zero(b.model);
  ASSERT_TRUE(sa.Run(&ua).completed);
  ASSERT_TRUE(sb.Run(&ub).completed);
  EXPECT_GT(ua.u.norm(), 0.1);
  EXPECT_LT((ua.u - ub.u).norm(), 1e-10 * ua.u.norm());
  EXPECT_NEAR(sa.ReactionOn("xmax", ua).force.x(), sb.ReactionOn("xmax", ub).force.x(), 1e-9);

  const Problem r = ParseCosimProblem(head + R"(
    <rigid name="bone" node_set="xmax">
      <rotation axis="0 0 2" center="2 0.5 0.5" angle_deg="30" curve="ramp"/>
    </rigid>
  </boundary></cosim_problem>)", "r.xml", "");
  const RigidMotion& m = r.model.rigid[0].motion;
  EXPECT_NEAR(m.angle_scale, std::numbers::pi / 6, 1e-15);
  EXPECT_NEAR((m.axis - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
  EXPECT_EQ(m.center, Eigen::Vector3d(2, 0.5, 0.5));
}

TEST(CosimProblemTest, ActiveMusclePresetFibersAndActivationAreRead) {
  const Problem p = ParseCosimProblem(R"(<cosim_problem version="1">
  <generate type="cylinder" n_cross="2" n_axial="2" radius="5" length="20"/>
  <materials><material name="muscle" preset="muscle" tau_max="0.25"/></materials>
  <fibers uniform="0 0 1"/>
  <load_curves><curve name="act" interpolation="smooth">0,0; 0.5,1; 1,1</curve></load_curves>
  <boundary><fixed node_set="zmin" dofs="xyz"/><fixed node_set="zmax" dofs="xyz"/></boundary>
  <activation region="solid" curve="act" scale="0.8"/>
  <step analysis="dynamic" end_time="0.1" dt="0.01" dt_max="0.01"/>
  <output fields="displacement,fiber_stretch,fiber_stress,activation" times="0.05"/>
</cosim_problem>)", "muscle.xml", "");
  const Model& m = p.model;
  EXPECT_EQ(p.options.analysis, Analysis::kDynamic);
  ASSERT_EQ(m.activations.size(), 1u);
  EXPECT_DOUBLE_EQ(m.activations[0].scale, 0.8);
  EXPECT_EQ(m.curves[0].interpolation, LoadCurve::Interpolation::kSmooth);
  ASSERT_EQ(m.mesh.element_fiber.size(), static_cast<size_t>(m.mesh.NumElements()));
  EXPECT_EQ(m.mesh.element_fiber[0], Eigen::Vector3d::UnitZ());
  bool active = false;
  for (const IsochoricPart& part : m.materials[0].parts)
    if (const auto* a = std::get_if<ActiveFiber>(&part)) active = a->law.tau_max == 0.25;
  EXPECT_TRUE(active);
  ASSERT_EQ(p.options.step.must_points.size(), 1u);
  EXPECT_DOUBLE_EQ(p.options.step.must_points[0], 0.05);
}

TEST(CosimProblemTest, PresetOgdenConventionIsRead) {
  const Problem p = ParseCosimProblem(R"(<cosim_problem version="1">
  <generate type="box" nx="1" ny="1" nz="1" lx="1" ly="1" lz="1"/>
  <materials><material name="t" preset="tendon" ogden_convention="febio"/></materials>
  <fibers uniform="0 0 1"/>
  <step end_time="1" dt="1"/>
</cosim_problem>)", "t.xml", "");
  const Ogden& o = std::get<Ogden>(p.model.materials[0].parts[0]);
  // FEBio c_i = mu_classic alpha_i: mu_classic = c_i / m_i.
  EXPECT_DOUBLE_EQ(o.mu[1], 0.3846 / -2.0);
  EXPECT_NEAR(InitialShearModulus(p.model.materials[0]), 0.5 * (0.1522 + 0.3846 + 0.376 - 2e-3), 1e-12);
}

// ----------------------------------------------------------------- errors

const char* kGood = R"(<cosim_problem version="1">
  <generate type="box" nx="1" ny="1" nz="1" lx="1" ly="1" lz="1"/>
  <materials>
    <material name="m"><neo_hookean mu="1"/><volumetric K="100"/></material>
  </materials>
  <load_curves><curve name="ramp">0,0; 1,1</curve></load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="xyz"/>
    <prescribed node_set="xmax" dof="x" scale="0.1" curve="ramp"/>
  </boundary>
  <step end_time="1" dt="0.5"/>
</cosim_problem>
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The error message of parsing `text` ("" if it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParseCosimProblem(text, "test.xml", "");
  } catch (const ProblemError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("(not a ProblemError) ") + e.what();
  }
  return "";
}

TEST(CosimProblemErrorTest, TheReferenceInputParses) { EXPECT_EQ(ErrorOf(kGood), ""); }

TEST(CosimProblemTest, SolverPolicyIsReadFromStepAndLinearSolver) {
  const Problem p = ParseCosimProblem(
      Replace(kGood, "<step end_time=\"1\" dt=\"0.5\"/>",
              "<step end_time=\"1\" dt=\"0.5\" method=\"bfgs\" predictor=\"extrapolate\" max_updates=\"7\" "
              "energy_tol=\"0.01\" residual_tol=\"0\" reuse_factorization=\"false\"/>\n"
              "  <linear_solver backend=\"cholmod\" ordering=\"metis\"/>"),
      "test.xml", "");
  const SolverOptions& o = p.options;
  EXPECT_EQ(o.newton.method, NonlinearMethod::kBfgs);
  EXPECT_EQ(o.newton.predictor, Predictor::kExtrapolate);
  EXPECT_EQ(o.newton.max_updates, 7);
  EXPECT_DOUBLE_EQ(o.newton.tol.energy_tol, 0.01);
  EXPECT_DOUBLE_EQ(o.newton.tol.residual_tol, 0.0);
  EXPECT_FALSE(o.newton.reuse_across_steps);
  EXPECT_EQ(o.linear.ordering, "metis");
}

TEST(CosimProblemErrorTest, BadSolverPolicyNamesTheLineAndTheValue) {
  std::string e = ErrorOf(Replace(kGood, "<step end_time=\"1\" dt=\"0.5\"/>",
                                  "<step end_time=\"1\" dt=\"0.5\" method=\"lbfgs\"/>"));
  EXPECT_NE(e.find("test.xml:"), std::string::npos) << e;
  EXPECT_NE(e.find("'lbfgs'"), std::string::npos) << e;
  e = ErrorOf(Replace(kGood, "<step end_time=\"1\" dt=\"0.5\"/>",
                      "<step end_time=\"1\" dt=\"0.5\" residual_tol=\"0\"/>"));
  EXPECT_NE(e.find("residual_tol and energy_tol"), std::string::npos) << e;
  e = ErrorOf(Replace(kGood, "<step end_time=\"1\" dt=\"0.5\"/>",
                      "<step end_time=\"1\" dt=\"0.5\"/><linear_solver ordering=\"rcm\"/>"));
  EXPECT_NE(e.find("'rcm'"), std::string::npos) << e;
}

TEST(CosimProblemTest, FacetSetFromCornerNodesMatchesTheBoxSet) {
  // The box x = 1 of a 1x1x1 box: the 4 corner nodes with x = 1 give the same 2 facets as the box rule.
  const std::string gen = R"(<generate type="box" nx="1" ny="1" nz="1" lx="1" ly="1" lz="1"/>)";
  const std::string with_sets = R"(<generate type="box" nx="1" ny="1" nz="1" lx="1" ly="1" lz="1">
    <facet_set name="by_box" box="0.9 -1 -1 1.1 2 2"/>
    <facet_set name="by_nodes" nodes="NODES"/>
  </generate>)";
  const Problem base = ParseCosimProblem(kGood, "test.xml", "");
  std::string ids;
  // Sets are read on the mesh as generated (Tet4, 8 nodes), before the Tet10 upgrade
  // appends the mid-edge nodes, so corner indices are the same in both.
  for (int n = 0; n < 8; ++n)
    if (base.model.mesh.nodes[n].x() > 0.99) ids += std::to_string(n) + " ";
  const Problem p = ParseCosimProblem(Replace(kGood, gen, Replace(with_sets, "NODES", ids)), "test.xml", "");
  const auto& a = p.model.mesh.facet_sets.at("by_box");
  const auto& b = p.model.mesh.facet_sets.at("by_nodes");
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].nodes, b[i].nodes);
  EXPECT_NE(ErrorOf(Replace(kGood, gen, Replace(with_sets, "NODES", "0"))).find("no boundary facet has all its corners"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, gen, Replace(with_sets, "NODES", "99999"))).find("outside"), std::string::npos);
}

TEST(CosimProblemErrorTest, BadOgdenConventionOnAPresetIsNamed) {
  const std::string e = ErrorOf(Replace(kGood, "<material name=\"m\"><neo_hookean mu=\"1\"/><volumetric K=\"100\"/></material>",
                                        "<material name=\"m\" preset=\"muscle\" ogden_convention=\"ansys\"/>"));
  EXPECT_NE(e.find("test.xml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("'ansys' is not classic, abaqus or febio"), std::string::npos) << e;
  const std::string e2 = ErrorOf(Replace(kGood, "<material name=\"m\">", "<material name=\"m\" ogden_convention=\"febio\">"));
  EXPECT_NE(e2.find("only applies to preset"), std::string::npos) << e2;
}

TEST(CosimProblemTest, ForceVelocityIsReadOntoTheActiveFibre) {
  const std::string mat = "<material name=\"m\"><neo_hookean mu=\"1\"/><volumetric K=\"100\"/></material>";
  const std::string good = Replace(kGood, "</materials>", "</materials><fibers uniform=\"0 0 1\"/>");
  const Problem p = ParseCosimProblem(
      Replace(good, mat,
              "<material name=\"m\" preset=\"muscle\"><force_velocity v_max=\"8\" eccentric_max=\"1.8\"/></material>"),
      "test.xml", "");
  bool found = false;
  for (const auto& part : p.model.materials[0].parts)
    if (const auto* a = std::get_if<ActiveFiber>(&part)) {
      found = true;
      EXPECT_TRUE(a->force_velocity.enabled);
      EXPECT_DOUBLE_EQ(a->force_velocity.v_max, 8.0);
      EXPECT_DOUBLE_EQ(a->force_velocity.curvature, 0.25);  // default
      EXPECT_DOUBLE_EQ(a->force_velocity.eccentric_max, 1.8);
    }
  EXPECT_TRUE(found);
  EXPECT_TRUE(IsRateDependent(p.model.materials[0]));
  EXPECT_FALSE(IsRateDependent(ParseCosimProblem(kGood, "test.xml", "").model.materials[0]));
  // Errors: no active part to act on, a bad value, two of them.
  std::string e = ErrorOf(Replace(good, mat,
                                  "<material name=\"m\"><neo_hookean mu=\"1\"/><volumetric K=\"100\"/>"
                                  "<force_velocity/></material>"));
  EXPECT_NE(e.find("test.xml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("no active fibre part"), std::string::npos) << e;
  e = ErrorOf(Replace(good, mat, "<material name=\"m\" preset=\"muscle\"><force_velocity v_max=\"-1\"/></material>"));
  EXPECT_NE(e.find("v_max"), std::string::npos) << e;
  e = ErrorOf(Replace(good, mat,
                      "<material name=\"m\" preset=\"muscle\"><force_velocity/><force_velocity/></material>"));
  EXPECT_NE(e.find("two <force_velocity>"), std::string::npos) << e;
}

TEST(CosimProblemErrorTest, UnknownMaterialNamesTheLineAndTheName) {
  const std::string t = Replace(
      kGood, "  <load_curves>",
      "  <regions><region name=\"solid\" material=\"muscel\"/></regions>\n  <load_curves>");
  const std::string e = ErrorOf(t);
  EXPECT_NE(e.find("test.xml:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("'muscel'"), std::string::npos) << e;
  EXPECT_NE(e.find("have: m"), std::string::npos) << e;
}

TEST(CosimProblemErrorTest, MissingNodeSetNamesTheLineAndTheSets) {
  const std::string e = ErrorOf(Replace(kGood, "node_set=\"xmin\"", "node_set=\"xmn\""));
  EXPECT_NE(e.find("test.xml:8:"), std::string::npos) << e;
  EXPECT_NE(e.find("node set 'xmn' is not in the mesh"), std::string::npos) << e;
  EXPECT_NE(e.find("xmax"), std::string::npos) << e;
}

TEST(CosimProblemErrorTest, MalformedNumberNamesTheAttributeAndValue) {
  const std::string e = ErrorOf(Replace(kGood, "scale=\"0.1\"", "scale=\"0.1x\""));
  EXPECT_NE(e.find("test.xml:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("'scale'"), std::string::npos) << e;
  EXPECT_NE(e.find("'0.1x' is not a number"), std::string::npos) << e;
}

TEST(CosimProblemErrorTest, NanIsRejected) {
  const std::string e = ErrorOf(Replace(kGood, "mu=\"1\"", "mu=\"nan\""));
  EXPECT_NE(e.find("test.xml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("'mu'"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  const std::string e2 = ErrorOf(Replace(kGood, "0,0; 1,1", "0,0; 1,inf"));
  EXPECT_NE(e2.find("test.xml:6:"), std::string::npos) << e2;
}

TEST(CosimProblemErrorTest, UnknownAttributeIsAnError) {
  const std::string e = ErrorOf(Replace(kGood, "dof=\"x\"", "dof=\"x\" scael=\"2\""));
  EXPECT_NE(e.find("test.xml:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown attribute 'scael'"), std::string::npos) << e;
}

TEST(CosimProblemErrorTest, UnknownCurveAndUnknownElementAreErrors) {
  const std::string e = ErrorOf(Replace(kGood, "curve=\"ramp\"", "curve=\"rmp\""));
  EXPECT_NE(e.find("test.xml:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("load curve 'rmp' is not defined"), std::string::npos) << e;
  const std::string e2 = ErrorOf(Replace(kGood, "<fixed ", "<fixd "));
  EXPECT_NE(e2.find("test.xml:8:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("<fixd>"), std::string::npos) << e2;
}

TEST(CosimProblemErrorTest, MalformedXmlNamesTheLine) {
  const std::string e = ErrorOf(Replace(kGood, "<step end_time=\"1\" dt=\"0.5\"/>", "<step end_time=\"1\""));
  EXPECT_NE(e.find("test.xml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed XML"), std::string::npos) << e;
}

TEST(CosimProblemErrorTest, FiberMaterialWithoutFibersIsAnError) {
  const std::string e = ErrorOf(
      Replace(kGood, "<neo_hookean mu=\"1\"/>", "<neo_hookean mu=\"1\"/><hgo_fiber k1=\"1\" k2=\"1\"/>"));
  EXPECT_NE(e.find("test.xml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("fiber"), std::string::npos) << e;
  const std::string ok = Replace(
      Replace(kGood, "<neo_hookean mu=\"1\"/>", "<neo_hookean mu=\"1\"/><hgo_fiber k1=\"1\" k2=\"1\"/>"),
      "  <load_curves>", "  <fibers uniform=\"0 0 2\"/>\n  <load_curves>");
  EXPECT_EQ(ErrorOf(ok), "");
}

TEST(CosimProblemErrorTest, UnknownProblemExtensionIsAnError) {
  EXPECT_THROW(ReadProblem("problem.json"), ProblemError);
  EXPECT_THROW(ReadProblem(kExamples + "does_not_exist.xml"), ProblemError);
}

}  // namespace
}  // namespace cosim::fem::io
