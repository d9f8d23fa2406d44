// Local topology of the tetrahedron (VTK node order, fem/shape.h) and the
// sorted-face keys used to match element faces (boundary extraction in
// fem/mesh.cc, facet lookup in fem/io/reader_util.cc).
#pragma once

#include <array>

namespace cosim::fem::tet {

// Local corner triples of the four faces (outward for a positive element).
inline constexpr int kFaceCorners[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
// Local VTK mid-edge node between local corners a and b (a != b).
inline constexpr int kEdgeNode[4][4] = {
    {-1, 4, 6, 7}, {4, -1, 5, 8}, {6, 5, -1, 9}, {7, 8, 9, -1}};

// A face's three corner nodes, sorted: equal for the two sides of a face.
using FaceKey = std::array<int, 3>;
// Element-wise comparisons (std::array's operators go through memcmp, slow in sorts).
inline bool KeyLess(const FaceKey& a, const FaceKey& b) {
  if (a[0] != b[0]) return a[0] < b[0];
  if (a[1] != b[1]) return a[1] < b[1];
  return a[2] < b[2];
}
inline bool KeyEq(const FaceKey& a, const FaceKey& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

}  // namespace cosim::fem::tet
