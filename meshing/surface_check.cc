#include "meshing/surface_check.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace cosim::meshing {
namespace {

uint64_t EdgeKey(int a, int b) {
  const auto lo = static_cast<uint32_t>(std::min(a, b)), hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

double SignedVolumeAbout(const TriSurface& s, const std::vector<int>& tris, const Eigen::Vector3d& c) {
  double v = 0;
  for (int t : tris) {
    const auto& f = s.triangles[t];
    v += (s.vertices[f[0]] - c).dot((s.vertices[f[1]] - c).cross(s.vertices[f[2]] - c)) / 6.0;
  }
  return v;
}

}  // namespace

std::string SurfaceCheck::Summary() const {
  std::ostringstream os;
  os << pieces.size() << " piece(s), merged " << merged_vertices << " vertices, dropped "
     << degenerate_triangles << " degenerate and " << duplicate_triangles << " duplicate triangles";
  for (size_t i = 0; i < pieces.size(); ++i) {
    const SurfacePiece& p = pieces[i];
    os << "\n  piece " << i << ": " << p.triangles << " triangles, volume " << p.volume
       << ", area " << p.area << ", open edges " << p.open_edges << ", non-manifold edges "
       << p.nonmanifold_edges << ", misoriented edges " << p.misoriented_edges << ", genus "
       << p.genus;
  }
  return os.str();
}

TriSurface CleanSurface(const TriSurface& in, double tolerance, SurfaceCheck* check) {
  TriSurface out;
  out.name = in.name;
  // Grid hashing: a vertex joins an existing one within `tolerance` in its
  // cell or the 26 neighbouring cells (first come, first kept).
  const double cell = tolerance > 0 ? tolerance : 1e-300;
  std::unordered_map<uint64_t, std::vector<int>> grid;
  auto key = [&](long i, long j, long k) {
    return (static_cast<uint64_t>(i & 0x1FFFFF) << 42) | (static_cast<uint64_t>(j & 0x1FFFFF) << 21) |
           static_cast<uint64_t>(k & 0x1FFFFF);
  };
  std::vector<int> map(in.vertices.size(), -1);
  int merged = 0;
  for (size_t v = 0; v < in.vertices.size(); ++v) {
    const Eigen::Vector3d& x = in.vertices[v];
    const long i = std::lround(std::floor(x.x() / cell)), j = std::lround(std::floor(x.y() / cell)),
               k = std::lround(std::floor(x.z() / cell));
    int found = -1;
    for (long di = -1; di <= 1 && found < 0; ++di)
      for (long dj = -1; dj <= 1 && found < 0; ++dj)
        for (long dk = -1; dk <= 1 && found < 0; ++dk) {
          auto it = grid.find(key(i + di, j + dj, k + dk));
          if (it == grid.end()) continue;
          for (int c : it->second)
            if ((out.vertices[c] - x).norm() <= tolerance) {
              found = c;
              break;
            }
        }
    if (found >= 0) {
      map[v] = found;
      ++merged;
    } else {
      map[v] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(x);
      grid[key(i, j, k)].push_back(map[v]);
    }
  }
  int degenerate = 0, duplicate = 0;
  std::unordered_map<uint64_t, std::vector<int>> seen;  // sorted triple hash -> triangles
  for (const auto& t : in.triangles) {
    std::array<int, 3> u{map[t[0]], map[t[1]], map[t[2]]};
    if (u[0] == u[1] || u[1] == u[2] || u[0] == u[2]) {
      ++degenerate;
      continue;
    }
    const Eigen::Vector3d n =
        (out.vertices[u[1]] - out.vertices[u[0]]).cross(out.vertices[u[2]] - out.vertices[u[0]]);
    if (n.norm() == 0.0) {
      ++degenerate;
      continue;
    }
    std::array<int, 3> s = u;
    std::sort(s.begin(), s.end());
    const uint64_t h = (static_cast<uint64_t>(s[0]) * 73856093u) ^ (static_cast<uint64_t>(s[1]) * 19349663u) ^
                       (static_cast<uint64_t>(s[2]) * 83492791u);
    bool dup = false;
    for (int o : seen[h]) {
      std::array<int, 3> so = out.triangles[o];
      std::sort(so.begin(), so.end());
      if (so == s) dup = true;
    }
    if (dup) {
      ++duplicate;
      continue;
    }
    seen[h].push_back(static_cast<int>(out.triangles.size()));
    out.triangles.push_back(u);
  }
  // Drop unused vertices.
  std::vector<int> used(out.vertices.size(), -1);
  TriSurface compact;
  compact.name = out.name;
  for (auto& t : out.triangles)
    for (int& v : t) {
      if (used[v] < 0) {
        used[v] = static_cast<int>(compact.vertices.size());
        compact.vertices.push_back(out.vertices[v]);
      }
      v = used[v];
    }
  compact.triangles = std::move(out.triangles);
  if (check) {
    check->merged_vertices = merged;
    check->degenerate_triangles = degenerate;
    check->duplicate_triangles = duplicate;
  }
  return compact;
}

std::vector<int> TrianglePieces(const TriSurface& s, int* num_pieces) {
  std::unordered_map<uint64_t, std::vector<int>> edge_tris;
  edge_tris.reserve(s.triangles.size() * 2);
  for (size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      edge_tris[EdgeKey(s.triangles[t][k], s.triangles[t][(k + 1) % 3])].push_back(static_cast<int>(t));
  std::vector<int> piece(s.triangles.size(), -1);
  int n = 0;
  std::vector<int> stack;
  for (size_t seed = 0; seed < s.triangles.size(); ++seed) {
    if (piece[seed] >= 0) continue;
    piece[seed] = n;
    stack.assign(1, static_cast<int>(seed));
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k)
        for (int o : edge_tris[EdgeKey(s.triangles[t][k], s.triangles[t][(k + 1) % 3])])
          if (piece[o] < 0) {
            piece[o] = n;
            stack.push_back(o);
          }
    }
    ++n;
  }
  if (num_pieces) *num_pieces = n;
  return piece;
}

SurfaceCheck CheckSurface(const TriSurface& s) {
  SurfaceCheck c;
  int n = 0;
  const std::vector<int> piece = TrianglePieces(s, &n);
  std::vector<std::vector<int>> tris(n);
  for (size_t t = 0; t < piece.size(); ++t) tris[piece[t]].push_back(static_cast<int>(t));
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : s.vertices) centre += v;
  if (!s.vertices.empty()) centre /= static_cast<double>(s.vertices.size());
  for (int p = 0; p < n; ++p) {
    SurfacePiece sp;
    sp.triangles = static_cast<int>(tris[p].size());
    // Directed edge counts: +1 for a -> b with a < b, -1 otherwise.
    std::unordered_map<uint64_t, std::pair<int, int>> edges;  // key -> (uses, signed sum)
    std::vector<int> verts;
    for (int t : tris[p]) {
      const auto& f = s.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const int a = f[k], b = f[(k + 1) % 3];
        auto& e = edges[EdgeKey(a, b)];
        ++e.first;
        e.second += a < b ? 1 : -1;
        verts.push_back(a);
      }
      sp.area += 0.5 * (s.vertices[f[1]] - s.vertices[f[0]]).cross(s.vertices[f[2]] - s.vertices[f[0]]).norm();
    }
    std::sort(verts.begin(), verts.end());
    sp.vertices = static_cast<int>(std::unique(verts.begin(), verts.end()) - verts.begin());
    sp.edges = static_cast<int>(edges.size());
    for (const auto& [k, e] : edges) {
      if (e.first == 1) ++sp.open_edges;
      else if (e.first > 2) ++sp.nonmanifold_edges;
      else if (e.second != 0) ++sp.misoriented_edges;
    }
    sp.volume = SignedVolumeAbout(s, tris[p], centre);
    sp.genus = sp.Closed() ? (2 - sp.vertices + sp.edges - sp.triangles) / 2 : -1;
    c.volume += sp.volume;
    c.pieces.push_back(sp);
  }
  std::sort(c.pieces.begin(), c.pieces.end(),
            [](const SurfacePiece& a, const SurfacePiece& b) { return std::abs(a.volume) > std::abs(b.volume); });
  return c;
}

TriSurface KeepLargePieces(const TriSurface& s, double min_fraction) {
  int n = 0;
  const std::vector<int> piece = TrianglePieces(s, &n);
  std::vector<std::vector<int>> tris(n);
  for (size_t t = 0; t < piece.size(); ++t) tris[piece[t]].push_back(static_cast<int>(t));
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : s.vertices) centre += v;
  if (!s.vertices.empty()) centre /= static_cast<double>(s.vertices.size());
  std::vector<double> vol(n);
  double vmax = 0;
  for (int p = 0; p < n; ++p) {
    vol[p] = std::abs(SignedVolumeAbout(s, tris[p], centre));
    vmax = std::max(vmax, vol[p]);
  }
  TriSurface out;
  out.name = s.name;
  std::vector<int> map(s.vertices.size(), -1);
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    if (vol[piece[t]] < min_fraction * vmax) continue;
    std::array<int, 3> u;
    for (int k = 0; k < 3; ++k) {
      int& m = map[s.triangles[t][k]];
      if (m < 0) {
        m = static_cast<int>(out.vertices.size());
        out.vertices.push_back(s.vertices[s.triangles[t][k]]);
      }
      u[k] = m;
    }
    out.triangles.push_back(u);
  }
  return out;
}

TriangleQuality MeasureTriangles(const TriSurface& s) {
  TriangleQuality q;
  if (s.triangles.empty()) return q;
  double sum = 0;
  q.min_edge = 1e300;
  for (const auto& t : s.triangles) {
    double tri_min = 180;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = s.vertices[t[k]];
      const Eigen::Vector3d u = s.vertices[t[(k + 1) % 3]] - a, w = s.vertices[t[(k + 2) % 3]] - a;
      const double ang = std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / M_PI;
      tri_min = std::min(tri_min, ang);
      q.max_angle_deg = std::max(q.max_angle_deg, ang);
      const double l = u.norm();
      sum += l;
      q.min_edge = std::min(q.min_edge, l);
      q.max_edge = std::max(q.max_edge, l);
    }
    q.min_angle_deg = std::min(q.min_angle_deg, tri_min);
    if (tri_min < 10.0) ++q.below_10_deg;
  }
  q.mean_edge = sum / (3.0 * static_cast<double>(s.triangles.size()));
  return q;
}

}  // namespace cosim::meshing
