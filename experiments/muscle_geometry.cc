#include "experiments/muscle_geometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fem/mesh_gen.h"

namespace cosim::experiments {
namespace {

void Require(bool ok, const char* what, const char* field, double value) {
  if (ok) return;
  std::ostringstream s;
  s << what << ": invalid " << field << " = " << value;
  throw std::invalid_argument(s.str());
}

// Square [0,1]^2 -> quarter of the unit disk (x, y >= 0); u = 0 -> x = 0, v = 0 -> y = 0.
Eigen::Vector2d QuarterDisk(double u, double v) {
  return {u * std::sqrt(1 - v * v / 2), v * std::sqrt(1 - u * u / 2)};
}

// Area of the discrete quarter disk of unit radius made of n x n mapped cells
// (each cell a planar quadrilateral, whatever its triangulation) [-].
double DiscreteQuarterDiskArea(int n) {
  double a = 0;
  auto p = [n](int i, int j) { return QuarterDisk(double(i) / n, double(j) / n); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d d1 = p(i + 1, j + 1) - p(i, j), d2 = p(i, j + 1) - p(i + 1, j);
      a += 0.5 * std::abs(d1.x() * d2.y() - d1.y() * d2.x());
    }
  return a;
}

// Adds the named sets every experiment uses.
void AddSets(fem::Mesh* m) {
  m->node_sets["sym_x"] = m->node_sets.at("xmin");
  m->node_sets["sym_y"] = m->node_sets.at("ymin");
  m->node_sets["origin"] = m->node_sets.at("zmin");
  m->node_sets["insertion"] = m->node_sets.at("zmax");
  std::vector<int> lateral = m->node_sets.at("xmax");
  lateral.insert(lateral.end(), m->node_sets.at("ymax").begin(), m->node_sets.at("ymax").end());
  std::sort(lateral.begin(), lateral.end());
  lateral.erase(std::unique(lateral.begin(), lateral.end()), lateral.end());
  m->node_sets["lateral"] = lateral;
  std::vector<fem::Facet> lat = m->facet_sets["xmax"];
  lat.insert(lat.end(), m->facet_sets["ymax"].begin(), m->facet_sets["ymax"].end());
  m->facet_sets["lateral"] = lat;
  m->facet_sets["origin"] = m->facet_sets["zmin"];
  m->facet_sets["insertion"] = m->facet_sets["zmax"];
}

Eigen::Vector3d Centroid(const fem::Mesh& m, int e) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const auto nodes = m.Element(e);
  for (int a = 0; a < 4; ++a) c += m.nodes[nodes[a]];
  return c / 4;
}

}  // namespace

void SpindleGeometry::Validate() const {
  const char* w = "SpindleGeometry";
  Require(std::isfinite(length) && length > 0, w, "length [mm]", length);
  Require(std::isfinite(tendon_length) && tendon_length > 0 && 2 * tendon_length < length, w,
          "tendon_length [mm]", tendon_length);
  Require(std::isfinite(belly_radius) && belly_radius > 0, w, "belly_radius [mm]", belly_radius);
  Require(std::isfinite(tendon_radius) && tendon_radius > 0 && tendon_radius <= belly_radius, w,
          "tendon_radius [mm]", tendon_radius);
  Require(n_cross >= 1, w, "n_cross", n_cross);
  Require(n_tendon >= 1, w, "n_tendon", n_tendon);
  Require(n_belly >= 2, w, "n_belly", n_belly);
}

void CylinderGeometry::Validate() const {
  const char* w = "CylinderGeometry";
  Require(std::isfinite(radius) && radius > 0, w, "radius [mm]", radius);
  Require(std::isfinite(length) && length > 0, w, "length [mm]", length);
  Require(n_cross >= 1, w, "n_cross", n_cross);
  Require(n_axial >= 1, w, "n_axial", n_axial);
}

double SpindleRadius(const SpindleGeometry& g, double z) {
  const double lb = g.length - 2 * g.tendon_length, zc = z - g.length / 2;
  if (std::abs(zc) >= lb / 2) return g.tendon_radius;
  const double c = std::cos(M_PI * zc / lb);
  return g.tendon_radius + (g.belly_radius - g.tendon_radius) * c * c;
}

double SpindleRadiusSlope(const SpindleGeometry& g, double z) {
  const double lb = g.length - 2 * g.tendon_length, zc = z - g.length / 2;
  if (std::abs(zc) >= lb / 2) return 0.0;
  // d/dz cos^2(k zc) = -k sin(2 k zc)
  const double k = M_PI / lb;
  return -(g.belly_radius - g.tendon_radius) * k * std::sin(2 * k * zc);
}

double SpindleBellyArea(const SpindleGeometry& g) {
  return 4 * DiscreteQuarterDiskArea(g.n_cross) * g.belly_radius * g.belly_radius;
}

namespace {

// Axial cells of a spindle: piecewise linear map s in [0, 1] -> z [mm] with
// n_tendon cells in each tendon and n_belly cells in the belly.
struct SpindleAxial {
  const SpindleGeometry& g;
  int cells() const { return 2 * g.n_tendon + g.n_belly; }
  double operator()(double s) const {
    const double t_frac = double(g.n_tendon) / cells();  // s fraction of each tendon
    if (s <= t_frac) return g.tendon_length * s / t_frac;
    if (s >= 1 - t_frac) return g.length - g.tendon_length * (1 - s) / t_frac;
    return g.tendon_length + (g.length - 2 * g.tendon_length) * (s - t_frac) / (1 - 2 * t_frac);
  }
};

// Regions "muscle" (belly) / "tendon" (ends) and meridian fibers, by element centroid.
void SetSpindleRegionsAndFibers(const SpindleGeometry& g, fem::Mesh* m) {
  m->region_names = {"muscle", "tendon"};
  m->element_fiber.resize(m->NumElements());
  for (int e = 0; e < m->NumElements(); ++e) {
    const Eigen::Vector3d c = Centroid(*m, e);
    const bool tendon = c.z() < g.tendon_length || c.z() > g.length - g.tendon_length;
    m->element_region[e] = tendon ? 1 : 0;
    const double slope = SpindleRadiusSlope(g, c.z()) / SpindleRadius(g, c.z());
    m->element_fiber[e] = Eigen::Vector3d(c.x() * slope, c.y() * slope, 1.0).normalized();
  }
}

}  // namespace

fem::Mesh MakeSpindleQuarter(const SpindleGeometry& g) {
  g.Validate();
  const SpindleAxial axial{g};
  fem::Mesh m = fem::MakeMappedBox(g.n_cross, g.n_cross, axial.cells(), [&](const Eigen::Vector3d& s) {
    const double z = axial(s(2));
    const Eigen::Vector2d q = SpindleRadius(g, z) * QuarterDisk(s(0), s(1));
    return Eigen::Vector3d(q.x(), q.y(), z);
  });
  SetSpindleRegionsAndFibers(g, &m);
  AddSets(&m);
  return fem::UpgradeToTet10(m);
}

fem::Mesh MakeSpindleHalf(const SpindleGeometry& g) {
  g.Validate();
  const SpindleAxial axial{g};
  // s0 in [0, 1] -> w = 2 s0 - 1 in [-1, 1] sweeps y from -R to R; s1 -> x
  // (s1 = 0 is the symmetry plane x = 0). Each half y >= 0 / y <= 0 is the
  // quarter-disk map, mirrored, so the mesh is symmetric about y = 0 up to
  // the triangulation of the cells.
  fem::Mesh m = fem::MakeMappedBox(2 * g.n_cross, g.n_cross, axial.cells(), [&](const Eigen::Vector3d& s) {
    const double z = axial(s(2)), w = 2 * s(0) - 1;
    const Eigen::Vector2d q = SpindleRadius(g, z) * QuarterDisk(s(1), std::abs(w));
    return Eigen::Vector3d(q.x(), w < 0 ? -q.y() : q.y(), z);
  });
  SetSpindleRegionsAndFibers(g, &m);
  m.node_sets["sym_x"] = m.node_sets.at("ymin");
  m.node_sets["origin"] = m.node_sets.at("zmin");
  m.node_sets["insertion"] = m.node_sets.at("zmax");
  std::vector<fem::Facet> lat = m.facet_sets["xmin"];
  for (const char* f : {"xmax", "ymax"})
    lat.insert(lat.end(), m.facet_sets[f].begin(), m.facet_sets[f].end());
  m.facet_sets["lateral"] = lat;
  std::vector<int> lat_nodes;
  for (const char* f : {"xmin", "xmax", "ymax"})
    lat_nodes.insert(lat_nodes.end(), m.node_sets.at(f).begin(), m.node_sets.at(f).end());
  std::sort(lat_nodes.begin(), lat_nodes.end());
  lat_nodes.erase(std::unique(lat_nodes.begin(), lat_nodes.end()), lat_nodes.end());
  m.node_sets["lateral"] = lat_nodes;
  m.facet_sets["origin"] = m.facet_sets["zmin"];
  m.facet_sets["insertion"] = m.facet_sets["zmax"];
  return fem::UpgradeToTet10(m);
}

fem::Mesh MakeCylinderQuarter(const CylinderGeometry& g) {
  g.Validate();
  fem::Mesh m = fem::MakeMappedBox(g.n_cross, g.n_cross, g.n_axial, [&](const Eigen::Vector3d& s) {
    const Eigen::Vector2d q = g.radius * QuarterDisk(s(0), s(1));
    return Eigen::Vector3d(q.x(), q.y(), g.length * s(2));
  });
  m.region_names = {"muscle"};
  m.element_fiber.assign(m.NumElements(), Eigen::Vector3d::UnitZ());
  AddSets(&m);
  return fem::UpgradeToTet10(m);
}

double MeshVolume(const fem::Mesh& mesh) {
  double v = 0;
  for (int e = 0; e < mesh.NumElements(); ++e) v += fem::SignedVolume(mesh, e);
  return v;
}

}  // namespace cosim::experiments
