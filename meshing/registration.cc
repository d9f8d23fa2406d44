#include "meshing/registration.h"

#include <algorithm>
#include <cmath>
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
  if (src.size() != dst.size() || src.size() < 3)
    throw std::invalid_argument("similarity fit: needs >= 3 point pairs (have " + std::to_string(src.size()) + ")");
  const double n = static_cast<double>(src.size());
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    ms += src[i] / n;
    md += dst[i] / n;
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  double var = 0;
  for (size_t i = 0; i < src.size(); ++i) {
    S += (dst[i] - md) * (src[i] - ms).transpose() / n;
    var += (src[i] - ms).squaredNorm() / n;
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

std::vector<Landmark> FindShoulderLandmarks(const fem::TriSurface& clav, const fem::TriSurface& scap,
                                            const fem::TriSurface& hum, const AnatomicalAxes& ax) {
  const Eigen::Vector3d sup = ax.superior, post = ax.posterior, lat = ax.lateral, med = -lat, ant = -post;
  const auto all = [](const Eigen::Vector3d&) { return true; };
  std::vector<Landmark> out;
  for (const auto* s : {&clav, &scap, &hum})
    if (s->vertices.empty()) throw std::runtime_error("landmarks: surface '" + s->name + "' is empty");
  // Clavicle: its long axis runs medial-lateral.
  const Eigen::Vector3d clav_med = Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(med); }, all, "SC");
  const Eigen::Vector3d clav_lat = Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(lat); }, all, "AC");
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int k = 0;
    for (const auto& p : clav.vertices)
      if ((p - clav_med).dot(lat) < 10.0) {
        c += p;
        ++k;
      }
    out.push_back({"SC", clav.name, c / k,
                   "centroid of the clavicle vertices within 10 mm (lateral) of its most medial vertex"});
  }
  out.push_back({"CLAV_SC", clav.name,
                 Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(ant); },
                         [&](const Eigen::Vector3d& p) { return (p - clav_med).dot(lat) < 20.0; }, "CLAV_SC"),
                 "most anterior clavicle vertex within 20 mm of its medial end"});
  out.push_back({"CLAV_AC", clav.name,
                 Extreme(clav, [&](const Eigen::Vector3d& p) { return p.dot(sup); },
                         [&](const Eigen::Vector3d& p) {
                           const double d = (clav_lat - p).dot(lat);
                           return d > 10.0 && d < 35.0;
                         },
                         "CLAV_AC"),
                 "most superior clavicle vertex 10-35 mm medial of its lateral end"});
  // AC: midpoint of the closest clavicle-scapula vertex pair near the lateral clavicle.
  {
    double best = 1e300;
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    for (const auto& p : clav.vertices) {
      if ((clav_lat - p).dot(lat) > 25.0) continue;
      for (const auto& q : scap.vertices) {
        const double d = (p - q).squaredNorm();
        if (d < best) {
          best = d;
          a = p;
          b = q;
        }
      }
    }
    if (best > 15.0 * 15.0)
      throw std::runtime_error("landmark AC: clavicle '" + clav.name + "' and scapula '" + scap.name +
                               "' are more than 15 mm apart at the lateral clavicle");
    out.push_back({"AC", scap.name, 0.5 * (a + b),
                   "midpoint of the closest clavicle/scapula vertex pair within 25 mm of the lateral clavicle"});
  }
  const Eigen::Vector3d ac = out.back().p_F;
  out.push_back({"Acrom", scap.name,
                 Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(sup); },
                         [&](const Eigen::Vector3d& p) { return (p - ac).norm() < 30.0; }, "Acrom"),
                 "most superior scapula vertex within 30 mm of AC (top of the acromion)"});
  const double scap_top = Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(sup); }, all, "top").dot(sup);
  out.push_back({"SCAP_AA", scap.name,
                 Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(lat) + p.dot(post); },
                         [&](const Eigen::Vector3d& p) { return p.dot(sup) > scap_top - 25.0; }, "SCAP_AA"),
                 "scapula vertex furthest lateral + posterior within 25 mm of its top (acromial angle)"});
  const Eigen::Vector3d ia = Extreme(scap, [&](const Eigen::Vector3d& p) { return -p.dot(sup); }, all, "SCAP_IA");
  out.push_back({"SCAP_IA", scap.name, ia, "most inferior scapula vertex (inferior angle)"});
  out.push_back({"SCAP_TS", scap.name,
                 Extreme(scap, [&](const Eigen::Vector3d& p) { return p.dot(med); },
                         [&](const Eigen::Vector3d& p) {
                           return p.dot(sup) > ia.dot(sup) + 0.6 * (scap_top - ia.dot(sup));
                         },
                         "SCAP_TS"),
                 "most medial scapula vertex in the upper 40 % of its height (root of the spine)"});
  const Sphere head = FitHumeralHead(hum, sup, med);
  out.push_back({"GH", hum.name, head.centre,
                 "centre of the sphere fitted to the humeral head (r = " + std::to_string(head.radius).substr(0, 5) +
                     " mm, RMS " + std::to_string(head.rms).substr(0, 4) + " mm, " + std::to_string(head.points) +
                     " vertices)"});
  const double hum_bottom = Extreme(hum, [&](const Eigen::Vector3d& p) { return -p.dot(sup); }, all, "EPIC").dot(sup);
  auto distal = [&](const Eigen::Vector3d& p) { return p.dot(sup) < hum_bottom + 40.0; };
  out.push_back({"EPICl", hum.name, Extreme(hum, [&](const Eigen::Vector3d& p) { return p.dot(lat); }, distal, "EPICl"),
                 "most lateral humerus vertex within 40 mm of its distal end (lateral epicondyle)"});
  out.push_back({"EPICm", hum.name, Extreme(hum, [&](const Eigen::Vector3d& p) { return p.dot(med); }, distal, "EPICm"),
                 "most medial humerus vertex within 40 mm of its distal end (medial epicondyle)"});
  return out;
}

}  // namespace cosim::meshing
