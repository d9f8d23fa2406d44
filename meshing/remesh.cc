#include "meshing/remesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "meshing/surface_check.h"

namespace cosim::meshing {
namespace {

uint64_t Dir(int a, int b) { return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b); }

// A triangle mesh with incremental adjacency: a directed-edge map (a -> b to
// the triangle holding it) and incident triangles per vertex.
class Editor {
 public:
  explicit Editor(const fem::TriSurface& s) : pos_(s.vertices), vtris_(s.vertices.size()) {
    alive_v_.assign(pos_.size(), 1);
    for (const auto& t : s.triangles) Add(t[0], t[1], t[2]);
  }

  fem::TriSurface ToSurface(const std::string& name) const {
    fem::TriSurface s;
    s.name = name;
    std::vector<int> map(pos_.size(), -1);
    for (size_t t = 0; t < tri_.size(); ++t) {
      if (!alive_t_[t]) continue;
      std::array<int, 3> u;
      for (int k = 0; k < 3; ++k) {
        int& m = map[tri_[t][k]];
        if (m < 0) {
          m = static_cast<int>(s.vertices.size());
          s.vertices.push_back(pos_[tri_[t][k]]);
        }
        u[k] = m;
      }
      s.triangles.push_back(u);
    }
    return s;
  }

  // Undirected edges (a < b) of alive triangles.
  std::vector<std::pair<int, int>> Edges() const {
    std::vector<std::pair<int, int>> e;
    for (size_t t = 0; t < tri_.size(); ++t) {
      if (!alive_t_[t]) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = tri_[t][k], b = tri_[t][(k + 1) % 3];
        if (a < b) e.emplace_back(a, b);
      }
    }
    return e;
  }

  bool HasEdge(int a, int b) const { return dir_.count(Dir(a, b)) || dir_.count(Dir(b, a)); }
  int TriOf(int a, int b) const {
    auto it = dir_.find(Dir(a, b));
    return it == dir_.end() ? -1 : it->second;
  }
  int Third(int t, int a, int b) const {
    for (int v : tri_[t])
      if (v != a && v != b) return v;
    return -1;
  }
  std::vector<int> Neighbours(int v) const {
    std::vector<int> n;
    for (int t : vtris_[v])
      for (int w : tri_[t])
        if (w != v) n.push_back(w);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }
  int Valence(int v) const { return static_cast<int>(vtris_[v].size()); }  // closed manifold
  Eigen::Vector3d Normal(int t) const {
    const auto& f = tri_[t];
    return (pos_[f[1]] - pos_[f[0]]).cross(pos_[f[2]] - pos_[f[0]]);
  }

  bool Split(int a, int b, const Eigen::Vector3d& p) {
    const int t1 = TriOf(a, b), t2 = TriOf(b, a);
    if (t1 < 0 || t2 < 0) return false;
    const int c = Third(t1, a, b), d = Third(t2, a, b);
    Remove(t1);
    Remove(t2);
    const int m = static_cast<int>(pos_.size());
    pos_.push_back(p);
    alive_v_.push_back(1);
    vtris_.emplace_back();
    Add(a, m, c);
    Add(m, b, c);
    Add(b, m, d);
    Add(m, a, d);
    return true;
  }

  // Removes vertex a, merging it into b, which moves to p.
  bool Collapse(int a, int b, const Eigen::Vector3d& p, double max_edge) {
    const int t1 = TriOf(a, b), t2 = TriOf(b, a);
    if (t1 < 0 || t2 < 0) return false;
    const int c = Third(t1, a, b), d = Third(t2, a, b);
    if (c == d) return false;
    // Link condition: a and b share exactly the neighbours c and d.
    const std::vector<int> na = Neighbours(a), nb = Neighbours(b);
    std::vector<int> common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != 2) return false;
    if (Valence(c) <= 3 || Valence(d) <= 3) return false;
    if (Valence(a) + Valence(b) - 4 < 3) return false;
    for (int x : na)
      if (x != b && (pos_[x] - p).norm() > max_edge) return false;
    for (int x : nb)
      if (x != a && (pos_[x] - p).norm() > max_edge) return false;
    // No flipped or degenerate triangle around a or b after the move.
    auto ok_after = [&](int t, int moved) {
      if (t == t1 || t == t2) return true;
      std::array<Eigen::Vector3d, 3> q;
      for (int k = 0; k < 3; ++k) q[k] = (tri_[t][k] == moved) ? p : pos_[tri_[t][k]];
      const Eigen::Vector3d n1 = (q[1] - q[0]).cross(q[2] - q[0]);
      const Eigen::Vector3d n0 = Normal(t);
      return n1.dot(n0) > 0.2 * n1.norm() * n0.norm() && n1.norm() > 1e-12 * n0.norm();
    };
    for (int t : vtris_[a])
      if (!ok_after(t, a)) return false;
    for (int t : vtris_[b])
      if (!ok_after(t, b)) return false;
    std::vector<std::array<int, 3>> readd;
    const std::vector<int> around = vtris_[a];
    for (int t : around) {
      std::array<int, 3> f = tri_[t];
      Remove(t);
      if (t == t1 || t == t2) continue;
      for (int& v : f)
        if (v == a) v = b;
      readd.push_back(f);
    }
    for (const auto& f : readd) Add(f[0], f[1], f[2]);
    pos_[b] = p;
    alive_v_[a] = 0;
    return true;
  }

  bool Flip(int a, int b) {
    const int t1 = TriOf(a, b), t2 = TriOf(b, a);
    if (t1 < 0 || t2 < 0) return false;
    const int c = Third(t1, a, b), d = Third(t2, a, b);
    if (c == d || HasEdge(c, d)) return false;
    if (Valence(a) <= 3 || Valence(b) <= 3) return false;
    auto dev = [](int v) { return std::abs(v - 6); };
    const int before = dev(Valence(a)) + dev(Valence(b)) + dev(Valence(c)) + dev(Valence(d));
    const int after = dev(Valence(a) - 1) + dev(Valence(b) - 1) + dev(Valence(c) + 1) + dev(Valence(d) + 1);
    if (after >= before) return false;
    // Geometry: both new triangles agree with the old normals (no fold).
    const Eigen::Vector3d n0 = (Normal(t1).normalized() + Normal(t2).normalized());
    const Eigen::Vector3d m1 = (pos_[a] - pos_[c]).cross(pos_[d] - pos_[c]);
    const Eigen::Vector3d m2 = (pos_[b] - pos_[d]).cross(pos_[c] - pos_[d]);
    if (m1.dot(n0) <= 0.3 * m1.norm() * n0.norm() || m2.dot(n0) <= 0.3 * m2.norm() * n0.norm()) return false;
    Remove(t1);
    Remove(t2);
    Add(c, a, d);
    Add(d, b, c);
    return true;
  }

  bool Alive(int v) const { return alive_v_[v] != 0; }
  size_t NumVertices() const { return pos_.size(); }
  Eigen::Vector3d& Pos(int v) { return pos_[v]; }
  const Eigen::Vector3d& Pos(int v) const { return pos_[v]; }
  const std::vector<int>& Tris(int v) const { return vtris_[v]; }
  const std::array<int, 3>& Tri(int t) const { return tri_[t]; }

 private:
  void Add(int a, int b, int c) {
    const int t = static_cast<int>(tri_.size());
    tri_.push_back({a, b, c});
    alive_t_.push_back(1);
    for (int k = 0; k < 3; ++k) {
      const int u = tri_[t][k], w = tri_[t][(k + 1) % 3];
      auto [it, fresh] = dir_.emplace(Dir(u, w), t);
      if (!fresh) throw std::logic_error("remesh: non-manifold edge created");
      vtris_[u].push_back(t);
    }
  }
  void Remove(int t) {
    alive_t_[t] = 0;
    for (int k = 0; k < 3; ++k) {
      const int u = tri_[t][k], w = tri_[t][(k + 1) % 3];
      dir_.erase(Dir(u, w));
      auto& vt = vtris_[u];
      vt.erase(std::find(vt.begin(), vt.end(), t));
    }
  }

  std::vector<Eigen::Vector3d> pos_;
  std::vector<char> alive_v_;
  std::vector<std::array<int, 3>> tri_;
  std::vector<char> alive_t_;
  std::vector<std::vector<int>> vtris_;
  std::unordered_map<uint64_t, int> dir_;
};

std::vector<Eigen::Vector3d> VertexNormals(const fem::TriSurface& s, double* area) {
  std::vector<Eigen::Vector3d> n(s.vertices.size(), Eigen::Vector3d::Zero());
  double a = 0;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d m = (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]);
    a += 0.5 * m.norm();
    for (int v : t) n[v] += m;
  }
  for (auto& x : n)
    if (x.norm() > 0) x.normalize();
  if (area) *area = a;
  return n;
}

}  // namespace

fem::TriSurface IsotropicRemesh(const fem::TriSurface& in, const RemeshOptions& o, const Projector& project) {
  const SurfaceCheck check = CheckSurface(in);
  for (const SurfacePiece& p : check.pieces)
    if (!p.Closed())
      throw std::invalid_argument("remesh: surface '" + in.name + "' is not a closed, oriented 2-manifold (" +
                                  std::to_string(p.open_edges) + " open, " + std::to_string(p.nonmanifold_edges) +
                                  " non-manifold, " + std::to_string(p.misoriented_edges) + " misoriented edges)");
  fem::TriSurface cur = in;
  for (int it = 0; it < o.iterations; ++it) {
    Editor e(cur);
    // Target edge per vertex (vertices added by splits get theirs on demand).
    std::vector<double> L(e.NumVertices(), o.target_edge);
    if (o.sizing)
      for (size_t v = 0; v < L.size(); ++v) L[v] = std::min(o.target_edge, o.sizing(e.Pos(static_cast<int>(v))));
    auto target = [&](int a, int b) {
      while (L.size() < e.NumVertices())
        L.push_back(o.sizing ? std::min(o.target_edge, o.sizing(e.Pos(static_cast<int>(L.size())))) : o.target_edge);
      return 0.5 * (L[a] + L[b]);
    };
    // 1. Split long edges (repeat until none is left; each pass halves them).
    for (int pass = 0; pass < 8; ++pass) {
      bool any = false;
      for (auto [a, b] : e.Edges()) {
        if (e.TriOf(a, b) < 0) continue;  // edge changed in this pass
        if ((e.Pos(a) - e.Pos(b)).norm() <= 4.0 / 3.0 * target(a, b)) continue;
        any |= e.Split(a, b, project(0.5 * (e.Pos(a) + e.Pos(b))));
      }
      if (!any) break;
    }
    // 2. Collapse short edges (to the midpoint).
    for (int pass = 0; pass < 8; ++pass) {
      bool any = false;
      for (auto [a, b] : e.Edges()) {
        if (!e.Alive(a) || !e.Alive(b) || e.TriOf(a, b) < 0) continue;
        const double t = target(a, b);
        if ((e.Pos(a) - e.Pos(b)).norm() >= 4.0 / 5.0 * t) continue;
        const Eigen::Vector3d mid = project(0.5 * (e.Pos(a) + e.Pos(b)));
        any |= e.Collapse(a, b, mid, 4.0 / 3.0 * t);
      }
      if (!any) break;
    }
    // 3. Flip towards valence 6.
    for (int pass = 0; pass < 4; ++pass) {
      bool any = false;
      for (auto [a, b] : e.Edges())
        if (e.TriOf(a, b) >= 0) any |= e.Flip(a, b);
      if (!any) break;
    }
    // 4. Tangential relaxation towards the area-weighted centroid, 5. project.
    cur = e.ToSurface(in.name);
    Editor r(cur);
    const std::vector<Eigen::Vector3d> normal = VertexNormals(cur, nullptr);
    std::vector<Eigen::Vector3d> next = cur.vertices;
    for (size_t v = 0; v < cur.vertices.size(); ++v) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      double w = 0;
      for (int t : r.Tris(static_cast<int>(v))) {
        const auto& f = r.Tri(t);
        const Eigen::Vector3d tc = (r.Pos(f[0]) + r.Pos(f[1]) + r.Pos(f[2])) / 3.0;
        const double a = r.Normal(t).norm();
        c += a * tc;
        w += a;
      }
      if (w <= 0) continue;
      c /= w;
      const Eigen::Vector3d d = c - cur.vertices[v];
      next[v] = project(cur.vertices[v] + o.relaxation * (d - d.dot(normal[v]) * normal[v]));
    }
    cur.vertices = next;
  }
  return cur;
}

void RefineTriangles(fem::TriSurface* s, const std::vector<int>& tris, const Projector& project) {
  Editor e(*s);
  std::vector<std::pair<int, int>> edges;
  for (int t : tris)
    for (int k = 0; k < 3; ++k) {
      const int a = s->triangles[t][k], b = s->triangles[t][(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (auto [a, b] : edges)
    if (e.TriOf(a, b) >= 0) e.Split(a, b, project(0.5 * (e.Pos(a) + e.Pos(b))));
  for (int pass = 0; pass < 2; ++pass)
    for (auto [a, b] : e.Edges())
      if (e.TriOf(a, b) >= 0) e.Flip(a, b);
  *s = e.ToSurface(s->name);
}

void SmoothAround(fem::TriSurface* s, const std::vector<int>& tris, int rings, int steps, const Projector& project) {
  std::vector<std::vector<int>> nb(s->vertices.size());
  for (const auto& t : s->triangles)
    for (int k = 0; k < 3; ++k) {
      nb[t[k]].push_back(t[(k + 1) % 3]);
      nb[t[k]].push_back(t[(k + 2) % 3]);
    }
  for (auto& n : nb) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  std::vector<char> in(s->vertices.size(), 0);
  for (int t : tris)
    for (int v : s->triangles[t]) in[v] = 1;
  for (int r = 0; r < rings; ++r) {
    std::vector<char> next = in;
    for (size_t v = 0; v < in.size(); ++v)
      if (in[v])
        for (int w : nb[v]) next[w] = 1;
    in = next;
  }
  for (int it = 0; it < steps; ++it) {
    std::vector<Eigen::Vector3d> p = s->vertices;
    for (size_t v = 0; v < in.size(); ++v) {
      if (!in[v] || nb[v].empty()) continue;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int w : nb[v]) c += s->vertices[w];
      p[v] = project(c / static_cast<double>(nb[v].size()));
    }
    s->vertices = p;
  }
}

double CorrectVolume(fem::TriSurface* s, double target_volume, int steps,
                     const std::function<double(const Eigen::Vector3d&)>& weight) {
  double total = 0;
  std::vector<double> w(s->vertices.size(), 1.0);
  if (weight)
    for (size_t v = 0; v < w.size(); ++v) w[v] = std::clamp(weight(s->vertices[v]), 0.0, 1.0);
  for (int i = 0; i < steps; ++i) {
    // Weighted area: dV/dd = sum over triangles of area x mean corner weight.
    const std::vector<Eigen::Vector3d> n = VertexNormals(*s, nullptr);
    double area = 0;
    for (const auto& t : s->triangles) {
      const double a = 0.5 * (s->vertices[t[1]] - s->vertices[t[0]]).cross(s->vertices[t[2]] - s->vertices[t[0]]).norm();
      area += a * (w[t[0]] + w[t[1]] + w[t[2]]) / 3.0;
    }
    const double dv = target_volume - fem::EnclosedVolume(*s);
    if (area <= 0) break;
    const double d = dv / area;
    for (size_t v = 0; v < s->vertices.size(); ++v) s->vertices[v] += d * w[v] * n[v];
    total += d;
  }
  return total;
}

}  // namespace cosim::meshing
