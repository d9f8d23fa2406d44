#include "meshing/model_geometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "fem/io/surface_reader.h"
#include "meshing/isosurface.h"
#include "meshing/remesh.h"
#include "meshing/tet_mesh.h"

namespace cosim::meshing {
namespace {

void BoundingBox(const std::vector<fem::TriSurface>& parts, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(1e300);
  *hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& s : parts)
    for (const auto& v : s.vertices) {
      *lo = lo->cwiseMin(v);
      *hi = hi->cwiseMax(v);
    }
}

bool BoxesNear(const Grid& a, const Grid& b, double margin) {
  for (int k = 0; k < 3; ++k) {
    const double alo = a.origin[k], ahi = a.origin[k] + a.h * (a.n[k] - 1);
    const double blo = b.origin[k], bhi = b.origin[k] + b.h * (b.n[k] - 1);
    if (ahi + margin < blo || bhi + margin < alo) return false;
  }
  return true;
}

// Smooth maximum (a + b + sqrt((a - b)^2 + r^2)) / 2 >= max(a, b): rounds the
// crease where a muscle meets a bone's gap surface (radius ~ r) so that
// projection and remeshing see a smooth surface there.
double SmoothMax(double a, double b, double r) {
  if (std::abs(a - b) > 50 * r) return std::max(a, b);  // also avoids cancellation with b = -1e30
  return 0.5 * (a + b + std::sqrt((a - b) * (a - b) + r * r));
}

// Occupancy volume of smax(field - t, constraint) < 0.
double GrownVolume(const Structure& s, double t) {
  double occ = 0;
  const double h = s.field.h;
  for (size_t i = 0; i < s.field.value.size(); ++i) {
    const double f = SmoothMax(static_cast<double>(s.field.value[i]) - t, static_cast<double>(s.constraint[i]), h);
    occ += std::clamp(0.5 - f / h, 0.0, 1.0);
  }
  return occ * h * h * h;
}

std::string Fmt(double v, int prec = 1) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

}  // namespace

fem::TriSurface LoadSurface(const SurfaceFile& file, const std::string& name, std::string* log) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file.path, ec))
    throw std::runtime_error(name + ": surface file '" + file.path + "' does not exist (or is not a file)");
  fem::TriSurface raw;
  try {
    raw = fem::io::ReadSurface(file.path);
  } catch (const std::exception& e) {
    throw std::runtime_error(name + ": cannot read surface: " + e.what());
  }
  raw = fem::Scaled(std::move(raw), file.to_mm);
  raw.name = name;
  SurfaceCheck merged;
  fem::TriSurface s = CleanSurface(raw, 1e-4, &merged);
  const SurfaceCheck before = CheckSurface(s);
  fem::TriSurface kept = KeepLargePieces(s, 1e-3);
  const SurfaceCheck after = CheckSurface(kept);
  std::ostringstream os;
  const std::string fname = std::filesystem::path(file.path).filename().string();
  os << name << " (" << fname << "): " << raw.triangles.size() << " triangles; merged " << merged.merged_vertices
     << " split vertices, dropped " << merged.degenerate_triangles << " degenerate and "
     << merged.duplicate_triangles << " duplicate triangles and " << before.pieces.size() - after.pieces.size()
     << " zero-volume piece(s)";
  if (after.pieces.empty()) throw std::runtime_error(name + " (" + file.path + "): no closed piece with volume");
  int genus = 0;
  for (const SurfacePiece& p : after.pieces) {
    if (!p.Closed())
      throw std::runtime_error(name + " (" + file.path + "): a piece of " + std::to_string(p.triangles) +
                               " triangles is not closed after merging vertices (" + std::to_string(p.open_edges) +
                               " open, " + std::to_string(p.nonmanifold_edges) + " non-manifold, " +
                               std::to_string(p.misoriented_edges) +
                               " misoriented edges): it cannot be repaired by an inside test");
    genus += p.genus;
  }
  if (after.volume < 0) {
    for (auto& t : kept.triangles) std::swap(t[1], t[2]);
    os << "; winding reversed (was inward)";
  }
  const TriangleQuality q = MeasureTriangles(kept);
  os << "; " << after.pieces.size() << " closed piece(s), genus " << genus << ", volume "
     << Fmt(std::abs(after.volume) / 1000.0, 2) << " cm^3, mean edge " << Fmt(q.mean_edge, 2) << " mm, "
     << q.below_10_deg << " triangles below 10 deg";
  *log += os.str() + "\n";
  return kept;
}

double StructureField(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p) {
  const Structure& s = all[index];
  if (s.bone) return s.field.Sample(p) - s.level;
  const double own = s.field.Sample(p);
  double cmax = -1e30;
  for (size_t k = 0; k < all.size(); ++k) {
    if (static_cast<int>(k) == index) continue;
    const Structure& o = all[k];
    if (!BoxesNear(s.field, o.field, 0.0)) continue;
    if (o.bone) cmax = std::max(cmax, gap - (o.field.Sample(p) - o.level));
    else cmax = std::max(cmax, 0.5 * (own - o.field.Sample(p) + gap));
  }
  const double f = SmoothMax(own - s.level, cmax, s.field.h);
  return f;
}

Eigen::Vector3d ProjectOnto(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p0) {
  // The nearest zero crossing along the gradient line through p0 (bracketed in
  // steps of h/4, then bisected): unlike free Newton steps it cannot jump to the
  // far side of a thin part.
  const double h = all[index].field.h;
  auto F = [&](const Eigen::Vector3d& q) { return StructureField(all, index, gap, q); };
  const double f0 = F(p0);
  if (std::abs(f0) < 1e-5) return p0;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = 0.25 * h;
    g[a] = (F(p0 + e) - F(p0 - e)) / (0.5 * h);
  }
  if (g.norm() < 1e-8) return p0;
  const Eigen::Vector3d dir = (f0 > 0 ? -1.0 : 1.0) * g.normalized();
  const double reach = 2.0 * std::abs(f0) + 2.0 * h;
  double s0 = 0, v0 = f0;
  for (double s1 = 0.25 * h; s1 <= reach + 1e-12; s1 += 0.25 * h) {
    const double v1 = F(p0 + s1 * dir);
    if ((v1 > 0) != (v0 > 0)) {
      double lo = s0, hi = s1, flo = v0;
      for (int it = 0; it < 30; ++it) {
        const double mid = 0.5 * (lo + hi), fm = F(p0 + mid * dir);
        if ((fm > 0) == (flo > 0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      return p0 + 0.5 * (lo + hi) * dir;
    }
    s0 = s1;
    v0 = v1;
  }
  return p0;  // no crossing within reach: leave the point
}

double LocalThickness(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p,
                      double max_depth) {
  const double h = all[index].field.h;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = 0.5 * h;
    g[a] = StructureField(all, index, gap, p + e) - StructureField(all, index, gap, p - e);
  }
  if (g.norm() == 0) return 2 * max_depth;
  const Eigen::Vector3d n = g.normalized();
  double fmin = StructureField(all, index, gap, p), smin = 0;
  for (double s = 0.25 * h; s <= max_depth; s += 0.25 * h) {
    const double f = StructureField(all, index, gap, p - s * n);
    if (f < fmin) {
      fmin = f;
      smin = s;
    } else if (f > fmin + 0.1 * h) {
      break;
    }
  }
  return 2 * std::max(smin, 0.25 * h);
}

double FreeSurfaceWeight(const std::vector<Structure>& all, double gap, const Eigen::Vector3d& p) {
  double d = 1e30, h = 1.0;
  for (const Structure& o : all)
    if (o.bone) {
      d = std::min(d, o.field.Sample(p) - o.level);
      h = o.field.h;
    }
  return std::clamp((d - gap - h) / (2 * h), 0.0, 1.0);
}

namespace {

Eigen::Vector3d FieldNormal(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p) {
  const double h = all[index].field.h;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = 0.25 * h;
    g[a] = StructureField(all, index, gap, p + e) - StructureField(all, index, gap, p - e);
  }
  return g.norm() > 0 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d::Zero();
}

}  // namespace

Eigen::Vector3d StructureNormal(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p) {
  return FieldNormal(all, index, gap, p);
}

Eigen::Vector3d SurfaceTarget(const std::vector<Structure>& all, int index, double gap, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = ProjectOnto(all, index, gap, p);
  const double d = all[index].volume_offset;
  if (d == 0) return q;
  return q + d * FreeSurfaceWeight(all, gap, q) * FieldNormal(all, index, gap, q);
}

double QuadraticSurfaceVolume(const fem::TriSurface& s, const std::vector<std::array<Eigen::Vector3d, 3>>& mid) {
  // Dunavant (1985) degree-5 rule, 7 points (barycentric, weights sum to 1).
  static const double a1 = 0.059715871789770, b1 = 0.470142064105115, a2 = 0.797426985353087,
                      b2 = 0.101286507323456, w0 = 0.225, w1 = 0.132394152788506, w2 = 0.125939180544827;
  static const double L[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3}, {a1, b1, b1}, {b1, a1, b1}, {b1, b1, a1},
                                 {a2, b2, b2}, {b2, a2, b2}, {b2, b2, a2}};
  static const double W[7] = {w0, w1, w1, w1, w2, w2, w2};
  double v = 0;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const Eigen::Vector3d& x1 = s.vertices[s.triangles[t][0]];
    const Eigen::Vector3d& x2 = s.vertices[s.triangles[t][1]];
    const Eigen::Vector3d& x3 = s.vertices[s.triangles[t][2]];
    const Eigen::Vector3d &m12 = mid[t][0], &m23 = mid[t][1], &m31 = mid[t][2];
    for (int q = 0; q < 7; ++q) {
      const double l1 = L[q][0], l2 = L[q][1], l3 = L[q][2];
      const Eigen::Vector3d x = x1 * l1 * (2 * l1 - 1) + x2 * l2 * (2 * l2 - 1) + x3 * l3 * (2 * l3 - 1) +
                                m12 * 4 * l1 * l2 + m23 * 4 * l2 * l3 + m31 * 4 * l3 * l1;
      // d/dl2 and d/dl3 with l1 = 1 - l2 - l3.
      const Eigen::Vector3d xa = -x1 * (4 * l1 - 1) + x2 * (4 * l2 - 1) + m12 * 4 * (l1 - l2) + m23 * 4 * l3 -
                                 m31 * 4 * l3;
      const Eigen::Vector3d xb = -x1 * (4 * l1 - 1) + x3 * (4 * l3 - 1) - m12 * 4 * l2 + m23 * 4 * l2 +
                                 m31 * 4 * (l1 - l3);
      v += W[q] * 0.5 * x.dot(xa.cross(xb)) / 3.0;
    }
  }
  return v;
}

namespace {

// Volume correction for a curved boundary: a uniform normal offset d of the
// free surface (FreeSurfaceWeight) applied to the vertices and to the projected
// edge midpoints, so that the quadratic surface through them encloses
// target [mm^3]. Returns d [mm].
double CorrectCurvedVolume(fem::TriSurface* s, const std::vector<Structure>& all, int index, double gap,
                           double target) {
  const size_t nv = s->vertices.size(), nt = s->triangles.size();
  std::vector<Eigen::Vector3d> n(nv, Eigen::Vector3d::Zero());
  for (const auto& t : s->triangles) {
    const Eigen::Vector3d m = (s->vertices[t[1]] - s->vertices[t[0]]).cross(s->vertices[t[2]] - s->vertices[t[0]]);
    for (int v : t) n[v] += m;
  }
  std::vector<double> w(nv);
  for (size_t v = 0; v < nv; ++v) {
    if (n[v].norm() > 0) n[v].normalize();
    w[v] = FreeSurfaceWeight(all, gap, s->vertices[v]);
  }
  std::map<std::pair<int, int>, std::pair<Eigen::Vector3d, Eigen::Vector3d>> edge;  // M, w n at M
  std::vector<std::array<std::pair<int, int>, 3>> key(nt);
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = s->triangles[t][k], b = s->triangles[t][(k + 1) % 3];
      key[t][k] = {std::min(a, b), std::max(a, b)};
      if (edge.count(key[t][k])) continue;
      const Eigen::Vector3d M = ProjectOnto(all, index, gap, 0.5 * (s->vertices[a] + s->vertices[b]));
      edge[key[t][k]] = {M, FreeSurfaceWeight(all, gap, M) * FieldNormal(all, index, gap, M)};
    }
  const std::vector<Eigen::Vector3d> v0 = s->vertices;
  auto volume = [&](double d) {
    for (size_t v = 0; v < nv; ++v) s->vertices[v] = v0[v] + d * w[v] * n[v];
    std::vector<std::array<Eigen::Vector3d, 3>> mid(nt);
    for (size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const auto& [M, wn] = edge.at(key[t][k]);
        mid[t][k] = M + d * wn;
      }
    return QuadraticSurfaceVolume(*s, mid);
  };
  double area = 0;
  for (const auto& t : s->triangles)
    area += 0.5 * (s->vertices[t[1]] - s->vertices[t[0]]).cross(s->vertices[t[2]] - s->vertices[t[0]]).norm() *
            (w[t[0]] + w[t[1]] + w[t[2]]) / 3.0;
  double d0 = 0, f0 = volume(0) - target;
  if (!(area > 0)) return 0;
  double d1 = -f0 / area, f1 = volume(d1) - target;
  for (int it = 0; it < 6 && std::abs(f1) > 1e-9 * target && f1 != f0; ++it) {
    const double d2 = d1 - f1 * (d1 - d0) / (f1 - f0);
    d0 = d1;
    f0 = f1;
    d1 = d2;
    f1 = volume(d1) - target;
  }
  return d1;
}

}  // namespace

std::vector<Structure> BuildSurfaces(const ModelConfig& c, const ResolutionConfig& res, std::ostream* log,
                                     const std::vector<RefinementZone>& zones) {
  using Clock = std::chrono::steady_clock;
  const int num_bones = static_cast<int>(c.bones.size());
  std::vector<Structure> all;
  // 1. Read and check.
  for (const BoneConfig& b : c.bones) {
    Structure s;
    s.name = b.name;
    s.bone = true;
    s.parts.push_back(LoadSurface(b.surface, b.name, &s.log));
    all.push_back(std::move(s));
  }
  for (const MuscleConfig& m : c.muscles) {
    Structure s;
    s.name = m.name;
    for (size_t i = 0; i < m.parts.size(); ++i) {
      std::string part_name = m.name;
      if (m.parts.size() > 1) part_name.append("[").append(std::to_string(i)).append("]");
      s.parts.push_back(LoadSurface(m.parts[i], part_name, &s.log));
    }
    all.push_back(std::move(s));
  }
  // 2. Implicit fields: inside test, signed distance, smoothing.
  for (Structure& s : all) {
    const auto t0 = Clock::now();
    Eigen::Vector3d lo, hi;
    BoundingBox(s.parts, &lo, &hi);
    const double pad = 3 * res.smoothing + 4 * res.voxel + (s.bone ? 0.0 : 4.0);
    s.field = MakeGrid(lo, hi, res.voxel, pad, 0.0f);
    std::vector<uint8_t> mask(s.field.Size(), 0);
    double voxel_sum = 0;
    for (const auto& part : s.parts) {
      const std::vector<uint8_t> m = InsideMask(part, s.field);
      for (size_t i = 0; i < m.size(); ++i) {
        voxel_sum += m[i];
        mask[i] |= m[i];
      }
      s.source_volume += std::abs(fem::EnclosedVolume(part));
    }
    double voxel_union = 0;
    for (uint8_t v : mask) voxel_union += v;
    if (voxel_union == 0)
      throw std::runtime_error(s.name + ": no grid node inside the surface at voxel " + Fmt(res.voxel, 2) +
                               " mm (too thin for this resolution?)");
    // Parts that overlap (deltoid heads) count once.
    s.target_volume = s.source_volume * voxel_union / voxel_sum;
    if (!s.bone && res.closing > 0) {
      // Morphological closing (dilate, then erode, by `closing` mm): fills the narrow
      // clefts between parts (the deltoid heads) that a coarse remesh would bridge
      // with crossing triangles. The volume it adds is taken back by the growth level.
      Grid tmp = s.field;
      SignedDistanceFromMask(mask, &tmp);
      for (size_t i = 0; i < mask.size(); ++i) mask[i] = tmp.value[i] < res.closing ? 1 : 0;
      SignedDistanceFromMask(mask, &tmp);
      for (size_t i = 0; i < mask.size(); ++i) mask[i] = tmp.value[i] < -res.closing ? 1 : 0;
    }
    if (!s.bone && res.opening > 0) {
      // Morphological opening (erode, then dilate, by `opening` mm): removes flaps
      // thinner than about 2 x opening, which no element of this size can resolve.
      Grid tmp = s.field;
      SignedDistanceFromMask(mask, &tmp);
      for (size_t i = 0; i < mask.size(); ++i) mask[i] = tmp.value[i] < -res.opening ? 1 : 0;
      SignedDistanceFromMask(mask, &tmp);
      for (size_t i = 0; i < mask.size(); ++i) mask[i] = tmp.value[i] < res.opening ? 1 : 0;
    }
    SignedDistanceFromMask(mask, &s.field);
    GaussianSmooth(&s.field, res.smoothing);
    if (log)
      *log << "  field " << s.name << ": " << s.field.n[0] << " x " << s.field.n[1] << " x " << s.field.n[2]
           << " nodes, " << std::chrono::duration<double>(Clock::now() - t0).count() << " s" << std::endl;
  }
  // 3. Bones: the level that keeps the source volume.
  auto bisect = [](auto volume_at, double target, double lo, double hi) {
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (volume_at(mid) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  for (Structure& s : all)
    if (s.bone)
      s.level = bisect([&](double t) { return LevelVolume(s.field, t); }, s.target_volume, -3 * res.voxel,
                       3 * res.voxel);
  // 4. Muscles: constraint terms, overlap with bones, growth back to the source volume.
  for (size_t mi = 0; mi < all.size(); ++mi) {
    Structure& s = all[mi];
    if (s.bone) continue;
    s.constraint.assign(s.field.Size(), -1e30f);
    double overlap_occ = 0;
    for (int k = 0; k < s.field.n[2]; ++k)
      for (int j = 0; j < s.field.n[1]; ++j)
        for (int i = 0; i < s.field.n[0]; ++i) {
          const size_t id = s.field.Index(i, j, k);
          const Eigen::Vector3d p = s.field.Node(i, j, k);
          const double own = s.field.value[id];
          double cmax = -1e30, in_bone = -1e30;
          for (size_t o = 0; o < all.size(); ++o) {
            if (o == mi) continue;
            const Structure& t = all[o];
            if (!BoxesNear(s.field, t.field, 0.0)) continue;
            const double phi = t.field.Sample(p);
            if (t.bone) {
              cmax = std::max(cmax, c.gap - (phi - t.level));
              in_bone = std::max(in_bone, -(phi - t.level));
            } else {
              cmax = std::max(cmax, 0.5 * (own - phi + c.gap));
            }
          }
          s.constraint[id] = static_cast<float>(cmax);
          // Occupancy of the source inside a bone.
          overlap_occ += std::clamp(0.5 - own / s.field.h, 0.0, 1.0) * std::clamp(0.5 + in_bone / s.field.h, 0.0, 1.0);
        }
    s.overlap_volume = overlap_occ * std::pow(s.field.h, 3);
    s.level = bisect([&](double t) { return GrownVolume(s, t); }, s.target_volume, -3.0, 6.0);
    if (s.level > 5.9)
      throw std::runtime_error(s.name + ": cannot regain its source volume outside the bones and other muscles "
                               "(growth would exceed 6 mm)");
  }
  // 5. Level-set surfaces (largest piece) and isotropic remeshing.
  for (size_t si = 0; si < all.size(); ++si) {
    Structure& s = all[si];
    const auto t0 = Clock::now();
    Grid g = s.field;
    if (!s.bone)
      for (size_t i = 0; i < g.value.size(); ++i)
        g.value[i] = static_cast<float>(SmoothMax(g.value[i] - s.level, s.constraint[i], g.h));
    fem::TriSurface iso = ExtractIsosurface(g, s.bone ? s.level : 0.0);
    iso.name = s.name;
    const size_t pieces_before = CheckSurface(iso).pieces.size();
    iso = KeepLargePieces(iso, 0.999);
    s.iso = iso;
    s.iso_volume = fem::EnclosedVolume(iso);
    RemeshOptions ro;
    ro.target_edge = s.bone ? res.bone_edge : res.muscle_edge;
    ro.iterations = res.remesh_iterations;
    const int index = static_cast<int>(si);
    const Projector project = [&](const Eigen::Vector3d& p) { return ProjectOnto(all, index, c.gap, p); };
    // Sizing from the local thickness, cached per 2 mm cell (it varies slowly).
    std::unordered_map<uint64_t, double> thickness_cache;
    if (!s.bone)
      ro.sizing = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d q = (p - s.field.origin) / 2.0;
        const uint64_t key = (static_cast<uint64_t>(std::max(0.0, std::floor(q.x()))) << 42) |
                             (static_cast<uint64_t>(std::max(0.0, std::floor(q.y()))) << 21) |
                             static_cast<uint64_t>(std::max(0.0, std::floor(q.z())));
        auto it = thickness_cache.find(key);
        if (it == thickness_cache.end())
          it = thickness_cache.emplace(key, LocalThickness(all, index, c.gap, ProjectOnto(all, index, c.gap, p))).first;
        double L = std::max(res.min_edge, res.thickness_fraction * it->second);
        if (res.tendon_fraction > 0)
          for (const RefinementZone& z : zones)
            if (z.muscle == index - num_bones && (p - z.centre).norm() < z.radius)
              L = std::min(L, std::max(res.tendon_min_edge, res.tendon_fraction * it->second));
        // Against a bone, shorter edges: a chord of a surface wrapped around a
        // convex bone (radius R) sags L^2 / (8 R) towards it, which must stay
        // well inside the gap (contact_edge).
        if (res.contact_edge > 0)
          for (size_t o = 0; o < all.size(); ++o)
            if (all[o].bone && all[o].field.Sample(p) - all[o].level < c.gap + 2 * res.voxel)
              L = std::min(L, res.contact_edge);
        return L;
      };
    // Remesh; where opposite sides of a thin part or a fold cross, smooth locally,
    // and if crossings remain remesh again with 15 % shorter edges (up to 4 times).
    int repaired = 0, sag_splits = 0;
    std::function<double(const Eigen::Vector3d&)> free_weight;
    if (!s.bone) free_weight = [&](const Eigen::Vector3d& p) { return FreeSurfaceWeight(all, c.gap, p); };
    // Curved muscles: no flat-triangle volume correction here (the curved one
    // follows once the surface is free of self-intersections).
    const bool curved = res.curved && !s.bone;
    const auto base_sizing = ro.sizing;
    for (int attempt = 0;; ++attempt) {
      const double shrink = std::pow(0.85, attempt);
      ro.target_edge = (s.bone ? res.bone_edge : res.muscle_edge) * shrink;
      if (base_sizing) ro.sizing = [&, shrink](const Eigen::Vector3d& p) { return shrink * base_sizing(p); };
      s.surface = IsotropicRemesh(iso, ro, project);
      s.surface.name = s.name;
      s.remeshed_volume = fem::EnclosedVolume(s.surface);
      // Volume correction on the free surface only: vertices against a bone keep their gap.
      s.volume_offset = curved ? 0.0 : CorrectVolume(&s.surface, s.target_volume, 4, free_weight);
      if (s.bone) {
        const size_t bad = SelfIntersectingTriangles(s.surface).size();
        if (bad) s.log += s.name + ": " + std::to_string(bad) + " self-intersecting triangles left (thin bone; contact only)\n";
        break;
      }
      if (!s.bone) {
        // Against a sharply curved bone (the acromion's rim, the spine) even a short
        // chord sags into the gap: split the edges whose midpoint comes closer to a
        // bone than half the gap (a few rounds), so that no FE edge has to bend far.
        for (int round = 0; round < 3; ++round) {
          std::vector<int> sagging;
          for (size_t t = 0; t < s.surface.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k) {
              const Eigen::Vector3d m = 0.5 * (s.surface.vertices[s.surface.triangles[t][k]] +
                                               s.surface.vertices[s.surface.triangles[t][(k + 1) % 3]]);
              bool close = false;
              for (const Structure& o : all)
                if (o.bone && o.field.Sample(m) - o.level < 0.5 * c.gap) close = true;
              if (close) {
                sagging.push_back(static_cast<int>(t));
                break;
              }
            }
          if (sagging.empty()) break;
          sag_splits += static_cast<int>(sagging.size());
          RefineTriangles(&s.surface, sagging, project);
        }
      }
      std::vector<int> bad = SelfIntersectingTriangles(s.surface);
      for (int round = 0; round < 3 && !bad.empty(); ++round) {
        repaired += static_cast<int>(bad.size());
        SmoothAround(&s.surface, bad, 1, 3, project);
        if (!curved) s.volume_offset += CorrectVolume(&s.surface, s.target_volume, 2, free_weight);
        bad = SelfIntersectingTriangles(s.surface);
      }
      if (std::getenv("COSIM_MESH_DEBUG"))
        *log << "    debug " << s.name << ": attempt " << attempt << " crossings " << bad.size() << std::endl;
      if (bad.empty() && curved) {
        s.volume_offset = CorrectCurvedVolume(&s.surface, all, index, c.gap, s.target_volume);
        bad = SelfIntersectingTriangles(s.surface);
      }
      if (bad.empty()) {
        if (attempt > 0) s.log += s.name + ": remeshed " + std::to_string(attempt) + " more time(s) with shorter edges (edge " + Fmt(ro.target_edge, 2) + " mm) to remove self-intersections\n";
        break;
      }
      if (attempt == 4)
        throw std::runtime_error(s.name + ": " + std::to_string(bad.size()) +
                                 " triangles still self-intersect after 5 remeshing attempts (edges down to " +
                                 Fmt(ro.target_edge, 2) + " mm): reduce muscle_edge or raise opening");
    }
    if (!s.bone) {
      // Vertices closer to a bone than the gap (smooth-maximum rounding, offsets) are
      // moved out along the bone's distance gradient.
      int pushed = 0;
      for (auto& p : s.surface.vertices)
        for (size_t o = 0; o < all.size(); ++o) {
          if (!all[o].bone) continue;
          const double d = all[o].field.Sample(p) - all[o].level;
          if (d >= c.gap) continue;
          const Eigen::Vector3d g = all[o].field.Gradient(p);
          if (g.norm() > 0) p += (c.gap - d) * g / g.squaredNorm();
          ++pushed;
        }
      if (pushed) s.log += s.name + ": moved " + std::to_string(pushed) + " vertices out to the gap from a bone\n";
    }
    if (sag_splits)
      s.log += s.name + ": split the edges of " + std::to_string(sag_splits) +
               " triangles whose edge midpoints sagged closer than half the gap to a bone\n";
    if (repaired) s.log += s.name + ": untangled " + std::to_string(repaired) + " self-intersecting triangles after remeshing (local smoothing)\n";
    s.final_volume = fem::EnclosedVolume(s.surface);
    if (curved) {
      std::vector<std::array<Eigen::Vector3d, 3>> mid(s.surface.triangles.size());
      for (size_t t = 0; t < mid.size(); ++t)
        for (int k = 0; k < 3; ++k)
          mid[t][k] = SurfaceTarget(all, index, c.gap,
                                    0.5 * (s.surface.vertices[s.surface.triangles[t][k]] +
                                           s.surface.vertices[s.surface.triangles[t][(k + 1) % 3]]));
      s.final_volume = QuadraticSurfaceVolume(s.surface, mid);
    }
    const TriangleQuality q = MeasureTriangles(s.surface);
    std::ostringstream os;
    os << s.name << ": rebuilt from the level set (" << pieces_before << " piece(s), kept the largest), "
       << iso.triangles.size() << " -> " << s.surface.triangles.size() << " triangles at edge " << ro.target_edge
       << " mm; volume source " << Fmt(s.source_volume / 1000, 2) << ", target " << Fmt(s.target_volume / 1000, 2)
       << ", level set " << Fmt(s.iso_volume / 1000, 2) << ", remeshed " << Fmt(s.remeshed_volume / 1000, 2)
       << " (" << Fmt(100 * (s.remeshed_volume / s.iso_volume - 1), 2) << " % of the level set), final "
       << Fmt(s.final_volume / 1000, 2) << " cm^3" << (curved ? " with curved edges" : "") << " (normal offset "
       << Fmt(s.volume_offset, 3) << " mm)";
    if (!s.bone)
      os << "; " << Fmt(s.overlap_volume / 1000, 2) << " cm^3 lay inside bones, given back by growing "
         << Fmt(s.level, 2) << " mm elsewhere";
    os << "; min angle " << Fmt(q.min_angle_deg, 1) << " deg, " << q.below_10_deg << " below 10 deg, mean edge "
       << Fmt(q.mean_edge, 2) << " mm";
    s.log += os.str() + "\n";
    if (log) *log << "  " << os.str() << " [" << std::chrono::duration<double>(Clock::now() - t0).count() << " s]" << std::endl;
  }
  return all;
}

}  // namespace cosim::meshing
