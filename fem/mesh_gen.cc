#include "fem/mesh_gen.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace cosim::fem {

Mesh MakeMappedBox(int nx, int ny, int nz, const CubeMap& map) {
  Mesh m;
  m.element_type = ElementType::kTet4;
  m.region_names = {"solid"};
  auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.nodes.push_back(map(Eigen::Vector3d(double(i) / nx, double(j) / ny, double(k) / nz)));
  // The 6 Kuhn tetrahedra of a cell: paths 000 -> 111 along axis permutations.
  static const int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : kPerm) {
          int c[3] = {0, 0, 0};
          int v[4];
          v[0] = id(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[p[s]] = 1;
            v[s + 1] = id(i + c[0], j + c[1], k + c[2]);
          }
          const Eigen::Vector3d &x0 = m.nodes[v[0]], &x1 = m.nodes[v[1]], &x2 = m.nodes[v[2]],
                                &x3 = m.nodes[v[3]];
          if ((x1 - x0).cross(x2 - x0).dot(x3 - x0) < 0) std::swap(v[1], v[2]);
          for (int a : v) m.connectivity.push_back(a);
          m.element_region.push_back(0);
        }
  // Face node sets (defined on the grid indices, so they survive the map).
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int n = id(i, j, k);
        if (i == 0) m.node_sets["xmin"].push_back(n);
        if (i == nx) m.node_sets["xmax"].push_back(n);
        if (j == 0) m.node_sets["ymin"].push_back(n);
        if (j == ny) m.node_sets["ymax"].push_back(n);
        if (k == 0) m.node_sets["zmin"].push_back(n);
        if (k == nz) m.node_sets["zmax"].push_back(n);
      }
  for (auto& [name, nodes] : m.node_sets) std::sort(nodes.begin(), nodes.end());
  // Face facet sets from the boundary facets whose nodes all lie in a face set.
  for (const Facet& f : BoundaryFacets(m)) {
    for (const auto& [name, nodes] : m.node_sets) {
      bool all = true;
      for (int a = 0; a < 3 && all; ++a)
        all = std::binary_search(nodes.begin(), nodes.end(), f.nodes[a]);
      if (all) m.facet_sets[name].push_back(f);
    }
  }
  return m;
}

Mesh MakeBox(int nx, int ny, int nz, double lx, double ly, double lz) {
  return MakeMappedBox(nx, ny, nz, [=](const Eigen::Vector3d& s) {
    return Eigen::Vector3d(lx * s(0), ly * s(1), lz * s(2));
  });
}

Mesh MakeCooksMembrane(int n, int nz, double thickness) {
  return MakeMappedBox(n, n, nz, [=](const Eigen::Vector3d& s) {
    // Bilinear map of the unit square onto the trapezoid.
    const double x = 48.0 * s(0);
    const double y_bottom = 44.0 * s(0), y_top = 44.0 + 16.0 * s(0);
    return Eigen::Vector3d(x, y_bottom + s(1) * (y_top - y_bottom), thickness * s(2));
  });
}

Mesh MakeCylinder(int n_cross, int n_axial, double radius, double length) {
  return MakeMappedBox(n_cross, n_cross, n_axial, [=](const Eigen::Vector3d& s) {
    const double u = 2 * s(0) - 1, v = 2 * s(1) - 1;  // square [-1,1]^2 -> unit disk
    const double x = u * std::sqrt(1 - v * v / 2), y = v * std::sqrt(1 - u * u / 2);
    return Eigen::Vector3d(radius * x, radius * y, length * s(2));
  });
}

double GradedCoordinate(double s, int n, int core, double core_len, double L) {
  if (core <= 0) return L * s * s;
  const double h0 = core_len / core;
  const int m = n - core;
  double lo = 1.0, hi = 3.0;
  for (int it = 0; it < 200; ++it) {
    const double r = 0.5 * (lo + hi);
    double sum = 0, h = h0;
    for (int j = 0; j < m; ++j) sum += (h *= r);
    (sum > L - core_len ? hi : lo) = r;
  }
  const double r = 0.5 * (lo + hi);
  const double i = s * n;
  if (i <= core) return h0 * i;
  double x = core_len, h = h0;
  const int full = static_cast<int>(std::floor(i));
  for (int j = core; j < full && j < n; ++j) x += (h *= r);
  if (full < n) x += (i - full) * h * r;
  return x;
}

}  // namespace cosim::fem
