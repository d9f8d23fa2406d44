// VTU reader tests on files written by VTK 9.1 itself (testdata/make_vtk_files.py),
// and writer round trips.
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "tests/cli_test_util.h"
#include <tinyxml2.h>

#include "fem/io/io_test_util.h"
#include "fem/io/text_scanner.h"
#include "fem/io/vtu_reader.h"
#include "fem/io/vtu_writer.h"
#include "fem/mesh_gen.h"

namespace cosim::fem::io {
namespace {

using testing::MeshErrorOf;
using testing::TestData;

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

void CheckCube(const VtuData& d) {
  const Mesh& m = d.mesh;
  ASSERT_EQ(m.NumElements(), 6);
  double v = 0;
  for (int e = 0; e < 6; ++e) v += SignedVolume(m, e);
  EXPECT_NEAR(v, 1.0, 1e-15);
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"region_3", "region_7"}));
  ASSERT_EQ(m.element_fiber.size(), 6u);
  for (int e = 0; e < 6; ++e) {
    EXPECT_EQ(m.element_region[e], e % 2);
    EXPECT_NEAR(m.element_fiber[e].x(), std::cos(0.5 * e), 1e-15);
    EXPECT_NEAR(m.element_fiber[e].y(), std::sin(0.5 * e), 1e-15);
    EXPECT_EQ(m.element_fiber[e].z(), 0.0);
  }
  const Field* t = d.PointField("temperature");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->components, 1);
  for (int i = 0; i < m.NumNodes(); ++i) {
    const auto& x = m.nodes[i];
    EXPECT_EQ(t->values[i], x.x() + 10 * x.y() + 100 * x.z());
  }
}

TEST(VtuReaderTest, ReadsVtkAsciiFile) {
  const VtuData d = ReadVtuData(TestData("vtk_cube_ascii.vtu"));
  EXPECT_EQ(d.mesh.element_type, ElementType::kTet4);
  EXPECT_EQ(d.mesh.NumNodes(), 8);
  CheckCube(d);
}

TEST(VtuReaderTest, EveryEncodingGivesTheSameData) {
  const VtuData a = ReadVtuData(TestData("vtk_cube_ascii.vtu"));
  for (const char* file :
       {"vtk_cube_binary_u32.vtu", "vtk_cube_binary_u64_zlib.vtu", "vtk_cube_appended_raw.vtu",
        "vtk_cube_appended_base64_zlib.vtu", "vtk_cube_appended_raw_u64_zlib.vtu",
        "vtk_cube_bigendian_binary.vtu", "vtk_cube_bigendian_appended_raw_zlib.vtu"}) {
    SCOPED_TRACE(file);
    const VtuData b = ReadVtuData(TestData(file));
    CheckCube(b);
    EXPECT_EQ(b.mesh.nodes, a.mesh.nodes);
    EXPECT_EQ(b.mesh.connectivity, a.mesh.connectivity);
    EXPECT_EQ(b.mesh.element_region, a.mesh.element_region);
    ASSERT_EQ(b.cell_data.size(), a.cell_data.size());
    for (size_t i = 0; i < a.cell_data.size(); ++i) {
      EXPECT_EQ(b.cell_data[i].name, a.cell_data[i].name);
      EXPECT_EQ(b.cell_data[i].values, a.cell_data[i].values);
    }
  }
}

TEST(VtuReaderTest, ReadsQuadraticTetra) {
  const VtuData d = ReadVtuData(TestData("vtk_cube_tet10_binary.vtu"));
  EXPECT_EQ(d.mesh.element_type, ElementType::kTet10);
  EXPECT_EQ(d.mesh.NumNodes(), 8 + 19);  // 12 cube edges, 6 face and 1 body diagonal
  testing::ExpectVtkMidEdges(d.mesh, 1e-15);
  CheckCube(d);
}

TEST(VtuReaderTest, RegionAliasesAndLeadingZeroOffsets) {
  const std::string ascii = ReadFileBytes(TestData("vtk_cube_ascii.vtu"));
  for (const char* alias : {"RegionId", "gmsh:physical"}) {
    const VtuData d = ParseVtu(Replace(ascii, "Name=\"region\"", std::string("Name=\"") + alias + "\""), "a.vtu");
    EXPECT_EQ(d.mesh.region_names, (std::vector<std::string>{"region_3", "region_7"}));
    EXPECT_EQ(d.mesh.element_region, (std::vector<int>{0, 1, 0, 1, 0, 1}));
  }
  // Offsets given with a leading 0 (NumberOfCells + 1 entries).
  const size_t o = ascii.find("Name=\"offsets\"");
  ASSERT_NE(o, std::string::npos);
  std::string lead = ascii;
  lead.insert(lead.find('>', o) + 1, " 0 ");
  EXPECT_EQ(ParseVtu(lead, "o.vtu").mesh.connectivity, ReadVtu(TestData("vtk_cube_ascii.vtu")).connectivity);
}

TEST(VtuReaderTest, OtherCellTypesAreNamed) {
  const std::string msg = MeshErrorOf([] { ReadVtu(TestData("vtk_hex_ascii.vtu")); });
  EXPECT_NE(msg.find("vtk_hex_ascii.vtu:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Name=\"types\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("cell 0 (0-based) has VTK cell type 12"), std::string::npos) << msg;
}

TEST(VtuReaderTest, BadInputIsLocated) {
  const std::string ascii = ReadFileBytes(TestData("vtk_cube_ascii.vtu"));
  std::string msg = MeshErrorOf([&] { ParseVtu(Replace(ascii, "NumberOfPoints=\"8\"", "NumberOfPoints=\"9\""), "p.vtu"); });
  EXPECT_NE(msg.find("8 points, NumberOfPoints says 9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("p.vtu:"), std::string::npos) << msg;

  // Connectivity "0 1 3 7" of cell 0 -> point 8 does not exist.
  const size_t c = ascii.find("Name=\"connectivity\"");
  ASSERT_NE(c, std::string::npos);
  std::string bad = ascii;
  const size_t seven = bad.find(" 7", bad.find('>', c));
  bad.replace(seven, 2, " 8");
  msg = MeshErrorOf([&] { ParseVtu(bad, "c.vtu"); });
  EXPECT_NE(msg.find("refers to point 8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Name=\"connectivity\""), std::string::npos) << msg;

  // Inverted: swap two nodes of cell 0.
  bad = ascii;
  const size_t first = bad.find_first_of("0123456789", bad.find('>', c));
  const std::string swapped = bad.substr(first, 7);  // "0 1 3 7" style
  std::string s2 = swapped;
  std::swap(s2[2], s2[4]);
  bad.replace(first, 7, s2);
  msg = MeshErrorOf([&] { ParseVtu(bad, "i.vtu"); });
  EXPECT_NE(msg.find("i.vtu: element 1 (1-based) is inverted"), std::string::npos) << msg;

  // NaN coordinate.
  const size_t pts = ascii.find("Name=\"Points\"");
  bad = ascii;
  const size_t p0 = bad.find_first_of("0123456789", bad.find('>', pts));
  bad.replace(p0, 1, "nan");
  msg = MeshErrorOf([&] { ParseVtu(bad, "n.vtu"); });
  EXPECT_NE(msg.find("point 0 (0-based) has a non-finite coordinate"), std::string::npos) << msg;

  msg = MeshErrorOf([&] { ParseVtu(Replace(ascii, "</VTKFile>", ""), "x.vtu"); });
  EXPECT_NE(msg.find("x.vtu:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("XML error"), std::string::npos) << msg;
}

TEST(VtuReaderTest, TruncatedOrCorruptBinaryIsRejected) {
  for (const char* file : {"vtk_cube_binary_u32.vtu", "vtk_cube_appended_raw.vtu",
                           "vtk_cube_appended_base64_zlib.vtu", "vtk_cube_bigendian_appended_raw_zlib.vtu"}) {
    const std::string full = ReadFileBytes(TestData(file));
    for (double frac : {0.3, 0.6, 0.9, 0.97}) {
      const std::string cut = full.substr(0, static_cast<size_t>(full.size() * frac));
      const std::string msg = MeshErrorOf([&] { ParseVtu(cut, file); });
      EXPECT_NE(msg.find(file), std::string::npos) << file << " " << frac << ": " << msg;
    }
  }
  // Flip bytes inside the zlib stream of the first array of a compressed file.
  std::string z = ReadFileBytes(TestData("vtk_cube_appended_raw_u64_zlib.vtu"));
  const size_t data = z.find('_', z.find("<AppendedData")) + 1;
  for (size_t i = 3 * 8 + 8 + 2; i < 3 * 8 + 8 + 8; ++i) z[data + i] ^= 0x5a;
  const std::string msg = MeshErrorOf([&] { ParseVtu(z, "z.vtu"); });
  EXPECT_NE(msg.find("zlib block 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Name=\"temperature\""), std::string::npos) << msg;

  std::string b = ReadFileBytes(TestData("vtk_cube_binary_u32.vtu"));
  const size_t t = b.find("Name=\"temperature\"");
  const size_t text = b.find_first_not_of(" \n", b.find('>', t) + 1);
  b[text + 5] = '*';
  const std::string m2 = MeshErrorOf([&] { ParseVtu(b, "b.vtu"); });
  EXPECT_NE(m2.find("invalid base64 data at character"), std::string::npos) << m2;
}

// Header words near 2^64 (found by the vtu fuzzer: a size read through a double, 2^64 - 1
// does not fit back into an integer): each is refused with the array named, never
// wrapped into a small size or allocated.
TEST(VtuReaderTest, HugeHeaderWordsAreRefusedNotWrapped) {
  const std::string z = ReadFileBytes(TestData("vtk_cube_appended_raw_u64_zlib.vtu"));
  const size_t data = z.find('_', z.find("<AppendedData")) + 1;
  // The first array's header: [blocks, block size, last block size, compressed sizes...].
  for (int word : {0, 1, 2, 3}) {
    std::string bad = z;
    for (int k = 0; k < 8; ++k) bad[data + 8 * word + k] = static_cast<char>(0xff);
    const std::string msg = MeshErrorOf([&] { ParseVtu(bad, "huge.vtu"); });
    EXPECT_NE(msg.find("huge.vtu"), std::string::npos) << "word " << word << ": " << msg;
    EXPECT_NE(msg.find("Name=\"temperature\""), std::string::npos) << "word " << word << ": " << msg;
  }
  // Two blocks of 2^64 - 5 bytes and a last one of 10: their sum wraps to 5 in 64 bits.
  std::string wrap = z;
  auto put = [&](int word, uint64_t v) {
    for (int k = 0; k < 8; ++k) wrap[data + 8 * word + k] = static_cast<char>((v >> (8 * k)) & 0xff);
  };
  put(0, 2);
  put(1, ~uint64_t{0} - 4);
  put(2, 10);
  const std::string msg = MeshErrorOf([&] { ParseVtu(wrap, "wrap.vtu"); });
  EXPECT_NE(msg.find("more than the file can inflate to"), std::string::npos) << msg;
}

// NumberOfPoints near 2^63 (the vtu fuzzer again: 3 * NumberOfPoints overflowed in the
// check against the points read): refused naming the count.
TEST(VtuReaderTest, HugeNumberOfPointsIsRefused) {
  std::string a = ReadFileBytes(TestData("vtk_cube_ascii.vtu"));
  const size_t at = a.find("NumberOfPoints=\"");
  ASSERT_NE(at, std::string::npos);
  const size_t v0 = at + std::string("NumberOfPoints=\"").size(), v1 = a.find('"', v0);
  a.replace(v0, v1 - v0, "9223372036854775807");
  const std::string msg = MeshErrorOf([&] { ParseVtu(a, "np.vtu"); });
  EXPECT_NE(msg.find("NumberOfPoints says 9223372036854775807"), std::string::npos) << msg;
}

// A cell type far outside int (the vtu fuzzer: 1.2e108 was converted to int before the
// check, undefined behaviour) is refused as read; a region id that is no integer is kept
// as a region of its own, named by its value.
TEST(VtuReaderTest, CellTypesAndRegionIdsAreCheckedBeforeConversion) {
  const std::string a = ReadFileBytes(TestData("vtk_cube_ascii.vtu"));
  for (const char* type : {"1e108", "nan", "10.5", "-1e300"}) {
    std::string bad = a;
    const std::string ten = "10 10 10 10 10 10";
    bad.replace(bad.find(ten), ten.size(), std::string("10 10 ") + type + " 10 10 10");
    bad.replace(bad.find("type=\"UInt8\" Name=\"types\""), 30, "type=\"Float64\" Name=\"types\"");
    const std::string msg = MeshErrorOf([&] { ParseVtu(bad, "types.vtu"); });
    EXPECT_NE(msg.find("cell 2 (0-based) has VTK cell type"), std::string::npos) << type << ": " << msg;
  }
  // Region ids 3..7 in the file: one of them 1e300 (finite, no integer type holds it).
  std::string big = a;
  const size_t r = big.find("Name=\"region\"");
  ASSERT_NE(r, std::string::npos);
  const size_t v0 = big.find('>', r) + 1;
  const size_t v1 = big.find('<', v0);
  std::string ids = big.substr(v0, v1 - v0);
  const size_t first = ids.find_first_of("0123456789");
  const size_t end = ids.find_first_not_of("0123456789", first);
  ids.replace(first, end - first, "1e300");
  big.replace(v0, v1 - v0, ids);
  big.replace(big.find("type=\"Int32\" Name=\"region\""), 28, "type=\"Float64\" Name=\"region\"");
  const Mesh m = ParseVtu(big, "big.vtu").mesh;
  EXPECT_NE(std::find(m.region_names.begin(), m.region_names.end(), "region_1e+300"), m.region_names.end());
}

// A writer test mesh: the VTK cube with named regions and fibers.
Mesh CubeMesh() {
  Mesh m = ReadVtu(TestData("vtk_cube_ascii.vtu"));
  m.region_names = {"muscle", "tendon \"A\" & <B>"};
  return m;
}

std::vector<Field> CellFields(int ne) {
  Field j{"J", 1, {}}, s{"cauchy_stress", 6, {}}, f{"F", 9, {}}, a{"activation_dir", 3, {}};
  for (int e = 0; e < ne; ++e) {
    j.values.push_back(1.0 + 1e-3 * e);
    for (int k = 0; k < 6; ++k) s.values.push_back(std::ldexp(1.0, -e) * (k + 1) / 3.0);
    for (int k = 0; k < 9; ++k) f.values.push_back(k % 4 == 0 ? 1.0 : 1e-17 * (k + e));
    for (int k = 0; k < 3; ++k) a.values.push_back(-std::sqrt(k + e + 0.5));
  }
  return {j, s, f, a};
}

TEST(VtuWriterTest, RoundTripKeepsMeshAndFieldsExactly) {
  const Mesh m = CubeMesh();
  Eigen::MatrixXd u(m.NumNodes(), 3);
  for (int i = 0; i < m.NumNodes(); ++i) u.row(i) = Eigen::Vector3d(0.1 * i, -std::exp(-i), 1.0 / 3.0);
  const std::vector<Field> pf = {{"pressure", 1, std::vector<double>(m.NumNodes(), M_PI)}};
  const std::vector<Field> cf = CellFields(m.NumElements());
  const cosim::test::ScratchDir scratch;
  const std::string dir = scratch / "vtu_roundtrip";
  std::filesystem::create_directories(dir);
  for (VtuFormat format : {VtuFormat::kAppendedRaw, VtuFormat::kBinary, VtuFormat::kBinaryZlib, VtuFormat::kAscii}) {
    SCOPED_TRACE(static_cast<int>(format));
    const std::string path = dir + "/cube_" + std::to_string(static_cast<int>(format)) + ".vtu";
    WriteVtu(path, m, u, pf, cf, format, 0.25);
    const VtuData d = ReadVtuData(path);
    EXPECT_EQ(d.mesh.nodes, m.nodes);
    EXPECT_EQ(d.mesh.connectivity, m.connectivity);
    EXPECT_EQ(d.mesh.element_region, m.element_region);
    EXPECT_EQ(d.mesh.region_names, m.region_names);
    EXPECT_EQ(d.mesh.element_fiber, m.element_fiber);
    const Field* disp = d.PointField("displacement");
    ASSERT_NE(disp, nullptr);
    ASSERT_EQ(disp->components, 3);
    for (int i = 0; i < m.NumNodes(); ++i) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(disp->values[3 * i + k], u(i, k));
    }
    EXPECT_EQ(d.PointField("pressure")->values, pf[0].values);
    for (const Field& f : cf) {
      const Field* g = d.CellField(f.name);
      ASSERT_NE(g, nullptr) << f.name;
      EXPECT_EQ(g->components, f.components);
      EXPECT_EQ(g->values, f.values);
    }
  }
  // Quadratic mesh too.
  const Mesh q = ReadVtu(TestData("vtk_cube_tet10_binary.vtu"));
  WriteVtu(dir + "/q.vtu", q, Eigen::MatrixXd(), {}, {});
  const Mesh q2 = ReadVtu(dir + "/q.vtu");
  EXPECT_EQ(q2.element_type, ElementType::kTet10);
  EXPECT_EQ(q2.connectivity, q.connectivity);
  EXPECT_EQ(q2.nodes, q.nodes);
}

TEST(VtuWriterTest, NanIsRefusedAndNamed) {
  const Mesh m = CubeMesh();
  std::vector<Field> cf = CellFields(m.NumElements());
  cf[1].values[4 * 6 + 2] = std::numeric_limits<double>::quiet_NaN();
  const cosim::test::ScratchDir scratch;
  const std::string path = scratch / "vtu_nan.vtu";
  std::filesystem::remove(path);
  try {
    WriteVtu(path, m, Eigen::MatrixXd(), {}, cf);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cell field 'cauchy_stress'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("element 4 (0-based), component 2"), std::string::npos) << msg;
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(m.NumNodes(), 3);
  u(5, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(WriteVtu(path, m, u, {}, {}), std::invalid_argument);
  EXPECT_THROW(WriteVtu(path, m, Eigen::MatrixXd::Zero(3, 3), {}, {}), std::invalid_argument);
  EXPECT_THROW(WriteVtu(path, m, Eigen::MatrixXd(), {{"short", 3, {1.0}}}, {}), std::invalid_argument);
}

// A full disk is an error, and neither a partial VTU nor the temporary file is left.
TEST(VtuWriterTest, DiskFullIsAnErrorAndLeavesNoFile) {
  const cosim::test::TmpfsMount fs("size=64k");
  if (!fs.mounted()) GTEST_SKIP() << "cannot mount a 64 kB tmpfs here (needs root with CAP_SYS_ADMIN)";
  const Mesh m = UpgradeToTet10(MakeBox(6, 6, 6, 1, 1, 1));  // a few hundred kB in ascii
  try {
    WriteVtu(fs / "big.vtu", m, Eigen::MatrixXd(), {}, {}, VtuFormat::kAscii);
    ADD_FAILURE() << "no error on a full disk";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("big.vtu: write failed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(fs.path()));
}

TEST(VtuWriterTest, SeriesRewritesAValidPvdAfterEveryStep) {
  const Mesh m = CubeMesh();
  const cosim::test::ScratchDir scratch;
  const std::string dir = scratch / "vtu_series";
  std::filesystem::remove_all(dir);
  VtuSeriesWriter w(dir, "run");
  const double times[3] = {0.0, 0.004, 0.0125};
  for (int step = 0; step < 3; ++step) {
    Eigen::MatrixXd u = Eigen::MatrixXd::Constant(m.NumNodes(), 3, 0.1 * step);
    const std::string path = w.Write(times[step], m, u, {}, CellFields(m.NumElements()));
    EXPECT_TRUE(std::filesystem::exists(path));
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.LoadFile(w.pvd_path().c_str()), tinyxml2::XML_SUCCESS);
    const auto* coll = doc.FirstChildElement("VTKFile")->FirstChildElement("Collection");
    int n = 0;
    for (const auto* ds = coll->FirstChildElement("DataSet"); ds; ds = ds->NextSiblingElement("DataSet"), ++n) {
      EXPECT_EQ(ds->DoubleAttribute("timestep"), times[n]);
      const VtuData d = ReadVtuData(dir + "/" + ds->Attribute("file"));
      EXPECT_EQ(d.PointField("displacement")->values[0], 0.1 * n);
    }
    EXPECT_EQ(n, step + 1);
  }
  EXPECT_FALSE(std::filesystem::exists(w.pvd_path() + ".tmp"));
  EXPECT_THROW(w.Write(std::nan(""), m, Eigen::MatrixXd(), {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace cosim::fem::io
