#include "meshing/tet_mesh.h"

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fem/shape.h"

#define TETLIBRARY
#include <tetgen.h>

namespace cosim::meshing {

double MinDihedralDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& d, double* max_dihedral_deg) {
  const Eigen::Vector3d p[4] = {a, b, c, d};
  // Outward face normals; face i is opposite vertex i.
  Eigen::Vector3d n[4];
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& x = p[(i + 1) % 4];
    const Eigen::Vector3d& y = p[(i + 2) % 4];
    const Eigen::Vector3d& z = p[(i + 3) % 4];
    Eigen::Vector3d m = (y - x).cross(z - x);
    if (m.dot(p[i] - x) > 0) m = -m;
    n[i] = m.normalized();
  }
  double lo = 180, hi = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double ang = 180.0 - std::acos(std::clamp(n[i].dot(n[j]), -1.0, 1.0)) * 180.0 / M_PI;
      lo = std::min(lo, ang);
      hi = std::max(hi, ang);
    }
  if (max_dihedral_deg) *max_dihedral_deg = hi;
  return lo;
}

double RadiusEdgeRatio(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& d) {
  // Circumcentre: solve 2 (p_i - a) . x = |p_i - a|^2 for x = centre - a.
  Eigen::Matrix3d M;
  M.row(0) = 2 * (b - a);
  M.row(1) = 2 * (c - a);
  M.row(2) = 2 * (d - a);
  const Eigen::Vector3d rhs((b - a).squaredNorm(), (c - a).squaredNorm(), (d - a).squaredNorm());
  const double det = M.determinant();
  if (std::abs(det) < 1e-300) return 1e300;
  const double R = M.partialPivLu().solve(rhs).norm();
  const double e = std::min({(b - a).norm(), (c - a).norm(), (d - a).norm(), (c - b).norm(), (d - b).norm(),
                             (d - c).norm()});
  return R / e;
}

namespace {

void FillInput(const fem::TriSurface& surface, tetgenio* in_ptr) {
  tetgenio& in = *in_ptr;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(surface.vertices.size());
  in.pointlist = new REAL[3 * in.numberofpoints];
  for (int i = 0; i < in.numberofpoints; ++i)
    for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = surface.vertices[i][k];
  in.numberoffacets = static_cast<int>(surface.triangles.size());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  in.facetmarkerlist = new int[in.numberoffacets];
  for (int f = 0; f < in.numberoffacets; ++f) {
    tetgenio::facet& fc = in.facetlist[f];
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    fc.numberofholes = 0;
    fc.holelist = nullptr;
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) fc.polygonlist[0].vertexlist[k] = surface.triangles[f][k];
    in.facetmarkerlist[f] = 1;
  }
}

}  // namespace

namespace {

double Orient(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a));
}

// Does segment pq cross triangle abc (proper crossing, not touching)?
bool SegmentCrossesTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double sp = Orient(a, b, c, p), sq = Orient(a, b, c, q);
  if ((sp > 0 && sq > 0) || (sp < 0 && sq < 0) || sp == sq) return false;
  const double u = Orient(p, q, a, b), v = Orient(p, q, b, c), w = Orient(p, q, c, a);
  return (u > 0 && v > 0 && w > 0) || (u < 0 && v < 0 && w < 0);
}

}  // namespace

std::vector<int> SelfIntersectingTriangles(const fem::TriSurface& s) {
  const size_t nt = s.triangles.size();
  if (nt == 0) return {};
  double cell = 0;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) cell = std::max(cell, (s.vertices[t[k]] - s.vertices[t[(k + 1) % 3]]).norm());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  for (const auto& v : s.vertices) lo = lo.cwiseMin(v);
  std::map<std::array<long, 3>, std::vector<int>> grid;
  std::vector<std::array<Eigen::Vector3d, 2>> box(nt);
  for (size_t t = 0; t < nt; ++t) {
    Eigen::Vector3d bl = Eigen::Vector3d::Constant(1e300), bh = -bl;
    for (int v : s.triangles[t]) {
      bl = bl.cwiseMin(s.vertices[v]);
      bh = bh.cwiseMax(s.vertices[v]);
    }
    box[t] = {bl, bh};
    const Eigen::Vector3d a = (bl - lo) / cell, b = (bh - lo) / cell;
    for (long i = static_cast<long>(a.x()); i <= static_cast<long>(b.x()); ++i)
      for (long j = static_cast<long>(a.y()); j <= static_cast<long>(b.y()); ++j)
        for (long k = static_cast<long>(a.z()); k <= static_cast<long>(b.z()); ++k)
          grid[{i, j, k}].push_back(static_cast<int>(t));
  }
  std::vector<char> bad(nt, 0);
  std::set<std::pair<int, int>> tested;
  for (const auto& [key, tris] : grid)
    for (size_t x = 0; x < tris.size(); ++x)
      for (size_t y = x + 1; y < tris.size(); ++y) {
        const int t1 = std::min(tris[x], tris[y]), t2 = std::max(tris[x], tris[y]);
        const auto& A = s.triangles[t1];
        const auto& B = s.triangles[t2];
        int shared = 0;
        for (int u : A)
          for (int v : B) shared += u == v;
        if ((box[t1][0].array() > box[t2][1].array()).any() || (box[t2][0].array() > box[t1][1].array()).any()) continue;
        if (!tested.insert({t1, t2}).second) continue;
        bool hit = false;
        if (shared == 2) {
          // Neighbours across an edge: folded back onto each other?
          const Eigen::Vector3d n1 = (s.vertices[A[1]] - s.vertices[A[0]]).cross(s.vertices[A[2]] - s.vertices[A[0]]);
          const Eigen::Vector3d n2 = (s.vertices[B[1]] - s.vertices[B[0]]).cross(s.vertices[B[2]] - s.vertices[B[0]]);
          hit = n1.dot(n2) < -0.985 * n1.norm() * n2.norm();
        } else {
          // Edges not incident to a shared vertex must not cross the other triangle.
          auto on = [](int v, const std::array<int, 3>& T) { return v == T[0] || v == T[1] || v == T[2]; };
          for (int k = 0; k < 3 && !hit; ++k) {
            const int a0 = A[k], a1 = A[(k + 1) % 3], b0 = B[k], b1 = B[(k + 1) % 3];
            if (!on(a0, B) && !on(a1, B))
              hit = SegmentCrossesTriangle(s.vertices[a0], s.vertices[a1], s.vertices[B[0]], s.vertices[B[1]], s.vertices[B[2]]);
            if (!hit && !on(b0, A) && !on(b1, A))
              hit = SegmentCrossesTriangle(s.vertices[b0], s.vertices[b1], s.vertices[A[0]], s.vertices[A[1]], s.vertices[A[2]]);
          }
        }
        if (hit) bad[t1] = bad[t2] = 1;
      }
  std::vector<int> out;
  for (size_t t = 0; t < nt; ++t)
    if (bad[t]) out.push_back(static_cast<int>(t));
  return out;
}

fem::Mesh Tetrahedralise(const fem::TriSurface& surface, const TetMeshOptions& o) {
  const std::vector<int> crossing = SelfIntersectingTriangles(surface);
  if (!crossing.empty())
    throw std::runtime_error("surface '" + surface.name + "' has " + std::to_string(crossing.size()) +
                             " self-intersecting triangles: TetGen cannot mesh it");
  // TetGen's own test (-d) as the last gate: its meshing step segfaults on what it finds.
  {
    tetgenio din, dout;
    FillInput(surface, &din);
    char dsw[] = "dzQ";
    try {
      tetrahedralize(dsw, &din, &dout);
    } catch (...) {
      throw std::runtime_error("TetGen's self-intersection check failed on surface '" + surface.name + "'");
    }
    if (dout.numberoftrifaces > 0)
      throw std::runtime_error("surface '" + surface.name + "': TetGen finds " + std::to_string(dout.numberoftrifaces) +
                               " intersecting faces (touching or coplanar triangles): it cannot be meshed");
  }
  tetgenio in, out;
  FillInput(surface, &in);
  std::ostringstream sw;
  sw << "pq" << o.radius_edge << "/" << o.min_dihedral_deg;
  if (o.max_volume > 0) sw << "a" << o.max_volume;
  sw << "O" << o.optimisation_level << "/7";
  if (o.keep_surface) sw << "Y";
  sw << "zQ";  // z: number from 0; Q: quiet
  std::string sws = sw.str();
  try {
    tetrahedralize(sws.data(), &in, &out);
  } catch (int code) {
    throw std::runtime_error("TetGen failed on surface '" + surface.name + "' (switches -" + sws + ", error code " +
                             std::to_string(code) +
                             (code == 3 ? ": self-intersecting input" : code == 2 ? ": out of memory" : "") + ")");
  } catch (...) {
    throw std::runtime_error("TetGen failed on surface '" + surface.name + "' (switches -" + sws + ")");
  }
  if (out.numberoftetrahedra <= 0)
    throw std::runtime_error("TetGen made no tetrahedra for surface '" + surface.name + "'");
  fem::Mesh m;
  m.element_type = fem::ElementType::kTet4;
  m.nodes.resize(out.numberofpoints);
  for (int i = 0; i < out.numberofpoints; ++i)
    m.nodes[i] = Eigen::Vector3d(out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]);
  m.connectivity.resize(4 * static_cast<size_t>(out.numberoftetrahedra));
  for (int e = 0; e < out.numberoftetrahedra; ++e) {
    int* t = out.tetrahedronlist + static_cast<size_t>(e) * out.numberofcorners;
    const Eigen::Vector3d& a = m.nodes[t[0]];
    const double det = (m.nodes[t[1]] - a).dot((m.nodes[t[2]] - a).cross(m.nodes[t[3]] - a));
    m.connectivity[4 * e + 0] = t[0];
    m.connectivity[4 * e + 1] = det > 0 ? t[1] : t[2];
    m.connectivity[4 * e + 2] = det > 0 ? t[2] : t[1];
    m.connectivity[4 * e + 3] = t[3];
  }
  m.element_region.assign(out.numberoftetrahedra, 0);
  m.region_names = {surface.name.empty() ? std::string("solid") : surface.name};
  return m;
}

SliverReport RemoveSlivers(fem::Mesh* m, double threshold, int sweeps) {
  SliverReport rep;
  auto tet_min = [&](int e) {
    const auto el = m->Element(e);
    return MinDihedralDeg(m->nodes[el[0]], m->nodes[el[1]], m->nodes[el[2]], m->nodes[el[3]]);
  };
  // (1) Peel boundary slivers (repeat: peeling exposes new boundary faces).
  for (int pass = 0; pass < 3; ++pass) {
    std::map<std::array<int, 3>, int> face_count;
    static const int kF[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    const int ne = m->NumElements();
    for (int e = 0; e < ne; ++e)
      for (const auto& f : kF) {
        std::array<int, 3> k{m->Element(e)[f[0]], m->Element(e)[f[1]], m->Element(e)[f[2]]};
        std::sort(k.begin(), k.end());
        ++face_count[k];
      }
    std::vector<char> drop(ne, 0);
    int dropped = 0;
    for (int e = 0; e < ne; ++e) {
      if (tet_min(e) >= threshold) continue;
      int boundary = 0;
      for (const auto& f : kF) {
        std::array<int, 3> k{m->Element(e)[f[0]], m->Element(e)[f[1]], m->Element(e)[f[2]]};
        std::sort(k.begin(), k.end());
        boundary += face_count[k] == 1;
      }
      if (boundary >= 2) {
        drop[e] = 1;
        ++dropped;
        rep.peeled_volume += fem::SignedVolume(*m, e);
      }
    }
    if (!dropped) break;
    rep.peeled += dropped;
    std::vector<int> conn;
    std::vector<int> region;
    for (int e = 0; e < ne; ++e) {
      if (drop[e]) continue;
      for (int v : m->Element(e)) conn.push_back(v);
      region.push_back(m->element_region.empty() ? 0 : m->element_region[e]);
    }
    m->connectivity = conn;
    m->element_region = region;
  }
  // Drop nodes no element uses any more.
  {
    std::vector<int> map(m->nodes.size(), -1);
    std::vector<Eigen::Vector3d> nodes;
    for (int& v : m->connectivity) {
      if (map[v] < 0) {
        map[v] = static_cast<int>(nodes.size());
        nodes.push_back(m->nodes[v]);
      }
      v = map[v];
    }
    m->nodes = nodes;
  }
  // (2) Smooth interior nodes of slivers.
  const int ne = m->NumElements();
  std::vector<std::vector<int>> ball(m->nodes.size());
  for (int e = 0; e < ne; ++e)
    for (int v : m->Element(e)) ball[v].push_back(e);
  std::vector<char> on_boundary(m->nodes.size(), 0);
  for (const fem::Facet& f : fem::BoundaryFacets(*m))
    for (int k = 0; k < 3; ++k) on_boundary[f.nodes[k]] = 1;
  auto ball_min = [&](int v) {
    double lo = 180;
    for (int e : ball[v]) {
      const auto el = m->Element(e);
      const Eigen::Vector3d& a = m->nodes[el[0]];
      if ((m->nodes[el[1]] - a).dot((m->nodes[el[2]] - a).cross(m->nodes[el[3]] - a)) <= 0) return -1.0;
      lo = std::min(lo, tet_min(e));
    }
    return lo;
  };
  std::set<int> smoothed;
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (int e = 0; e < ne; ++e) {
      if (tet_min(e) >= threshold) continue;
      for (int v : m->Element(e)) {
        if (on_boundary[v]) continue;
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        int n = 0;
        for (int f : ball[v])
          for (int w : m->Element(f))
            if (w != v) {
              c += m->nodes[w];
              ++n;
            }
        const Eigen::Vector3d old = m->nodes[v];
        const double before = ball_min(v);
        for (double step : {1.0, 0.5, 0.25}) {
          m->nodes[v] = old + step * (c / n - old);
          if (ball_min(v) > before + 1e-9) {
            smoothed.insert(v);
            break;
          }
          m->nodes[v] = old;
        }
      }
    }
  rep.smoothed_nodes = static_cast<int>(smoothed.size());
  for (int e = 0; e < ne; ++e) rep.remaining += tet_min(e) < threshold;
  return rep;
}

double JacobianRatio(const fem::Mesh& m, int e) {
  static const std::vector<Eigen::Vector3d> pts = [] {
    std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0, 0}, {0.5, 0.5, 0},
                                      {0, 0.5, 0}, {0, 0, 0.5}, {0.5, 0, 0.5}, {0, 0.5, 0.5}, {0.25, 0.25, 0.25}};
    for (const auto& q : fem::StiffnessRule(fem::ElementType::kTet10)) p.push_back(q.xi);
    return p;
  }();
  const auto el = m.Element(e);
  const int n = m.NodesPerElem();
  std::vector<double> N(n);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(n, 3);
  double lo = 1e300, hi = -1e300;
  for (const auto& xi : pts) {
    fem::ShapeFunctions(m.element_type, xi, N.data(), &dN);
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int a = 0; a < n; ++a) J += m.nodes[el[a]] * dN.row(a);
    const double d = J.determinant();
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (!(hi > 0)) return -1.0;
  return lo / hi;
}

double CurvedVolume(const fem::Mesh& m, int e) {
  // Degree-3 rule on the unit tetrahedron (Stroud T3:3-1; weights sum to 1/6):
  // the centroid with weight -4/5 and four points (1/2, 1/6, 1/6) with 9/20.
  static const std::array<std::pair<Eigen::Vector3d, double>, 5> rule = {{
      {{0.25, 0.25, 0.25}, -0.8 / 6.0},
      {{1.0 / 6, 1.0 / 6, 1.0 / 6}, 0.45 / 6.0},
      {{0.5, 1.0 / 6, 1.0 / 6}, 0.45 / 6.0},
      {{1.0 / 6, 0.5, 1.0 / 6}, 0.45 / 6.0},
      {{1.0 / 6, 1.0 / 6, 0.5}, 0.45 / 6.0},
  }};
  const auto el = m.Element(e);
  const int n = m.NodesPerElem();
  std::vector<double> N(n);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(n, 3);
  double v = 0;
  for (const auto& [xi, w] : rule) {
    fem::ShapeFunctions(m.element_type, xi, N.data(), &dN);
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int a = 0; a < n; ++a) J += m.nodes[el[a]] * dN.row(a);
    v += w * J.determinant();
  }
  return v;
}

CurveReport CurveBoundaryEdges(fem::Mesh* m, const std::vector<int>& elements,
                               const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& target,
                               double min_ratio) {
  CurveReport rep;
  if (m->element_type != fem::ElementType::kTet10)
    throw std::invalid_argument("CurveBoundaryEdges: needs a Tet10 mesh");
  static const int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  // Boundary faces of the element subset (sorted corner keys used once).
  std::map<std::array<int, 3>, int> face_count;
  static const int kF[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (int e : elements)
    for (const auto& f : kF) {
      std::array<int, 3> k{m->Element(e)[f[0]], m->Element(e)[f[1]], m->Element(e)[f[2]]};
      std::sort(k.begin(), k.end());
      ++face_count[k];
    }
  std::map<std::pair<int, int>, int> mid_of;  // corner pair -> mid-edge node
  std::map<int, std::vector<int>> ball;       // mid node -> elements of the subset
  for (int e : elements) {
    const auto el = m->Element(e);
    for (int k = 0; k < 6; ++k) {
      const int a = el[kEdge[k][0]], b = el[kEdge[k][1]];
      mid_of[{std::min(a, b), std::max(a, b)}] = el[4 + k];
      ball[el[4 + k]].push_back(e);
    }
  }
  std::set<int> boundary_mids;
  for (const auto& [k, c] : face_count) {
    if (c != 1) continue;
    for (int i = 0; i < 3; ++i) {
      const int a = k[i], b = k[(i + 1) % 3];
      boundary_mids.insert(mid_of.at({std::min(a, b), std::max(a, b)}));
    }
  }
  // Corners of each boundary mid node (for the chord midpoint).
  std::map<int, std::pair<int, int>> ends;
  for (const auto& [pr, mid] : mid_of)
    if (boundary_mids.count(mid)) ends[mid] = pr;
  auto ball_ratio = [&](int node) {
    double worst = 1e300;
    for (int e : ball.at(node)) worst = std::min(worst, JacobianRatio(*m, e));
    return worst;
  };
  // Pass 1: each boundary mid node as far towards the surface as the elements allow.
  std::map<int, Eigen::Vector3d> goal, chord;
  std::map<int, double> reached;  // fraction of the move taken
  for (int mid : boundary_mids) {
    const auto [a, b] = ends.at(mid);
    chord[mid] = 0.5 * (m->nodes[a] + m->nodes[b]);
    goal[mid] = target(chord[mid]);
    reached[mid] = 0;
    for (double f : {1.0, 0.5, 0.25}) {
      m->nodes[mid] = chord[mid] + f * (goal[mid] - chord[mid]);
      if (ball_ratio(mid) >= min_ratio) {
        reached[mid] = f;
        break;
      }
    }
    if (reached[mid] == 0) m->nodes[mid] = chord[mid];
  }
  // Pass 2: where a boundary node was held back, carry half of the mean
  // displacement of the boundary mid nodes of the same element into the
  // element's interior mid nodes (a blend of the curved face into the
  // volume), if that keeps the elements valid; then try the held-back moves again.
  std::set<int> held;
  for (int mid : boundary_mids)
    if (reached[mid] < 1.0) held.insert(mid);
  if (!held.empty()) {
    std::set<int> blended;
    for (int mid : held)
      for (int e : ball.at(mid)) {
        const auto el = m->Element(e);
        Eigen::Vector3d disp = Eigen::Vector3d::Zero();
        int nb = 0;
        for (int k = 0; k < 6; ++k)
          if (boundary_mids.count(el[4 + k])) {
            disp += goal[el[4 + k]] - chord[el[4 + k]];
            ++nb;
          }
        if (nb == 0) continue;
        disp /= nb;
        for (int k = 0; k < 6; ++k) {
          const int im = el[4 + k];
          if (boundary_mids.count(im) || blended.count(im)) continue;
          const Eigen::Vector3d old = m->nodes[im];
          const double before = ball_ratio(im);
          m->nodes[im] = old + 0.5 * disp;
          if (ball_ratio(im) < std::min(before, min_ratio)) m->nodes[im] = old;
          else blended.insert(im);
        }
      }
    rep.blended = static_cast<int>(blended.size());
    for (int mid : held) {
      const Eigen::Vector3d keep = m->nodes[mid];
      for (double f : {1.0, 0.75, 0.5, 0.25}) {
        if (f <= reached[mid]) break;
        m->nodes[mid] = chord[mid] + f * (goal[mid] - chord[mid]);
        if (ball_ratio(mid) >= min_ratio) {
          reached[mid] = f;
          break;
        }
        m->nodes[mid] = keep;
      }
    }
  }
  for (int mid : boundary_mids) {
    ++rep.edges;
    if (reached[mid] == 1.0) ++rep.full;
    else if (reached[mid] > 0) ++rep.partial;
    else ++rep.kept;
    rep.max_move = std::max(rep.max_move, (m->nodes[mid] - chord[mid]).norm());
    rep.min_ratio = std::min(rep.min_ratio, ball_ratio(mid));
  }
  return rep;
}

TetQuality MeasureTets(const fem::Mesh& mesh) { return MeasureTets(mesh, 0, mesh.NumElements()); }

TetQuality MeasureTets(const fem::Mesh& mesh, int first, int last) {
  TetQuality q;
  q.elements = last - first;
  std::vector<char> used(mesh.nodes.size(), 0);
  double edge_sum = 0, re_sum = 0;
  q.min_edge = 1e300;
  for (int e = first; e < last; ++e) {
    const auto el = mesh.Element(e);
    for (int v : el) used[v] = 1;
    const Eigen::Vector3d &a = mesh.nodes[el[0]], &b = mesh.nodes[el[1]], &c = mesh.nodes[el[2]],
                          &d = mesh.nodes[el[3]];
    double hi = 0;
    const double lo = MinDihedralDeg(a, b, c, d, &hi);
    q.min_dihedral_deg = std::min(q.min_dihedral_deg, lo);
    q.max_dihedral_deg = std::max(q.max_dihedral_deg, hi);
    if (lo < 5) ++q.dihedral_below_5;
    if (lo < 10) ++q.dihedral_below_10;
    const double re = RadiusEdgeRatio(a, b, c, d);
    q.max_radius_edge = std::max(q.max_radius_edge, re);
    re_sum += re;
    const Eigen::Vector3d p[4] = {a, b, c, d};
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double l = (p[i] - p[j]).norm();
        edge_sum += l;
        q.min_edge = std::min(q.min_edge, l);
      }
    q.volume += (b - a).dot((c - a).cross(d - a)) / 6.0;
  }
  q.nodes = static_cast<int>(std::count(used.begin(), used.end(), 1));
  if (q.elements > 0) {
    q.mean_edge = edge_sum / (6.0 * q.elements);
    q.mean_radius_edge = re_sum / q.elements;
  }
  return q;
}

}  // namespace cosim::meshing
