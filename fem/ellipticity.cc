#include "fem/ellipticity.h"

#include <algorithm>
#include <limits>
#include <sstream>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "fem/element.h"
#include "fem/material_internal.h"
#include "fem/solver.h"

namespace cosim::fem {
namespace {

int VoigtIndex(int i, int j) {
  if (i == j) return i;
  const int a = std::min(i, j), b = std::max(i, j);
  if (a == 0 && b == 1) return 3;
  if (a == 1 && b == 2) return 4;
  return 5;  // (0, 2)
}

// Total 2nd Piola-Kirchhoff stress and tangent (isochoric + volumetric at det F).
struct TotalResponse {
  Mat3 S;
  Mat6 CC;
};

TotalResponse Total(const Material& m, const MaterialPointInput& in) {
  const IsochoricResponse iso = EvaluateIsochoric(m, in);  // validates F
  const double J = in.F.determinant();
  const Mat3 Ci = (in.F.transpose() * in.F).inverse();
  const double p = m.volumetric.dU(J);
  const double pt = p + J * m.volumetric.d2U(J);
  TotalResponse r;
  r.S = iso.S + J * p * Ci;
  r.CC = iso.CC + J * pt * internal::Outer(Ci, Ci) - 2.0 * J * p * internal::SymOdot(Ci, Ci);
  return r;
}

Mat3 AcousticFrom(const TotalResponse& t, const Mat3& F, const Vec3& n) {
  // B_MN = C_MJNL n_J n_L with C_MJNL = CC(v(M,J), v(N,L)).
  Mat3 B = Mat3::Zero();
  for (int M = 0; M < 3; ++M)
    for (int N = 0; N < 3; ++N) {
      double s = 0;
      for (int J = 0; J < 3; ++J)
        for (int L = 0; L < 3; ++L) s += t.CC(VoigtIndex(M, J), VoigtIndex(N, L)) * n(J) * n(L);
      B(M, N) = s;
    }
  return n.dot(t.S * n) * Mat3::Identity() + F * B * F.transpose();
}

struct Trial {
  double value;
  Vec3 n;
  Vec3 m;
};

Trial Evaluate(const TotalResponse& t, const Mat3& F, const Vec3& n) {
  const Mat3 Q = AcousticFrom(t, F, n);
  Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (Q + Q.transpose()));
  return {es.eigenvalues()(0), n, es.eigenvectors().col(0)};
}

Vec3 FromAngles(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

}  // namespace

Mat3 AcousticTensor(const Material& m, const MaterialPointInput& in, const Vec3& n) {
  if (!n.allFinite()) throw std::invalid_argument("fem::AcousticTensor: direction n is not finite");
  return AcousticFrom(Total(m, in), in.F, n);
}

EllipticityResult CheckEllipticity(const Material& m, const MaterialPointInput& in, int directions) {
  if (directions < 16)
    throw std::invalid_argument("fem::CheckEllipticity: directions = " + std::to_string(directions) +
                                " (need >= 16)");
  const TotalResponse t = Total(m, in);
  // Fibonacci points on the upper half sphere (n and -n give the same Q).
  std::vector<Trial> trials;
  trials.reserve(directions);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < directions; ++k) {
    const double z = 1.0 - (k + 0.5) / directions;  // (0, 1)
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * k;
    trials.push_back(Evaluate(t, in.F, Vec3(r * std::cos(phi), r * std::sin(phi), z)));
  }
  // The three coordinate axes and the in-plane diagonals are often the
  // extremal directions of symmetric states: include them exactly.
  for (const Vec3& n : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}) trials.push_back(Evaluate(t, in.F, n));
  const int keep = std::min<int>(4, trials.size());
  std::partial_sort(trials.begin(), trials.begin() + keep, trials.end(),
                    [](const Trial& a, const Trial& b) { return a.value < b.value; });
  // Local pattern search in spherical angles around the best candidates.
  Trial best = trials[0];
  const double step0 = 2.0 * std::sqrt(2.0 * M_PI / directions);
  for (int c = 0; c < keep; ++c) {
    Trial cur = trials[c];
    double theta = std::acos(std::clamp(cur.n.z(), -1.0, 1.0));
    double phi = std::atan2(cur.n.y(), cur.n.x());
    for (double step = step0; step > 1e-7; step *= 0.5) {
      bool moved = true;
      for (int guard = 0; moved && guard < 50; ++guard) {
        moved = false;
        for (const auto& d : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
          const double th = theta + d.first * step, ph = phi + d.second * step;
          const Trial tr = Evaluate(t, in.F, FromAngles(th, ph));
          if (tr.value < cur.value) {
            cur = tr, theta = th, phi = ph, moved = true;
          }
        }
      }
    }
    if (cur.value < best.value) best = cur;
  }
  EllipticityResult res;
  res.min_eigenvalue = best.value;
  res.n = best.n.normalized();
  res.m = best.m.normalized();
  return res;
}

const char* ToString(DeformationPath path) {
  switch (path) {
    case DeformationPath::kUniaxialAlongFiber: return "uniaxial along fibre";
    case DeformationPath::kPlaneStrainAlongFiber: return "plane strain along fibre";
    case DeformationPath::kUniaxialAcrossFiber: return "uniaxial across fibre";
    case DeformationPath::kEquibiaxialAcrossFiber: return "equibiaxial across fibre";
  }
  return "?";
}

const std::vector<DeformationPath>& AllDeformationPaths() {
  static const std::vector<DeformationPath> all = {
      DeformationPath::kUniaxialAlongFiber, DeformationPath::kPlaneStrainAlongFiber,
      DeformationPath::kUniaxialAcrossFiber, DeformationPath::kEquibiaxialAcrossFiber};
  return all;
}

Mat3 PathDeformation(DeformationPath path, double l) {
  if (!(l > 0) || !std::isfinite(l))
    throw std::invalid_argument("fem::PathDeformation: stretch " + std::to_string(l) + " (must be > 0)");
  Vec3 d = Vec3::Ones();
  switch (path) {
    case DeformationPath::kUniaxialAlongFiber: d = {1 / std::sqrt(l), 1 / std::sqrt(l), l}; break;
    case DeformationPath::kPlaneStrainAlongFiber: d = {1 / l, 1, l}; break;
    case DeformationPath::kUniaxialAcrossFiber: d = {l, 1 / std::sqrt(l), 1 / std::sqrt(l)}; break;
    case DeformationPath::kEquibiaxialAcrossFiber: d = {l, l, 1 / (l * l)}; break;
  }
  return d.asDiagonal();
}

bool EllipticityScan::elliptic_everywhere() const {
  for (const auto& p : points)
    if (!p.result.elliptic()) return false;
  return true;
}

EllipticityScan ScanEllipticity(const Material& m, DeformationPath path, double from, double to,
                                int samples, double activation) {
  if (!(from > 0) || !(to > from) || !std::isfinite(to) || samples < 2)
    throw std::invalid_argument("fem::ScanEllipticity: need 0 < from < to and samples >= 2 (got from " +
                                std::to_string(from) + ", to " + std::to_string(to) + ", samples " +
                                std::to_string(samples) + ")");
  auto at = [&](double l) {
    MaterialPointInput in;
    in.F = PathDeformation(path, l);
    in.a0 = Vec3::UnitZ();
    in.activation = activation;
    return CheckEllipticity(m, in);
  };
  EllipticityScan scan;
  scan.path = path;
  scan.activation = activation;
  for (int k = 0; k < samples; ++k) {
    const double l = from + (to - from) * k / (samples - 1);
    scan.points.push_back({l, at(l)});
  }
  for (std::size_t k = 1; k < scan.points.size(); ++k) {
    const bool a = scan.points[k - 1].result.elliptic(), b = scan.points[k].result.elliptic();
    if (a == b) continue;
    double lo = scan.points[k - 1].stretch, hi = scan.points[k].stretch;
    while (hi - lo > 1e-4) {
      const double mid = 0.5 * (lo + hi);
      (at(mid).elliptic() == a ? lo : hi) = mid;
    }
    scan.boundaries.push_back(0.5 * (lo + hi));
  }
  return scan;
}

ModelEllipticity CheckModelEllipticity(const Solver& solver, const State& state, int directions) {
  const Mesh& mesh = solver.model().mesh;
  const int ne = mesh.NumElements();
  const std::vector<double> act = solver.AppliedElementActivation(state);
  std::vector<double> worst(ne);
#pragma omp parallel for schedule(dynamic, 16)
  for (int e = 0; e < ne; ++e) {
    Eigen::Vector3d X[kMaxElementNodes], ue[kMaxElementNodes], u0[kMaxElementNodes];
    const ElementInput in = solver.assembler().MakeInput(e, state.u, act[e], X, ue, RateOf(state), u0);
    worst[e] = ElementMinAcousticEigenvalue(in, directions);
  }
  ModelEllipticity r;
  r.elements = ne;
  r.non_elliptic_per_region.assign(mesh.region_names.size(), 0);
  r.worst = std::numeric_limits<double>::infinity();
  for (int e = 0; e < ne; ++e) {
    if (std::isnan(worst[e])) {
      ++r.inverted;
      continue;
    }
    if (worst[e] <= 0) {
      ++r.non_elliptic;
      const int reg = e < static_cast<int>(mesh.element_region.size()) ? mesh.element_region[e] : -1;
      if (reg >= 0 && reg < static_cast<int>(r.non_elliptic_per_region.size())) ++r.non_elliptic_per_region[reg];
    }
    if (worst[e] < r.worst) {
      r.worst = worst[e], r.worst_element = e;
      r.worst_region = e < static_cast<int>(mesh.element_region.size()) ? mesh.element_region[e] : -1;
      const Model& model = solver.model();
      const double mu0 =
          r.worst_region >= 0 && r.worst_region < static_cast<int>(model.region_material.size())
              ? InitialShearModulus(model.materials[model.region_material[r.worst_region]])
              : 0.0;
      r.worst_relative = mu0 > 0 ? worst[e] / mu0 : std::nan("");
    }
  }
  return r;
}

std::string ModelEllipticity::Describe(const std::vector<std::string>& region_names) const {
  std::ostringstream s;
  s << non_elliptic << " of " << elements << " elements not strongly elliptic";
  bool first = true;
  for (std::size_t k = 0; k < non_elliptic_per_region.size(); ++k) {
    if (!non_elliptic_per_region[k]) continue;
    s << (first ? " (" : ", ") << (k < region_names.size() ? region_names[k] : "region " + std::to_string(k))
      << " " << non_elliptic_per_region[k];
    first = false;
  }
  if (!first) s << ")";
  if (inverted) s << ", " << inverted << " inverted";
  if (worst_element >= 0) {
    s << "; smallest acoustic eigenvalue " << worst << " MPa";
    if (std::isfinite(worst_relative)) s << " (" << worst_relative << " of the initial shear modulus)";
    s << " in element " << worst_element + 1 << " (1-based";
    if (worst_region >= 0 && worst_region < static_cast<int>(region_names.size())) s << ", " << region_names[worst_region];
    s << ")";
  }
  return s.str();
}

}  // namespace cosim::fem
