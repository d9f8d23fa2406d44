// TetGen reader tests on files written by Debian's tetgen 1.5 from
// testdata/tetgen_box.poly (two stacked unit cubes, regions 1 and 2, facet
// markers 1 bottom, 2 sides, 3 interface z = 1, 4 top).
#include "fem/io/tetgen_reader.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"

#include "fem/io/io_test_util.h"
#include "fem/io/text_scanner.h"

namespace cosim::fem::io {
namespace {

using testing::AreaNormal;
using testing::MeshErrorOf;
using testing::RegionVolume;
using testing::TestData;

Eigen::Vector3d SumNormals(const Mesh& m, const std::string& set) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const Facet& f : m.facet_sets.at(set)) {
    testing::ExpectFacetOnElement(m, f);
    s += AreaNormal(m, f);
  }
  return s;
}

double Area(const Mesh& m, const std::string& set) {
  double a = 0;
  for (const Facet& f : m.facet_sets.at(set)) a += AreaNormal(m, f).norm();
  return a;
}

void CheckBox(const Mesh& m) {
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"region_1", "region_2"}));
  EXPECT_NEAR(RegionVolume(m, 0), 1.0, 1e-14);
  EXPECT_NEAR(RegionVolume(m, 1), 1.0, 1e-14);
  EXPECT_LT((SumNormals(m, "face_marker_1") - Eigen::Vector3d(0, 0, -1)).norm(), 1e-14);
  EXPECT_LT((SumNormals(m, "face_marker_4") - Eigen::Vector3d(0, 0, 1)).norm(), 1e-14);
  EXPECT_LT(SumNormals(m, "face_marker_2").norm(), 1e-14);
  EXPECT_NEAR(Area(m, "face_marker_2"), 8.0, 1e-14);
  EXPECT_NEAR(Area(m, "face_marker_3"), 1.0, 1e-14);  // interior interface
  for (int n : m.node_sets.at("face_marker_3")) EXPECT_NEAR(m.nodes[n].z(), 1.0, 1e-15);
}

TEST(TetgenReaderTest, ReadsTetgenOutputWithRegionsAndMarkers) {
  const Mesh m = ReadTetgen(TestData("tetgen_box.ele"));
  EXPECT_EQ(m.element_type, ElementType::kTet4);
  EXPECT_EQ(m.NumNodes(), 12);
  EXPECT_EQ(m.NumElements(), 12);
  CheckBox(m);
}

TEST(TetgenReaderTest, SecondOrderOutputIsReorderedToVtk) {
  const Mesh q = ReadTetgen(TestData("tetgen_box_o2"));
  EXPECT_EQ(q.element_type, ElementType::kTet10);
  testing::ExpectVtkMidEdges(q, 1e-15);
  CheckBox(q);
  for (const Facet& f : q.facet_sets.at("face_marker_1")) EXPECT_EQ(f.num_nodes, 6);
  // Same corners as the linear mesh; the quadratic one equals UpgradeToTet10.
  const Mesh l = ReadTetgen(TestData("tetgen_box.node"));
  ASSERT_EQ(q.NumElements(), l.NumElements());
  for (int e = 0; e < l.NumElements(); ++e) {
    for (int k = 0; k < 4; ++k) EXPECT_EQ(q.Element(e)[k], l.Element(e)[k]);
  }
  EXPECT_EQ(UpgradeToTet10(l).NumNodes(), q.NumNodes());
}

class TetgenBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    node_ = ReadFileBytes(TestData("tetgen_box.node"));
    ele_ = ReadFileBytes(TestData("tetgen_box.ele"));
    face_ = ReadFileBytes(TestData("tetgen_box.face"));
  }
  std::string Error(const std::string& node, const std::string& ele, const std::string& face) {
    const std::string base = dir_ + "/b";
    std::ofstream(base + ".node") << node;
    std::ofstream(base + ".ele") << ele;
    std::ofstream(base + ".face") << face;
    return MeshErrorOf([&] { ReadTetgen(base); });
  }
  static std::string ReplaceLine(const std::string& text, int line, const std::string& with) {
    std::istringstream in(text);
    std::string out, l;
    for (int i = 1; std::getline(in, l); ++i) out += (i == line ? with : l) + "\n";
    return out;
  }
  cosim::test::ScratchDir scratch_;
  std::string dir_, node_, ele_, face_;
};

TEST_F(TetgenBadInput, ZeroBasedFilesGiveTheSameMesh) {
  // Shift every index by -1.
  auto shift = [](const std::string& text, int first_cols, int last_cols) {
    std::istringstream in(text);
    std::string out, l;
    bool header = true;
    while (std::getline(in, l)) {
      if (l.empty() || l[0] == '#' || header) {
        out += l + "\n";
        header = header && (l.empty() || l[0] == '#');
        continue;
      }
      std::istringstream ls(l);
      std::vector<std::string> tok;
      for (std::string t; ls >> t;) tok.push_back(t);
      for (int k = first_cols; k < static_cast<int>(tok.size()) - last_cols; ++k) {
        tok[k] = std::to_string(std::stoi(tok[k]) - 1);
      }
      tok[0] = std::to_string(std::stoi(tok[0]) - 1);
      for (const auto& t : tok) out += t + " ";
      out += "\n";
    }
    return out;
  };
  const std::string base = dir_ + "/z";
  std::ofstream(base + ".node") << shift(node_, 0, 100);
  std::ofstream(base + ".ele") << shift(ele_, 1, 1);
  std::ofstream(base + ".face") << shift(face_, 1, 1);
  const Mesh z = ReadTetgen(base);
  const Mesh o = ReadTetgen(TestData("tetgen_box"));
  EXPECT_EQ(z.connectivity, o.connectivity);
  EXPECT_EQ(z.nodes, o.nodes);
  EXPECT_EQ(z.node_sets, o.node_sets);
}

TEST_F(TetgenBadInput, UnusedNodesAreDroppedWithTheirMarkers) {
  std::string node = ReplaceLine(node_, 1, "13  3  0  1");
  node += "13 5 5 5 7\n";  // no tetrahedron uses it
  const std::string base = dir_ + "/u";
  std::ofstream(base + ".node") << node;
  std::ofstream(base + ".ele") << ele_;
  const Mesh m = ReadTetgen(base);
  EXPECT_EQ(m.NumNodes(), 12);
  EXPECT_EQ(m.node_sets.count("node_marker_7"), 0u);
}

TEST_F(TetgenBadInput, ErrorsNameFileLineAndField) {
  std::string msg = Error(ReplaceLine(node_, 4, "  3 1 nan 0 0"), ele_, face_);
  EXPECT_NE(msg.find("b.node:4: node 3 has a non-finite coordinate 'nan'"), std::string::npos) << msg;

  msg = Error(ReplaceLine(node_, 4, "  3 1 1"), ele_, face_);
  EXPECT_NE(msg.find("b.node:4: node line has 3 values, expected 5"), std::string::npos) << msg;

  msg = Error(node_, ReplaceLine(ele_, 3, "    2       1     3     7     13    1"), face_);
  EXPECT_NE(msg.find("b.ele:3: tetrahedron 2 node 13 is out of range [1, 12]"), std::string::npos) << msg;

  msg = Error(node_, ReplaceLine(ele_, 3, "    2       1     7     3     2    1"), face_);
  EXPECT_NE(msg.find("b.ele: element 2 (1-based) is inverted"), std::string::npos) << msg;

  msg = Error(node_, ReplaceLine(ele_, 3, "    5       1     3     7     2    1"), face_);
  EXPECT_NE(msg.find("b.ele:3: tetrahedron index 5 out of sequence"), std::string::npos) << msg;

  size_t cut = 0;
  for (int i = 0; i < 7; ++i) cut = node_.find('\n', cut) + 1;  // header + 6 of 12 nodes
  msg = Error(node_.substr(0, cut), ele_, face_);
  EXPECT_NE(msg.find("b.node:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  msg = Error(node_, ele_, ReplaceLine(face_, 2, "    1      3     1     12    1"));
  EXPECT_NE(msg.find("b.face:2: face is not a face of any tetrahedron"), std::string::npos) << msg;

  msg = Error(node_, "12 5 1\n", face_);
  EXPECT_NE(msg.find("b.ele:1: nodes per tetrahedron must be 4 or 10, got 5"), std::string::npos) << msg;
}

}  // namespace
}  // namespace cosim::fem::io
