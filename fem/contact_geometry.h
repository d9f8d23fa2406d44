// Geometry kernels for contact: closest point on a triangle (with the
// feature it lies on), an AABB tree over triangles, and a second-order
// forward-mode "jet" (value, gradient, Hessian) used to differentiate the
// gap function exactly.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace cosim::fem::contact_detail {

// Feature of a triangle (a, b, c) that holds the closest point.
enum class Feature { kFace, kEdge01, kEdge12, kEdge20, kVertex0, kVertex1, kVertex2 };

struct ClosestPoint {
  Eigen::Vector3d point;
  Feature feature = Feature::kFace;
  double dist2 = 0.0;
};

// Closest point of triangle (a, b, c) to p, by Voronoi regions.
ClosestPoint ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  void Grow(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Grow(const Aabb& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  double Dist2(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    return d.squaredNorm();
  }
};

// Bounding-volume hierarchy of triangle boxes (median split, leaves <= 4).
class Bvh {
 public:
  void Build(const std::vector<Aabb>& boxes);
  // Appends the items whose box is within distance r of p.
  void Query(const Eigen::Vector3d& p, double r, std::vector<int>* out) const;

 private:
  struct Node {
    Aabb box;
    int left = -1, right = -1;  // children (internal)
    int begin = 0, end = 0;     // item range (leaf)
  };
  int BuildRange(int begin, int end, const std::vector<Aabb>& boxes,
                 std::vector<Eigen::Vector3d>& centers);
  std::vector<Node> nodes_;
  std::vector<int> items_;
};

// Second-order jet over N variables.
template <int N>
struct Jet {
  double v = 0.0;
  Eigen::Matrix<double, N, 1> g = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, N> h = Eigen::Matrix<double, N, N>::Zero();
  static Jet Constant(double x) {
    Jet j;
    j.v = x;
    return j;
  }
  static Jet Variable(double x, int i) {
    Jet j;
    j.v = x;
    j.g(i) = 1.0;
    return j;
  }
};

template <int N>
Jet<N> operator+(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v + b.v;
  r.g = a.g + b.g;
  r.h = a.h + b.h;
  return r;
}
template <int N>
Jet<N> operator-(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v - b.v;
  r.g = a.g - b.g;
  r.h = a.h - b.h;
  return r;
}
template <int N>
Jet<N> operator*(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v * b.v;
  r.g = a.g * b.v + b.g * a.v;
  r.h = a.h * b.v + b.h * a.v + a.g * b.g.transpose() + b.g * a.g.transpose();
  return r;
}
template <int N>
Jet<N> operator*(double s, const Jet<N>& a) {
  Jet<N> r;
  r.v = s * a.v;
  r.g = s * a.g;
  r.h = s * a.h;
  return r;
}
// f(a) with f' = d1, f'' = d2 at a.v.
template <int N>
Jet<N> Chain(const Jet<N>& a, double f, double d1, double d2) {
  Jet<N> r;
  r.v = f;
  r.g = d1 * a.g;
  r.h = d1 * a.h + d2 * a.g * a.g.transpose();
  return r;
}
template <int N>
Jet<N> Sqrt(const Jet<N>& a) {
  const double s = std::sqrt(a.v);
  return Chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}
template <int N>
Jet<N> Inverse(const Jet<N>& a) {
  return Chain(a, 1.0 / a.v, -1.0 / (a.v * a.v), 2.0 / (a.v * a.v * a.v));
}

template <int N>
using JetVec = std::array<Jet<N>, 3>;

template <int N>
JetVec<N> Sub(const JetVec<N>& a, const JetVec<N>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <int N>
Jet<N> Dot(const JetVec<N>& a, const JetVec<N>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <int N>
JetVec<N> Cross(const JetVec<N>& a, const JetVec<N>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <int N>
JetVec<N> MakeJetVec(const Eigen::Vector3d& x, int first_var) {
  JetVec<N> r;
  for (int i = 0; i < 3; ++i)
    r[i] = first_var < 0 ? Jet<N>::Constant(x(i)) : Jet<N>::Variable(x(i), first_var + i);
  return r;
}

// Signed gap of x to the feature of triangle (a, b, c) as a jet. Face:
// (x-a).n with n the unit face normal (positive on the counter-clockwise
// side); edge: sign * distance to the edge's line; vertex: sign * distance to
// the vertex. `sign` (+1/-1) is from the feature's pseudo-normal.
template <int N>
Jet<N> FeatureGap(Feature f, const JetVec<N>& x, const JetVec<N>& a, const JetVec<N>& b,
                       const JetVec<N>& c, double sign) {
  switch (f) {
    case Feature::kFace: {
      const JetVec<N> n = Cross(Sub(b, a), Sub(c, a));
      const Jet<N> inv = Inverse(Sqrt(Dot(n, n)));
      return Dot(Sub(x, a), n) * inv;  // signed by the winding
    }
    case Feature::kEdge01:
    case Feature::kEdge12:
    case Feature::kEdge20: {
      const JetVec<N>& p = f == Feature::kEdge01 ? a : (f == Feature::kEdge12 ? b : c);
      const JetVec<N>& q = f == Feature::kEdge01 ? b : (f == Feature::kEdge12 ? c : a);
      const JetVec<N> e = Sub(q, p), r = Sub(x, p);
      const Jet<N> ee = Dot(e, e), re = Dot(r, e);
      // |r|^2 - (r.e)^2 / |e|^2
      const Jet<N> d2 = Dot(r, r) - re * re * Inverse(ee);
      return sign * Sqrt(d2);
    }
    default: {
      const JetVec<N>& p = f == Feature::kVertex0 ? a : (f == Feature::kVertex1 ? b : c);
      const JetVec<N> r = Sub(x, p);
      return sign * Sqrt(Dot(r, r));
    }
  }
}


// ---------------------------------------------------------------------------
// Quadratic (6-node) triangle facets: X(xi, eta) = sum N_i x_i with corner
// nodes 0, 1, 2 at (0,0), (1,0), (0,1) and mid-edge nodes 3 (0-1), 4 (1-2),
// 5 (2-0); L0 = 1 - xi - eta, L1 = xi, L2 = eta, N_k = L_k (2 L_k - 1),
// N_{3+k} = 4 L_k L_{k+1}. Edge k runs from corner k (t = 0) to corner k+1
// (t = 1) through node 3+k.
using QuadNodes = std::array<Eigen::Vector3d, 6>;

// Shape functions and their parametric derivatives at (xi, eta).
void QuadShape(double xi, double eta, double N[6], double dN[6][2]);
Eigen::Vector3d QuadPosition(const QuadNodes& x, double xi, double eta);
// Unit normal (X,xi x X,eta normalised; positive on the counter-clockwise side).
Eigen::Vector3d QuadNormal(const QuadNodes& x, double xi, double eta);

// Closest point of the curved facet to p (constrained to the parametric
// triangle): interior (Newton on (xi, eta) from the best of the 4 flat
// sub-triangles through the 6 nodes), else the closest point on the three
// quadratic edge curves (1-D Newton), which may be a corner.
struct QuadClosest {
  Feature feature = Feature::kFace;  // kFace, kEdge01/12/20 (edge k), kVertex0..2
  double xi = 0.0, eta = 0.0;        // parametric point (also set for edges / corners)
  double t = 0.0;                    // edge parameter (edge features)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double dist2 = 0.0;
};
QuadClosest ClosestOnQuadTriangle(const Eigen::Vector3d& p, const QuadNodes& x);

// Signed gap of p to the feature `c` of the curved facet, as a jet over
// z = (p, x_0, ..., x_5) (21 variables). Face: (p - X(xi*)) . n(xi*), with
// xi*(z) the closest-point projection (its dependence on z is included in
// the Hessian by implicit differentiation). Edge: sign * distance to the edge
// curve (envelope of the 1-D projection); corner: sign * distance to the
// node. With hessian = false only the value and gradient are filled (the
// gradient is then n, -N_i n in closed form).
Jet<21> QuadFeatureGap(const QuadClosest& c, const Eigen::Vector3d& p, const QuadNodes& x,
                       double sign, bool hessian);

}  // namespace cosim::fem::contact_detail
