#include "fem/io/reader_util.h"

#include <algorithm>

#include "fem/tet_topology.h"

namespace cosim::fem::io {
namespace {
using tet::kEdgeNode;
using tet::kFaceCorners;
using tet::KeyEq;
using tet::KeyLess;

bool SameWinding(const std::array<int, 3>& a, const int* b) {
  for (int r = 0; r < 3; ++r) {
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return true;
  }
  return false;
}
}  // namespace

FaceIndex::FaceIndex(const Mesh& mesh) : mesh_(mesh) {
  const int ne = mesh.NumElements();
  faces_.reserve(static_cast<size_t>(ne) * 4);
  for (int e = 0; e < ne; ++e) {
    auto el = mesh.Element(e);
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> k = {el[kFaceCorners[f][0]], el[kFaceCorners[f][1]],
                              el[kFaceCorners[f][2]]};
      std::sort(k.begin(), k.end());
      faces_.push_back({k, e, f});
    }
  }
  std::sort(faces_.begin(), faces_.end(), [](const Face& a, const Face& b) {
    return !KeyEq(a.key, b.key) ? KeyLess(a.key, b.key) : a.element < b.element;
  });
}

bool FaceIndex::Attach(Facet& facet) const {
  const std::array<int, 3> corners = {facet.nodes[0], facet.nodes[1], facet.nodes[2]};
  std::array<int, 3> key = corners;
  std::sort(key.begin(), key.end());
  auto lo = std::lower_bound(faces_.begin(), faces_.end(), key,
                             [](const Face& f, const std::array<int, 3>& k) { return KeyLess(f.key, k); });
  if (lo == faces_.end() || !KeyEq(lo->key, key)) return false;
  auto hi = lo;
  while (hi != faces_.end() && KeyEq(hi->key, key)) ++hi;
  const Face* chosen = &*lo;
  for (auto it = lo; it != hi; ++it) {
    auto el = mesh_.Element(it->element);
    const int f[3] = {el[kFaceCorners[it->local_face][0]], el[kFaceCorners[it->local_face][1]],
                      el[kFaceCorners[it->local_face][2]]};
    if (SameWinding(corners, f)) {
      chosen = &*it;
      break;
    }
  }
  const bool boundary = (hi - lo) == 1;
  facet.element = chosen->element;
  facet.local_face = chosen->local_face;
  auto el = mesh_.Element(chosen->element);
  const int* c = kFaceCorners[chosen->local_face];
  if (boundary) {
    for (int k = 0; k < 3; ++k) facet.nodes[k] = el[c[k]];
  }
  if (mesh_.element_type == ElementType::kTet10) {
    // Mid-edge nodes follow the (possibly rewritten) corner order.
    for (int k = 0; k < 3; ++k) {
      int la = -1, lb = -1;
      for (int m = 0; m < 4; ++m) {
        if (el[m] == facet.nodes[k]) la = m;
        if (el[m] == facet.nodes[(k + 1) % 3]) lb = m;
      }
      facet.nodes[3 + k] = el[kEdgeNode[la][lb]];
    }
    facet.num_nodes = 6;
  } else {
    for (int k = 3; k < 6; ++k) facet.nodes[k] = -1;
    facet.num_nodes = 3;
  }
  return true;
}

void CompactUnusedNodes(Mesh& mesh, const std::string& source, bool drop_from_node_sets) {
  const int nn = mesh.NumNodes();
  std::vector<int> map(nn, -1);
  for (int n : mesh.connectivity) {
    if (n < 0 || n >= nn) return;  // ValidateMesh reports it
    map[n] = 0;
  }
  int next = 0;
  for (int i = 0; i < nn; ++i) {
    if (map[i] == 0) map[i] = next++;
  }
  if (next == nn) return;
  std::vector<Eigen::Vector3d> nodes(next);
  for (int i = 0; i < nn; ++i) {
    if (map[i] >= 0) nodes[map[i]] = mesh.nodes[i];
  }
  mesh.nodes = std::move(nodes);
  for (int& n : mesh.connectivity) n = map[n];
  for (auto it = mesh.node_sets.begin(); it != mesh.node_sets.end();) {
    std::vector<int> kept;
    for (int n : it->second) {
      if (n < 0 || n >= nn || map[n] < 0) {
        if (drop_from_node_sets) continue;
        throw MeshError(source + ": node set '" + it->first + "' contains node " +
                        std::to_string(n + 1) +
                        " (1-based, in file order) that no volume element uses");
      }
      kept.push_back(map[n]);
    }
    if (kept.empty() && !it->second.empty()) {
      it = mesh.node_sets.erase(it);
    } else {
      it->second = std::move(kept);
      ++it;
    }
  }
  for (auto& [name, facets] : mesh.facet_sets) {
    for (Facet& f : facets) {
      for (int k = 0; k < f.num_nodes; ++k) {
        if (f.nodes[k] < 0 || f.nodes[k] >= nn || map[f.nodes[k]] < 0) {
          throw MeshError(source + ": facet set '" + name +
                          "' uses a node that no volume element uses");
        }
        f.nodes[k] = map[f.nodes[k]];
      }
    }
  }
}

}  // namespace cosim::fem::io
