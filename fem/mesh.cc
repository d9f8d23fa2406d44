// Mesh operations: validation, volumes, Tet4 -> Tet10 upgrade, boundary facets.
// Node ordering and the local face table are documented in fem/mesh.h.
#include "fem/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

#include <Eigen/Dense>

#include "fem/tet_topology.h"

namespace cosim::fem {
namespace {

using tet::kEdgeNode;
using tet::kFaceCorners;
using tet::KeyEq;
using tet::KeyLess;
// The six edges in VTK mid-node order 4..9.
constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw MeshError(source + ": " + what);
}

// Jacobian determinant of the 10-node isoparametric map at natural point
// (r, s, t) (corner 0 at the origin, corners 1..3 along r, s, t).
double Tet10JacobianDet(const Mesh& mesh, int e, double r, double s, double t) {
  const double l[4] = {1.0 - r - s - t, r, s, t};
  // dL_i / d(r,s,t)
  const double dl[4][3] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  auto el = mesh.Element(e);
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();  // j(:, k) = dx/d(xi_k)
  for (int i = 0; i < 4; ++i) {
    const double f = 4.0 * l[i] - 1.0;  // d/dL_i of L_i (2 L_i - 1)
    for (int k = 0; k < 3; ++k) j.col(k) += f * dl[i][k] * mesh.nodes[el[i]];
  }
  for (int m = 0; m < 6; ++m) {
    const int a = kEdges[m][0], b = kEdges[m][1];
    for (int k = 0; k < 3; ++k) {
      const double d = 4.0 * (dl[a][k] * l[b] + l[a] * dl[b][k]);
      j.col(k) += d * mesh.nodes[el[4 + m]];
    }
  }
  return j.determinant();
}

uint64_t EdgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

}  // namespace

int Mesh::RegionId(const std::string& name) const {
  auto it = std::find(region_names.begin(), region_names.end(), name);
  return it == region_names.end() ? -1 : static_cast<int>(it - region_names.begin());
}

double SignedVolume(const Mesh& mesh, int e) {
  auto el = mesh.Element(e);
  const Eigen::Vector3d& x0 = mesh.nodes[el[0]];
  Eigen::Matrix3d m;
  m.col(0) = mesh.nodes[el[1]] - x0;
  m.col(1) = mesh.nodes[el[2]] - x0;
  m.col(2) = mesh.nodes[el[3]] - x0;
  return m.determinant() / 6.0;
}

void ValidateMesh(const Mesh& mesh, const std::string& source) {
  const int npe = mesh.NodesPerElem();
  if (mesh.connectivity.size() % npe != 0) {
    Fail(source, "connectivity has " + std::to_string(mesh.connectivity.size()) +
                     " entries, not a multiple of " + std::to_string(npe) + " nodes per element");
  }
  const int ne = mesh.NumElements();
  const int nn = mesh.NumNodes();
  for (int i = 0; i < nn; ++i) {
    const auto& x = mesh.nodes[i];
    if (!x.allFinite()) {
      Fail(source, "node " + std::to_string(i + 1) + " (1-based) has a non-finite coordinate (" +
                       Fmt(x.x()) + ", " + Fmt(x.y()) + ", " + Fmt(x.z()) + ")");
    }
  }
  for (int e = 0; e < ne; ++e) {
    auto el = mesh.Element(e);
    for (int k = 0; k < npe; ++k) {
      if (el[k] < 0 || el[k] >= nn) {
        Fail(source, "element " + std::to_string(e + 1) + " (1-based) local node " +
                         std::to_string(k) + " refers to node index " + std::to_string(el[k]) +
                         " (0-based), outside [0, " + std::to_string(nn) + ")");
      }
    }
    for (int a = 0; a < npe; ++a) {
      for (int b = a + 1; b < npe; ++b) {
        if (el[a] == el[b]) {
          Fail(source, "element " + std::to_string(e + 1) + " (1-based) uses node " +
                           std::to_string(el[a]) + " (0-based) twice (local nodes " +
                           std::to_string(a) + " and " + std::to_string(b) + ")");
        }
      }
    }
  }
  // Regions: empty (one implicit region) or one valid id per element.
  if (!mesh.element_region.empty()) {
    if (static_cast<int>(mesh.element_region.size()) != ne) {
      Fail(source, "element_region has " + std::to_string(mesh.element_region.size()) +
                       " entries for " + std::to_string(ne) + " elements");
    }
    const int nr = static_cast<int>(mesh.region_names.size());
    for (int e = 0; e < ne; ++e) {
      const int r = mesh.element_region[e];
      if (r < 0 || r >= nr) {
        Fail(source, "element " + std::to_string(e + 1) + " (1-based) has region id " +
                         std::to_string(r) + ", outside [0, " + std::to_string(nr) +
                         ") (region_names size)");
      }
    }
  }
  auto check_unit = [&](const Eigen::Vector3d& f, const std::string& what) {
    if (!f.allFinite() || std::abs(f.norm() - 1.0) > 1e-6) {
      Fail(source, what + " is not a unit vector: (" + Fmt(f.x()) + ", " + Fmt(f.y()) + ", " +
                       Fmt(f.z()) + "), length " + Fmt(f.norm()));
    }
  };
  if (!mesh.element_fiber.empty()) {
    if (static_cast<int>(mesh.element_fiber.size()) != ne) {
      Fail(source, "element_fiber has " + std::to_string(mesh.element_fiber.size()) +
                       " entries for " + std::to_string(ne) + " elements");
    }
    for (int e = 0; e < ne; ++e) {
      check_unit(mesh.element_fiber[e], "fiber of element " + std::to_string(e + 1) + " (1-based)");
    }
  }
  if (!mesh.point_fiber.empty()) {
    if (ne == 0 || mesh.point_fiber.size() % ne != 0) {
      Fail(source, "point_fiber has " + std::to_string(mesh.point_fiber.size()) +
                       " entries, not a multiple of " + std::to_string(ne) + " elements");
    }
    for (size_t i = 0; i < mesh.point_fiber.size(); ++i) {
      check_unit(mesh.point_fiber[i], "point_fiber entry " + std::to_string(i + 1) + " (1-based)");
    }
  }
  for (const auto& [name, set] : mesh.node_sets) {
    for (size_t i = 0; i < set.size(); ++i) {
      if (set[i] < 0 || set[i] >= nn) {
        Fail(source, "node set '" + name + "' entry " + std::to_string(i + 1) +
                         " (1-based) is node index " + std::to_string(set[i]) +
                         " (0-based), outside [0, " + std::to_string(nn) + ")");
      }
      if (i > 0 && set[i] <= set[i - 1]) {
        Fail(source, "node set '" + name + "' is not sorted and unique at entry " +
                         std::to_string(i + 1) + " (1-based): " + std::to_string(set[i - 1]) +
                         " then " + std::to_string(set[i]));
      }
    }
  }
  for (const auto& [name, facets] : mesh.facet_sets) {
    for (size_t i = 0; i < facets.size(); ++i) {
      const Facet& f = facets[i];
      const std::string where =
          "facet set '" + name + "' facet " + std::to_string(i + 1) + " (1-based)";
      if (f.num_nodes != 3 && f.num_nodes != 6) {
        Fail(source, where + " has " + std::to_string(f.num_nodes) + " nodes (3 or 6 expected)");
      }
      for (int k = 0; k < f.num_nodes; ++k) {
        if (f.nodes[k] < 0 || f.nodes[k] >= nn) {
          Fail(source, where + " node " + std::to_string(k) + " is node index " +
                           std::to_string(f.nodes[k]) + ", outside [0, " + std::to_string(nn) +
                           ")");
        }
      }
      if (f.element < -1 || f.element >= ne || f.local_face < -1 || f.local_face > 3) {
        Fail(source, where + " has element " + std::to_string(f.element) + " / local_face " +
                         std::to_string(f.local_face) + " out of range");
      }
    }
  }
  // Inverted / degenerate elements, relative to the mean |volume|.
  if (ne == 0) return;
  std::vector<double> vol(ne);
  double mean_abs = 0.0;
  for (int e = 0; e < ne; ++e) {
    vol[e] = SignedVolume(mesh, e);
    mean_abs += std::abs(vol[e]);
  }
  mean_abs /= ne;
  const double tol = 1e-12 * mean_abs;
  for (int e = 0; e < ne; ++e) {
    if (!(vol[e] > tol)) {
      Fail(source, "element " + std::to_string(e + 1) + " (1-based) is " +
                       (vol[e] < 0 ? "inverted" : "degenerate") + ": signed volume " +
                       Fmt(vol[e]) + " mm^3 (mean |volume| " + Fmt(mean_abs) + " mm^3)");
    }
  }
  if (mesh.element_type == ElementType::kTet10) {
    // det J of the quadratic map at the 4 corners and the centroid; for a
    // straight-sided element det J = 6 V everywhere.
    const double pts[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.25, 0.25, 0.25}};
    const char* names[5] = {"corner 0", "corner 1", "corner 2", "corner 3", "centroid"};
    for (int e = 0; e < ne; ++e) {
      for (int p = 0; p < 5; ++p) {
        const double det = Tet10JacobianDet(mesh, e, pts[p][0], pts[p][1], pts[p][2]);
        if (!(det > 6.0 * tol)) {
          Fail(source, "element " + std::to_string(e + 1) +
                           " (1-based, 10-node) has a non-positive Jacobian determinant " +
                           Fmt(det) + " at " + names[p] +
                           " (misplaced mid-edge nodes?); corner volume " + Fmt(vol[e]) + " mm^3");
        }
      }
    }
  }
}

Mesh UpgradeToTet10(const Mesh& tet4) {
  if (tet4.element_type == ElementType::kTet10) return tet4;
  Mesh out;
  out.element_type = ElementType::kTet10;
  out.nodes = tet4.nodes;
  out.element_region = tet4.element_region;
  out.region_names = tet4.region_names;
  out.element_fiber = tet4.element_fiber;
  out.point_fiber = tet4.point_fiber;
  const int ne = tet4.NumElements();
  out.connectivity.reserve(static_cast<size_t>(ne) * 10);
  std::unordered_map<uint64_t, int> mid;  // edge -> new node index
  mid.reserve(static_cast<size_t>(ne) * 2);
  for (int e = 0; e < ne; ++e) {
    auto el = tet4.Element(e);
    for (int k = 0; k < 4; ++k) out.connectivity.push_back(el[k]);
    for (const auto& edge : kEdges) {
      const int a = el[edge[0]], b = el[edge[1]];
      auto [it, inserted] = mid.try_emplace(EdgeKey(a, b), static_cast<int>(out.nodes.size()));
      if (inserted) out.nodes.push_back(0.5 * (tet4.nodes[a] + tet4.nodes[b]));
      out.connectivity.push_back(it->second);
    }
  }
  for (const auto& [name, set] : tet4.node_sets) {
    std::vector<char> in(tet4.nodes.size(), 0);
    for (int n : set) {
      if (n >= 0 && n < tet4.NumNodes()) in[n] = 1;
    }
    std::vector<int> ext = set;
    for (const auto& [key, node] : mid) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      if (in[a] && in[b]) ext.push_back(node);
    }
    std::sort(ext.begin(), ext.end());
    ext.erase(std::unique(ext.begin(), ext.end()), ext.end());
    out.node_sets[name] = std::move(ext);
  }
  for (const auto& [name, facets] : tet4.facet_sets) {
    std::vector<Facet>& dst = out.facet_sets[name];
    dst.reserve(facets.size());
    for (size_t i = 0; i < facets.size(); ++i) {
      Facet f = facets[i];
      if (f.num_nodes == 3) {
        for (int k = 0; k < 3; ++k) {
          const int a = f.nodes[k], b = f.nodes[(k + 1) % 3];
          auto it = mid.find(EdgeKey(a, b));
          if (it == mid.end()) {
            throw MeshError("UpgradeToTet10: facet set '" + name + "' facet " +
                            std::to_string(i + 1) + " (1-based) edge (" + std::to_string(a) +
                            ", " + std::to_string(b) + ") is not an edge of any element");
          }
          f.nodes[3 + k] = it->second;
        }
        f.num_nodes = 6;
      }
      dst.push_back(f);
    }
  }
  return out;
}

std::vector<Facet> BoundaryFacets(const Mesh& mesh) {
  struct Face {
    std::array<int, 3> key;  // sorted corner nodes
    int element;
    int local_face;
  };
  const int ne = mesh.NumElements();
  std::vector<Face> faces;
  faces.reserve(static_cast<size_t>(ne) * 4);
  for (int e = 0; e < ne; ++e) {
    auto el = mesh.Element(e);
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> k = {el[kFaceCorners[f][0]], el[kFaceCorners[f][1]],
                              el[kFaceCorners[f][2]]};
      std::sort(k.begin(), k.end());
      faces.push_back({k, e, f});
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    if (!KeyEq(a.key, b.key)) return KeyLess(a.key, b.key);
    if (a.element != b.element) return a.element < b.element;
    return a.local_face < b.local_face;
  });
  std::vector<Facet> out;
  const bool quad = mesh.element_type == ElementType::kTet10;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && KeyEq(faces[j].key, faces[i].key)) ++j;
    if (j - i > 2) {
      throw MeshError("BoundaryFacets: face (" + std::to_string(faces[i].key[0]) + ", " +
                      std::to_string(faces[i].key[1]) + ", " + std::to_string(faces[i].key[2]) +
                      ") (0-based nodes) is shared by " + std::to_string(j - i) +
                      " elements (non-manifold mesh), e.g. element " +
                      std::to_string(faces[i].element + 1) + " (1-based)");
    }
    if (j - i == 1) {
      const Face& fc = faces[i];
      auto el = mesh.Element(fc.element);
      Facet facet;
      facet.element = fc.element;
      facet.local_face = fc.local_face;
      const int* c = kFaceCorners[fc.local_face];
      for (int k = 0; k < 3; ++k) facet.nodes[k] = el[c[k]];
      if (quad) {
        for (int k = 0; k < 3; ++k) facet.nodes[3 + k] = el[kEdgeNode[c[k]][c[(k + 1) % 3]]];
        facet.num_nodes = 6;
      }
      out.push_back(facet);
    }
    i = j;
  }
  // Deterministic order: by element, then local face.
  std::sort(out.begin(), out.end(), [](const Facet& a, const Facet& b) {
    return a.element != b.element ? a.element < b.element : a.local_face < b.local_face;
  });
  return out;
}

}  // namespace cosim::fem
