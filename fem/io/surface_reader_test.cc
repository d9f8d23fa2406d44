// Surface readers against files written by VTK's own writers (see
// testdata/contact_make_surfaces.py) and hand-written STL / OBJ files; the
// same sphere from every format must agree exactly; malformed input throws
// naming the place.
#include "fem/io/surface_reader.h"

#include <cstring>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "fem/io/text_scanner.h"
#include "fem/mesh.h"

namespace cosim::fem::io {
namespace {

std::string Data(const std::string& name) {
  return std::string(COSIM_SOURCE_DIR) + "/fem/io/testdata/" + name;
}

double Volume(const TriSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles)
    v += s.vertices[t[0]].dot(s.vertices[t[1]].cross(s.vertices[t[2]])) / 6.0;
  return v;
}

TEST(SurfaceReader, AsciiStlTetrahedronMergesVerticesAndKeepsOutwardWinding) {
  const TriSurface s = ReadSurface(Data("contact_tetra.stl"));
  EXPECT_EQ(s.vertices.size(), 4u);
  EXPECT_EQ(s.triangles.size(), 4u);
  EXPECT_NEAR(Volume(s), 1.0 / 6.0, 1e-15);  // positive: outward normals
}

TEST(SurfaceReader, ObjPolygonsAndNegativeIndices) {
  const TriSurface s = ReadSurface(Data("contact_square.obj"));
  EXPECT_EQ(s.vertices.size(), 5u);
  ASSERT_EQ(s.triangles.size(), 3u);  // quad fan (2) + 1
  EXPECT_EQ(s.triangles[2], (std::array<int, 3>{1, 4, 2}));
}

TEST(SurfaceReader, VtkWrittenSphereIsIdenticalInEveryFormat) {
  const TriSurface ref = ReadSurface(Data("contact_sphere_ascii.vtp"));
  EXPECT_EQ(ref.vertices.size(), 34u);
  EXPECT_EQ(ref.triangles.size(), 64u);
  for (const auto& x : ref.vertices) EXPECT_NEAR((x - Eigen::Vector3d(1, 2, 3)).norm(), 2.0, 1e-6);
  // Closed and outward: volume of the inscribed polyhedron, a bit under 4/3 pi r^3.
  const double v = Volume(ref);
  EXPECT_GT(v, 0.6 * 4.0 / 3.0 * M_PI * 8.0);
  EXPECT_LT(v, 4.0 / 3.0 * M_PI * 8.0);
  for (const char* f : {"contact_sphere_binary.vtp", "contact_sphere_appended_raw_zlib.vtp",
                        "contact_sphere_appended_b64_u64.vtp"}) {
    const TriSurface s = ReadSurface(Data(f));
    ASSERT_EQ(s.vertices.size(), ref.vertices.size()) << f;
    ASSERT_EQ(s.triangles, ref.triangles) << f;
    for (size_t i = 0; i < s.vertices.size(); ++i) EXPECT_EQ(s.vertices[i], ref.vertices[i]) << f;
  }
  // Binary STL (float32 corners, merged): same volume.
  const TriSurface stl = ReadSurface(Data("contact_sphere_binary.stl"));
  EXPECT_EQ(stl.vertices.size(), 34u);
  EXPECT_EQ(stl.triangles.size(), 64u);
  EXPECT_NEAR(Volume(stl), v, 1e-5 * v);
}

void ExpectError(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one containing '" << needle << "'";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SurfaceReader, MalformedInputNamesThePlace) {
  ExpectError([] { ParseObj("v 0 0 0\nv 1 0 0\nf 1 2 7\n", "bad.obj"); }, "bad.obj: line 3: face index 7");
  ExpectError([] { ParseObj("v 0 0 x\n", "bad.obj"); }, "line 1");
  ExpectError([] { ParseStl("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", "bad.stl"); },
              "line 6: a facet loop has 2 vertices");
  ExpectError([] { ParseStl("hello", "bad.stl"); }, "bad.stl");
  std::string bin(84 + 50, '\0');
  const uint32_t n = 1;
  std::memcpy(&bin[80], &n, 4);
  const float nan = std::nanf("");
  std::memcpy(&bin[84 + 12], &nan, 4);
  ExpectError([&] { ParseStl(bin, "nan.stl"); }, "byte offset 96");
  ExpectError([] {
    ParseVtp("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"3\" NumberOfPolys=\"1\">"
             "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0"
             "</DataArray></Points><Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 5"
             "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray></Polys>"
             "</Piece></PolyData></VTKFile>",
             "bad.vtp");
  }, "connectivity[2] = 5");
  // A fractional point index or offset is refused, not truncated (the checks are written so
  // that a NaN from binary data fails them as well; ASCII "nan" is refused on reading).
  for (const char* conn : {"0 1 1.5"}) {
    ExpectError([&] {
      ParseVtp(std::string("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"3\" NumberOfPolys=\"1\">"
                           "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0"
                           "</DataArray></Points><Polys><DataArray type=\"Float64\" Name=\"connectivity\" format=\"ascii\">") +
                   conn + "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray></Polys>"
                          "</Piece></PolyData></VTKFile>",
               "nan.vtp");
    }, "connectivity[2]");
  }
  ExpectError([] {
    ParseVtp("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"3\" NumberOfPolys=\"1\">"
             "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0"
             "</DataArray></Points><Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2"
             "</DataArray><DataArray type=\"Float64\" Name=\"offsets\" format=\"ascii\">2.5</DataArray></Polys>"
             "</Piece></PolyData></VTKFile>",
             "nanoff.vtp");
  }, "offsets[0]");
  ExpectError([] { ParseVtp("<VTKFile type=\"UnstructuredGrid\"/>", "grid.vtp"); }, "PolyData expected");
  ExpectError([] { ReadSurface("/nonexistent/x.ply"); }, "x.ply");
}

// The compressed Points array's header words (blocks, block size, last block size, the
// compressed size) set to 2^32 - 1 one at a time: each is refused naming the file and the
// array, never allocated or wrapped (the VTP and VTU readers share this decoder).
TEST(SurfaceReader, HugeVtpHeaderWordsAreRefused) {
  const std::string z = ReadFileBytes(Data("contact_sphere_appended_raw_zlib.vtp"));
  const size_t points = z.find('_', z.find("<AppendedData")) + 1 + 184;  // offset="184"
  for (int word : {0, 1, 2, 3}) {
    std::string bad = z;
    for (int k = 0; k < 4; ++k) bad[points + 4 * word + k] = static_cast<char>(0xff);
    try {
      ParseVtp(bad, "huge.vtp");
      ADD_FAILURE() << "word " << word << ": no error";
    } catch (const MeshError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("huge.vtp"), std::string::npos) << "word " << word << ": " << msg;
      EXPECT_NE(msg.find("Points"), std::string::npos) << "word " << word << ": " << msg;
    }
  }
}

}  // namespace
}  // namespace cosim::fem::io
