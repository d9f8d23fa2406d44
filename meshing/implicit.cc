#include "meshing/implicit.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cosim::meshing {

double Grid::Sample(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin) / h;
  double extra = 0;
  Eigen::Vector3d c = q;
  for (int a = 0; a < 3; ++a) {
    const double hi = n[a] - 1;
    if (c[a] < 0) c[a] = 0;
    if (c[a] > hi) c[a] = hi;
  }
  extra = (q - c).norm() * h;
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    i0[a] = std::min(static_cast<int>(std::floor(c[a])), n[a] - 2);
    i0[a] = std::max(i0[a], 0);
    f[a] = c[a] - i0[a];
  }
  double v = 0;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const double w = (di ? f[0] : 1 - f[0]) * (dj ? f[1] : 1 - f[1]) * (dk ? f[2] : 1 - f[2]);
        v += w * value[Index(i0[0] + di, i0[1] + dj, i0[2] + dk)];
      }
  return v + extra;
}

Eigen::Vector3d Grid::Gradient(const Eigen::Vector3d& p) const {
  Eigen::Vector3d g;
  const double d = 0.5 * h;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = d;
    g[a] = (Sample(p + e) - Sample(p - e)) / (2 * d);
  }
  return g;
}

Grid MakeGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double h, double pad, float fill) {
  Grid g;
  g.h = h;
  // Irrational offsets (fractions of h) keep rays off round vertex coordinates.
  const Eigen::Vector3d jitter(0.1234567 * h, 0.2718281 * h, 0.3141592 * h);
  g.origin = lo - Eigen::Vector3d::Constant(pad) + jitter;
  for (int a = 0; a < 3; ++a)
    g.n[a] = static_cast<int>(std::ceil((hi[a] + pad - g.origin[a]) / h)) + 1;
  g.value.assign(g.Size(), fill);
  return g;
}

std::vector<uint8_t> InsideMask(const fem::TriSurface& s, const Grid& g) {
  std::vector<uint8_t> votes(g.Size(), 0);
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = g.n[u], nv = g.n[v];
    std::vector<std::vector<float>> hits(static_cast<size_t>(nu) * nv);
    for (const auto& t : s.triangles) {
      const Eigen::Vector3d& A = s.vertices[t[0]];
      const Eigen::Vector3d& B = s.vertices[t[1]];
      const Eigen::Vector3d& C = s.vertices[t[2]];
      // Grid-index coordinates in the (u, v) plane.
      const double au = (A[u] - g.origin[u]) / g.h, av = (A[v] - g.origin[v]) / g.h;
      const double bu = (B[u] - g.origin[u]) / g.h, bv = (B[v] - g.origin[v]) / g.h;
      const double cu = (C[u] - g.origin[u]) / g.h, cv = (C[v] - g.origin[v]) / g.h;
      const double det = (bu - au) * (cv - av) - (cu - au) * (bv - av);
      if (det == 0.0) continue;
      const int i0 = std::max(0, static_cast<int>(std::ceil(std::min({au, bu, cu}))));
      const int i1 = std::min(nu - 1, static_cast<int>(std::floor(std::max({au, bu, cu}))));
      const int j0 = std::max(0, static_cast<int>(std::ceil(std::min({av, bv, cv}))));
      const int j1 = std::min(nv - 1, static_cast<int>(std::floor(std::max({av, bv, cv}))));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          // Barycentric coordinates of (i, j); half-open edge rule is not needed
          // because the jittered grid never hits an edge exactly in practice.
          const double l1 = ((i - au) * (cv - av) - (cu - au) * (j - av)) / det;
          const double l2 = ((bu - au) * (j - av) - (i - au) * (bv - av)) / det;
          const double l0 = 1 - l1 - l2;
          if (l0 < 0 || l1 < 0 || l2 < 0) continue;
          const double w = l0 * A[axis] + l1 * B[axis] + l2 * C[axis];
          hits[static_cast<size_t>(i) + static_cast<size_t>(nu) * j].push_back(
              static_cast<float>((w - g.origin[axis]) / g.h));
        }
    }
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        auto& col = hits[static_cast<size_t>(i) + static_cast<size_t>(nu) * j];
        if (col.empty()) continue;
        std::sort(col.begin(), col.end());
        size_t next = 0;
        for (int k = 0; k < g.n[axis]; ++k) {
          while (next < col.size() && col[next] < k) ++next;
          if (next % 2 == 1) {
            int idx[3];
            idx[axis] = k;
            idx[u] = i;
            idx[v] = j;
            ++votes[g.Index(idx[0], idx[1], idx[2])];
          }
        }
      }
  }
  for (auto& x : votes) x = x >= 2 ? 1 : 0;
  return votes;
}

namespace {

// 1D squared distance transform of f (Felzenszwalb & Huttenlocher), in place.
void Dt1d(std::vector<double>& f, std::vector<double>& d, std::vector<int>& vtx, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  const double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  vtx[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    if (f[q] == inf) continue;
    if (f[vtx[k]] == inf) {  // first finite sample
      vtx[k] = q;
      continue;
    }
    double s = ((f[q] + q * q) - (f[vtx[k]] + vtx[k] * vtx[k])) / (2.0 * q - 2.0 * vtx[k]);
    while (s <= z[k]) {
      --k;
      s = ((f[q] + q * q) - (f[vtx[k]] + vtx[k] * vtx[k])) / (2.0 * q - 2.0 * vtx[k]);
    }
    ++k;
    vtx[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  if (f[vtx[0]] == inf) {
    for (int q = 0; q < n; ++q) d[q] = inf;
  } else {
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z[k + 1] < q) ++k;
      d[q] = (q - vtx[k]) * (q - vtx[k]) + f[vtx[k]];
    }
  }
  f = d;
}

// Squared distance (in node units) from every node to the nearest node with
// mask == target.
std::vector<double> SquaredDistanceTo(const std::vector<uint8_t>& mask, uint8_t target, const Grid& g) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> D(mask.size());
  for (size_t i = 0; i < mask.size(); ++i) D[i] = mask[i] == target ? 0.0 : inf;
  const int nmax = std::max({g.n[0], g.n[1], g.n[2]});
  std::vector<double> f, d(nmax), z(nmax + 1);
  std::vector<int> v(nmax);
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    f.resize(g.n[axis]);
    d.resize(g.n[axis]);
    for (int b = 0; b < g.n[w]; ++b)
      for (int a = 0; a < g.n[u]; ++a) {
        int idx[3];
        idx[u] = a;
        idx[w] = b;
        for (int c = 0; c < g.n[axis]; ++c) {
          idx[axis] = c;
          f[c] = D[g.Index(idx[0], idx[1], idx[2])];
        }
        Dt1d(f, d, v, z);
        for (int c = 0; c < g.n[axis]; ++c) {
          idx[axis] = c;
          D[g.Index(idx[0], idx[1], idx[2])] = f[c];
        }
      }
  }
  return D;
}

}  // namespace

void SignedDistanceFromMask(const std::vector<uint8_t>& mask, Grid* g) {
  const std::vector<double> to_in = SquaredDistanceTo(mask, 1, *g);
  const std::vector<double> to_out = SquaredDistanceTo(mask, 0, *g);
  const double big = 1e6;
  for (size_t i = 0; i < mask.size(); ++i) {
    double v;
    if (mask[i]) v = std::isfinite(to_out[i]) ? -(std::sqrt(to_out[i]) - 0.5) * g->h : -big;
    else v = std::isfinite(to_in[i]) ? (std::sqrt(to_in[i]) - 0.5) * g->h : big;
    g->value[i] = static_cast<float>(v);
  }
}

void GaussianSmooth(Grid* g, double sigma) {
  if (sigma <= 0) return;
  const double s = sigma / g->h;
  const int r = std::max(1, static_cast<int>(std::ceil(3 * s)));
  std::vector<double> k(2 * r + 1);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = std::exp(-0.5 * i * i / (s * s));
  for (auto& x : k) x /= sum;
  std::vector<float> line;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const int n = g->n[axis];
    line.resize(n);
    for (int b = 0; b < g->n[w]; ++b)
      for (int a = 0; a < g->n[u]; ++a) {
        int idx[3];
        idx[u] = a;
        idx[w] = b;
        for (int c = 0; c < n; ++c) {
          idx[axis] = c;
          line[c] = g->value[g->Index(idx[0], idx[1], idx[2])];
        }
        for (int c = 0; c < n; ++c) {
          double acc = 0;
          for (int t = -r; t <= r; ++t) acc += k[t + r] * line[std::clamp(c + t, 0, n - 1)];
          idx[axis] = c;
          g->value[g->Index(idx[0], idx[1], idx[2])] = static_cast<float>(acc);
        }
      }
  }
}

double LevelVolume(const Grid& g, double level) {
  double occ = 0;
  for (float v : g.value) occ += std::clamp(0.5 - (v - level) / g.h, 0.0, 1.0);
  return occ * g.h * g.h * g.h;
}

}  // namespace cosim::meshing
