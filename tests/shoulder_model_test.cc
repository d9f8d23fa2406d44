// The shoulder model builder end to end on the shipped surfaces
// (models/shoulder, never ../shared): the coarse resolution is rebuilt into a
// temporary folder and must reproduce the committed files, keep every MTU
// within 2 % of its source volume, leave no muscle node inside a bone (checked
// with an independent ray-parity test against the written bone surfaces), give
// valid elements, and be stress-free at q_ref (one solver step with the
// attachments held returns u = 0). Bad input gives errors naming the file.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include "fem/io/problem.h"
#include "fem/io/surface_reader.h"
#include "fem/io/vtu_reader.h"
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
};

void RebuildReproducesTheCommittedFiles(const Built& b) {
  const std::string* dir_ = b.dir_;
  const auto ref = fem::io::ReadVtuData(kModelDir + "/coarse/shoulder_coarse.vtu");
  const auto now = fem::io::ReadVtuData(*dir_ + "/shoulder_coarse.vtu");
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
  EXPECT_EQ(test::Slurp(*dir_ + "/shoulder_coarse.xml"), test::Slurp(kModelDir + "/coarse/shoulder_coarse.xml"));
}

void MtuVolumesWithinTwoPercentOfTheSourceSurfaces(const Built& b) {
  const meshing::BuildResult* result_ = b.result_;
  ASSERT_EQ(result_->mtus.size(), 4u);
  for (const auto& m : result_->mtus) {
    EXPECT_NEAR(m.fe_volume / m.source_volume, 1.0, 0.02) << m.name;
    EXPECT_GT(m.origin_nodes, 0) << m.name;
    EXPECT_GT(m.insertion_nodes, 0) << m.name;
  }
  EXPECT_LE(result_->dofs, 30000);  // coarse: about 20k dofs (see README for the measured count)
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

void ValidElementsAndStressFreeAtQref(const Built& b) {
  const std::string* dir_ = b.dir_;
  fem::io::Problem p = fem::io::ReadProblem(*dir_ + "/shoulder_coarse.xml");  // validates the mesh
  EXPECT_EQ(p.model.mesh.element_type, fem::ElementType::kTet10);
  EXPECT_GT(p.contact_pairs.size(), 4u);
  fem::Solver solver(p.model);
  fem::State state = fem::State::Zero(p.model);
  const fem::StepReport r = solver.Step(&state, 1.0);
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_LT(state.u.cwiseAbs().maxCoeff(), 1e-9);  // no load, attachments held: u = 0
  EXPECT_LT(solver.internal_force().cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ShoulderCoarseTest, RebuildMatchesCommittedFilesVolumesNoPenetrationStressFree) {
  const test::ScratchDir scratch;
  Built b{new std::string(scratch.path()), nullptr};
  const meshing::ModelConfig c = meshing::ReadModelConfig(kModelDir + "/shoulder_model.xml");
  meshing::BuildOptions o;
  o.resolution = "coarse";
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
  std::filesystem::create_directories(d + "/das3");
  std::filesystem::copy(kModelDir + "/das3/das4_v4.osim", d + "/das3/das4_v4.osim");
  try {
    meshing::ReadModelConfig(d + "/m.xml");
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_muscle.obj"), std::string::npos) << e.what();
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
