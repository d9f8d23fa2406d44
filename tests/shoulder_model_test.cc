// The shoulder model builder end to end on the shipped surfaces
// (models/shoulder, never ../shared): the coarse resolution is rebuilt into a
// temporary folder and must reproduce the committed files, stay at most about
// 20,000 dofs, keep every MTU within 2 % of its source volume (measured here
// independently: the divergence theorem over the written curved Tet10
// boundary), leave no muscle node inside a bone (an independent ray-parity
// test against the written bone surfaces), give valid elements (det J > 0 at
// the quadrature points and on a lattice in every curved Tet10, computed here
// from the shape functions), carry the supraspinatus/infraspinatus fusion zone
// and attachment areas of at least 12 nodes (contact sets on the source bone),
// and be stress-free at q_ref (one solver step with the attachments held
// returns u = 0). Bad input gives errors naming the file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include "fem/io/problem.h"
#include "fem/io/problem_error.h"
#include "fem/io/surface_reader.h"
#include "fem/io/vtu_reader.h"
#include "fem/shape.h"
#include "fem/solver.h"
#include "meshing/model_builder.h"
#include "meshing/model_config.h"
#include "meshing/model_geometry.h"

namespace cosim {
namespace {

const std::string kModelDir = std::string(COSIM_SOURCE_DIR) + "/models/shoulder";

// One build, several checks (ctest runs every TEST in its own process, so a
// fixture would rebuild the model once per test).
struct Built {
  std::string* dir_;
  meshing::BuildResult* result_;
  std::string res;  // the resolution: coarse or default
};

void RebuildReproducesTheCommittedFiles(const Built& b) {
  const std::string* dir_ = b.dir_;
  const std::string name = "/shoulder_" + b.res;
  const auto ref = fem::io::ReadVtuData(kModelDir + "/" + b.res + name + ".vtu");
  const auto now = fem::io::ReadVtuData(*dir_ + name + ".vtu");
  ASSERT_EQ(now.mesh.NumNodes(), ref.mesh.NumNodes());
  ASSERT_EQ(now.mesh.connectivity, ref.mesh.connectivity);
  EXPECT_EQ(now.mesh.element_region, ref.mesh.element_region);
  EXPECT_EQ(now.mesh.region_names, ref.mesh.region_names);
  double dx = 0, df = 0;
  for (int v = 0; v < now.mesh.NumNodes(); ++v) dx = std::max(dx, (now.mesh.nodes[v] - ref.mesh.nodes[v]).norm());
  for (size_t e = 0; e < now.mesh.element_fiber.size(); ++e)
    df = std::max(df, (now.mesh.element_fiber[e] - ref.mesh.element_fiber[e]).norm());
  EXPECT_LT(dx, 1e-6) << "node positions [mm]";
  EXPECT_LT(df, 1e-6) << "fibres";
  // The problem file (all node and facet sets) is identical text.
  EXPECT_EQ(test::Slurp(*dir_ + name + ".xml"), test::Slurp(kModelDir + "/" + b.res + name + ".xml"));
  EXPECT_EQ(test::Slurp(*dir_ + "/frames.txt"), test::Slurp(kModelDir + "/" + b.res + "/frames.txt"));
}

// The MTUs of the written mesh as its connected element sets (each MTU is
// meshed on its own, so they share no node), named by the region-name prefix of
// their non-fusion elements.
std::map<std::string, std::vector<int>> MtuElements(const fem::Mesh& mesh) {
  std::vector<int> parent(mesh.NumNodes());
  for (int v = 0; v < mesh.NumNodes(); ++v) parent[v] = v;
  std::function<int(int)> root = [&](int v) { return parent[v] == v ? v : parent[v] = root(parent[v]); };
  for (int e = 0; e < mesh.NumElements(); ++e)
    for (int v : mesh.Element(e)) parent[root(v)] = root(mesh.Element(e)[0]);
  std::map<int, std::vector<int>> by_root;
  std::map<int, std::string> name;
  for (int e = 0; e < mesh.NumElements(); ++e) {
    const int r = root(mesh.Element(e)[0]);
    by_root[r].push_back(e);
    const std::string& rn = mesh.region_names[mesh.element_region[e]];
    for (const char* suffix : {"_belly", "_tendon"})
      if (rn.size() > std::string(suffix).size() && rn.compare(rn.size() - std::string(suffix).size(), std::string::npos, suffix) == 0)
        name[r] = rn.substr(0, rn.size() - std::string(suffix).size());
  }
  std::map<std::string, std::vector<int>> out;
  for (const auto& [r, elems] : by_root) out[name[r]] = elems;
  return out;
}

// Volume of an element set by the divergence theorem: (1/3) the integral of
// x.n over its boundary facets, each a 6-node triangle (7-point degree-5 rule,
// exact for the quadratic facets of Tet10 elements) [mm^3].
double BoundaryVolume(const fem::Mesh& mesh, const std::vector<int>& elements) {
  fem::Mesh sub;
  sub.element_type = mesh.element_type;
  sub.nodes = mesh.nodes;
  for (int e : elements)
    for (int v : mesh.Element(e)) sub.connectivity.push_back(v);
  const double a = 0.059715871789770, b = 0.470142064105115, c = 0.797426985353087, d = 0.101286507323456;
  const double L[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3}, {a, b, b}, {b, a, b}, {b, b, a}, {c, d, d}, {d, c, d}, {d, d, c}};
  const double W[7] = {0.225, 0.132394152788506, 0.132394152788506, 0.132394152788506,
                       0.125939180544827, 0.125939180544827, 0.125939180544827};
  double v = 0;
  for (const fem::Facet& f : fem::BoundaryFacets(sub)) {
    const auto& n = f.nodes;
    const Eigen::Vector3d &x1 = mesh.nodes[n[0]], &x2 = mesh.nodes[n[1]], &x3 = mesh.nodes[n[2]];
    const Eigen::Vector3d &m12 = mesh.nodes[n[3]], &m23 = mesh.nodes[n[4]], &m31 = mesh.nodes[n[5]];
    for (int q = 0; q < 7; ++q) {
      const double l1 = L[q][0], l2 = L[q][1], l3 = L[q][2];
      const Eigen::Vector3d x = x1 * l1 * (2 * l1 - 1) + x2 * l2 * (2 * l2 - 1) + x3 * l3 * (2 * l3 - 1) +
                                4 * (m12 * l1 * l2 + m23 * l2 * l3 + m31 * l3 * l1);
      const Eigen::Vector3d xs = -x1 * (4 * l1 - 1) + x2 * (4 * l2 - 1) + 4 * (m12 * (l1 - l2) + (m23 - m31) * l3);
      const Eigen::Vector3d xt = -x1 * (4 * l1 - 1) + x3 * (4 * l3 - 1) + 4 * ((m23 - m12) * l2 + m31 * (l1 - l3));
      v += W[q] * 0.5 * x.dot(xs.cross(xt)) / 3.0;
    }
  }
  return v;
}

void MtuVolumesWithinTwoPercentOfTheSourceSurfaces(const Built& b) {
  const meshing::BuildResult* result_ = b.result_;
  ASSERT_EQ(result_->mtus.size(), 4u);
  const auto mtus = MtuElements(result_->mesh);
  ASSERT_EQ(mtus.size(), 4u);
  for (const auto& m : result_->mtus) {
    // Source: the enclosed volume of the shipped surfaces; FE: the written mesh's curved boundary.
    ASSERT_TRUE(mtus.count(m.name)) << m.name;
    const double v = BoundaryVolume(result_->mesh, mtus.at(m.name));
    EXPECT_NEAR(v / m.source_volume, 1.0, 0.02) << m.name;
    EXPECT_NEAR(v, m.fe_volume, 1e-6 * m.fe_volume) << m.name << ": the builder's own volume integral";
    EXPECT_GT(m.origin_nodes, 0) << m.name;
    EXPECT_GT(m.insertion_nodes, 0) << m.name;
  }
  if (b.res == "coarse") {
    EXPECT_LE(result_->dofs, 20000);  // coarse: at most about 20,000 dofs
  } else {
    // default: at least 3 Tet10 elements through every tendon (its thickness over the
    // tendon elements' mean edge).
    for (const auto& m : result_->mtus) EXPECT_GE(m.tendon_elements_through, 3.0) << m.name;
  }
}

// Shortest distance from p to a triangle surface: the minimum over triangles of
// the distance to the triangle (the plane inside it, else the nearest edge) [mm].
double DistanceToSurface(const fem::TriSurface& s, const Eigen::Vector3d& p) {
  auto segment = [](const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return (p - (a + t * (b - a))).norm();
  };
  double best = 1e300;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d q = p - n.dot(p - a) * n;  // projection onto the plane
    const bool inside = ((b - a).cross(q - a)).dot(n) >= 0 && ((c - b).cross(q - b)).dot(n) >= 0 &&
                        ((a - c).cross(q - c)).dot(n) >= 0;
    best = std::min(best, inside ? std::abs(n.dot(p - a)) : std::min({segment(p, a, b), segment(p, b, c), segment(p, c, a)}));
  }
  return best;
}

void FusionZoneAndAttachmentAreas(const Built& b) {
  const fem::Mesh& mesh = b.result_->mesh;
  // The fusion zone is a region with elements of both supraspinatus and infraspinatus.
  int fusion = -1;
  for (size_t r = 0; r < mesh.region_names.size(); ++r)
    if (mesh.region_names[r] == "supraspinatus_infraspinatus_fusion") fusion = static_cast<int>(r);
  ASSERT_GE(fusion, 0) << "no fusion region";
  const auto mtus = MtuElements(mesh);
  for (const char* m : {"supraspinatus", "infraspinatus"}) {
    int n = 0;
    for (int e : mtus.at(m)) n += mesh.element_region[e] == fusion;
    EXPECT_GT(n, 0) << m << " has no fusion-zone element";
  }
  // Each attachment set: at least 12 nodes, a positive area, and a stated rule;
  // a set found from bone contact lies within the contact distance of the
  // anatomical bone: the shipped source surface (not the builder's level set,
  // whose smoothed signed distance on the voxel grid decided the contact, so
  // one voxel of tolerance; and not the written bones/*.obj, a remesh at the
  // resolution's bone edge that departs from the source at the thin scapula
  // borders).
  ASSERT_FALSE(b.result_->attachments.empty());
  const meshing::ModelConfig c = meshing::ReadModelConfig(kModelDir + "/shoulder_model.xml");
  const double tolerance = c.contact_distance + c.Resolution(b.res).voxel;
  std::map<std::string, fem::TriSurface> bones;
  for (const meshing::BoneConfig& bone : c.bones) {
    fem::TriSurface s = fem::io::ReadSurface(bone.surface.path);
    for (auto& x : s.vertices) x *= bone.surface.to_mm;
    bones[bone.name] = s;
  }
  for (const auto& a : b.result_->attachments) {
    EXPECT_GE(a.nodes, 12) << a.name;
    EXPECT_GT(a.area_mm2, 0.0) << a.name;
    EXPECT_FALSE(a.rule.empty()) << a.name;
    ASSERT_TRUE(mesh.node_sets.count(a.name)) << a.name;
    EXPECT_EQ(static_cast<int>(mesh.node_sets.at(a.name).size()), a.nodes) << a.name;
    if (a.rule != "contact") continue;
    int far = 0;
    double worst = 0;
    for (int v : mesh.node_sets.at(a.name)) {
      const double d = DistanceToSurface(bones.at(a.bone), mesh.nodes[v]);
      worst = std::max(worst, d);
      far += d > tolerance;
    }
    EXPECT_EQ(far, 0) << a.name << " worst " << worst << " mm (tolerance " << tolerance << " mm)";
  }
  // Between its origin and its insertion each MTU holds at least its tendon
  // (tendon_length of the model file, from the literature or stated): no origin
  // node nearer the insertion set than that (the subscapularis origin once came
  // within 4.8 mm of its insertion, a 15 mm tendon; its fibres were then
  // stretched past their stress peak by a 35 deg arm elevation).
  for (const meshing::MuscleConfig& mc : c.muscles) {
    const auto ins = mesh.node_sets.find(mc.name + "_insertion");
    const auto org = mesh.node_sets.find(mc.name + "_origin");
    ASSERT_TRUE(ins != mesh.node_sets.end() && org != mesh.node_sets.end()) << mc.name;
    double nearest = 1e300;
    for (int i : ins->second)
      for (int o : org->second) nearest = std::min(nearest, (mesh.nodes[i] - mesh.nodes[o]).norm());
    EXPECT_GE(nearest, mc.tendon_length) << mc.name << ": origin and insertion sets " << nearest << " mm apart";
  }
  // Region rules at the attachments: no belly element has a node on its insertion (the
  // tendon meets the bone); a muscle with origin_tissue="aponeurosis" has no belly element
  // on its origin and every element of its aponeurosis region is on it; a fleshy one has
  // no aponeurosis region.
  auto region_id = [&](const std::string& n) {
    for (size_t r = 0; r < mesh.region_names.size(); ++r)
      if (mesh.region_names[r] == n) return static_cast<int>(r);
    return -1;
  };
  for (const meshing::MuscleConfig& mc : c.muscles) {
    const std::set<int> ins(mesh.node_sets.at(mc.name + "_insertion").begin(), mesh.node_sets.at(mc.name + "_insertion").end());
    const std::set<int> org(mesh.node_sets.at(mc.name + "_origin").begin(), mesh.node_sets.at(mc.name + "_origin").end());
    const int belly = region_id(mc.name + "_belly"), apo = region_id(mc.name + "_aponeurosis");
    ASSERT_GE(belly, 0) << mc.name;
    EXPECT_EQ(apo >= 0, mc.origin_aponeurosis) << mc.name;
    int belly_on_insertion = 0, belly_on_origin = 0, apo_elements = 0, apo_off_origin = 0;
    for (int e : mtus.at(mc.name)) {
      bool on_ins = false, on_org = false;
      for (int v : mesh.Element(e)) on_ins = on_ins || ins.count(v), on_org = on_org || org.count(v);
      if (mesh.element_region[e] == belly) belly_on_insertion += on_ins, belly_on_origin += on_org;
      if (mesh.element_region[e] == apo) ++apo_elements, apo_off_origin += !on_org;
    }
    EXPECT_EQ(belly_on_insertion, 0) << mc.name;
    if (mc.origin_aponeurosis) {
      EXPECT_EQ(belly_on_origin, 0) << mc.name;
      EXPECT_GT(apo_elements, 0) << mc.name;
      EXPECT_EQ(apo_off_origin, 0) << mc.name;
    } else {
      EXPECT_GT(belly_on_origin, 0) << mc.name << " (a fleshy origin: belly elements on the bone)";
    }
  }
}

// Ray parity along +z against a closed triangle surface.
bool Inside(const fem::TriSurface& s, const Eigen::Vector3d& p) {
  int crossings = 0;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (det == 0) continue;
    const double l1 = ((p.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (p.y() - a.y())) / det;
    const double l2 = ((b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y())) / det;
    if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
    const double z = a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z());
    crossings += z > p.z();
  }
  return crossings % 2 == 1;
}

void NoMuscleNodeInsideABone(const Built& b) {
  const std::string* dir_ = b.dir_;
  const meshing::BuildResult* result_ = b.result_;
  int inside = 0;
  for (const char* bone : {"scapula", "humerus", "clavicle"}) {
    const fem::TriSurface s = fem::io::ReadSurface(*dir_ + "/bones/" + bone + ".obj");
    for (const auto& p : result_->mesh.nodes) inside += Inside(s, p);
  }
  EXPECT_EQ(inside, 0);
  for (const auto& m : result_->mtus) EXPECT_GT(m.min_bone_distance, 0.0) << m.name;
}

// det J of every element of the written (curved Tet10) mesh, computed here from
// the shape functions: positive at the solver's quadrature points, and at every
// point of a barycentric lattice (spacing 1/8: corners, mid-edges and 159
// more; det J is a cubic, so the lattice samples it well between the
// quadrature points). Returns the smallest min / max det J ratio of an element.
double CheckPositiveJacobians(const fem::Mesh& mesh) {
  const int n = mesh.NodesPerElem();
  std::vector<Eigen::Vector3d> lattice;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; i + j <= 8; ++j)
      for (int k = 0; i + j + k <= 8; ++k) lattice.emplace_back(i / 8.0, j / 8.0, k / 8.0);
  std::vector<double> N(n);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(n, 3);
  auto det = [&](int e, const Eigen::Vector3d& xi) {
    fem::ShapeFunctions(mesh.element_type, xi, N.data(), &dN);
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int a = 0; a < n; ++a) J += mesh.nodes[mesh.Element(e)[a]] * dN.row(a);
    return J.determinant();
  };
  int bad_qp = 0, bad_lattice = 0;
  double worst_ratio = 1e300;
  for (int e = 0; e < mesh.NumElements(); ++e) {
    double lo = 1e300, hi = -1e300;
    for (const auto& q : fem::StiffnessRule(mesh.element_type)) {
      const double d = det(e, q.xi);
      bad_qp += !(d > 0);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    for (const auto& xi : lattice) {
      const double d = det(e, xi);
      bad_lattice += !(d > 0);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    worst_ratio = std::min(worst_ratio, lo / hi);
  }
  EXPECT_EQ(bad_qp, 0) << "quadrature points with det J <= 0";
  EXPECT_EQ(bad_lattice, 0) << "lattice points with det J <= 0";
  return worst_ratio;
}

void ValidElementsAndStressFreeAtQref(const Built& b) {
  const std::string* dir_ = b.dir_;
  fem::io::Problem p = fem::io::ReadProblem(*dir_ + "/shoulder_" + b.res + ".xml");  // validates the mesh
  EXPECT_EQ(p.model.mesh.element_type, fem::ElementType::kTet10);
  const double ratio = CheckPositiveJacobians(p.model.mesh);
  EXPECT_GT(ratio, 0.0);
  std::printf("%s model: %d Tet10, smallest det J ratio (min / max per element) %.3f\n", b.res.c_str(),
              p.model.mesh.NumElements(), ratio);
  EXPECT_GT(p.contact_pairs.size(), 4u);
  fem::Solver solver(p.model);
  fem::State state = fem::State::Zero(p.model);
  const fem::StepReport r = solver.Step(&state, 1.0);
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_LT(state.u.cwiseAbs().maxCoeff(), 1e-9);  // no load, attachments held: u = 0
  EXPECT_LT(solver.internal_force().cwiseAbs().maxCoeff(), 1e-9);
}

void RebuildAndCheck(const std::string& resolution) {
  const test::ScratchDir scratch;
  Built b{new std::string(scratch.path()), nullptr, resolution};
  const meshing::ModelConfig c = meshing::ReadModelConfig(kModelDir + "/shoulder_model.xml");
  meshing::BuildOptions o;
  o.resolution = resolution;
  o.out_dir = *b.dir_;
  o.render = false;
  b.result_ = new meshing::BuildResult(meshing::BuildModel(c, o));
  {
    SCOPED_TRACE("rebuild reproduces the committed files");
    RebuildReproducesTheCommittedFiles(b);
  }
  {
    SCOPED_TRACE("MTU volumes within 2 % of the source surfaces");
    MtuVolumesWithinTwoPercentOfTheSourceSurfaces(b);
  }
  {
    SCOPED_TRACE("fusion zone and attachment areas");
    FusionZoneAndAttachmentAreas(b);
  }
  {
    SCOPED_TRACE("no muscle node inside a bone");
    NoMuscleNodeInsideABone(b);
  }
  {
    SCOPED_TRACE("valid elements, stress-free at q_ref");
    ValidElementsAndStressFreeAtQref(b);
  }
  delete b.dir_;
  delete b.result_;
}

TEST(ShoulderCoarseTest, RebuildMatchesCommittedFilesVolumesNoPenetrationStressFree) { RebuildAndCheck("coarse"); }

// The default resolution (28,312 Tet10, 157,845 dofs): the same checks, and at least three
// elements through every tendon. About a minute to rebuild on the 2-core VM.
TEST(ShoulderDefaultTest, RebuildMatchesCommittedFilesVolumesNoPenetrationStressFree) { RebuildAndCheck("default"); }

TEST(ShoulderModelInput, BadInputNamesTheFile) {
  const test::ScratchDir scratch;
  const std::string d = scratch.path();
  // A model whose muscle surface is missing.
  std::string xml = test::Slurp(kModelDir + "/shoulder_model.xml");
  const std::string from = "surfaces/supraspinatus_r.obj";
  xml.replace(xml.find(from), from.size(), "surfaces/no_such_muscle.obj");
  {
    std::ofstream(d + "/m.xml") << xml;
  }
  std::filesystem::create_directories(d + "/surfaces");
  for (const auto& f : std::filesystem::directory_iterator(kModelDir + "/surfaces"))
    std::filesystem::copy(f.path(), d + "/surfaces/" + f.path().filename().string());
  std::filesystem::create_directories(d + "/wu");
  std::filesystem::copy(kModelDir + "/wu/Wu_Shoulder_Model_via_points.osim", d + "/wu/Wu_Shoulder_Model_via_points.osim");
  std::filesystem::copy(kModelDir + "/das3", d + "/das3");  // the .osim and the DAS3 bones
  try {
    meshing::ReadModelConfig(d + "/m.xml");
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_muscle.obj"), std::string::npos) << e.what();
  }
  // An unknown origin tissue is named with the file and line.
  {
    std::string bad = test::Slurp(kModelDir + "/shoulder_model.xml");
    const std::string t = "origin_tissue=\"aponeurosis\"\n";  // the attribute, not the comment
    ASSERT_NE(bad.find(t), std::string::npos);
    bad.replace(bad.find(t), t.size(), "origin_tissue=\"bony\"\n");
    std::ofstream(d + "/tissue.xml") << bad;
  }
  try {
    meshing::ReadModelConfig(d + "/tissue.xml");
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tissue.xml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'bony' is not fleshy or aponeurosis"), std::string::npos) << e.what();
  }
  // A file name the system cannot even look up (longer than NAME_MAX: found by fuzzing, it
  // threw std::filesystem::filesystem_error) and a folder named as a file are both errors
  // naming the file and line of the model XML.
  for (const std::string& name : {std::string(300, 'x') + ".obj", std::string("surfaces")}) {
    std::string bad = test::Slurp(kModelDir + "/shoulder_model.xml");
    bad.replace(bad.find(from), from.size(), name);
    std::ofstream(d + "/long.xml") << bad;
    try {
      meshing::ReadModelConfig(d + "/long.xml");
      ADD_FAILURE() << "no error for " << name.substr(0, 20);
    } catch (const fem::io::ProblemError& e) {
      EXPECT_NE(std::string(e.what()).find("long.xml:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("is not an existing file"), std::string::npos) << e.what();
    }
  }
  // An open surface (a cube missing a face) cannot be repaired by an inside test.
  {
    std::ofstream o(d + "/open.obj");
    o << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 3 2\nf 1 4 3\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  }
  std::string log;
  try {
    meshing::LoadSurface({d + "/open.obj", 1.0}, "broken_muscle", &log);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken_muscle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
  // A NaN coordinate.
  {
    std::ofstream o(d + "/nan.obj");
    o << "v 0 0 0\nv 1 0 nan\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  }
  try {
    meshing::LoadSurface({d + "/nan.obj", 1.0}, "nan_muscle", &log);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nan_muscle"), std::string::npos) << e.what();
  }
  // The CLI: exit 1 and the file named; 2 for usage errors.
  EXPECT_EQ(test::Shell(std::string(COSIM_EXE) + " model build " + d + "/m.xml --out " + d + "/out > " + d +
                        "/log.txt 2>&1"),
            1);
  EXPECT_NE(test::Slurp(d + "/log.txt").find("no_such_muscle.obj"), std::string::npos);
  EXPECT_EQ(test::Shell(std::string(COSIM_EXE) + " model build > /dev/null 2>&1"), 2);
}

}  // namespace
}  // namespace cosim
