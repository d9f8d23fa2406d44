#include "coupling/muscle_lines.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "fem/fiber_field.h"
#include "fem/mesh.h"

namespace cosim::coupling {

namespace {

Eigen::Vector3d Centroid(const fem::Mesh& mesh, const std::vector<int>& nodes, const Eigen::VectorXd& u) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int n : nodes) c += mesh.nodes[n] + (u.size() ? u.segment<3>(3 * n).eval() : Eigen::Vector3d::Zero());
  return c / std::max<size_t>(nodes.size(), 1);
}

Eigen::Vector3d ElementCentroid(const fem::Mesh& mesh, int e, const Eigen::VectorXd& u) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const auto conn = mesh.Element(e);
  for (int k = 0; k < 4; ++k) {
    const int n = conn[k];
    c += mesh.nodes[n] + (u.size() ? u.segment<3>(3 * n).eval() : Eigen::Vector3d::Zero());
  }
  return c / 4;
}

double PointSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double PointTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5 (closest point on a triangle).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (a + d1 / (d1 - d3) * ab - p).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (a + d2 / (d2 - d6) * ac - p).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b) - p).norm();
  const double den = 1.0 / (va + vb + vc);
  return (a + ab * (vb * den) + ac * (vc * den) - p).norm();
}

}  // namespace

std::vector<int> MtuElements(const fem::Mesh& mesh, const std::string& name) {
  const int ne = mesh.NumElements();
  int belly = -1;
  std::vector<char> named(mesh.region_names.size(), 0);
  for (size_t r = 0; r < mesh.region_names.size(); ++r) {
    if (mesh.region_names[r] == name + "_belly") belly = static_cast<int>(r);
    if (mesh.region_names[r].rfind(name + "_", 0) == 0) named[r] = 1;
  }
  std::vector<int> stack;
  std::vector<char> in(ne, 0);
  for (int e = 0; e < ne; ++e) {
    const int r = mesh.element_region[e];
    if (belly >= 0 ? r == belly : (r >= 0 && named[r])) {
      in[e] = 1;
      stack.push_back(e);
    }
  }
  if (stack.empty()) throw std::invalid_argument("muscle '" + name + "': no elements in a region named '" + name + "_*'");
  std::vector<std::vector<int>> node_elements(mesh.NumNodes());
  for (int e = 0; e < ne; ++e)
    for (int n : mesh.Element(e)) node_elements[n].push_back(e);
  while (!stack.empty()) {
    const int e = stack.back();
    stack.pop_back();
    for (int n : mesh.Element(e))
      for (int f : node_elements[n])
        if (!in[f]) {
          in[f] = 1;
          stack.push_back(f);
        }
  }
  std::vector<int> out;
  for (int e = 0; e < ne; ++e)
    if (in[e]) out.push_back(e);
  return out;
}

MuscleLines MakeMuscleLines(const fem::Mesh& mesh, const std::string& name, const std::vector<int>& elements,
                            const std::vector<int>& origin, const std::vector<int>& insertion, int sections,
                            int bundles) {
  MuscleLines m;
  m.name = name;
  m.sections = sections;
  m.bundles = bundles;
  m.origin = origin;
  m.insertion = insertion;
  m.elements = elements;
  if (m.elements.empty()) throw std::invalid_argument("muscle '" + name + "': no elements");
  if (origin.empty() || insertion.empty())
    throw std::invalid_argument("muscle '" + name + "': empty origin or insertion node set");
  fem::FiberField f;
  try {
    f = fem::ComputeFiberField(mesh, m.elements, origin, insertion, name);
  } catch (const std::exception& e) {
    throw std::invalid_argument("muscle '" + name + "': lines of action: " + e.what());
  }
  // s at element centroids (mean of the corner potentials), reference volumes.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double vol = 0;
  std::vector<Eigen::Vector3d> cen(m.elements.size());
  for (size_t k = 0; k < m.elements.size(); ++k) {
    const int e = m.elements[k];
    const auto conn = mesh.Element(e);
    double s = 0;
    for (int c = 0; c < 4; ++c) s += f.potential[conn[c]];
    m.element_s.push_back(std::clamp(s / 4, 0.0, 1.0));
    const double v = std::abs(fem::SignedVolume(mesh, e));
    m.element_volume.push_back(v);
    cen[k] = ElementCentroid(mesh, e, {});
    mean += v * cen[k];
    vol += v;
  }
  mean /= vol;
  // Axis: principal direction of the centroids; bundles: angle in the plane normal to it.
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < cen.size(); ++k) C += m.element_volume[k] * (cen[k] - mean) * (cen[k] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::Vector3d e2 = es.eigenvectors().col(1), e3 = es.eigenvectors().col(0);
  // Section centroids in the reference configuration: the angle of an element is
  // taken around its own section's centroid, so that bundles follow the MTU's curve.
  std::vector<Eigen::Vector3d> sec_c(sections, Eigen::Vector3d::Zero());
  std::vector<double> sec_v(sections, 0.0);
  for (size_t k = 0; k < cen.size(); ++k) {
    const int b = std::min(sections - 1, static_cast<int>(m.element_s[k] * sections));
    sec_c[b] += m.element_volume[k] * cen[k];
    sec_v[b] += m.element_volume[k];
  }
  for (int b = 0; b < sections; ++b) sec_c[b] = sec_v[b] > 0 ? Eigen::Vector3d(sec_c[b] / sec_v[b]) : mean;
  for (size_t k = 0; k < cen.size(); ++k) {
    const int b = std::min(sections - 1, static_cast<int>(m.element_s[k] * sections));
    const Eigen::Vector3d d = cen[k] - sec_c[b];
    const double angle = std::atan2(d.dot(e3), d.dot(e2)) + M_PI;  // [0, 2 pi]
    m.element_bundle.push_back(std::min(bundles - 1, static_cast<int>(angle / (2 * M_PI) * bundles)));
  }
  m.reference_length = PolylineLength(LineOfAction(mesh, m, -1, {}));
  return m;
}

std::vector<Eigen::Vector3d> LineOfAction(const fem::Mesh& mesh, const MuscleLines& m, int bundle,
                                          const Eigen::VectorXd& u) {
  std::vector<Eigen::Vector3d> c(m.sections, Eigen::Vector3d::Zero());
  std::vector<double> w(m.sections, 0.0);
  for (size_t k = 0; k < m.elements.size(); ++k) {
    if (bundle >= 0 && m.element_bundle[k] != bundle) continue;
    const int b = std::min(m.sections - 1, static_cast<int>(m.element_s[k] * m.sections));
    c[b] += m.element_volume[k] * ElementCentroid(mesh, m.elements[k], u);
    w[b] += m.element_volume[k];
  }
  std::vector<Eigen::Vector3d> line{Centroid(mesh, m.origin, u)};
  for (int b = 0; b < m.sections; ++b)
    if (w[b] > 0) line.push_back(c[b] / w[b]);
  line.push_back(Centroid(mesh, m.insertion, u));
  return line;
}

double PolylineLength(const std::vector<Eigen::Vector3d>& line) {
  double L = 0;
  for (size_t i = 1; i < line.size(); ++i) L += (line[i] - line[i - 1]).norm();
  return L;
}

LineDistance PolylineDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  LineDistance d;
  if (a.empty() || b.size() < 2) return d;
  for (const Eigen::Vector3d& p : a) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 1; i < b.size(); ++i) best = std::min(best, PointSegment(p, b[i - 1], b[i]));
    d.mean += best;
    d.max = std::max(d.max, best);
  }
  d.mean /= a.size();
  return d;
}

LineDistance SurfaceDistance(const fem::Mesh& mesh, const std::vector<fem::Facet>& facets,
                             const Eigen::VectorXd& u_a, const Eigen::VectorXd& u_b) {
  LineDistance d;
  std::set<int> nodes;
  for (const fem::Facet& f : facets)
    for (int k = 0; k < 3; ++k) nodes.insert(f.nodes[k]);
  if (nodes.empty()) return d;
  auto x = [&](int n, const Eigen::VectorXd& u) -> Eigen::Vector3d {
    return mesh.nodes[n] + u.segment<3>(3 * n);
  };
  for (int n : nodes) {
    const Eigen::Vector3d p = x(n, u_a);
    double best = std::numeric_limits<double>::infinity();
    for (const fem::Facet& f : facets)
      best = std::min(best, PointTriangle(p, x(f.nodes[0], u_b), x(f.nodes[1], u_b), x(f.nodes[2], u_b)));
    d.mean += best;
    d.max = std::max(d.max, best);
  }
  d.mean /= nodes.size();
  return d;
}

Percentiles ComputePercentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) {
    p.min = p.p5 = p.p50 = p.p95 = p.max = std::nan("");
    return p;
  }
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {  // linear interpolation between order statistics
    const double x = q * (v.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(x));
    const size_t j = std::min(i + 1, v.size() - 1);
    return v[i] + (x - i) * (v[j] - v[i]);
  };
  p.min = v.front();
  p.p5 = at(0.05);
  p.p50 = at(0.5);
  p.p95 = at(0.95);
  p.max = v.back();
  return p;
}

}  // namespace cosim::coupling
