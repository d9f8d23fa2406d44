#include "meshing/registration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

namespace cosim::meshing {

Sphere FitSphere(const std::vector<Eigen::Vector3d>& pts) {
  if (pts.size() < 4) throw std::invalid_argument("sphere fit: fewer than 4 points");
  // Algebraic: |p|^2 = 2 c.p + (r^2 - |c|^2), about the mean for conditioning.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::MatrixXd A(pts.size(), 4);
  Eigen::VectorXd b(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d q = pts[i] - mean;
    A.row(i) << 2 * q.x(), 2 * q.y(), 2 * q.z(), 1.0;
    b[i] = q.squaredNorm();
  }
  const Eigen::Vector4d x = A.colPivHouseholderQr().solve(b);
  Eigen::Vector3d c = x.head<3>();
  double r = std::sqrt(std::max(0.0, x[3] + c.squaredNorm()));
  // Gauss-Newton on r_i = |q_i - c| - r.
  for (int it = 0; it < 20; ++it) {
    Eigen::MatrixXd J(pts.size(), 4);
    Eigen::VectorXd res(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d d = pts[i] - mean - c;
      const double n = std::max(d.norm(), 1e-12);
      res[i] = n - r;
      J.row(i) << -d.x() / n, -d.y() / n, -d.z() / n, -1.0;
    }
    const Eigen::Vector4d dx = J.colPivHouseholderQr().solve(-res);
    c += dx.head<3>();
    r += dx[3];
    if (dx.norm() < 1e-10 * std::max(1.0, r)) break;
  }
  Sphere s;
  s.centre = c + mean;
  s.radius = r;
  double sum = 0;
  for (const auto& p : pts) sum += std::pow((p - s.centre).norm() - r, 2);
  s.rms = std::sqrt(sum / static_cast<double>(pts.size()));
  s.points = static_cast<int>(pts.size());
  return s;
}

Sphere FitHumeralHead(const fem::TriSurface& h, const Eigen::Vector3d& sup, const Eigen::Vector3d& med) {
  if (h.vertices.empty()) throw std::runtime_error("humerus '" + h.name + "': empty surface");
  // Vertex normals (area weighted) to keep only outward-facing points.
  std::vector<Eigen::Vector3d> n(h.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : h.triangles) {
    const Eigen::Vector3d m = (h.vertices[t[1]] - h.vertices[t[0]]).cross(h.vertices[t[2]] - h.vertices[t[0]]);
    for (int v : t) n[v] += m;
  }
  double top = -1e300;
  for (const auto& p : h.vertices) top = std::max(top, p.dot(sup));
  // Start: proximal 40 mm, medial half of that slab.
  Eigen::Vector3d slab_c = Eigen::Vector3d::Zero();
  int ns = 0;
  for (const auto& p : h.vertices)
    if (p.dot(sup) > top - 40) {
      slab_c += p;
      ++ns;
    }
  if (ns < 10) throw std::runtime_error("humerus '" + h.name + "': too few vertices near its proximal end");
  slab_c /= ns;
  std::vector<Eigen::Vector3d> pts;
  for (size_t i = 0; i < h.vertices.size(); ++i) {
    const Eigen::Vector3d& p = h.vertices[i];
    if (p.dot(sup) > top - 40 && (p - slab_c).dot(med) > 0) pts.push_back(p);
  }
  Sphere s = FitSphere(pts);
  for (int it = 0; it < 10; ++it) {
    pts.clear();
    for (size_t i = 0; i < h.vertices.size(); ++i) {
      const Eigen::Vector3d d = h.vertices[i] - s.centre;
      const double nn = n[i].norm();
      if (nn <= 0) continue;
      if (std::abs(d.norm() - s.radius) > 2.0) continue;
      if (d.dot(n[i]) < 0.9 * d.norm() * nn) continue;  // facing away from the centre
      if (d.dot(sup) < -0.3 * s.radius) continue;      // not the neck or shaft
      pts.push_back(h.vertices[i]);
    }
    if (pts.size() < 10) break;
    s = FitSphere(pts);
  }
  if (!(s.radius > 15 && s.radius < 35) || !(s.rms < 1.5))
    throw std::runtime_error("humerus '" + h.name + "': no humeral head found (sphere radius " +
                             std::to_string(s.radius) + " mm, RMS " + std::to_string(s.rms) + " mm)");
  return s;
}

Similarity FitSimilarity(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                         bool allow_scale) {
  return FitSimilarity(src, dst, allow_scale, std::vector<double>(src.size(), 1.0));
}

Similarity FitSimilarity(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                         bool allow_scale, const std::vector<double>& weights) {
  if (src.size() != dst.size() || src.size() < 3 || weights.size() != src.size())
    throw std::invalid_argument("similarity fit: needs >= 3 point pairs with one weight each (have " +
                                std::to_string(src.size()) + " and " + std::to_string(dst.size()) + ")");
  double W = 0;
  for (double w : weights) {
    if (!(w > 0)) throw std::invalid_argument("similarity fit: weights must be positive");
    W += w;
  }
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    ms += weights[i] * src[i] / W;
    md += weights[i] * dst[i] / W;
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  double var = 0;
  for (size_t i = 0; i < src.size(); ++i) {
    S += weights[i] * (dst[i] - md) * (src[i] - ms).transpose() / W;
    var += weights[i] * (src[i] - ms).squaredNorm() / W;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (sv[1] < 1e-9 * std::max(sv[0], 1e-300))
    throw std::invalid_argument("similarity fit: the points are collinear");
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  Similarity x;
  x.R = svd.matrixU() * D * svd.matrixV().transpose();
  x.s = allow_scale ? (sv.asDiagonal() * D).trace() / var : 1.0;
  x.t = md - x.s * x.R * ms;
  return x;
}

Eigen::Isometry3d AttachmentMotion(const Eigen::Isometry3d& X_GB, const Eigen::Isometry3d& X_GB_ref,
                                   const Eigen::Isometry3d& X_GF) {
  // In ground [m]: D = X_GB X_GB_ref^-1. FE point x [mm] -> g = X_GF (1e-3 x).
  const Eigen::Isometry3d D = X_GB * X_GB_ref.inverse();
  const Eigen::Matrix3d R_GF = X_GF.linear();
  const Eigen::Vector3d t_GF = X_GF.translation();
  // x' = 1e3 R_GF^T (D (R_GF 1e-3 x + t_GF) - t_GF)
  //    = (R_GF^T R_D R_GF) x + 1e3 R_GF^T (R_D t_GF + t_D - t_GF).
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  M.linear() = R_GF.transpose() * D.linear() * R_GF;
  M.translation() = R_GF.transpose() * (D.linear() * t_GF + D.translation() - t_GF) / kMetresPerMm;
  return M;
}

namespace {

// Vertex maximising score(p) among those passing keep(p).
template <class Score, class Keep>
Eigen::Vector3d Extreme(const fem::TriSurface& s, Score score, Keep keep, const std::string& what) {
  double best = -1e300;
  const Eigen::Vector3d* arg = nullptr;
  for (const auto& p : s.vertices)
    if (keep(p) && score(p) > best) {
      best = score(p);
      arg = &p;
    }
  if (!arg) throw std::runtime_error("landmark " + what + ": no candidate vertex on surface '" + s.name + "'");
  return *arg;
}

}  // namespace

std::vector<Landmark> ClavicleLandmarks(const fem::TriSurface& clav, const AnatomicalAxes& ax,
                                        const fem::TriSurface* scap) {
  const Eigen::Vector3d sup = ax.superior, lat = ax.lateral, med = -lat, ant = -ax.posterior;
  if (clav.vertices.empty()) throw std::runtime_error("landmarks: clavicle surface '" + clav.name + "' is empty");
  const auto all = [](const Eigen::Vector3d&) { return true; };
  std::vector<Landmark> out;
  const Eigen::Vector3d clav_med = Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(med); }, all, "SC");
  const Eigen::Vector3d clav_lat = Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(lat); }, all, "AC");
  auto centroid_near_end = [&](const Eigen::Vector3d& end, const Eigen::Vector3d& inward, double depth) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int k = 0;
    for (const auto& p : clav.vertices)
      if ((p - end).dot(inward) < depth) {
        c += p;
        ++k;
      }
    return Eigen::Vector3d(c / k);
  };
  Landmark sc{"SC", clav.name, centroid_near_end(clav_med, lat, 10.0),
              "centroid of the clavicle vertices within 10 mm (lateral) of its most medial vertex", true};
  out.push_back(sc);
  out.push_back({"CLAV_SC", clav.name,
                 Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(ant); },
                         [&](const Eigen::Vector3d& p) { return (p - clav_med).dot(lat) < 20.0; }, "CLAV_SC"),
                 "most anterior clavicle vertex within 20 mm of its medial end", false});
  out.push_back({"CLAV_AC", clav.name,
                 Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(sup); },
                         [&](const Eigen::Vector3d& p) {
                           const double d = (clav_lat - p).dot(lat);
                           return d > 10.0 && d < 35.0;
                         },
                         "CLAV_AC"),
                 "most superior clavicle vertex 10-35 mm medial of its lateral end", false});
  if (!scap) {
    out.push_back({"AC", clav.name, centroid_near_end(clav_lat, med, 5.0),
                   "centroid of the clavicle vertices within 5 mm (medial) of its most lateral vertex (lateral facet)",
                   true});
    return out;
  }
  // AC: the facing articular facets of the lateral clavicle and the acromion:
  // clavicle vertices within 15 mm of its lateral end and within 6 mm of a
  // scapula vertex, and those scapula vertices; the midpoint of the two
  // centroids (the closest vertex pair if no vertex is that close).
  double best = 1e300;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  Eigen::Vector3d cc = Eigen::Vector3d::Zero(), cs = Eigen::Vector3d::Zero();
  int nc = 0;
  std::vector<char> scap_used(scap->vertices.size(), 0);
  for (const auto& p : clav.vertices) {
    if ((clav_lat - p).dot(lat) > 15.0) continue;
    bool close = false;
    for (size_t i = 0; i < scap->vertices.size(); ++i) {
      const double d = (p - scap->vertices[i]).squaredNorm();
      if (d < best) {
        best = d;
        a = p;
        b = scap->vertices[i];
      }
      if (d < 36.0) {
        close = true;
        scap_used[i] = 1;
      }
    }
    if (close) {
      cc += p;
      ++nc;
    }
  }
  int ns = 0;
  for (size_t i = 0; i < scap->vertices.size(); ++i)
    if (scap_used[i]) {
      cs += scap->vertices[i];
      ++ns;
    }
  if (best > 15.0 * 15.0)
    throw std::runtime_error("landmark AC: clavicle '" + clav.name + "' and scapula '" + scap->name +
                             "' are more than 15 mm apart at the lateral clavicle");
  if (nc > 0 && ns > 0)
    out.push_back({"AC", clav.name, 0.5 * (cc / nc + cs / ns),
                   "midpoint of the centroids of the facing clavicle (" + std::to_string(nc) + ") and acromion (" +
                       std::to_string(ns) + ") vertices closer than 6 mm, within 15 mm of the lateral clavicle",
                   true});
  else
    out.push_back({"AC", clav.name, 0.5 * (a + b),
                   "midpoint of the closest clavicle/scapula vertex pair within 15 mm of the lateral clavicle", true});
  return out;
}

std::vector<Landmark> ScapulaLandmarks(const fem::TriSurface& scap, const AnatomicalAxes& ax, const Eigen::Vector3d& ac,
                                       const Eigen::Vector3d& head, double head_radius) {
  if (scap.vertices.empty()) throw std::runtime_error("landmarks: scapula surface '" + scap.name + "' is empty");
  const auto all = [](const Eigen::Vector3d&) { return true; };
  std::vector<Landmark> out;
  out.push_back({"AC", scap.name, ac, "the acromioclavicular joint centre (clavicle rule)", true});
  // IA: the vertex farthest from AC (whatever the scapula's rotation); the
  // others in the frame's anatomical axes (the bodies stand upright).
  const Eigen::Vector3d sup = ax.superior, post = ax.posterior, lat = ax.lateral, med = -lat;
  const Eigen::Vector3d ia = Extreme(scap, [&](const Eigen::Vector3d& p) { return (p - ac).squaredNorm(); }, all,
                                     "SCAP_IA");
  out.push_back({"Acrom", scap.name,
                 Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(sup); },
                         [&](const Eigen::Vector3d& p) { return (p - ac).norm() < 30.0; }, "Acrom"),
                 "most superior scapula vertex within 30 mm of AC (top of the acromion)", false});
  out.push_back({"SCAP_AA", scap.name,
                 Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(lat) + p.dot(post); },
                         [&](const Eigen::Vector3d& p) { return (p - ac).norm() < 50.0; }, "SCAP_AA"),
                 "scapula vertex furthest lateral + posterior within 50 mm of AC (acromial angle)", false});
  const double scap_top = Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(sup); }, all, "top").dot(sup);
  out.push_back({"SCAP_TS", scap.name,
                 Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(med); },
                         [&](const Eigen::Vector3d& p) {
                           return p.dot(sup) > ia.dot(sup) + 0.6 * (scap_top - ia.dot(sup));
                         },
                         "SCAP_TS"),
                 "most medial scapula vertex in the upper 40 % of its height (root of the spine)", false});
  out.push_back({"SCAP_IA", scap.name, ia, "scapula vertex farthest from AC (inferior angle)", false});
  // Glenoid: the scapula vertices within head_radius + 15 mm of the head centre
  // whose outward normal faces it (within 45 deg). Its axis: the normal of the
  // least-squares plane through them, towards the head. GH on the scapula: the
  // head centre projected onto that axis (the scapula's own estimate of the
  // joint centre, free of the head's off-axis offset in this pose).
  std::vector<Eigen::Vector3d> n(scap.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : scap.triangles) {
    const Eigen::Vector3d m = (scap.vertices[t[1]] - scap.vertices[t[0]]).cross(scap.vertices[t[2]] - scap.vertices[t[0]]);
    for (int v : t) n[v] += m;
  }
  std::vector<Eigen::Vector3d> glen;
  for (size_t i = 0; i < scap.vertices.size(); ++i) {
    const Eigen::Vector3d d = head - scap.vertices[i];
    if (d.norm() > head_radius + 15.0 || n[i].norm() == 0) continue;
    if (n[i].dot(d) > 0.7071 * n[i].norm() * d.norm()) glen.push_back(scap.vertices[i]);
  }
  if (glen.size() < 4)
    throw std::runtime_error("landmark GH: no glenoid found on scapula '" + scap.name + "' (" +
                             std::to_string(glen.size()) + " vertices face the humeral head within " +
                             std::to_string(static_cast<int>(head_radius + 15)) + " mm)");
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (const auto& p : glen) g += p / static_cast<double>(glen.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : glen) C += (p - g) * (p - g).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Eigen::Vector3d axis = es.eigenvectors().col(0);
  if (axis.dot(head - g) < 0) axis = -axis;
  const Eigen::Vector3d gh = g + (head - g).dot(axis) * axis;
  std::ostringstream rule;
  rule.setf(std::ios::fixed);
  rule.precision(1);
  rule << "humeral head centre projected onto the glenoid axis (" << glen.size()
       << " glenoid vertices; head centre " << (head - gh).norm() << " mm off the axis, "
       << (head - g).dot(axis) << " mm from the glenoid centre)";
  out.push_back({"GH", scap.name, gh, rule.str(), true});
  return out;
}

std::vector<Landmark> HumerusLandmarks(const fem::TriSurface& hum, const AnatomicalAxes& ax, Sphere* head_out) {
  const Eigen::Vector3d sup = ax.superior, lat = ax.lateral, med = -lat;
  if (hum.vertices.empty()) throw std::runtime_error("landmarks: humerus surface '" + hum.name + "' is empty");
  const auto all = [](const Eigen::Vector3d&) { return true; };
  std::vector<Landmark> out;
  const Sphere head = FitHumeralHead(hum, sup, med);
  if (head_out) *head_out = head;
  std::ostringstream hr;
  hr.setf(std::ios::fixed);
  hr.precision(2);
  hr << "centre of the sphere fitted to the humeral head (r = " << head.radius << " mm, RMS " << head.rms << " mm, "
     << head.points << " vertices)";
  out.push_back({"GH", hum.name, head.centre, hr.str(), true});
  // Shaft axis from the distal slab centroid to the head centre; the
  // epicondyles are the ends of the widest direction of the distal 40 mm
  // perpendicular to it (the epicondylar axis), whatever the humeral rotation.
  const double bottom = Extreme(hum, [&](const Eigen::Vector3d& p) { return -p.dot(sup); }, all, "EPIC").dot(sup);
  std::vector<Eigen::Vector3d> slab;
  for (const auto& p : hum.vertices)
    if (p.dot(sup) < bottom + 40.0) slab.push_back(p);
  if (slab.size() < 10) throw std::runtime_error("landmarks EPICl/EPICm: too few vertices at the distal end of '" + hum.name + "'");
  Eigen::Vector3d dc = Eigen::Vector3d::Zero();
  for (const auto& p : slab) dc += p / static_cast<double>(slab.size());
  const Eigen::Vector3d a = (head.centre - dc).normalized();
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : slab) {
    const Eigen::Vector3d q = (p - dc) - (p - dc).dot(a) * a;
    C += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Eigen::Vector3d e1 = es.eigenvectors().col(2);
  if (e1.dot(lat) < 0) e1 = -e1;
  Eigen::Vector3d el = slab.front(), em = slab.front();
  for (const auto& p : slab) {
    if (p.dot(e1) > el.dot(e1)) el = p;
    if (p.dot(e1) < em.dot(e1)) em = p;
  }
  out.push_back({"EPICl", hum.name, el,
                 "lateral end of the widest direction (perpendicular to the shaft) of the distal 40 mm (lateral "
                 "epicondyle)",
                 false});
  out.push_back({"EPICm", hum.name, em, "medial end of that direction (medial epicondyle)", false});
  out.push_back({"EJC", hum.name, 0.5 * (el + em),
                 "midpoint of the epicondyles (elbow joint centre, ISB: Wu et al. 2005 J Biomech 38:981)", true});
  return out;
}

std::vector<Landmark> FindShoulderLandmarks(const fem::TriSurface& clav, const fem::TriSurface& scap,
                                            const fem::TriSurface& hum, const AnatomicalAxes& ax) {
  std::vector<Landmark> out = ClavicleLandmarks(clav, ax, &scap);
  Sphere head;
  std::vector<Landmark> h = HumerusLandmarks(hum, ax, &head);
  Eigen::Vector3d ac = Eigen::Vector3d::Zero();
  for (const auto& l : out)
    if (l.name == "AC") ac = l.p_F;
  std::vector<Landmark> s = ScapulaLandmarks(scap, ax, ac, head.centre, head.radius);
  s.front().rule = out.back().rule;
  out.insert(out.end(), s.begin(), s.end());
  out.insert(out.end(), h.begin(), h.end());
  return out;
}

bool InsideClosedSurface(const fem::TriSurface& s, const Eigen::Vector3d& p) {
  // Moller & Trumbore (1997) ray-triangle test along an irrational direction.
  const Eigen::Vector3d d = Eigen::Vector3d(0.5773, 0.6180, 0.5331).normalized();
  int crossings = 0;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const Eigen::Vector3d e1 = b - a, e2 = c - a, h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) continue;
    const Eigen::Vector3d sv = p - a;
    const double u = sv.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = sv.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

std::vector<double> PointSurfaceDistances(const std::vector<Eigen::Vector3d>& pts, const fem::TriSurface& s) {
  // Ericson, Real-Time Collision Detection (2005), 5.1.5: closest point on a triangle.
  auto closest = [](const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c) -> Eigen::Vector3d {
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const double den = 1.0 / (va + vb + vc);
    return a + ab * (vb * den) + ac * (vc * den);
  };
  std::vector<double> out(pts.size(), 1e300);
  for (size_t i = 0; i < pts.size(); ++i)
    for (const auto& t : s.triangles)
      out[i] = std::min(out[i], (pts[i] - closest(pts[i], s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]])).norm());
  return std::vector<double>(out.begin(), out.end());
}

}  // namespace cosim::meshing
