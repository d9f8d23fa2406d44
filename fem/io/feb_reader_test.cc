// Tests of the FEBio .feb reader: the example parses; a problem given as
// .feb solves to the same displacements as the same problem given as cosim
// XML (Tet4 and Tet10, tri3 / tri6 traction surfaces); FEBio's Ogden
// convention W = sum c_i/m_i^2 (...) gives FEBio's uniaxial stress; and
// unsupported physics is an error naming the line.
#include "fem/io/feb_reader.h"

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fem/io/problem.h"
#include "fem/mesh_gen.h"
#include "fem/solver.h"

namespace cosim::fem::io {
namespace {

const std::string kExamples = std::string(COSIM_SOURCE_DIR) + "/examples/";

// A .feb file (4.0) for `mesh` (node / element ids 1-based, in order), with
// node sets and facet sets (as Surfaces) of the mesh, and the given material,
// boundary and loads sections.
std::string WriteFeb(const Mesh& mesh, const std::string& material, const std::string& boundary,
                     const std::string& loads, int steps, double dt) {
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n<febio_spec version=\"4.0\">\n<Module type=\"solid\"/>\n"
    << "<Control><analysis>STATIC</analysis><time_steps>" << steps << "</time_steps><step_size>"
    << dt << "</step_size></Control>\n<Material>" << material << "</Material>\n<Mesh>\n<Nodes>\n";
  for (int n = 0; n < mesh.NumNodes(); ++n)
    o << "<node id=\"" << n + 1 << "\">" << mesh.nodes[n].x() << "," << mesh.nodes[n].y() << ","
      << mesh.nodes[n].z() << "</node>\n";
  o << "</Nodes>\n<Elements type=\"" << (mesh.element_type == ElementType::kTet4 ? "tet4" : "tet10")
    << "\" name=\"solid\">\n";
  for (int e = 0; e < mesh.NumElements(); ++e) {
    o << "<elem id=\"" << e + 1 << "\">";
    const auto el = mesh.Element(e);
    for (size_t a = 0; a < el.size(); ++a) o << (a ? "," : "") << el[a] + 1;
    o << "</elem>\n";
  }
  o << "</Elements>\n";
  for (const auto& [name, set] : mesh.node_sets) {
    o << "<NodeSet name=\"ns_" << name << "\">";
    for (size_t i = 0; i < set.size(); ++i) o << (i ? "," : "") << set[i] + 1;
    o << "</NodeSet>\n";
  }
  for (const auto& [name, facets] : mesh.facet_sets) {
    o << "<Surface name=\"" << name << "\">\n";
    int id = 1;
    for (const Facet& f : facets) {
      o << "<" << (f.num_nodes == 3 ? "tri3" : "tri6") << " id=\"" << id++ << "\">";
      for (int k = 0; k < f.num_nodes; ++k) o << (k ? "," : "") << f.nodes[k] + 1;
      o << "</" << (f.num_nodes == 3 ? "tri3" : "tri6") << ">\n";
    }
    o << "</Surface>\n";
  }
  o << "</Mesh>\n<MeshDomains><SolidDomain name=\"solid\" mat=\"mat\"/></MeshDomains>\n"
    << "<Boundary>" << boundary << "</Boundary>\n<Loads>" << loads << "</Loads>\n"
    << "<LoadData><load_controller id=\"1\" type=\"loadcurve\"><interpolate>LINEAR</interpolate>"
    << "<points><pt>0,0</pt><pt>1,1</pt></points></load_controller></LoadData>\n"
    << "</febio_spec>\n";
  return o.str();
}

Eigen::VectorXd Solve(const Problem& p) {
  Solver solver(p.model, p.options);
  State s = State::Zero(p.model);
  const RunResult r = solver.Run(&s);
  EXPECT_TRUE(r.completed) << r.reason;
  return s.u;
}

// The same clamped block under a shear traction on xmax and a nodal load, as
// .feb (Mooney-Rivlin c1, c2, k) and as cosim XML, on the same mesh.
void ExpectFebEqualsXml(bool tet10) {
  const char* xml = R"(<cosim_problem version="1">
  <generate type="box" nx="2" ny="1" nz="1" lx="2" ly="1" lz="1"/>
  <element formulation="%s"/>
  <materials><material name="mat"><mooney_rivlin c1="0.3" c2="0.1"/><volumetric K="5" form="log"/></material></materials>
  <load_curves><curve name="lc">0,0; 1,1</curve></load_curves>
  <boundary>
    <fixed node_set="xmin" dofs="xyz"/>
    <surface_load facet_set="xmax" traction="0 0.05 0.02" curve="lc"/>
    <nodal_load node_set="zmax" force="0 0 -0.01" curve="lc"/>
  </boundary>
  <step end_time="1" dt="0.5" dt_max="0.5"/>
</cosim_problem>)";
  char buf[2048];
  std::snprintf(buf, sizeof buf, xml, tet10 ? "tet10" : "tet4");
  const Problem px = ParseCosimProblem(buf, "block.xml", "");
  if (!tet10) {
    EXPECT_FALSE(px.warnings.empty());  // the Tet4 locking warning
  }
  Mesh mesh = px.model.mesh;
  const std::string mat =
      "<material id=\"1\" name=\"mat\" type=\"Mooney-Rivlin\"><c1>0.3</c1><c2>0.1</c2><k>5</k>"
      "</material>";
  const std::string bc =
      "<bc node_set=\"ns_xmin\" type=\"zero displacement\"><x_dof>1</x_dof><y_dof>1</y_dof>"
      "<z_dof>1</z_dof></bc>";
  const std::string loads =
      "<surface_load surface=\"xmax\" type=\"traction\"><linear>1</linear><scale lc=\"1\">1</scale>"
      "<traction>0,0.05,0.02</traction></surface_load>"
      "<nodal_load node_set=\"ns_zmax\" type=\"nodal_force\"><value lc=\"1\">0,0,-0.01</value>"
      "</nodal_load>";
  const Problem pf = ParseFeb(WriteFeb(mesh, mat, bc, loads, 2, 0.5), "block.feb");
  ASSERT_EQ(pf.model.mesh.NumNodes(), mesh.NumNodes());
  ASSERT_EQ(pf.model.mesh.element_type, mesh.element_type);
  const Eigen::VectorXd ux = Solve(px), uf = Solve(pf);
  ASSERT_EQ(ux.size(), uf.size());
  EXPECT_GT(ux.norm(), 1e-3);  // it did deform
  EXPECT_LT((ux - uf).norm(), 1e-10 * ux.norm()) << "max diff " << (ux - uf).cwiseAbs().maxCoeff();
}

TEST(FebReaderTest, Tet4FebSolvesLikeTheEquivalentXml) { ExpectFebEqualsXml(false); }
TEST(FebReaderTest, Tet10FebSolvesLikeTheEquivalentXml) { ExpectFebEqualsXml(true); }

TEST(FebReaderTest, UniaxialExampleMatchesTheXmlExample) {
  const Problem pf = ReadProblem(kExamples + "uniaxial_block.feb");
  EXPECT_EQ(pf.model.mesh.element_type, ElementType::kTet10);
  EXPECT_EQ(pf.log_records.size(), 3u);
  EXPECT_EQ(pf.logfile, "uniaxial_block.log");
  EXPECT_DOUBLE_EQ(pf.options.step.end_time, 1.0);
  EXPECT_DOUBLE_EQ(pf.options.step.dt_max, 0.1);
  EXPECT_DOUBLE_EQ(pf.options.step.dt_min, 1e-4);
  const Problem px = ReadProblem(kExamples + "uniaxial_block.xml");
  Solver sf(pf.model, pf.options), sx(px.model, px.options);
  State uf = State::Zero(pf.model), ux = State::Zero(px.model);
  ASSERT_TRUE(sf.Run(&uf).completed);
  ASSERT_TRUE(sx.Run(&ux).completed);
  const double ff = sf.ReactionOn("xmax", uf).force.x(), fx = sx.ReactionOn("xmax", ux).force.x();
  EXPECT_NEAR(ff, fx, 1e-9 * fx);
}

// FEBio "Ogden" (uncoupled): W = sum c_i/m_i^2 (lbar1^m_i + lbar2^m_i + lbar3^m_i - 3) + U(J).
// Homogeneous uniaxial stress, F = diag(l, t, t), lbar = J^(-1/3) (l, t, t):
//   J sigma_1 = sum (c_i/m_i) (lbar1^m_i - lbar2^m_i)                 (exact, any K)
//   with sigma_2 = 0 <=> K ln J = sum (c_i/m_i) (lbar1^m_i - lbar2^m_i)/3;
// incompressible limit: sigma = sum (c_i/m_i) (l^m_i - l^(-m_i/2)).
TEST(FebReaderTest, OgdenFebioParametersGiveFebioUniaxialStress) {
  const std::vector<double> c = {0.4, 0.1}, m = {4.0, -2.0};
  const double k = 2000.0, l = 1.3;
  Mesh mesh = MakeBox(1, 1, 1, 1, 1, 1);
  const std::string mat =
      "<material id=\"1\" name=\"mat\" type=\"Ogden\"><c1>0.4</c1><m1>4</m1><c2>0.1</c2>"
      "<m2>-2</m2><k>2000</k></material>";
  const std::string bc =
      "<bc node_set=\"ns_xmin\" type=\"zero displacement\"><x_dof>1</x_dof><y_dof>0</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_ymin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>1</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_zmin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>0</y_dof><z_dof>1</z_dof></bc>"
      "<bc node_set=\"ns_xmax\" type=\"prescribed displacement\"><dof>x</dof><value lc=\"1\">0.3</value>"
      "<relative>0</relative></bc>";
  mesh.facet_sets.clear();
  const Problem p = ParseFeb(WriteFeb(mesh, mat, bc, "", 4, 0.25), "ogden.feb");
  ASSERT_EQ(p.model.materials.size(), 1u);
  const Ogden& og = std::get<Ogden>(p.model.materials[0].parts[0]);
  EXPECT_DOUBLE_EQ(og.mu[0], 0.4 / 4.0);  // classic mu_i = c_i / m_i
  EXPECT_DOUBLE_EQ(og.alpha[1], -2.0);
  EXPECT_EQ(p.model.materials[0].volumetric.form, Volumetric::Form::kLogSquared);

  Solver solver(p.model, p.options);
  State s = State::Zero(p.model);
  ASSERT_TRUE(solver.Run(&s).completed);
  // Current lateral stretch from the corner (1,1,1); axial Cauchy stress from the reaction.
  int corner = -1;
  for (int n = 0; n < mesh.NumNodes(); ++n)
    if ((mesh.nodes[n] - Eigen::Vector3d(1, 1, 1)).norm() < 1e-12) corner = n;
  const double t = 1 + s.u(3 * corner + 1);
  const double sigma = solver.ReactionOn("ns_xmax", s).force.x() / (t * t);

  // Exact closed form for this K: solve sigma_2 = 0 for t by bisection.
  auto dev = [&](double tt) {
    const double J = l * tt * tt, s13 = std::cbrt(J);
    double d = 0;
    for (size_t i = 0; i < c.size(); ++i)
      d += c[i] / m[i] * (std::pow(l / s13, m[i]) - std::pow(tt / s13, m[i]));
    return d;
  };
  auto g = [&](double tt) { return k * std::log(l * tt * tt) - dev(tt) / 3; };
  double a = 0.5, b = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (a + b);
    if ((g(a) < 0) == (g(mid) < 0)) a = mid;
    else b = mid;
  }
  const double t_exact = 0.5 * (a + b);
  const double sigma_exact = dev(t_exact) / (l * t_exact * t_exact);
  EXPECT_NEAR(t, t_exact, 1e-9);
  EXPECT_NEAR(sigma, sigma_exact, 1e-8 * sigma_exact);
  double sigma_incomp = 0;
  for (size_t i = 0; i < c.size(); ++i)
    sigma_incomp += c[i] / m[i] * (std::pow(l, m[i]) - std::pow(l, -m[i] / 2));
  // K / mu0 = 8000: the incompressible limit agrees to ~sigma/K.
  EXPECT_NEAR(sigma, sigma_incomp, 2e-3 * sigma_incomp);
}

// A homogeneous uniaxial stretch l along x of the unit cube (symmetry planes
// xmin, ymin, zmin; xmax prescribed in 4 steps) of the uncoupled FEBio
// material `mat` (K/2 (ln J)^2). F = diag(l, t, t), J = l t^2,
// Bbar = J^-2/3 diag(l^2, t^2, t^2) =: diag(b1, b2, b2), I1 = b1 + 2 b2. FEBio's
// spatial deviatoric stress (FEUncoupledMaterial: T = (W1 + W2 I1) Bbar - W2 Bbar^2,
// sigma = 2/J dev T; fiber along x: dev(sn(lbar)/J e1 (x) e1), lbar = J^-1/3 l)
// gives sigma11 - sigma22 =
//   D(t) = 2/J [(W1 + W2 I1)(b1 - b2) - W2 (b1^2 - b2^2)] + sn(lbar)/J,
// the traction-free sides sigma22 = 0 fix p = K ln J / J = D/3, and sigma11 = D.
// Returns the cosim solution's sigma11 (reaction / current area) and lateral
// stretch, and checks both against that closed form solved by bisection in t.
void ExpectUniaxialFebMatchesClosedForm(const std::string& mat, const std::function<double(double)>& w1,
                                        double w2, const std::function<double(double)>& sn, double K,
                                        double l) {
  Mesh mesh = MakeBox(1, 1, 1, 1, 1, 1);
  mesh.facet_sets.clear();
  std::ostringstream disp;
  disp.precision(17);
  disp << l - 1;
  const std::string bc =
      "<bc node_set=\"ns_xmin\" type=\"zero displacement\"><x_dof>1</x_dof><y_dof>0</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_ymin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>1</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_zmin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>0</y_dof><z_dof>1</z_dof></bc>"
      "<bc node_set=\"ns_xmax\" type=\"prescribed displacement\"><dof>x</dof><value lc=\"1\">" + disp.str() +
      "</value><relative>0</relative></bc>";
  const Problem p = ParseFeb(WriteFeb(mesh, mat, bc, "", 4, 0.25), "uniaxial.feb");
  Solver solver(p.model, p.options);
  State s = State::Zero(p.model);
  ASSERT_TRUE(solver.Run(&s).completed);
  int corner = -1;
  for (int n = 0; n < mesh.NumNodes(); ++n)
    if ((mesh.nodes[n] - Eigen::Vector3d(1, 1, 1)).norm() < 1e-12) corner = n;
  ASSERT_GE(corner, 0);
  EXPECT_NEAR(s.u(3 * corner), l - 1, 1e-12);
  const double t = 1 + s.u(3 * corner + 1);
  const double sigma = solver.ReactionOn("ns_xmax", s).force.x() / (t * t);

  auto D = [&](double tt) {
    const double J = l * tt * tt, j23 = std::pow(J, -2.0 / 3.0);
    const double b1 = j23 * l * l, b2 = j23 * tt * tt, I1 = b1 + 2 * b2;
    return 2 / J * ((w1(I1) + w2 * I1) * (b1 - b2) - w2 * (b1 * b1 - b2 * b2)) + sn(l / std::cbrt(J)) / J;
  };
  auto g = [&](double tt) { const double J = l * tt * tt; return K * std::log(J) / J - D(tt) / 3; };
  double a = 0.5, b = 1.0;
  ASSERT_NE(g(a) < 0, g(b) < 0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (a + b);
    if ((g(a) < 0) == (g(mid) < 0)) a = mid;
    else b = mid;
  }
  const double t_exact = 0.5 * (a + b);
  EXPECT_NEAR(t, t_exact, 1e-9);
  EXPECT_NEAR(sigma, D(t_exact), 1e-8 * D(t_exact));
}

TEST(FebReaderTest, VerondaWestmannUniaxialMatchesFebiosClosedForm) {
  const double c1 = 0.1, c2 = 2.0, K = 100;
  const std::string mat =
      "<material id=\"1\" name=\"mat\" type=\"Veronda-Westmann\"><c1>0.1</c1><c2>2</c2><k>100</k></material>";
  ExpectUniaxialFebMatchesClosedForm(mat, [&](double I1) { return c1 * c2 * std::exp(c2 * (I1 - 3)); },
                                     -0.5 * c1 * c2, [](double) { return 0.0; }, K, 1.3);
}

// Stretch 1.3 along the fiber: through the toe (lbar < lam_max = 1.12) into
// the linear part. sn as FEBio's FEFiberExpLinearUC::DevFiberStress.
TEST(FebReaderTest, TransIsoMooneyRivlinUniaxialAlongTheFiberMatchesFebiosClosedForm) {
  const double c1 = 0.1, c2 = 0.02, c3 = 0.02, c4 = 15, c5 = 3, lm = 1.12, K = 100;
  const std::string mat =
      "<material id=\"1\" name=\"mat\" type=\"trans iso Mooney-Rivlin\"><c1>0.1</c1><c2>0.02</c2>"
      "<c3>0.02</c3><c4>15</c4><c5>3</c5><lam_max>1.12</lam_max><fiber type=\"vector\">2,0,0</fiber>"
      "<k>100</k></material>";
  auto sn = [&](double lam) {
    if (lam < 1) return 0.0;
    if (lam < lm) return c3 * (std::exp(c4 * (lam - 1)) - 1);
    return c5 * lam + c3 * (std::exp(c4 * (lm - 1)) - 1) - c5 * lm;
  };
  ExpectUniaxialFebMatchesClosedForm(mat, [&](double) { return c1; }, c2, sn, K, 1.3);
}

// Coupled laws, compressible uniaxial stress on the plain displacement element
// (Tet4 and Tet10), against the closed forms of fem/material_test.cc: the
// nominal stress (reaction per reference area) is
//   neo-Hookean: mu (l^2 - t^2) / l,  mu (t^2 - 1) + lambda ln(l t^2) = 0;
//   isotropic elastic (SVK): E (l^2 - 1)/2 l (Young's modulus times the Green strain, times l),
//     t^2 = 1 - v (l^2 - 1).
void ExpectCoupledUniaxial(const std::string& type, bool tet10, double l) {
  const double E = 2.0, v = 0.3, mu = E / (2 * (1 + v)), lambda = v * E / ((1 + v) * (1 - 2 * v));
  Mesh mesh = MakeBox(2, 1, 1, 1, 1, 1);
  if (tet10) mesh = UpgradeToTet10(mesh);
  mesh.facet_sets.clear();
  std::ostringstream disp;
  disp.precision(17);
  disp << l - 1;
  const std::string bc =
      "<bc node_set=\"ns_xmin\" type=\"zero displacement\"><x_dof>1</x_dof><y_dof>0</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_ymin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>1</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_zmin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>0</y_dof><z_dof>1</z_dof></bc>"
      "<bc node_set=\"ns_xmax\" type=\"prescribed displacement\"><dof>x</dof><value lc=\"1\">" + disp.str() +
      "</value><relative>0</relative></bc>";
  const std::string mat = "<material id=\"1\" name=\"mat\" type=\"" + type + "\"><E>2</E><v>0.3</v></material>";
  const Problem p = ParseFeb(WriteFeb(mesh, mat, bc, "", 5, 0.2), "coupled.feb");
  Solver solver(p.model, p.options);
  State s = State::Zero(p.model);
  ASSERT_TRUE(solver.Run(&s).completed) << type;
  int corner = -1;
  for (int n = 0; n < mesh.NumNodes(); ++n)
    if ((mesh.nodes[n] - Eigen::Vector3d(1, 1, 1)).norm() < 1e-12) corner = n;
  ASSERT_GE(corner, 0);
  const double t = 1 + s.u(3 * corner + 1);
  const double nominal = solver.ReactionOn("ns_xmax", s).force.x();  // reference area 1
  double t_exact, nominal_exact;
  if (type == "neo-Hookean") {
    auto g = [&](double tt) { return mu * (tt * tt - 1) + lambda * std::log(l * tt * tt); };
    double a = 0.3, b = 1.5;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (a + b);
      if ((g(a) < 0) == (g(mid) < 0)) a = mid;
      else b = mid;
    }
    t_exact = 0.5 * (a + b);
    nominal_exact = mu * (l * l - t_exact * t_exact) / l;
  } else {
    t_exact = std::sqrt(1 - v * (l * l - 1));
    nominal_exact = E * (l * l - 1) / 2 * l;
  }
  EXPECT_NEAR(t, t_exact, 1e-9) << type;
  EXPECT_NEAR(nominal, nominal_exact, 1e-8 * std::abs(nominal_exact)) << type;
  // Every node on the exact homogeneous field (no mean-dilatation split to disturb it).
  double worst = 0;
  for (int n = 0; n < mesh.NumNodes(); ++n) {
    const Eigen::Vector3d X = mesh.nodes[n];
    const Eigen::Vector3d u_exact((l - 1) * X.x(), (t_exact - 1) * X.y(), (t_exact - 1) * X.z());
    worst = std::max(worst, (s.u.segment<3>(3 * n) - u_exact).norm());
  }
  EXPECT_LT(worst, 1e-9) << type;
}

TEST(FebReaderTest, CoupledNeoHookeanUniaxialMatchesTheClosedForm) {
  ExpectCoupledUniaxial("neo-Hookean", false, 1.4);
  ExpectCoupledUniaxial("neo-Hookean", true, 0.7);
}

TEST(FebReaderTest, IsotropicElasticUniaxialMatchesTheClosedForm) {
  ExpectCoupledUniaxial("isotropic elastic", false, 1.25);
  ExpectCoupledUniaxial("isotropic elastic", true, 0.8);
}

// <linear>1</linear>: FEBio's traction times the REFERENCE area, so the nominal
// stress of a uniaxial bar is the traction itself. Coupled neo-Hookean (E = 2,
// v = 0.3): the solved stretches satisfy mu (l^2 - t^2)/l = traction and
// mu (t^2 - 1) + lambda ln(l t^2) = 0 (per current area the first would be
// traction * t^2, 15 % less here).
TEST(FebReaderTest, LinearTractionIsPerReferenceArea) {
  const double E = 2.0, v = 0.3, mu = E / (2 * (1 + v)), lambda = v * E / ((1 + v) * (1 - 2 * v)), P = 0.5;
  Mesh mesh = MakeBox(2, 1, 1, 1, 1, 1);
  const std::string bc =
      "<bc node_set=\"ns_xmin\" type=\"zero displacement\"><x_dof>1</x_dof><y_dof>0</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_ymin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>1</y_dof><z_dof>0</z_dof></bc>"
      "<bc node_set=\"ns_zmin\" type=\"zero displacement\"><x_dof>0</x_dof><y_dof>0</y_dof><z_dof>1</z_dof></bc>";
  const std::string loads =
      "<surface_load surface=\"xmax\" type=\"traction\"><scale lc=\"1\">1</scale><traction>0.5,0,0</traction>"
      "<linear>1</linear></surface_load>";
  const std::string mat = "<material id=\"1\" name=\"mat\" type=\"neo-Hookean\"><E>2</E><v>0.3</v></material>";
  const Problem p = ParseFeb(WriteFeb(mesh, mat, bc, loads, 5, 0.2), "traction.feb");
  Solver solver(p.model, p.options);
  State s = State::Zero(p.model);
  ASSERT_TRUE(solver.Run(&s).completed);
  int corner = -1;
  for (int n = 0; n < mesh.NumNodes(); ++n)
    if ((mesh.nodes[n] - Eigen::Vector3d(1, 1, 1)).norm() < 1e-12) corner = n;
  ASSERT_GE(corner, 0);
  const double l = 1 + s.u(3 * corner), t = 1 + s.u(3 * corner + 1);
  EXPECT_GT(l, 1.2);
  EXPECT_NEAR(mu * (l * l - t * t) / l, P, 1e-8);
  EXPECT_NEAR(mu * (t * t - 1) + lambda * std::log(l * t * t), 0, 1e-8);
}

// ----------------------------------------------------------------- errors

std::string FebError(const std::string& text) {
  try {
    ParseFeb(text, "bad.feb");
  } catch (const ProblemError& e) {
    return e.what();
  }
  return "";
}

const char* kSmall = R"(<febio_spec version="4.0">
<Material><material id="1" name="m" type="Mooney-Rivlin"><c1>1</c1><k>10</k></material></Material>
<Mesh>
<Nodes><node id="1">0,0,0</node><node id="2">1,0,0</node><node id="3">0,1,0</node><node id="4">0,0,1</node></Nodes>
<Elements type="tet4" name="p"><elem id="1">1,2,3,4</elem></Elements>
<NodeSet name="base">1,2,3</NodeSet>
<Surface name="top"><tri3 id="1">2,3,4</tri3></Surface>
</Mesh>
<MeshDomains><SolidDomain name="p" mat="m"/></MeshDomains>
<Boundary><bc node_set="base" type="zero displacement"><x_dof>1</x_dof><y_dof>1</y_dof><z_dof>1</z_dof></bc></Boundary>
</febio_spec>
)";

std::string Sub(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(FebReaderErrorTest, TheSmallReferenceParses) {
  EXPECT_EQ(FebError(kSmall), "");
  const Problem p = ParseFeb(kSmall, "small.feb");
  EXPECT_EQ(p.model.fixed.size(), 1u);
  EXPECT_EQ(p.model.mesh.facet_sets.at("top")[0].element, 0);
}

TEST(FebReaderErrorTest, UnsupportedElementTypeIsAnErrorNotADrop) {
  const std::string e = FebError(Sub(kSmall, "<Elements type=\"tet4\"", "<Elements type=\"hex8\""));
  EXPECT_NE(e.find("bad.feb:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("'hex8' is not supported"), std::string::npos) << e;
}

TEST(FebReaderErrorTest, UnsupportedMaterialAndSectionsNameTheLine) {
  const std::string e = FebError(Sub(kSmall, "type=\"Mooney-Rivlin\"", "type=\"Holzapfel-Gasser-Ogden\""));
  EXPECT_NE(e.find("bad.feb:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("Holzapfel-Gasser-Ogden"), std::string::npos) << e;
  const std::string e2 = FebError(Sub(kSmall, "</febio_spec>",
                                      "<Contact><contact type=\"sliding-elastic\"/></Contact>\n</febio_spec>"));
  EXPECT_NE(e2.find("bad.feb:11:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("<Contact> is not supported"), std::string::npos) << e2;
}

TEST(FebReaderErrorTest, FollowerPressureIsAnErrorDeadPressureIsRead) {
  const std::string follower = Sub(kSmall, "</Boundary>",
      "</Boundary>\n<Loads><surface_load surface=\"top\" type=\"pressure\"><pressure>0.1</pressure></surface_load></Loads>");
  const std::string e = FebError(follower);
  EXPECT_NE(e.find("bad.feb:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("follower pressure"), std::string::npos) << e;
  const std::string dead = Sub(follower, "<pressure>0.1</pressure>", "<pressure>0.1</pressure><linear>1</linear>");
  EXPECT_EQ(FebError(dead), "");
}

TEST(FebReaderErrorTest, TractionPerCurrentAreaIsAnErrorLinearTractionIsRead) {
  const std::string current = Sub(kSmall, "</Boundary>",
      "</Boundary>\n<Loads><surface_load surface=\"top\" type=\"traction\"><traction>0,0,0.1</traction>"
      "</surface_load></Loads>");
  const std::string e = FebError(current);
  EXPECT_NE(e.find("bad.feb:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("traction per current area (linear = 0"), std::string::npos) << e;
  EXPECT_NE(FebError(Sub(current, "</traction>", "</traction><linear>0</linear>")).find("per current area"),
            std::string::npos);
  const Problem p = ParseFeb(Sub(current, "</traction>", "</traction><linear>1</linear>"), "t.feb");
  ASSERT_EQ(p.model.surface_loads.size(), 1u);
  EXPECT_EQ(p.model.surface_loads[0].traction, Eigen::Vector3d(0, 0, 0.1));
  // The pressure's symmetric_stiffness is read (no effect on a dead pressure), and must be a number.
  const std::string dead = Sub(kSmall, "</Boundary>",
      "</Boundary>\n<Loads><surface_load surface=\"top\" type=\"pressure\"><pressure>0.1</pressure><linear>1</linear>"
      "<symmetric_stiffness>0</symmetric_stiffness></surface_load></Loads>");
  EXPECT_EQ(FebError(dead), "");
  const std::string e2 = FebError(Sub(dead, "<symmetric_stiffness>0<", "<symmetric_stiffness>yes<"));
  EXPECT_NE(e2.find("bad.feb:11:"), std::string::npos) << e2;
}

TEST(FebReaderErrorTest, BadNumbersAndMissingSetsNameTheLine) {
  const std::string e = FebError(Sub(kSmall, "<node id=\"2\">1,0,0</node>", "<node id=\"2\">1,nan,0</node>"));
  EXPECT_NE(e.find("bad.feb:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("'nan' is not finite"), std::string::npos) << e;
  const std::string e2 = FebError(Sub(kSmall, "node_set=\"base\"", "node_set=\"bse\""));
  EXPECT_NE(e2.find("bad.feb:10:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("'bse'"), std::string::npos) << e2;
  const std::string e3 = FebError(Sub(kSmall, "<elem id=\"1\">1,2,3,4</elem>", "<elem id=\"1\">1,2,3,9</elem>"));
  EXPECT_NE(e3.find("bad.feb:5:"), std::string::npos) << e3;
  EXPECT_NE(e3.find("node 9 is not defined"), std::string::npos) << e3;
}

TEST(FebReaderErrorTest, CoupledNeoHookeanAndIsotropicElasticAreExactCoupledLaws) {
  const std::string t = Sub(kSmall, "type=\"Mooney-Rivlin\"><c1>1</c1><k>10</k>",
                            "type=\"neo-Hookean\"><E>3</E><v>0.25</v>");
  const Problem p = ParseFeb(t, "nh.feb");
  const Material& m = p.model.materials[0];
  ASSERT_EQ(m.parts.size(), 1u);
  const auto& nh = std::get<CoupledNeoHookean>(m.parts[0]);
  EXPECT_DOUBLE_EQ(nh.mu, 3 / 2.5);
  EXPECT_DOUBLE_EQ(nh.lambda, 0.25 * 3 / (1.25 * 0.5));
  EXPECT_EQ(m.volumetric.K, 0.0);  // no split: the plain displacement element
  for (const std::string& w : p.warnings) EXPECT_EQ(w.find("neo-Hookean"), std::string::npos) << w;
  const Problem q = ParseFeb(Sub(t, "neo-Hookean", "isotropic elastic"), "svk.feb");
  EXPECT_DOUBLE_EQ(std::get<StVenantKirchhoff>(q.model.materials[0].parts[0]).mu, 3 / 2.5);
  const std::string e = FebError(Sub(t, "<v>0.25</v>", "<v>0.5</v>"));
  EXPECT_NE(e.find("bad.feb:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("-1 < v < 0.5"), std::string::npos) << e;
  // Inside an uncoupled mixture a coupled law is an error (as in FEBio).
  const std::string mix = Sub(kSmall, "type=\"Mooney-Rivlin\"><c1>1</c1><k>10</k>",
                              "type=\"uncoupled solid mixture\"><solid type=\"neo-Hookean\"><E>1</E><v>0.3</v>"
                              "</solid>");
  EXPECT_NE(FebError(mix).find("'neo-Hookean' is not supported inside a mixture"), std::string::npos) << FebError(mix);
}

// <LoadData>: FEBio's interpolate / extend names (any case) and numbers map to
// the curve forms of fem/load_curve.h; the values are those of
// fem/load_curve_test.cc's hand-worked cases.
std::string WithCurve(const std::string& interpolate, const std::string& extend) {
  return Sub(kSmall, "</febio_spec>",
             "<LoadData><load_controller id=\"1\" type=\"loadcurve\"><interpolate>" + interpolate +
                 "</interpolate><extend>" + extend + "</extend>\n<points><pt>0,0</pt><pt>1,2</pt>"
                 "<pt>3,3</pt></points></load_controller></LoadData>\n</febio_spec>");
}

TEST(FebReaderTest, LoadCurveInterpolationAndExtendModes) {
  using I = LoadCurve::Interpolation;
  using E = LoadCurve::Extend;
  struct Case { std::string interpolate, extend; I i; E e; double t, v; };
  const Case cases[] = {
      {"LINEAR", "EXTRAPOLATE", I::kLinear, E::kExtrapolate, 5.0, 4.0},
      {"linear", "REPEAT", I::kLinear, E::kRepeat, 7.5, 2.25},
      {"LINEAR", "REPEAT OFFSET", I::kLinear, E::kRepeatOffset, -4.0, -3.5},
      {"0", "3", I::kLinear, E::kRepeatOffset, 3000.5, 3001.0},
      {"STEP", "CONSTANT", I::kFebioStep, E::kConstant, 0.5, 2.0},  // the next point's value
      {"step", "1", I::kFebioStep, E::kExtrapolate, 9.0, 3.0},
      // One quadratic through (0,0) (1,2) (3,3): -t^2/2 + 5t/2, above the data at its top.
      {"SMOOTH", "CONSTANT", I::kFebioSmooth, E::kConstant, 2.5, 3.125},
      {"2", "2", I::kFebioSmooth, E::kRepeat, 5.5, 3.125},
      {"SMOOTH STEP", "constant", I::kFebioSmoothStep, E::kConstant, 0.5, 1.0},
  };
  for (const Case& c : cases) {
    const Problem p = ParseFeb(WithCurve(c.interpolate, c.extend), "lc.feb");
    ASSERT_EQ(p.model.curves.size(), 1u);
    const LoadCurve& lc = p.model.curves[0];
    EXPECT_EQ(lc.interpolation, c.i) << c.interpolate;
    EXPECT_EQ(lc.extend, c.e) << c.extend;
    EXPECT_NEAR(lc(c.t), c.v, 1e-12) << c.interpolate << " " << c.extend << " t = " << c.t;
    for (const std::string& w : p.warnings) EXPECT_EQ(w.find("interpolation"), std::string::npos) << w;
  }
}

TEST(FebReaderErrorTest, UnsupportedCurveFormsNameTheLine) {
  const std::string e = FebError(WithCurve("CUBIC SPLINE", "CONSTANT"));
  EXPECT_NE(e.find("bad.feb:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("interpolate 'cubic spline' is not supported"), std::string::npos) << e;
  const std::string e2 = FebError(WithCurve("LINEAR", "MIRROR"));
  EXPECT_NE(e2.find("bad.feb:11:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("extend 'mirror'"), std::string::npos) << e2;
}

TEST(FebReaderErrorTest, TransIsoMooneyRivlinActiveContractionAndMissingFiberNameTheLine) {
  const std::string timr =
      "type=\"trans iso Mooney-Rivlin\"><c1>1</c1><c3>0.1</c3><c4>10</c4><c5>5</c5><lam_max>1.1</lam_max>"
      "<fiber type=\"vector\">1,0,0</fiber><k>10</k>\n<active_contraction type=\"active_contraction\">"
      "<ascl lc=\"1\">1</ascl><Tmax>1</Tmax></active_contraction>";
  const std::string t = Sub(kSmall, "type=\"Mooney-Rivlin\"><c1>1</c1><k>10</k>", timr);
  const std::string e = FebError(t);
  EXPECT_NE(e.find("bad.feb:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("active_contraction of a trans iso Mooney-Rivlin is not supported"), std::string::npos) << e;
  const std::string no_ac = Sub(t, "\n<active_contraction type=\"active_contraction\"><ascl lc=\"1\">1</ascl>"
                                   "<Tmax>1</Tmax></active_contraction>", "");
  EXPECT_EQ(FebError(no_ac), "");
  const std::string e2 = FebError(Sub(no_ac, "<fiber type=\"vector\">1,0,0</fiber>", ""));
  EXPECT_NE(e2.find("bad.feb:2:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("needs a <fiber>"), std::string::npos) << e2;
  const std::string e3 = FebError(Sub(no_ac, "<c4>10</c4>", "<c4>-1</c4>"));
  EXPECT_NE(e3.find("bad.feb:2:"), std::string::npos) << e3;
  EXPECT_NE(e3.find("c4"), std::string::npos) << e3;
  // FEBio Studio's form of the same fiber: the vector as the valuator's parameter.
  const Problem ps = ParseFeb(Sub(no_ac, "<fiber type=\"vector\">1,0,0</fiber>",
                                  "<fiber type=\"vector\">\n<vector>0,2,0</vector>\n</fiber>"), "timr.feb");
  EXPECT_NEAR((ps.model.mesh.element_fiber.at(0) - Eigen::Vector3d::UnitY()).norm(), 0, 1e-15);
  const std::string e5 = FebError(Sub(no_ac, "<fiber type=\"vector\">1,0,0</fiber>",
                                      "<fiber type=\"vector\">\n<vec>0,2,0</vec>\n</fiber>"));
  EXPECT_NE(e5.find("bad.feb:3:"), std::string::npos) << e5;
  EXPECT_NE(e5.find("<vector>x,y,z</vector>"), std::string::npos) << e5;
  const Problem p = ParseFeb(Sub(no_ac, "<fiber type=\"vector\">1,0,0</fiber>", "<fiber>0,0,3</fiber>"), "timr.feb");
  const Material& m = p.model.materials[0];
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<MooneyRivlin>(m.parts[0]).c1, 1.0);
  EXPECT_DOUBLE_EQ(std::get<ExpLinearFiber>(m.parts[1]).c5, 5.0);
  EXPECT_DOUBLE_EQ(std::get<ExpLinearFiber>(m.parts[1]).lam_max, 1.1);
  EXPECT_NEAR((p.model.mesh.element_fiber.at(0) - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
  const std::string e4 = FebError(Sub(kSmall, "type=\"Mooney-Rivlin\"><c1>1</c1>",
                                      "type=\"Veronda-Westmann\"><c1>1</c1><c2>0</c2>"));
  EXPECT_NE(e4.find("bad.feb:2:"), std::string::npos) << e4;
  EXPECT_NE(e4.find("c2 = 0 is invalid"), std::string::npos) << e4;
}

TEST(FebReaderTest, UncoupledMixtureMapsPartsFiberAndBulkModulus) {
  const std::string mix =
      "type=\"uncoupled solid mixture\"><k>50</k>"
      "<solid type=\"Mooney-Rivlin\"><c1>0.2</c1><c2>0.05</c2><k>7</k></solid>"
      "<solid type=\"fiber-exp-pow-uncoupled\"><ksi>0.17</ksi><alpha>3</alpha><beta>2</beta>"
      "<fiber type=\"vector\">0,0,2</fiber></solid>";
  const std::string t = Sub(kSmall, "type=\"Mooney-Rivlin\"><c1>1</c1><k>10</k>", mix);
  const Problem p = ParseFeb(t, "mix.feb");
  const Material& m = p.model.materials[0];
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<MooneyRivlin>(m.parts[0]).c2, 0.05);
  EXPECT_DOUBLE_EQ(std::get<HgoFiber>(m.parts[1]).k1, 0.17);  // ksi
  EXPECT_DOUBLE_EQ(std::get<HgoFiber>(m.parts[1]).k2, 3.0);   // alpha (beta = 2)
  EXPECT_DOUBLE_EQ(m.volumetric.K, 50.0);  // the mixture's k wins over the parts'
  ASSERT_EQ(p.model.mesh.element_fiber.size(), 1u);
  EXPECT_NEAR((p.model.mesh.element_fiber[0] - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
  const Problem q = ParseFeb(Sub(t, "<k>50</k>", ""), "mix.feb");
  EXPECT_DOUBLE_EQ(q.model.materials[0].volumetric.K, 7.0);  // no mixture k: sum of the parts'
  const std::string e = FebError(Sub(t, "<beta>2</beta>", "<beta>3</beta>"));
  EXPECT_NE(e.find("beta != 2"), std::string::npos) << e;
}

}  // namespace
}  // namespace cosim::fem::io
