#include "fem/contact.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "fem/contact_geometry.h"

namespace cosim::fem {

using namespace contact_detail;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A master triangle surface with its current geometry.
struct Surface {
  std::string name;
  bool rigid = true;
  std::vector<Eigen::Vector3d> ref;        // rigid: reference vertices [mm]
  std::vector<int> node;                   // deformable: mesh node of each vertex
  std::vector<std::array<int, 3>> tris;
  std::vector<std::array<int, 3>> neighbor;  // triangle across edge k (k, k+1), -1 if none
  // Deformable Tet10 masters: the 6-node facets (local vertex ids). Facet f
  // owns the flat sub-triangles tris[4f .. 4f+3] (broad phase, pseudo-
  // normals); the gap is computed on the curved facet.
  std::vector<std::array<int, 6>> quads;
  std::vector<std::array<int, 3>> quad_neighbor;  // facet across edge k (corners k, k+1), -1 if none
  RigidMotion motion;
  std::optional<Eigen::Isometry3d> pose;
  double mean_edge = 0.0;
  // Current geometry (Update).
  std::vector<Eigen::Vector3d> x, face_n, vert_n;
  std::vector<Aabb> boxes;
  Bvh bvh;

  void Topology() {
    std::map<std::pair<int, int>, std::pair<int, int>> edges;  // (lo, hi) -> (tri, k)
    neighbor.assign(tris.size(), {-1, -1, -1});
    double sum = 0;
    for (size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = tris[t][k], b = tris[t][(k + 1) % 3];
        const auto key = std::minmax(a, b);
        auto it = edges.find(key);
        if (it == edges.end()) {
          edges[key] = {static_cast<int>(t), k};
        } else {
          neighbor[t][k] = it->second.first;
          neighbor[it->second.first][it->second.second] = static_cast<int>(t);
        }
      }
    quad_neighbor.assign(quads.size(), {-1, -1, -1});
    std::map<std::pair<int, int>, int> quad_edges;
    for (size_t f = 0; f < quads.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const auto key = std::minmax(quads[f][k], quads[f][(k + 1) % 3]);
        auto it = quad_edges.find(key);
        if (it == quad_edges.end()) {
          quad_edges[key] = static_cast<int>(f) * 3 + k;
        } else {
          quad_neighbor[f][k] = it->second / 3;
          quad_neighbor[it->second / 3][it->second % 3] = static_cast<int>(f);
        }
      }
    const std::vector<Eigen::Vector3d>& X = ref;
    if (!X.empty()) {
      for (const auto& t : tris)
        for (int k = 0; k < 3; ++k) sum += (X[t[k]] - X[t[(k + 1) % 3]]).norm();
      mean_edge = tris.empty() ? 0.0 : sum / (3.0 * tris.size());
    }
  }

  void Geometry(bool rebuild_tree = true) {
    const size_t nt = tris.size();
    face_n.resize(nt);
    vert_n.assign(x.size(), Eigen::Vector3d::Zero());
    boxes.resize(nt);
    for (size_t t = 0; t < nt; ++t) {
      const Eigen::Vector3d &a = x[tris[t][0]], &b = x[tris[t][1]], &c = x[tris[t][2]];
      Eigen::Vector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      face_n[t] = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
      Aabb box;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& p = x[tris[t][k]];
        box.Grow(p);
        // Angle-weighted vertex pseudo-normal.
        const Eigen::Vector3d e1 = (x[tris[t][(k + 1) % 3]] - p).normalized();
        const Eigen::Vector3d e2 = (x[tris[t][(k + 2) % 3]] - p).normalized();
        vert_n[tris[t][k]] += std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * face_n[t];
      }
      boxes[t] = box;
    }
    if (rebuild_tree) bvh.Build(boxes);
  }

  bool quadratic() const { return !quads.empty(); }
  QuadNodes QuadX(int f) const {
    QuadNodes q;
    for (int k = 0; k < 6; ++k) q[k] = x[quads[f][k]];
    return q;
  }
  // Pseudo-normal of edge k of curved facet f at the closest point c: the sum
  // of the unit normals of both facets at that point.
  Eigen::Vector3d QuadEdgeNormal(int f, int k, const QuadNodes& xf, const QuadClosest& c) const {
    Eigen::Vector3d n = QuadNormal(xf, c.xi, c.eta);
    const int o = quad_neighbor[f][k];
    if (o < 0) return n;
    int ko = 0;
    for (int j = 0; j < 3; ++j)
      if (quads[o][j] != quads[f][k] && quads[o][j] != quads[f][(k + 1) % 3]) ko = (j + 1) % 3;
    // Neighbour's edge ko runs from its corner ko to ko+1.
    const double to = quads[o][ko] == quads[f][k] ? c.t : 1.0 - c.t;
    const double L[3] = {ko == 0 ? 1 - to : (ko == 2 ? to : 0.0), ko == 0 ? to : (ko == 1 ? 1 - to : 0.0),
                         ko == 1 ? to : (ko == 2 ? 1 - to : 0.0)};
    return n + QuadNormal(QuadX(o), L[1], L[2]);
  }

  Eigen::Vector3d EdgeNormal(int t, int k) const {
    const int o = neighbor[t][k];
    return o < 0 ? face_n[t] : Eigen::Vector3d(face_n[t] + face_n[o]);
  }
};

// A slave integration point on a slave facet: x = sum N_k x_k.
struct SlavePoint {
  std::array<int, 6> node{-1, -1, -1, -1, -1, -1};
  std::array<double, 6> N{};
  int nn = 3;
  double w = 0.0;  // reference area weight [mm^2]
  double h = 1.0;  // mean edge of its facet [mm] (local penalty scale)
};

struct SlaveSet {
  std::vector<SlavePoint> points;
  std::vector<int> nodes;   // all facet nodes (sorted)
  double mean_edge = 0.0;   // [mm]
  double modulus = 0.0;     // [MPa]
  double area = 0.0;        // [mm^2]
};

struct NodeState {
  double g = 0.0;       // gap [mm]
  double p = 0.0;       // pressure [MPa]
  bool near = false;
};

struct Pass {
  int slave = 0;        // index into Impl::slaves
  int master = 0;       // index into Impl::surfaces
  double weight = 1.0;  // 0.5 per pass in two-pass pairs
  double sign = 1.0;    // +1: slave is the pair's slave body; -1 otherwise (force report)
  double eps = 0.0;     // nominal penalty E f / mean edge [N/mm^3] (reports)
  double eps_scale = 0.0;  // penalty_factor * E [MPa]; per point eps = eps_scale / h
  double radius = 0.0;  // [mm]
  std::vector<std::vector<int>> candidates;  // per slave node
  std::vector<double> lambda, lambda_committed;  // [MPa]
  std::vector<NodeState> state, state_committed;
};

}  // namespace

struct Contact::Impl {
  std::vector<Surface> surfaces;
  std::vector<SlaveSet> slaves;
  struct Pair {
    ContactPairParams params;
    std::vector<Pass> passes;
    ContactPairReport last, committed;
    double tol = 0.0;
  };
  std::vector<Pair> pairs;
  int num_nodes = 0;
  // Couplings() of the current candidate lists; Update drops it when a list changes.
  std::vector<std::pair<int, int>> couplings;
  bool couplings_valid = false;
};

// ---------------------------------------------------------------------------
// Analytic surfaces.

RigidSurface MakePlaneSurface(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                              double half, int n) {
  const Eigen::Vector3d nz = normal.normalized();
  Eigen::Vector3d t1 = nz.unitOrthogonal();
  Eigen::Vector3d t2 = nz.cross(t1);
  RigidSurface s;
  s.name = "plane";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      s.vertices.push_back(center + (-half + 2 * half * i / n) * t1 + (-half + 2 * half * j / n) * t2);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

namespace {
// Icosphere; with a cap filter, triangles entirely (with a margin of two
// edge angles) outside the cap are dropped before each subdivision.
RigidSurface Icosphere(const Eigen::Vector3d& center, double radius, int levels,
                       const Eigen::Vector3d* axis, double half_angle) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                    {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                    {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& x : v) x.normalize();
  auto outside = [&](const std::array<int, 3>& t, double margin) {
    if (!axis) return false;
    const double c = std::cos(std::min(M_PI, half_angle + margin));
    for (int k : t)
      if (v[k].dot(*axis) >= c) return false;
    return true;
  };
  for (int l = 0; l < levels; ++l) {
    const double edge_angle = 1.11 / std::pow(2.0, l);  // icosahedron edge: 1.107 rad
    f.erase(std::remove_if(f.begin(), f.end(), [&](const auto& t) { return outside(t, 2 * edge_angle); }),
            f.end());
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      mid[key] = static_cast<int>(v.size()) - 1;
      return static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& t : f) {
      const int a = m(t[0], t[1]), b = m(t[1], t[2]), c = m(t[2], t[0]);
      g.push_back({t[0], a, c});
      g.push_back({t[1], b, a});
      g.push_back({t[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  RigidSurface s;
  s.name = "sphere";
  for (const auto& x : v) s.vertices.push_back(center + radius * x);
  s.triangles = f;
  return s;
}
}  // namespace

RigidSurface MakeSphereSurface(const Eigen::Vector3d& center, double radius, int levels) {
  return Icosphere(center, radius, levels, nullptr, 0.0);
}

RigidSurface MakeSphereCapSurface(const Eigen::Vector3d& center, double radius,
                                  const Eigen::Vector3d& axis, double half_angle, int levels) {
  const Eigen::Vector3d a = axis.normalized();
  const RigidSurface full = Icosphere(center, radius, levels, &a, half_angle);
  const double c = std::cos(half_angle);
  std::vector<int> id(full.vertices.size(), -1);
  RigidSurface s;
  s.name = "sphere_cap";
  for (const auto& t : full.triangles) {
    bool in = true;
    for (int k : t) in = in && (full.vertices[k] - center).dot(a) >= c * radius * (1 - 1e-12);
    if (!in) continue;
    std::array<int, 3> u;
    for (int k = 0; k < 3; ++k) {
      if (id[t[k]] < 0) {
        id[t[k]] = static_cast<int>(s.vertices.size());
        s.vertices.push_back(full.vertices[t[k]]);
      }
      u[k] = id[t[k]];
    }
    s.triangles.push_back(u);
  }
  return s;
}

RigidSurface MakeCylinderSurface(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                                 double radius, double length, int n_around, int n_along) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  RigidSurface s;
  s.name = "cylinder";
  for (int j = 0; j <= n_along; ++j)
    for (int i = 0; i < n_around; ++i) {
      const double th = 2 * M_PI * i / n_around;
      s.vertices.push_back(center + (-0.5 * length + length * j / n_along) * a +
                           radius * (std::cos(th) * e1 + std::sin(th) * e2));
    }
  auto id = [&](int i, int j) { return j * n_around + (i % n_around); };
  for (int j = 0; j < n_along; ++j)
    for (int i = 0; i < n_around; ++i) {
      // Outward normal: (e1 x e2 = a) ordering around then along.
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  // Check orientation on the first triangle and flip all if inward.
  const auto& t = s.triangles[0];
  const Eigen::Vector3d n = (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]);
  const Eigen::Vector3d c = (s.vertices[t[0]] + s.vertices[t[1]] + s.vertices[t[2]]) / 3.0 - center;
  if (n.dot(c - c.dot(a) * a) < 0)
    for (auto& tri : s.triangles) std::swap(tri[1], tri[2]);
  return s;
}

// ---------------------------------------------------------------------------

Contact::Contact(const Model& model) : model_(model), impl_(new Impl) {
  impl_->num_nodes = model.mesh.NumNodes();
}

Contact::~Contact() { delete impl_; }

int Contact::AddRigidSurface(RigidSurface rs) {
  const std::string who = "rigid surface '" + rs.name + "'";
  if (rs.triangles.empty()) throw std::invalid_argument(who + ": no triangles");
  for (size_t i = 0; i < rs.vertices.size(); ++i)
    if (!rs.vertices[i].allFinite())
      throw std::invalid_argument(who + ": vertex " + std::to_string(i) + " is not finite");
  for (size_t t = 0; t < rs.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k)
      if (rs.triangles[t][k] < 0 || rs.triangles[t][k] >= static_cast<int>(rs.vertices.size()))
        throw std::invalid_argument(who + ": triangle " + std::to_string(t) + " refers to vertex " +
                                    std::to_string(rs.triangles[t][k]) + " of " +
                                    std::to_string(rs.vertices.size()));
    const auto& tr = rs.triangles[t];
    const double area2 = (rs.vertices[tr[1]] - rs.vertices[tr[0]])
                             .cross(rs.vertices[tr[2]] - rs.vertices[tr[0]]).norm();
    if (!(area2 > 0))
      throw std::invalid_argument(who + ": triangle " + std::to_string(t) + " is degenerate (zero area)");
  }
  Surface s;
  s.name = rs.name;
  s.rigid = true;
  s.ref = std::move(rs.vertices);
  s.tris = std::move(rs.triangles);
  s.motion = rs.motion;
  s.Topology();
  s.x = s.ref;
  s.Geometry();
  impl_->surfaces.push_back(std::move(s));
  return static_cast<int>(impl_->surfaces.size()) - 1;
}

void Contact::SetPose(int surface, const Eigen::Isometry3d& X_WB) {
  if (surface < 0 || surface >= static_cast<int>(impl_->surfaces.size()) || !impl_->surfaces[surface].rigid)
    throw std::invalid_argument("Contact::SetPose: no rigid surface " + std::to_string(surface));
  impl_->surfaces[surface].pose = X_WB;
}

void Contact::ClearPose(int surface) {
  if (surface < 0 || surface >= static_cast<int>(impl_->surfaces.size()))
    throw std::invalid_argument("Contact::ClearPose: no surface " + std::to_string(surface));
  impl_->surfaces[surface].pose.reset();
}

namespace {

const std::vector<Facet>& FacetSet(const Model& m, const std::string& name, const std::string& pair) {
  auto it = m.mesh.facet_sets.find(name);
  if (it == m.mesh.facet_sets.end() || it->second.empty())
    throw std::invalid_argument("contact pair '" + pair + "': facet set '" + name +
                                "' is missing or empty");
  return it->second;
}

double SlaveModulus(const Model& m, const std::vector<Facet>& facets) {
  int region = 0;
  for (const Facet& f : facets)
    if (f.element >= 0 && f.element < static_cast<int>(m.mesh.element_region.size())) {
      region = m.mesh.element_region[f.element];
      break;
    }
  int mat = 0;
  if (region >= 0 && region < static_cast<int>(m.region_material.size())) mat = m.region_material[region];
  if (mat < 0 || mat >= static_cast<int>(m.materials.size())) return 0.0;
  const double mu = InitialShearModulus(m.materials[mat]);
  const double K = m.materials[mat].volumetric.K;
  if (K <= 0) return 2 * mu;
  return 9 * K * mu / (3 * K + mu);
}

// 7-point degree-5 rule on the triangle (barycentric coordinates, weights
// summing to 1).
constexpr int kQuadPoints = 7;
constexpr double kQa1 = 0.059715871789770, kQb1 = 0.470142064105115, kQw1 = 0.132394152788506;
constexpr double kQa2 = 0.797426985353087, kQb2 = 0.101286507323456, kQw2 = 0.125939180544827;
const double kQuad[kQuadPoints][4] = {
    {1.0 / 3, 1.0 / 3, 1.0 / 3, 0.225},
    {kQa1, kQb1, kQb1, kQw1}, {kQb1, kQa1, kQb1, kQw1}, {kQb1, kQb1, kQa1, kQw1},
    {kQa2, kQb2, kQb2, kQw2}, {kQb2, kQa2, kQb2, kQw2}, {kQb2, kQb2, kQa2, kQw2}};

// Sub-triangles (barycentric corners) of a uniform refinement, 4^level.
using SubTri = std::array<std::array<double, 3>, 3>;
std::vector<SubTri> Subdivide(int level) {
  std::vector<SubTri> t = {SubTri{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}};
  for (int l = 0; l < level; ++l) {
    std::vector<SubTri> u;
    for (const SubTri& s : t) {
      SubTri m;
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) m[k][i] = 0.5 * (s[k][i] + s[(k + 1) % 3][i]);
      u.push_back({s[0], m[0], m[2]});
      u.push_back({m[0], s[1], m[1]});
      u.push_back({m[2], m[1], s[2]});
      u.push_back({m[0], m[1], m[2]});
    }
    t = std::move(u);
  }
  return t;
}

SlaveSet MakeSlave(const Model& m, const std::vector<Facet>& facets, int level) {
  SlaveSet s;
  const std::vector<SubTri> subs = Subdivide(std::clamp(level, 0, 4));
  double sum = 0;
  int ne = 0;
  for (const Facet& f : facets) {
    const Eigen::Vector3d &a = m.mesh.nodes[f.nodes[0]], &b = m.mesh.nodes[f.nodes[1]],
                          &c = m.mesh.nodes[f.nodes[2]];
    const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
    sum += perimeter;
    ne += 3;
    for (int k = 0; k < f.num_nodes; ++k) s.nodes.push_back(f.nodes[k]);
    for (int sub = 0; sub < static_cast<int>(subs.size()); ++sub)
    for (const auto& q0 : kQuad) {
      // Barycentric coordinates of the point in the facet (sub-triangle map).
      std::array<double, 4> q{0, 0, 0, q0[3] / static_cast<double>(subs.size())};
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) q[i] += q0[j] * subs[sub][j][i];
      SlavePoint sp;
      sp.h = perimeter / 3.0;
      sp.nn = f.num_nodes;
      for (int k = 0; k < f.num_nodes; ++k) sp.node[k] = f.nodes[k];
      const double L[3] = {q[0], q[1], q[2]};
      // dN/dL_j for the Jacobian (xi = L1, eta = L2, L0 = 1 - xi - eta).
      double dN[6][3] = {};
      if (f.num_nodes == 6) {
        for (int k = 0; k < 3; ++k) {
          sp.N[k] = L[k] * (2 * L[k] - 1);
          dN[k][k] = 4 * L[k] - 1;
          const int k1 = (k + 1) % 3;
          sp.N[3 + k] = 4 * L[k] * L[k1];
          dN[3 + k][k] = 4 * L[k1];
          dN[3 + k][k1] = 4 * L[k];
        }
      } else {
        for (int k = 0; k < 3; ++k) {
          sp.N[k] = L[k];
          dN[k][k] = 1;
        }
      }
      Eigen::Vector3d dxi = Eigen::Vector3d::Zero(), deta = Eigen::Vector3d::Zero();
      for (int k = 0; k < f.num_nodes; ++k) {
        dxi += (dN[k][1] - dN[k][0]) * m.mesh.nodes[f.nodes[k]];
        deta += (dN[k][2] - dN[k][0]) * m.mesh.nodes[f.nodes[k]];
      }
      sp.w = 0.5 * q[3] * dxi.cross(deta).norm();
      s.area += sp.w;
      s.points.push_back(sp);
    }
  }
  std::sort(s.nodes.begin(), s.nodes.end());
  s.nodes.erase(std::unique(s.nodes.begin(), s.nodes.end()), s.nodes.end());
  s.mean_edge = ne ? sum / ne : 0.0;
  s.modulus = SlaveModulus(m, facets);
  return s;
}

Surface MakeDeformableSurface(const Model& m, const std::string& set, const std::vector<Facet>& facets) {
  Surface s;
  s.name = set;
  s.rigid = false;
  std::map<int, int> local;
  for (const Facet& f : facets) {
    std::array<int, 6> v;
    for (int k = 0; k < f.num_nodes; ++k) {
      auto it = local.find(f.nodes[k]);
      if (it == local.end()) {
        it = local.emplace(f.nodes[k], static_cast<int>(s.node.size())).first;
        s.node.push_back(f.nodes[k]);
      }
      v[k] = it->second;
    }
    if (f.num_nodes != facets[0].num_nodes)
      throw std::invalid_argument("contact: facet set '" + set + "' mixes " +
                                  std::to_string(facets[0].num_nodes) + "- and " +
                                  std::to_string(f.num_nodes) + "-node facets");
    if (f.num_nodes == 6) {
      // Quadratic facet (the gap is computed on the curved facet); its 4 flat
      // sub-triangles through all 6 nodes serve the broad phase.
      s.quads.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
      s.tris.push_back({v[0], v[3], v[5]});
      s.tris.push_back({v[3], v[1], v[4]});
      s.tris.push_back({v[5], v[4], v[2]});
      s.tris.push_back({v[3], v[4], v[5]});
    } else {
      s.tris.push_back({v[0], v[1], v[2]});
    }
  }
  for (int n : s.node) s.ref.push_back(m.mesh.nodes[n]);
  s.Topology();
  s.x = s.ref;
  s.Geometry();
  return s;
}

}  // namespace

int Contact::AddPair(const ContactPairParams& params) {
  impl_->couplings_valid = false;
  const std::string& pn = params.name;
  const std::vector<Facet>& sf = FacetSet(model_, params.slave_facet_set, pn);
  for (const Facet& f : sf)
    for (int k = 0; k < f.num_nodes; ++k)
      if (f.nodes[k] < 0 || f.nodes[k] >= model_.mesh.NumNodes())
        throw std::invalid_argument("contact pair '" + pn + "': facet set '" + params.slave_facet_set +
                                    "' refers to node " + std::to_string(f.nodes[k]));
  if (!(params.penalty_factor > 0))
    throw std::invalid_argument("contact pair '" + pn + "': penalty_factor must be > 0, got " +
                                std::to_string(params.penalty_factor));
  Impl::Pair pair;
  pair.params = params;
  auto add_pass = [&](int slave, int master, double weight, double sign) {
    const SlaveSet& ss = impl_->slaves[slave];
    const Surface& ms = impl_->surfaces[master];
    Pass p;
    p.slave = slave;
    p.master = master;
    p.weight = weight;
    p.sign = sign;
    const double E = params.modulus > 0 ? params.modulus : ss.modulus;
    if (!(E > 0))
      throw std::invalid_argument("contact pair '" + pn + "': no positive modulus for the penalty (set modulus)");
    p.eps_scale = params.penalty_factor * E;
    p.eps = p.eps_scale / ss.mean_edge;
    p.radius = params.search_radius > 0 ? params.search_radius
                                        : 2.0 * std::max(ss.mean_edge, ms.mean_edge);
    p.candidates.resize(ss.points.size());
    p.lambda.assign(ss.points.size(), 0.0);
    p.lambda_committed = p.lambda;
    p.state.resize(ss.points.size());
    pair.passes.push_back(std::move(p));
  };
  impl_->slaves.push_back(MakeSlave(model_, sf, params.quadrature_level));
  const int s1 = static_cast<int>(impl_->slaves.size()) - 1;
  if (params.master_rigid >= 0) {
    if (params.master_rigid >= static_cast<int>(impl_->surfaces.size()) ||
        !impl_->surfaces[params.master_rigid].rigid)
      throw std::invalid_argument("contact pair '" + pn + "': no rigid surface " +
                                  std::to_string(params.master_rigid));
    add_pass(s1, params.master_rigid, 1.0, 1.0);
  } else {
    const std::vector<Facet>& mf = FacetSet(model_, params.master_facet_set, pn);
    impl_->surfaces.push_back(MakeDeformableSurface(model_, params.master_facet_set, mf));
    const int m1 = static_cast<int>(impl_->surfaces.size()) - 1;
    if (params.two_pass) {
      impl_->surfaces.push_back(MakeDeformableSurface(model_, params.slave_facet_set, sf));
      const int m2 = static_cast<int>(impl_->surfaces.size()) - 1;
      impl_->slaves.push_back(MakeSlave(model_, mf, params.quadrature_level));
      const int s2 = static_cast<int>(impl_->slaves.size()) - 1;
      add_pass(s1, m1, 0.5, 1.0);
      add_pass(s2, m2, 0.5, -1.0);
      // One penalty for both passes (the slave side's).
      // One penalty for both passes, from the mean edge of both sides: the
      // two passes then see the same pressure for the same gap.
      const double h = 0.5 * (impl_->slaves[s1].mean_edge + impl_->slaves[s2].mean_edge);
      for (int k : {s1, s2})
        for (SlavePoint& sp : impl_->slaves[k].points) sp.h = h;
      pair.passes[1].eps_scale = pair.passes[0].eps_scale;
      for (Pass& q : pair.passes) q.eps = q.eps_scale / h;
    } else {
      add_pass(s1, m1, 1.0, 1.0);
    }
  }
  pair.tol = params.tolerance > 0 ? params.tolerance : 1e-3 * impl_->slaves[s1].mean_edge;
  pair.last.name = pair.committed.name = pn;
  pair.last.eps = pair.committed.eps = pair.passes[0].eps;
  impl_->pairs.push_back(std::move(pair));
  return static_cast<int>(impl_->pairs.size()) - 1;
}

namespace {
Eigen::Vector3d PointPosition(const Model& m, const SlavePoint& sp, const Eigen::VectorXd& u) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < sp.nn; ++k) x += sp.N[k] * (m.mesh.nodes[sp.node[k]] + u.segment<3>(3 * sp.node[k]));
  return x;
}
}  // namespace

void Contact::Update(const Eigen::VectorXd& u, double t) {
  const double t0 = Now();
  for (Surface& s : impl_->surfaces) {
    if (s.rigid) {
      const Eigen::Isometry3d X = s.pose ? *s.pose : RigidPoseAt(s.motion, model_, t);
      for (size_t i = 0; i < s.ref.size(); ++i) s.x[i] = X * s.ref[i];
    } else {
      for (size_t i = 0; i < s.node.size(); ++i) s.x[i] = s.ref[i] + u.segment<3>(3 * s.node[i]);
    }
    s.Geometry();
  }
  std::vector<int> hits, fresh;
  for (Impl::Pair& pair : impl_->pairs)
    for (Pass& p : pair.passes) {
      const SlaveSet& ss = impl_->slaves[p.slave];
      const Surface& ms = impl_->surfaces[p.master];
      const double r2 = p.radius * p.radius;
      for (size_t i = 0; i < ss.points.size(); ++i) {
        const SlavePoint& sp = ss.points[i];
        const Eigen::Vector3d xs = PointPosition(model_, sp, u);
        hits.clear();
        ms.bvh.Query(xs, p.radius, &hits);
        std::vector<int>& c = fresh;
        c.clear();
        for (int tri : hits) {
          if (ms.boxes[tri].Dist2(xs) > r2) continue;
          if (ms.quadratic()) {  // candidates are curved facets
            const int f = tri / 4;
            bool shared = false;
            for (int k = 0; k < sp.nn && !shared; ++k)
              for (int j = 0; j < 6 && !shared; ++j) shared = ms.node[ms.quads[f][j]] == sp.node[k];
            if (!shared) c.push_back(f);
            continue;
          }
          if (!ms.rigid) {
            const auto& tr = ms.tris[tri];
            bool shared = false;
            for (int k = 0; k < sp.nn && !shared; ++k)
              shared = ms.node[tr[0]] == sp.node[k] || ms.node[tr[1]] == sp.node[k] ||
                       ms.node[tr[2]] == sp.node[k];
            if (shared) continue;
          }
          c.push_back(tri);
        }
        if (ms.quadratic()) {
          std::sort(c.begin(), c.end());
          c.erase(std::unique(c.begin(), c.end()), c.end());
        }
        if (c != p.candidates[i]) {
          p.candidates[i].swap(c);
          impl_->couplings_valid = false;
        }
      }
    }
  search_seconds_ += Now() - t0;
}

std::vector<std::pair<int, int>> Contact::Couplings() const {
  // Cached: the solver asks after every Update, and on a fine mesh with deformable pairs
  // the list is large (162,690 node pairs on the default shoulder model: 4.3 s to build
  // pair by pair and point by point). Built per slave facet: consecutive points of one
  // facet share its nodes, so their candidates' master nodes are merged first.
  if (impl_->couplings_valid) return impl_->couplings;
  std::vector<std::pair<int, int>> out;
  std::vector<int> masters;
  for (const Impl::Pair& pair : impl_->pairs)
    for (const Pass& p : pair.passes) {
      const Surface& ms = impl_->surfaces[p.master];
      if (ms.rigid) continue;
      const SlaveSet& ss = impl_->slaves[p.slave];
      const int nv = ms.quadratic() ? 6 : 3;
      auto flush = [&](const SlavePoint& sp) {
        std::sort(masters.begin(), masters.end());
        masters.erase(std::unique(masters.begin(), masters.end()), masters.end());
        for (int a = 0; a < sp.nn; ++a)
          for (int m : masters) out.emplace_back(sp.node[a], m);
        masters.clear();
      };
      for (size_t i = 0; i < ss.points.size(); ++i) {
        const SlavePoint& sp = ss.points[i];
        for (int tri : p.candidates[i])
          for (int k = 0; k < nv; ++k) masters.push_back(ms.node[ms.quadratic() ? ms.quads[tri][k] : ms.tris[tri][k]]);
        const bool last_of_facet = i + 1 == ss.points.size() || ss.points[i + 1].nn != sp.nn ||
                                   ss.points[i + 1].node != sp.node;
        if (last_of_facet) flush(sp);
      }
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  impl_->couplings = out;
  impl_->couplings_valid = true;
  return out;
}

namespace {

// Closest candidate triangle and its signed gap feature.
struct Closest {
  int tri = -1;
  ClosestPoint cp;
  double sign = 1.0;
  double g = 0.0;
};

Closest FindClosest(const Surface& ms, const std::vector<int>& cand, const Eigen::Vector3d& xs,
                    double tiny2) {
  Closest best;
  best.cp.dist2 = std::numeric_limits<double>::infinity();
  for (int tri : cand) {
    const auto& t = ms.tris[tri];
    const ClosestPoint cp = ClosestOnTriangle(xs, ms.x[t[0]], ms.x[t[1]], ms.x[t[2]]);
    if (cp.dist2 < best.cp.dist2) {
      best.tri = tri;
      best.cp = cp;
    }
  }
  if (best.tri < 0) return best;
  const auto& t = ms.tris[best.tri];
  Eigen::Vector3d pn;
  switch (best.cp.feature) {
    case Feature::kFace: pn = ms.face_n[best.tri]; break;
    case Feature::kEdge01: pn = ms.EdgeNormal(best.tri, 0); break;
    case Feature::kEdge12: pn = ms.EdgeNormal(best.tri, 1); break;
    case Feature::kEdge20: pn = ms.EdgeNormal(best.tri, 2); break;
    case Feature::kVertex0: pn = ms.vert_n[t[0]]; break;
    case Feature::kVertex1: pn = ms.vert_n[t[1]]; break;
    default: pn = ms.vert_n[t[2]]; break;
  }
  // On (or within round-off of) the surface, edge/vertex distances have no
  // derivative: use the plane of the face instead (same value, zero gap).
  if (best.cp.dist2 <= tiny2) best.cp.feature = Feature::kFace;
  const double d = (xs - best.cp.point).dot(pn);
  best.sign = d >= 0 ? 1.0 : -1.0;
  if (best.cp.feature == Feature::kFace)
    best.g = (xs - ms.x[t[0]]).dot(ms.face_n[best.tri]);
  else
    best.g = best.sign * std::sqrt(best.cp.dist2);
  return best;
}

// Closest curved facet of a quadratic (Tet10) master.
struct QuadHit {
  int facet = -1;
  QuadClosest cp;
  QuadNodes x;
  double sign = 1.0;
  double g = 0.0;
};

// Squared distance from p to the box of facet xf's Bezier control net (corners, and
// 2 m - (a + b)/2 for the mid-edge node m of edge ab): the quadratic facet lies in the net's
// convex hull, so this is a lower bound of its distance.
double QuadLowerBound2(const QuadNodes& xf, const Eigen::Vector3d& p) {
  Aabb box;
  for (int k = 0; k < 3; ++k) box.Grow(xf[k]);
  for (int k = 0; k < 3; ++k) box.Grow(Eigen::Vector3d(2.0 * xf[3 + k] - 0.5 * (xf[k] + xf[(k + 1) % 3])));
  return box.Dist2(p);
}

QuadHit FindClosestQuad(const Surface& ms, const std::vector<int>& cand, const Eigen::Vector3d& xs,
                        double tiny2) {
  QuadHit best;
  best.cp.dist2 = std::numeric_limits<double>::infinity();
  // Branch and bound: the candidates in order of their lower bound, stopping once the bound
  // passes the best distance found (the closest-point solve on a curved facet is the cost of
  // contact on fine meshes, where a point has tens of candidates). The result is the one of
  // trying all: the smallest distance, the lowest facet index among equal ones.
  thread_local std::vector<std::pair<double, int>> order;
  order.clear();
  for (int f : cand) order.emplace_back(QuadLowerBound2(ms.QuadX(f), xs), f);
  std::sort(order.begin(), order.end());
  for (const auto& [bound2, f] : order) {
    if (bound2 > best.cp.dist2 * (1.0 + 1e-12)) break;  // the margin: round-off of the facet's point
    const QuadNodes xf = ms.QuadX(f);
    const QuadClosest cp = ClosestOnQuadTriangle(xs, xf);
    if (cp.dist2 < best.cp.dist2 || (cp.dist2 == best.cp.dist2 && f < best.facet)) {
      best.facet = f;
      best.cp = cp;
      best.x = xf;
    }
  }
  if (best.facet < 0) return best;
  Eigen::Vector3d pn;
  const Feature ft = best.cp.feature;
  if (ft == Feature::kFace) {
    pn = QuadNormal(best.x, best.cp.xi, best.cp.eta);
  } else if (ft == Feature::kEdge01 || ft == Feature::kEdge12 || ft == Feature::kEdge20) {
    pn = ms.QuadEdgeNormal(best.facet, static_cast<int>(ft) - static_cast<int>(Feature::kEdge01),
                           best.x, best.cp);
  } else {
    pn = ms.vert_n[ms.quads[best.facet][static_cast<int>(ft) - static_cast<int>(Feature::kVertex0)]];
  }
  // On the surface (within round-off) only the face formula is differentiable.
  if (best.cp.dist2 <= tiny2) best.cp.feature = Feature::kFace;
  const double d = (xs - best.cp.point).dot(pn);
  best.sign = d >= 0 ? 1.0 : -1.0;
  if (best.cp.feature == Feature::kFace)
    best.g = (xs - best.cp.point).dot(QuadNormal(best.x, best.cp.xi, best.cp.eta));
  else
    best.g = best.sign * std::sqrt(best.cp.dist2);
  return best;
}

}  // namespace

double Contact::Assemble(const Eigen::VectorXd& u, double /*t*/, Eigen::VectorXd* f_int, BlockSink* K) {
  double energy_total = 0;
  // Deformable masters follow u (line search, finite differences); the
  // candidate lists from Update stay.
  for (Surface& s : impl_->surfaces)
    if (!s.rigid) {
      for (size_t i = 0; i < s.node.size(); ++i) s.x[i] = s.ref[i] + u.segment<3>(3 * s.node[i]);
      s.Geometry(false);
    }
  for (Impl::Pair& pair : impl_->pairs) {
    ContactPairReport rep;
    rep.name = pair.params.name;
    rep.eps = pair.passes[0].eps;
    for (Pass& p : pair.passes) {
      const SlaveSet& ss = impl_->slaves[p.slave];
      const Surface& ms = impl_->surfaces[p.master];
      const double tiny2 = std::pow(1e-10 * ss.mean_edge, 2);
      for (size_t i = 0; i < ss.points.size(); ++i) {
        NodeState& st = p.state[i];
        st = NodeState{};
        if (p.candidates[i].empty()) continue;
        const SlavePoint& sp = ss.points[i];
        const Eigen::Vector3d xs = PointPosition(model_, sp, u);
        if (ms.quadratic()) {
          const QuadHit c = FindClosestQuad(ms, p.candidates[i], xs, tiny2);
          if (c.facet < 0 || std::abs(c.g) > p.radius) continue;
          st.near = true;
          st.g = c.g;
          const double eps = p.eps_scale / sp.h;
          const double pn = p.lambda[i] - eps * c.g;
          if (pn < 0 || (pn == 0 && c.g > 0)) continue;
          st.p = pn;
          const double wA = p.weight * sp.w;
          const Jet<21> g = QuadFeatureGap(c.cp, xs, c.x, c.sign, K != nullptr);
          const Eigen::Vector3d gx = g.g.head<3>();
          int mn[6];
          for (int k = 0; k < 6; ++k) mn[k] = ms.node[ms.quads[c.facet][k]];
          if (f_int) {
            for (int a = 0; a < sp.nn; ++a) f_int->segment<3>(3 * sp.node[a]) -= wA * pn * sp.N[a] * gx;
            for (int k = 0; k < 6; ++k) f_int->segment<3>(3 * mn[k]) -= wA * pn * g.g.segment<3>(3 + 3 * k);
          }
          if (K) {
            const Eigen::Matrix<double, 21, 21> Kl = wA * (eps * g.g * g.g.transpose() - pn * g.h);
            const Eigen::Matrix3d Kss = Kl.block<3, 3>(0, 0);
            for (int a = 0; a < sp.nn; ++a) {
              for (int b = 0; b < sp.nn; ++b) K->Add(sp.node[a], sp.node[b], (sp.N[a] * sp.N[b]) * Kss);
              for (int k = 0; k < 6; ++k) {
                K->Add(sp.node[a], mn[k], sp.N[a] * Kl.block<3, 3>(0, 3 + 3 * k));
                K->Add(mn[k], sp.node[a], sp.N[a] * Kl.block<3, 3>(3 + 3 * k, 0));
              }
            }
            for (int k = 0; k < 6; ++k)
              for (int l = 0; l < 6; ++l) K->Add(mn[k], mn[l], Kl.block<3, 3>(3 + 3 * k, 3 + 3 * l));
          }
          rep.energy += wA * pn * pn / (2 * eps);
          rep.max_penetration = std::max(rep.max_penetration, -c.g);
          rep.area += wA;
          rep.force += p.sign * wA * pn * gx;
          rep.normal_force += wA * pn;
          ++rep.active_points;
          continue;
        }
        const Closest c = FindClosest(ms, p.candidates[i], xs, tiny2);
        if (c.tri < 0 || std::abs(c.g) > p.radius) continue;
        st.near = true;
        st.g = c.g;
        const double eps = p.eps_scale / sp.h;  // local penalty [N/mm^3]
        const double pn = p.lambda[i] - eps * c.g;
        if (pn < 0 || (pn == 0 && c.g > 0)) continue;  // touching (g = 0) is active
        st.p = pn;
        const double wA = p.weight * sp.w;
        const auto& t = ms.tris[c.tri];
        Eigen::Vector3d gx;
        if (ms.rigid) {
          const JetVec<3> x = MakeJetVec<3>(xs, 0);
          const Jet<3> g = FeatureGap<3>(c.cp.feature, x, MakeJetVec<3>(ms.x[t[0]], -1),
                                         MakeJetVec<3>(ms.x[t[1]], -1), MakeJetVec<3>(ms.x[t[2]], -1),
                                         c.sign);
          gx = g.g;
          if (f_int)
            for (int a = 0; a < sp.nn; ++a) f_int->segment<3>(3 * sp.node[a]) -= wA * pn * sp.N[a] * gx;
          if (K) {
            const Eigen::Matrix3d Kl = wA * (eps * gx * gx.transpose() - pn * g.h);
            for (int a = 0; a < sp.nn; ++a)
              for (int b = 0; b < sp.nn; ++b) K->Add(sp.node[a], sp.node[b], (sp.N[a] * sp.N[b]) * Kl);
          }
        } else {
          const JetVec<12> x = MakeJetVec<12>(xs, 0);
          const Jet<12> g = FeatureGap<12>(c.cp.feature, x, MakeJetVec<12>(ms.x[t[0]], 3),
                                           MakeJetVec<12>(ms.x[t[1]], 6), MakeJetVec<12>(ms.x[t[2]], 9),
                                           c.sign);
          gx = g.g.head<3>();
          const int mn[3] = {ms.node[t[0]], ms.node[t[1]], ms.node[t[2]]};
          if (f_int) {
            for (int a = 0; a < sp.nn; ++a) f_int->segment<3>(3 * sp.node[a]) -= wA * pn * sp.N[a] * gx;
            for (int k = 0; k < 3; ++k) f_int->segment<3>(3 * mn[k]) -= wA * pn * g.g.segment<3>(3 + 3 * k);
          }
          if (K) {
            const Eigen::Matrix<double, 12, 12> Kl = wA * (eps * g.g * g.g.transpose() - pn * g.h);
            const Eigen::Matrix3d Kss = Kl.block<3, 3>(0, 0);
            for (int a = 0; a < sp.nn; ++a) {
              for (int b = 0; b < sp.nn; ++b) K->Add(sp.node[a], sp.node[b], (sp.N[a] * sp.N[b]) * Kss);
              for (int k = 0; k < 3; ++k) {
                K->Add(sp.node[a], mn[k], sp.N[a] * Kl.block<3, 3>(0, 3 + 3 * k));
                K->Add(mn[k], sp.node[a], sp.N[a] * Kl.block<3, 3>(3 + 3 * k, 0));
              }
            }
            for (int k = 0; k < 3; ++k)
              for (int l = 0; l < 3; ++l) K->Add(mn[k], mn[l], Kl.block<3, 3>(3 + 3 * k, 3 + 3 * l));
          }
        }
        const double e = wA * pn * pn / (2 * eps);
        rep.energy += e;
        rep.max_penetration = std::max(rep.max_penetration, -c.g);
        rep.area += wA;
        rep.force += p.sign * wA * pn * gx;
        rep.normal_force += wA * pn;
        ++rep.active_points;
      }
    }
    energy_total += rep.energy;
    pair.last = rep;
  }
  return energy_total;
}

bool Contact::Augment(const Eigen::VectorXd& /*u*/, double /*t*/) {
  bool more = false;
  for (Impl::Pair& pair : impl_->pairs) {
    if (!pair.params.augmented) continue;
    if (pair.last.max_penetration <= pair.tol) continue;
    for (Pass& p : pair.passes)
      for (size_t i = 0; i < p.lambda.size(); ++i) p.lambda[i] = p.state[i].p;
    more = true;
  }
  return more;
}

void Contact::Commit() {
  for (Impl::Pair& pair : impl_->pairs) {
    pair.committed = pair.last;
    for (Pass& p : pair.passes) {
      p.lambda_committed = p.lambda;
      p.state_committed = p.state;
    }
  }
}

void Contact::Rollback() {
  for (Impl::Pair& pair : impl_->pairs)
    for (Pass& p : pair.passes) p.lambda = p.lambda_committed;
}

// Per pair: the committed report (8 numbers), then per pass: the number of
// points n, n multipliers, n (gap, pressure, near) triples.
std::vector<double> Contact::SaveCommitted() const {
  std::vector<double> out;
  for (const Impl::Pair& pair : impl_->pairs) {
    const ContactPairReport& r = pair.committed;
    out.insert(out.end(), {r.energy, r.max_penetration, r.area, r.force(0), r.force(1), r.force(2), r.normal_force,
                           static_cast<double>(r.active_points)});
    for (const Pass& p : pair.passes) {
      out.push_back(static_cast<double>(p.lambda_committed.size()));
      out.insert(out.end(), p.lambda_committed.begin(), p.lambda_committed.end());
      for (size_t i = 0; i < p.lambda_committed.size(); ++i) {
        const NodeState st = i < p.state_committed.size() ? p.state_committed[i] : NodeState{};
        out.insert(out.end(), {st.g, st.p, st.near ? 1.0 : 0.0});
      }
    }
  }
  return out;
}

void Contact::LoadCommitted(const std::vector<double>& saved) {
  size_t k = 0;
  auto take = [&](size_t n) {
    if (saved.size() - k < n)
      throw std::invalid_argument("contact: the saved state has " + std::to_string(saved.size()) +
                                  " numbers, fewer than this contact's pairs and points need");
    const size_t at = k;
    k += n;
    return at;
  };
  for (Impl::Pair& pair : impl_->pairs) {
    size_t at = take(8);
    ContactPairReport& r = pair.committed;
    r.energy = saved[at];
    r.max_penetration = saved[at + 1];
    r.area = saved[at + 2];
    r.force = Eigen::Vector3d(saved[at + 3], saved[at + 4], saved[at + 5]);
    r.normal_force = saved[at + 6];
    r.active_points = static_cast<int>(saved[at + 7]);
    pair.last = r;
    for (Pass& p : pair.passes) {
      at = take(1);
      if (saved[at] != static_cast<double>(p.lambda.size()))
        throw std::invalid_argument("contact pair '" + pair.committed.name + "': the saved state has " +
                                    std::to_string(saved[at]) + " points in a pass, this contact " +
                                    std::to_string(p.lambda.size()));
      const size_t n = p.lambda.size();
      at = take(4 * n);
      for (size_t i = 0; i < n; ++i) p.lambda[i] = p.lambda_committed[i] = saved[at + i];
      p.state.resize(n);
      for (size_t i = 0; i < n; ++i) {
        const double* x = &saved[at + n + 3 * i];
        p.state[i] = NodeState{x[0], x[1], x[2] != 0};
      }
      p.state_committed = p.state;
    }
  }
  if (k != saved.size())
    throw std::invalid_argument("contact: the saved state has " + std::to_string(saved.size() - k) +
                                " numbers more than this contact's pairs and points");
}

std::vector<ContactPairReport> Contact::PairReports() const {
  std::vector<ContactPairReport> out;
  for (const Impl::Pair& pair : impl_->pairs) out.push_back(pair.committed);
  return out;
}

std::vector<double> Contact::NodalPressure() const {
  std::vector<double> p(impl_->num_nodes, 0.0);
  for (const Impl::Pair& pair : impl_->pairs)
    for (const Pass& pass : pair.passes) {
      const SlaveSet& ss = impl_->slaves[pass.slave];
      // Facet-wise average of the point pressures, averaged over the facets
      // around each node.
      std::vector<double> num(impl_->num_nodes, 0.0), den(impl_->num_nodes, 0.0);
      for (size_t i = 0; i < ss.points.size(); ++i)
        for (int a = 0; a < ss.points[i].nn; ++a) {
          const double pi = i < pass.state_committed.size() ? pass.state_committed[i].p : 0.0;
          num[ss.points[i].node[a]] += ss.points[i].w * pi;
          den[ss.points[i].node[a]] += ss.points[i].w;
        }
      for (int n : ss.nodes)
        if (den[n] > 0) p[n] = std::max(p[n], num[n] / den[n]);
    }
  return p;
}

std::string Contact::Report() const {
  std::ostringstream os;
  for (const Impl::Pair& pair : impl_->pairs) {
    const ContactPairReport& r = pair.committed;
    os << "contact '" << r.name << "': energy " << r.energy << " mJ, max penetration "
       << r.max_penetration << " mm, area " << r.area << " mm^2, normal force " << r.normal_force
       << " N, force (" << r.force.transpose() << ") N, active points " << r.active_points << "; ";
  }
  return os.str();
}

}  // namespace cosim::fem
