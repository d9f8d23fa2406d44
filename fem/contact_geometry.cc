#include "fem/contact_geometry.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace cosim::fem::contact_detail {

// Voronoi-region walk (vertex regions, then edge regions, then the face).
ClosestPoint ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  ClosestPoint r;
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  auto done = [&](const Eigen::Vector3d& q, Feature f) {
    r.point = q;
    r.feature = f;
    r.dist2 = (p - q).squaredNorm();
    return r;
  };
  if (d1 <= 0 && d2 <= 0) return done(a, Feature::kVertex0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return done(b, Feature::kVertex1);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return done(a + (d1 / (d1 - d3)) * ab, Feature::kEdge01);
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return done(c, Feature::kVertex2);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return done(a + (d2 / (d2 - d6)) * ac, Feature::kEdge20);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return done(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), Feature::kEdge12);
  const double denom = 1.0 / (va + vb + vc);
  return done(a + ab * (vb * denom) + ac * (vc * denom), Feature::kFace);
}

void Bvh::Build(const std::vector<Aabb>& boxes) {
  nodes_.clear();
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), 0);
  if (boxes.empty()) return;
  std::vector<Eigen::Vector3d> centers(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) centers[i] = 0.5 * (boxes[i].lo + boxes[i].hi);
  nodes_.reserve(2 * boxes.size() / 2 + 8);
  BuildRange(0, static_cast<int>(boxes.size()), boxes, centers);
}

int Bvh::BuildRange(int begin, int end, const std::vector<Aabb>& boxes,
                    std::vector<Eigen::Vector3d>& centers) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Aabb box, cbox;
  for (int i = begin; i < end; ++i) {
    box.Grow(boxes[items_[i]]);
    cbox.Grow(centers[items_[i]]);
  }
  nodes_[id].box = box;
  if (end - begin <= 4) {
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    return id;
  }
  int axis;
  (cbox.hi - cbox.lo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                   [&](int x, int y) { return centers[x](axis) < centers[y](axis); });
  const int l = BuildRange(begin, mid, boxes, centers);
  const int r = BuildRange(mid, end, boxes, centers);
  nodes_[id].left = l;
  nodes_[id].right = r;
  return id;
}

void Bvh::Query(const Eigen::Vector3d& p, double r, std::vector<int>* out) const {
  if (nodes_.empty()) return;
  const double r2 = r * r;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (n.box.Dist2(p) > r2) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) out->push_back(items_[i]);
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
}

}  // namespace cosim::fem::contact_detail

// ---------------------------------------------------------------------------
// Quadratic facets.

namespace cosim::fem::contact_detail {

namespace {

// Second parametric derivatives (xi xi, xi eta, eta eta) of the 6 shape
// functions (constants).
constexpr double kD2N[6][3] = {{4, 4, 4}, {4, 0, 0}, {0, 0, 4}, {-8, -4, 0}, {0, 4, 0}, {0, -4, -8}};
// Parametric coordinates of the 6 nodes and the 4 flat sub-triangles.
constexpr double kNodeParam[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
constexpr int kSub[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};

// Edge k: corner k, corner k+1, mid node 3+k; weights at parameter t.
void EdgeShape(double t, double M[3], double dM[3], double d2M[3]) {
  M[0] = (1 - t) * (1 - 2 * t);
  M[1] = t * (2 * t - 1);
  M[2] = 4 * t * (1 - t);
  dM[0] = 4 * t - 3;
  dM[1] = 4 * t - 1;
  dM[2] = 4 - 8 * t;
  d2M[0] = 4;
  d2M[1] = 4;
  d2M[2] = -8;
}
std::array<int, 3> EdgeNodes(int k) { return {k, (k + 1) % 3, 3 + k}; }
void EdgeParam(int k, double t, double* xi, double* eta) {
  if (k == 0) {
    *xi = t;
    *eta = 0;
  } else if (k == 1) {
    *xi = 1 - t;
    *eta = t;
  } else {
    *xi = 0;
    *eta = 1 - t;
  }
}

// Barycentric coordinates of q (in the plane) in triangle (a, b, c).
Eigen::Vector3d Barycentric(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = q - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0),
               d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1 - v - w, v, w};
}

}  // namespace

void QuadShape(double xi, double eta, double N[6], double dN[6][2]) {
  const double L0 = 1 - xi - eta;
  N[0] = L0 * (2 * L0 - 1);
  N[1] = xi * (2 * xi - 1);
  N[2] = eta * (2 * eta - 1);
  N[3] = 4 * L0 * xi;
  N[4] = 4 * xi * eta;
  N[5] = 4 * eta * L0;
  dN[0][0] = dN[0][1] = 1 - 4 * L0;
  dN[1][0] = 4 * xi - 1;
  dN[1][1] = 0;
  dN[2][0] = 0;
  dN[2][1] = 4 * eta - 1;
  dN[3][0] = 4 * (L0 - xi);
  dN[3][1] = -4 * xi;
  dN[4][0] = 4 * eta;
  dN[4][1] = 4 * xi;
  dN[5][0] = -4 * eta;
  dN[5][1] = 4 * (L0 - eta);
}

Eigen::Vector3d QuadPosition(const QuadNodes& x, double xi, double eta) {
  double N[6], dN[6][2];
  QuadShape(xi, eta, N, dN);
  Eigen::Vector3d X = Eigen::Vector3d::Zero();
  for (int i = 0; i < 6; ++i) X += N[i] * x[i];
  return X;
}

Eigen::Vector3d QuadNormal(const QuadNodes& x, double xi, double eta) {
  double N[6], dN[6][2];
  QuadShape(xi, eta, N, dN);
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  for (int i = 0; i < 6; ++i) {
    a += dN[i][0] * x[i];
    b += dN[i][1] * x[i];
  }
  const Eigen::Vector3d n = a.cross(b);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

QuadClosest ClosestOnQuadTriangle(const Eigen::Vector3d& p, const QuadNodes& x) {
  QuadClosest out;
  // Start: closest point on the best flat sub-triangle.
  double best = std::numeric_limits<double>::infinity();
  double xi = 1.0 / 3, eta = 1.0 / 3;
  for (const auto& s : kSub) {
    const ClosestPoint cp = ClosestOnTriangle(p, x[s[0]], x[s[1]], x[s[2]]);
    if (cp.dist2 < best) {
      best = cp.dist2;
      const Eigen::Vector3d L = Barycentric(cp.point, x[s[0]], x[s[1]], x[s[2]]);
      xi = L(0) * kNodeParam[s[0]][0] + L(1) * kNodeParam[s[1]][0] + L(2) * kNodeParam[s[2]][0];
      eta = L(0) * kNodeParam[s[0]][1] + L(1) * kNodeParam[s[1]][1] + L(2) * kNodeParam[s[2]][1];
    }
  }
  // Unconstrained Newton on (p - X) . X,alpha = 0.
  bool converged = false;
  for (int it = 0; it < 40; ++it) {
    double N[6], dN[6][2];
    QuadShape(xi, eta, N, dN);
    Eigen::Vector3d X = Eigen::Vector3d::Zero(), a = X, b = X, aa = X, ab = X, bb = X;
    for (int i = 0; i < 6; ++i) {
      X += N[i] * x[i];
      a += dN[i][0] * x[i];
      b += dN[i][1] * x[i];
      aa += kD2N[i][0] * x[i];
      ab += kD2N[i][1] * x[i];
      bb += kD2N[i][2] * x[i];
    }
    const Eigen::Vector3d r = X - p;
    const Eigen::Vector2d g(r.dot(a), r.dot(b));
    Eigen::Matrix2d H;
    H << a.dot(a) + r.dot(aa), a.dot(b) + r.dot(ab), a.dot(b) + r.dot(ab), b.dot(b) + r.dot(bb);
    if (!(H(0, 0) > 0 && H.determinant() > 0)) {
      H << a.dot(a), a.dot(b), a.dot(b), b.dot(b);  // Gauss-Newton
    }
    Eigen::Vector2d step = -H.inverse() * g;
    const double m = step.cwiseAbs().maxCoeff();
    if (!std::isfinite(m)) break;
    if (m > 0.5) step *= 0.5 / m;
    xi += step(0);
    eta += step(1);
    if (m < 1e-13) {  // quadratic convergence: the remaining error is ~1e-26
      converged = true;
      break;
    }
    if (xi < -1 || eta < -1 || xi + eta > 2) break;  // far outside: boundary
  }
  const double tol = 1e-12;
  if (converged && xi >= -tol && eta >= -tol && xi + eta <= 1 + tol) {
    out.feature = Feature::kFace;
    out.xi = xi;
    out.eta = eta;
    out.point = QuadPosition(x, xi, eta);
    out.dist2 = (p - out.point).squaredNorm();
    return out;
  }
  // Boundary: closest point on the three edge curves.
  out.dist2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const std::array<int, 3> e = EdgeNodes(k);
    double M[3], dM[3], d2M[3];
    auto curve = [&](double t, Eigen::Vector3d* c, Eigen::Vector3d* dc, Eigen::Vector3d* d2c) {
      EdgeShape(t, M, dM, d2M);
      *c = M[0] * x[e[0]] + M[1] * x[e[1]] + M[2] * x[e[2]];
      *dc = dM[0] * x[e[0]] + dM[1] * x[e[1]] + dM[2] * x[e[2]];
      *d2c = d2M[0] * x[e[0]] + d2M[1] * x[e[1]] + d2M[2] * x[e[2]];
    };
    Eigen::Vector3d c, dc, d2c;
    double t = 0, bd = std::numeric_limits<double>::infinity();
    for (double ts : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      curve(ts, &c, &dc, &d2c);
      const double d = (c - p).squaredNorm();
      if (d < bd) {
        bd = d;
        t = ts;
      }
    }
    for (int it = 0; it < 40; ++it) {
      curve(t, &c, &dc, &d2c);
      const Eigen::Vector3d r = c - p;
      const double f1 = r.dot(dc);
      double f2 = dc.dot(dc) + r.dot(d2c);
      if (!(f2 > 0)) f2 = dc.dot(dc);
      const double tn = std::clamp(t - f1 / f2, 0.0, 1.0);
      const double dt = std::abs(tn - t);
      t = tn;
      if (!(dt > 1e-15)) break;
    }
    curve(t, &c, &dc, &d2c);
    const double d2 = (c - p).squaredNorm();
    if (d2 < out.dist2) {
      out.dist2 = d2;
      out.point = c;
      out.t = t;
      EdgeParam(k, t, &out.xi, &out.eta);
      if (t <= 0)
        out.feature = static_cast<Feature>(static_cast<int>(Feature::kVertex0) + k);
      else if (t >= 1)
        out.feature = static_cast<Feature>(static_cast<int>(Feature::kVertex0) + (k + 1) % 3);
      else
        out.feature = static_cast<Feature>(static_cast<int>(Feature::kEdge01) + k);
    }
  }
  return out;
}

Jet<21> QuadFeatureGap(const QuadClosest& c, const Eigen::Vector3d& p, const QuadNodes& x,
                       double sign, bool hessian) {
  Jet<21> out;
  if (c.feature == Feature::kFace) {
    double N[6], dN[6][2];
    QuadShape(c.xi, c.eta, N, dN);
    if (!hessian) {
      const Eigen::Vector3d n = QuadNormal(x, c.xi, c.eta);
      out.v = (p - QuadPosition(x, c.xi, c.eta)).dot(n);
      out.g.head<3>() = n;
      for (int i = 0; i < 6; ++i) out.g.segment<3>(3 + 3 * i) = -N[i] * n;
      return out;
    }
    constexpr int kXi = 21, kEta = 22;
    using J = Jet<23>;
    JetVec<23> X, Xa, Xb;
    for (int k = 0; k < 3; ++k) {
      J &Xk = X[k], &Ak = Xa[k], &Bk = Xb[k];
      for (int i = 0; i < 6; ++i) {
        const int v = 3 + 3 * i + k;
        const double xc = x[i](k);
        Xk.v += N[i] * xc;
        Xk.g(v) = N[i];
        Xk.g(kXi) += dN[i][0] * xc;
        Xk.g(kEta) += dN[i][1] * xc;
        Xk.h(kXi, kXi) += kD2N[i][0] * xc;
        Xk.h(kXi, kEta) += kD2N[i][1] * xc;
        Xk.h(kEta, kEta) += kD2N[i][2] * xc;
        Xk.h(kXi, v) = Xk.h(v, kXi) = dN[i][0];
        Xk.h(kEta, v) = Xk.h(v, kEta) = dN[i][1];
        Ak.v += dN[i][0] * xc;
        Ak.g(v) = dN[i][0];
        Ak.g(kXi) += kD2N[i][0] * xc;
        Ak.g(kEta) += kD2N[i][1] * xc;
        Ak.h(kXi, v) = Ak.h(v, kXi) = kD2N[i][0];
        Ak.h(kEta, v) = Ak.h(v, kEta) = kD2N[i][1];
        Bk.v += dN[i][1] * xc;
        Bk.g(v) = dN[i][1];
        Bk.g(kXi) += kD2N[i][1] * xc;
        Bk.g(kEta) += kD2N[i][2] * xc;
        Bk.h(kXi, v) = Bk.h(v, kXi) = kD2N[i][1];
        Bk.h(kEta, v) = Bk.h(v, kEta) = kD2N[i][2];
      }
      Xk.h(kEta, kXi) = Xk.h(kXi, kEta);
    }
    const JetVec<23> P = MakeJetVec<23>(p, 0);
    const JetVec<23> r = Sub(P, X);
    const JetVec<23> n = Cross(Xa, Xb);
    const J G = Dot(r, n) * Inverse(Sqrt(Dot(n, n)));
    const J D = 0.5 * Dot(r, r);
    // xi*(z): D_xi(xi*(z), z) = 0  =>  dxi/dz = -D_xixi^-1 D_xiz.
    const Eigen::Matrix2d Dxx = D.h.block<2, 2>(21, 21);
    const Eigen::Matrix<double, 2, 21> dxi = -Dxx.inverse() * D.h.block<2, 21>(21, 0);
    const Eigen::Matrix<double, 21, 2> Gzx = G.h.block<21, 2>(0, 21);
    out.v = G.v;
    out.g = G.g.head<21>() + dxi.transpose() * G.g.tail<2>();
    out.h = G.h.block<21, 21>(0, 0) + Gzx * dxi + dxi.transpose() * Gzx.transpose() +
            dxi.transpose() * G.h.block<2, 2>(21, 21) * dxi;
    return out;
  }
  if (c.feature == Feature::kEdge01 || c.feature == Feature::kEdge12 ||
      c.feature == Feature::kEdge20) {
    const int k = static_cast<int>(c.feature) - static_cast<int>(Feature::kEdge01);
    const std::array<int, 3> e = EdgeNodes(k);
    double M[3], dM[3], d2M[3];
    EdgeShape(c.t, M, dM, d2M);
    if (!hessian) {
      const Eigen::Vector3d C = M[0] * x[e[0]] + M[1] * x[e[1]] + M[2] * x[e[2]];
      const Eigen::Vector3d r = p - C;
      const double d = r.norm();
      const Eigen::Vector3d u = sign * r / d;
      out.v = sign * d;
      out.g.head<3>() = u;
      for (int j = 0; j < 3; ++j) out.g.segment<3>(3 + 3 * e[j]) = -M[j] * u;
      return out;
    }
    constexpr int kT = 21;
    using J = Jet<22>;
    JetVec<22> C;
    for (int q = 0; q < 3; ++q) {
      J& Cq = C[q];
      for (int j = 0; j < 3; ++j) {
        const int v = 3 + 3 * e[j] + q;
        const double xc = x[e[j]](q);
        Cq.v += M[j] * xc;
        Cq.g(v) = M[j];
        Cq.g(kT) += dM[j] * xc;
        Cq.h(kT, kT) += d2M[j] * xc;
        Cq.h(kT, v) = Cq.h(v, kT) = dM[j];
      }
    }
    const JetVec<22> r = Sub(MakeJetVec<22>(p, 0), C);
    const J D = 0.5 * Dot(r, r);
    Jet<21> V;
    V.v = D.v;
    V.g = D.g.head<21>();
    V.h = D.h.block<21, 21>(0, 0) -
          D.h.block<21, 1>(0, kT) * D.h.block<1, 21>(kT, 0) / D.h(kT, kT);
    return sign * Sqrt(2.0 * V);
  }
  const int k = static_cast<int>(c.feature) - static_cast<int>(Feature::kVertex0);
  if (!hessian) {
    const Eigen::Vector3d r = p - x[k];
    const double d = r.norm();
    const Eigen::Vector3d u = sign * r / d;
    out.v = sign * d;
    out.g.head<3>() = u;
    out.g.segment<3>(3 + 3 * k) = -u;
    return out;
  }
  const JetVec<21> r = Sub(MakeJetVec<21>(p, 0), MakeJetVec<21>(x[k], 3 + 3 * k));
  return sign * Sqrt(Dot(r, r));
}

}  // namespace cosim::fem::contact_detail
