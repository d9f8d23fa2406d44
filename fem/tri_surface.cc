#include "fem/tri_surface.h"

namespace cosim::fem {

double SurfaceArea(const TriSurface& s) {
  double a = 0;
  for (const auto& t : s.triangles)
    a += 0.5 * (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]).norm();
  return a;
}

double EnclosedVolume(const TriSurface& s) {
  // Signed tetrahedra against the centroid of the vertices (less cancellation
  // than against the origin for surfaces far from it, e.g. at z = 1300 mm).
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : s.vertices) c += v;
  if (!s.vertices.empty()) c /= static_cast<double>(s.vertices.size());
  double v = 0;
  for (const auto& t : s.triangles)
    v += (s.vertices[t[0]] - c).dot((s.vertices[t[1]] - c).cross(s.vertices[t[2]] - c)) / 6.0;
  return v;
}

TriSurface Scaled(TriSurface s, double factor) {
  for (auto& v : s.vertices) v *= factor;
  return s;
}

TriSurface Transformed(TriSurface s, const Eigen::Isometry3d& X) {
  for (auto& v : s.vertices) v = X * v;
  return s;
}

}  // namespace cosim::fem
