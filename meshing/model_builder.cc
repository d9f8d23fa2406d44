#include "meshing/model_builder.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "fem/fiber_field.h"
#include "fem/shape.h"
#include "fem/io/vtu_writer.h"
#include "meshing/das3_registration.h"
#include "meshing/model_geometry.h"
#include "meshing/osim_tendons.h"
#include "meshing/render.h"
#include "meshing/skeleton_registration.h"
#include "meshing/tet_mesh.h"

namespace cosim::meshing {
namespace {

using Clock = std::chrono::steady_clock;

std::string Fmt(double v, int prec = 2) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

// Everything the steps share.
struct Build {
  Build(const ModelConfig& config, const ResolutionConfig& resolution, std::ostream* out)
      : c(config), res(resolution), log(out) {}
  const ModelConfig& c;
  const ResolutionConfig& res;
  std::ostream* log;
  std::vector<Structure> all;  // bones first, then muscles (config order)
  int num_bones = 0;
  SkeletonRegistration reg;
  Das3Registration das3;
  std::vector<std::vector<FePath>> wu_paths, das3_paths;  // per MTU, in the FE frame
  std::map<std::string, MuscleTendon> wu_tendons, das3_tendons;
  std::vector<AttachmentSummary> attachments;
  fem::Mesh mesh;                            // Tet10
  std::vector<std::pair<int, int>> elem_range;  // per MTU [first, last)
  std::vector<std::vector<fem::Facet>> facets;  // boundary facets per MTU
  std::vector<std::vector<int>> origin, insertion;
  std::vector<std::map<std::string, std::vector<int>>> origin_by_bone;
  std::vector<std::vector<double>> potential_elem;  // per MTU element
  std::vector<std::vector<Eigen::Vector3d>> loa;    // line of action per MTU (origin -> insertion)
  std::vector<MtuSummary> mtus;
  std::vector<TetQuality> tet_quality;
  std::vector<std::string> notes;
  std::vector<double> node_potential;

  int MuscleStructure(int m) const { return num_bones + m; }
  int BoneStructure(const std::string& name) const {
    for (int i = 0; i < num_bones; ++i)
      if (all[i].name == name) return i;
    return -1;
  }
  double BoneDistance(int b, const Eigen::Vector3d& p) const { return all[b].field.Sample(p) - all[b].level; }
  void Log(const std::string& s) const {
    if (log) *log << s << "\n" << std::flush;
  }
};

Eigen::Vector3d Centroid(const fem::Mesh& m, int e) {
  const auto el = m.Element(e);
  return 0.25 * (m.nodes[el[0]] + m.nodes[el[1]] + m.nodes[el[2]] + m.nodes[el[3]]);
}

bool PositiveJacobian(const fem::Mesh& m, int e) { return JacobianRatio(m, e) > 0; }

double FacetArea(const fem::Mesh& m, const fem::Facet& f);

// Offsets the free boundary nodes (corners and mid-edge nodes) of one MTU's
// Tet10 elements along the field normal by d x FreeSurfaceWeight so that the
// curved volume becomes target [mm^3]; a node whose move would make an element
// around it invalid (JacobianRatio < 0.1) stays. Returns d [mm].
double CorrectFeVolume(Build& b, const std::vector<int>& elems, int si, double target) {
  std::vector<fem::Facet> bnd;
  {
    fem::Mesh sub;
    sub.element_type = b.mesh.element_type;
    sub.nodes = b.mesh.nodes;
    for (int e : elems)
      for (int v : b.mesh.Element(e)) sub.connectivity.push_back(v);
    bnd = fem::BoundaryFacets(sub);
  }
  std::set<int> nodes_set;
  for (const auto& f : bnd)
    for (int k = 0; k < f.num_nodes; ++k) nodes_set.insert(f.nodes[k]);
  const std::vector<int> nodes(nodes_set.begin(), nodes_set.end());
  std::map<int, std::vector<int>> ball;
  for (int e : elems)
    for (int v : b.mesh.Element(e))
      if (nodes_set.count(v)) ball[v].push_back(e);
  std::vector<Eigen::Vector3d> dir(nodes.size());
  double area = 0;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Eigen::Vector3d& p = b.mesh.nodes[nodes[i]];
    dir[i] = FreeSurfaceWeight(b.all, b.c.gap, p) * StructureNormal(b.all, si, b.c.gap, p);
  }
  for (const auto& f : bnd) {
    double w = 0;
    for (int k = 0; k < 3; ++k) w += FreeSurfaceWeight(b.all, b.c.gap, b.mesh.nodes[f.nodes[k]]) / 3.0;
    area += w * FacetArea(b.mesh, f);
  }
  auto volume = [&] {
    double v = 0;
    for (int e : elems) v += CurvedVolume(b.mesh, e);
    return v;
  };
  double total = 0;
  for (int it = 0; it < 3 && area > 0; ++it) {
    const double d = (target - volume()) / area;
    if (std::abs(d) < 1e-4) break;
    for (size_t i = 0; i < nodes.size(); ++i) {
      const Eigen::Vector3d old = b.mesh.nodes[nodes[i]];
      b.mesh.nodes[nodes[i]] = old + d * dir[i];
      for (int e : ball[nodes[i]])
        if (JacobianRatio(b.mesh, e) < 0.1) {
          b.mesh.nodes[nodes[i]] = old;
          break;
        }
    }
    total += d;
  }
  return total;
}

// 5. TetGen per MTU, merged; Tet10.
void Tetrahedralise(Build& b) {
  fem::Mesh tet4;
  tet4.element_type = fem::ElementType::kTet4;
  TetMeshOptions o;
  o.radius_edge = b.res.radius_edge;
  o.min_dihedral_deg = b.res.min_dihedral;
  o.max_volume = b.res.max_volume;
  // Curved boundaries: the surface mesh is kept as it is (no Steiner points on
  // it), so every boundary edge is one of the remeshed surface's.
  o.keep_surface = b.res.curved;
  for (size_t m = 0; m < b.c.muscles.size(); ++m) {
    const Structure& s = b.all[b.MuscleStructure(static_cast<int>(m))];
    const auto t0 = Clock::now();
    fem::Mesh part = meshing::Tetrahedralise(s.surface, o);
    const TetQuality raw = MeasureTets(part);
    const SliverReport sr = RemoveSlivers(&part, b.res.sliver_dihedral);
    b.notes.push_back(s.name + ": TetGen min dihedral " + Fmt(raw.min_dihedral_deg) + " deg (" +
                      std::to_string(raw.dihedral_below_5) + " below 5 deg); sliver removal below " +
                      Fmt(b.res.sliver_dihedral, 1) + " deg peeled " + std::to_string(sr.peeled) + " boundary tets (" +
                      Fmt(sr.peeled_volume, 1) + " mm^3), moved " + std::to_string(sr.smoothed_nodes) +
                      " interior nodes, " + std::to_string(sr.remaining) + " left");
    const int node0 = tet4.NumNodes(), e0 = tet4.NumElements();
    tet4.nodes.insert(tet4.nodes.end(), part.nodes.begin(), part.nodes.end());
    for (int v : part.connectivity) tet4.connectivity.push_back(v + node0);
    tet4.element_region.insert(tet4.element_region.end(), part.NumElements(), static_cast<int>(m));
    tet4.region_names.push_back(s.name);
    b.elem_range.emplace_back(e0, tet4.NumElements());
    b.tet_quality.push_back(MeasureTets(tet4, e0, tet4.NumElements()));
    const TetQuality& q = b.tet_quality.back();
    b.Log("  tetgen " + s.name + ": " + std::to_string(q.elements) + " tets, min dihedral " + Fmt(q.min_dihedral_deg) +
          " deg, max radius-edge " + Fmt(q.max_radius_edge) + " [" +
          Fmt(std::chrono::duration<double>(Clock::now() - t0).count()) + " s]");
  }
  b.mesh = fem::UpgradeToTet10(tet4);
  if (b.res.curved)
    for (size_t m = 0; m < b.c.muscles.size(); ++m) {
      std::vector<int> elems;
      for (int e = b.elem_range[m].first; e < b.elem_range[m].second; ++e) elems.push_back(e);
      const int si = b.MuscleStructure(static_cast<int>(m));
      const CurveReport cr = CurveBoundaryEdges(
          &b.mesh, elems, [&](const Eigen::Vector3d& p) { return SurfaceTarget(b.all, si, b.c.gap, p); }, 0.1);
      // The curved surface's volume was set on the remeshed surface assuming every
      // mid-edge node reaches it; the ones held back (element validity) leave
      // the FE volume a little short: one more normal offset of the free boundary
      // nodes (FreeSurfaceWeight) on the Tet10 itself, as far as elements stay valid.
      const double fe_offset = CorrectFeVolume(b, elems, si, b.all[si].target_volume);
      b.notes.push_back(b.c.muscles[m].name + ": Tet10 volume offset of the free boundary " + Fmt(fe_offset, 3) + " mm");
      b.notes.push_back(b.c.muscles[m].name + ": curved Tet10 boundary: " + std::to_string(cr.full) + " of " +
                        std::to_string(cr.edges) + " boundary mid-edge nodes on the surface, " +
                        std::to_string(cr.partial) + " part of the way, " + std::to_string(cr.kept) +
                        " kept straight (element validity; " + std::to_string(cr.blended) +
                        " interior mid nodes blended); largest move " + Fmt(cr.max_move) +
                        " mm, smallest det J ratio " + Fmt(cr.min_ratio));
    }
  // No muscle node inside a bone: straight Tet10 edges and TetGen's surface
  // Steiner points can cut the chord of a surface curved around a bone (the
  // humeral head); nodes closer than gap/2 are moved out to gap/2 along the
  // bone's distance gradient, and a move that would invert an element is undone.
  std::vector<std::vector<int>> ball(b.mesh.NumNodes());
  for (int e = 0; e < b.mesh.NumElements(); ++e)
    for (int v : b.mesh.Element(e)) ball[v].push_back(e);
  const double keep = 0.5 * b.c.gap;
  int moved = 0, undone = 0;
  for (int v = 0; v < b.mesh.NumNodes(); ++v)
    for (int bi = 0; bi < b.num_bones; ++bi) {
      const double d = b.BoneDistance(bi, b.mesh.nodes[v]);
      if (d >= keep) continue;
      const Eigen::Vector3d old = b.mesh.nodes[v];
      for (int it = 0; it < 4; ++it) {
        const Eigen::Vector3d g = b.all[bi].field.Gradient(b.mesh.nodes[v]);
        const double dd = b.BoneDistance(bi, b.mesh.nodes[v]);
        if (dd >= keep || g.norm() == 0) break;
        b.mesh.nodes[v] += (keep - dd + 1e-3) * g / g.squaredNorm();
      }
      auto valid = [&] {
        for (int e : ball[v])
          if (!PositiveJacobian(b.mesh, e)) return false;
        return true;
      };
      bool ok = valid();
      if (!ok) {
        // A corner node: move the mid-edge nodes of its edges by half as much too
        // (edges stay straight), which keeps thin elements positive more often.
        const Eigen::Vector3d delta = b.mesh.nodes[v] - old;
        std::vector<std::pair<int, Eigen::Vector3d>> mids;
        static const int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
        for (int e : ball[v]) {
          const auto el = b.mesh.Element(e);
          for (int k = 0; k < 6; ++k)
            if (el[kEdge[k][0]] == v || el[kEdge[k][1]] == v) mids.emplace_back(el[4 + k], b.mesh.nodes[el[4 + k]]);
        }
        std::sort(mids.begin(), mids.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        mids.erase(std::unique(mids.begin(), mids.end(), [](const auto& x, const auto& y) { return x.first == y.first; }),
                   mids.end());
        for (const auto& [id, p] : mids) b.mesh.nodes[id] = p + 0.5 * delta;
        ok = valid();
        if (ok)
          for (const auto& [id, p] : mids)
            for (int e : ball[id]) ok = ok && PositiveJacobian(b.mesh, e);
        if (!ok)
          for (const auto& [id, p] : mids) b.mesh.nodes[id] = p;
      }
      if (!ok) {
        b.mesh.nodes[v] = old;
        ++undone;
      } else {
        ++moved;
      }
    }
  b.notes.push_back("moved " + std::to_string(moved) + " FE nodes out of the bones to " + Fmt(keep) +
                    " mm (" + std::to_string(undone) + " moves undone: would invert an element)");
}

// Boundary facets per MTU.
void SplitFacets(Build& b) {
  b.facets.assign(b.c.muscles.size(), {});
  for (const fem::Facet& f : fem::BoundaryFacets(b.mesh))
    for (size_t m = 0; m < b.elem_range.size(); ++m)
      if (f.element >= b.elem_range[m].first && f.element < b.elem_range[m].second) b.facets[m].push_back(f);
}

std::vector<int> FacetNodes(const std::vector<fem::Facet>& fs) {
  std::vector<int> n;
  for (const auto& f : fs)
    for (int k = 0; k < f.num_nodes; ++k) n.push_back(f.nodes[k]);
  std::sort(n.begin(), n.end());
  n.erase(std::unique(n.begin(), n.end()), n.end());
  return n;
}

// Area of a boundary facet: its 6-node triangle split into four flat ones
// through the mid-edge nodes (the corners' triangle for 3-node facets) [mm^2].
double FacetArea(const fem::Mesh& m, const fem::Facet& f) {
  auto tri = [&](int a, int b, int c) {
    return 0.5 * (m.nodes[b] - m.nodes[a]).cross(m.nodes[c] - m.nodes[a]).norm();
  };
  const auto& n = f.nodes;
  if (f.num_nodes < 6) return tri(n[0], n[1], n[2]);
  return tri(n[0], n[3], n[5]) + tri(n[3], n[1], n[4]) + tri(n[5], n[4], n[2]) + tri(n[3], n[4], n[5]);
}

// Smallest attachment node set per bone: fewer would hold the MTU at (nearly) a
// point, a singular constraint in the co-simulation.
constexpr int kMinAttachmentNodes = 12;

// 6. Attachment node sets: boundary nodes within contact distance of the bone
// and within attachment_radius of a 1D path end on that bone.
void Attachments(Build& b) {
  const size_t nm = b.c.muscles.size();
  b.origin.assign(nm, {});
  b.insertion.assign(nm, {});
  b.origin_by_bone.assign(nm, {});
  for (size_t m = 0; m < nm; ++m) {
    const MuscleConfig& mc = b.c.muscles[m];
    const std::vector<int> surf = FacetNodes(b.facets[m]);
    // The path ends of the Wu and the DAS3 paths of this MTU.
    std::vector<Eigen::Vector3d> o_pts, i_pts;
    for (const auto* paths : {&b.wu_paths[m], &b.das3_paths[m]})
      for (const FePath& path : *paths) {
        o_pts.push_back(path.points.front());
        i_pts.push_back(path.points.back());
      }
    // Per attachment set (by name, e.g. "deltoid_origin_clavicle"): how it was found.
    std::map<std::string, std::string> rules;
    // An origin node is at least 0.4 L from the insertion set (L: the mean length of the
    // MTU's Wu and DAS3 paths). Without this, a muscle lying on its origin bone close to its
    // insertion (the subscapularis over the glenoid neck) had origin nodes 4.8 mm from its
    // insertion set: a tendon a few mm long, which a 35 deg arm elevation stretched past the
    // fibres' stress peak (a limit point of the quasi-static positioning).
    double path_length = 0;
    int n_paths = 0;
    for (const auto* paths : {&b.wu_paths[m], &b.das3_paths[m]})
      for (const FePath& path : *paths) {
        for (size_t k = 1; k < path.points.size(); ++k) path_length += (path.points[k] - path.points[k - 1]).norm();
        ++n_paths;
      }
    if (n_paths) path_length /= n_paths;
    const std::vector<int>* keep_away = nullptr;  // the insertion set, when picking the origin
    const double keep_away_distance = 0.4 * path_length;
    auto pick = [&](const std::vector<std::string>& bones, const std::vector<Eigen::Vector3d>& ends, double radius,
                    const char* what, std::map<std::string, std::vector<int>>* by_bone) {
      std::map<std::string, std::vector<int>> local;
      if (!by_bone) by_bone = &local;
      auto set_name = [&](const std::string& bn) {
        return mc.name + "_" + what + (std::string(what) == "origin" ? "_" + bn : std::string());
      };
      std::vector<int> set;
      std::string rule = "contact";
      std::vector<int> near_ends;  // surface nodes within `radius` of a path end
      for (int v : surf) {
        const Eigen::Vector3d& p = b.mesh.nodes[v];
        double dmin = 1e300;
        for (const auto& e : ends) dmin = std::min(dmin, (p - e).norm());
        if (!ends.empty() && dmin > radius) continue;
        if (keep_away) {
          double di = 1e300;
          for (int w : *keep_away) di = std::min(di, (p - b.mesh.nodes[w]).norm());
          if (di < keep_away_distance) continue;
        }
        near_ends.push_back(v);
        for (const std::string& bn : bones) {
          const int bi = b.BoneStructure(bn);
          if (b.BoneDistance(bi, p) < b.c.contact_distance) {
            set.push_back(v);
            (*by_bone)[bn].push_back(v);
            break;
          }
        }
      }
      if (set.size() >= 6) {
        // A bone that the muscle touches at only a few nodes (the coarse deltoid met the
        // clavicle at one node: a point constraint) gets at least kMinAttachmentNodes: its
        // contact nodes plus the nodes of the boundary facets nearest to that bone near the
        // path ends.
        for (const std::string& bn : bones) {
          const auto found = by_bone->find(bn);
          if (found == by_bone->end() || found->second.empty()) continue;  // not touching this bone
          std::vector<int>& v = found->second;
          if (static_cast<int>(v.size()) >= kMinAttachmentNodes) {
            rules[set_name(bn)] = "contact";
            continue;
          }
          const int bi = b.BoneStructure(bn);
          const int contact = static_cast<int>(v.size());
          // Whole boundary facets (all their nodes near the path ends), the nearest to the
          // bone first (by their farthest corner), so that the set covers an area.
          // Facets with a node of another bone's set are skipped (the sets stay disjoint).
          const std::set<int> near(near_ends.begin(), near_ends.end()), mine(v.begin(), v.end()),
              taken(set.begin(), set.end());
          std::vector<std::pair<double, int>> by_distance;
          for (size_t f = 0; f < b.facets[m].size(); ++f) {
            const fem::Facet& fc = b.facets[m][f];
            bool inside = true;
            double d = 0;
            for (int k = 0; k < fc.num_nodes; ++k) {
              inside = inside && near.count(fc.nodes[k]) && (mine.count(fc.nodes[k]) || !taken.count(fc.nodes[k]));
              if (k < 3) d = std::max(d, b.BoneDistance(bi, b.mesh.nodes[fc.nodes[k]]));
            }
            if (inside) by_distance.emplace_back(d, static_cast<int>(f));
          }
          std::sort(by_distance.begin(), by_distance.end());
          std::set<int> in_set(set.begin(), set.end());
          double farthest = 0;
          for (size_t i = 0; i < by_distance.size() && static_cast<int>(v.size()) < kMinAttachmentNodes; ++i) {
            const fem::Facet& fc = b.facets[m][by_distance[i].second];
            for (int k = 0; k < fc.num_nodes; ++k)
              if (in_set.insert(fc.nodes[k]).second) {
                v.push_back(fc.nodes[k]);
                set.push_back(fc.nodes[k]);
              }
            farthest = by_distance[i].first;
          }
          std::sort(v.begin(), v.end());
          rules[set_name(bn)] = "contact at " + std::to_string(contact) + " node(s), plus the " +
                                std::to_string(v.size() - contact) + " nodes of the boundary facets nearest to the " + bn + " (up to " +
                                Fmt(farthest) + " mm from it)";
        }
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
      } else {
        // No contact near the path end (e.g. a tendon that stops short of the bone in the
        // segmentation): the surface nodes within 4 mm of the nearest one to the path end.
        rule = "nearest to the path end (no bone contact within " + Fmt(b.c.contact_distance, 1) + " mm)";
        set.clear();
        by_bone->clear();
        // The surface nodes within 4 mm of the one nearest the path end, and at
        // least the 12 nearest (a coarse mesh would otherwise attach at a point).
        for (const auto& e : ends) {
          std::vector<std::pair<double, int>> by_distance;
          for (int v : surf) by_distance.emplace_back((b.mesh.nodes[v] - e).norm(), v);
          std::sort(by_distance.begin(), by_distance.end());
          for (size_t i = 0; i < by_distance.size(); ++i)
            if (static_cast<int>(i) < kMinAttachmentNodes || by_distance[i].first < by_distance.front().first + 4.0)
              set.push_back(by_distance[i].second);
        }
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
        // Assign each node to its nearest listed bone.
        for (int v : set) {
          std::string best;
          double bd = 1e300;
          for (const std::string& bn : bones) {
            const double d = b.BoneDistance(b.BoneStructure(bn), b.mesh.nodes[v]);
            if (d < bd) {
              bd = d;
              best = bn;
            }
          }
          (*by_bone)[best].push_back(v);
        }
        for (const auto& [bn, v] : *by_bone) rules[set_name(bn)] = rule;
      }
      if (set.empty()) throw std::runtime_error(mc.name + ": empty " + what + " attachment set");
      b.notes.push_back(mc.name + " " + what + ": " + std::to_string(set.size()) + " nodes (" + rule + ")");
      for (const std::string& bn : bones) {
        const auto it = rules.find(set_name(bn));
        if (it != rules.end() && it->second.rfind("contact at", 0) == 0)
          b.notes.push_back(set_name(bn) + ": " + it->second);
      }
      return set;
    };
    b.insertion[m] = pick({mc.insertion_bone}, i_pts, mc.insertion_radius, "insertion", nullptr);
    keep_away = &b.insertion[m];
    std::vector<int> o = pick(mc.origin_bones, o_pts, mc.attachment_radius, "origin", &b.origin_by_bone[m]);
    // Disjoint sets: a node in both stays with the insertion.
    std::vector<int> od;
    std::set_difference(o.begin(), o.end(), b.insertion[m].begin(), b.insertion[m].end(), std::back_inserter(od));
    b.origin[m] = od;
    for (auto& [bn, v] : b.origin_by_bone[m]) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
      std::vector<int> d;
      std::set_difference(v.begin(), v.end(), b.insertion[m].begin(), b.insertion[m].end(), std::back_inserter(d));
      v = d;
    }
    if (b.origin[m].empty()) throw std::runtime_error(mc.name + ": origin and insertion areas coincide");
    // Per attachment area: nodes, area, and how far the path ends on that bone are from it.
    auto summarise = [&](const std::string& name, const std::string& bone, const std::vector<int>& set) {
      AttachmentSummary a;
      a.mtu = mc.name;
      a.name = name;
      a.bone = bone;
      a.nodes = static_cast<int>(set.size());
      const std::set<int> in(set.begin(), set.end());
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const fem::Facet& f : b.facets[m]) {
        if (!in.count(f.nodes[0]) || !in.count(f.nodes[1]) || !in.count(f.nodes[2])) continue;
        a.area_mm2 += FacetArea(b.mesh, f);
      }
      for (int v : set) c += b.mesh.nodes[v] / static_cast<double>(set.size());
      a.centroid = c;
      for (int src = 0; src < 2; ++src)
        for (const FePath& path : src == 0 ? b.wu_paths[m] : b.das3_paths[m]) {
          const bool insertion = name == mc.name + "_insertion";
          const Eigen::Vector3d& e = insertion ? path.points.back() : path.points.front();
          const std::string& eb = insertion ? path.bones.back() : path.bones.front();
          if (eb != bone) continue;
          double d = 1e300;
          for (int v : set) d = std::min(d, (b.mesh.nodes[v] - e).norm());
          (src == 0 ? a.wu_mm : a.das3_mm).push_back(d);
          (src == 0 ? a.wu_centroid_mm : a.das3_centroid_mm).push_back((c - e).norm());
        }
      a.rule = rules.at(name);
      b.attachments.push_back(a);
    };
    for (const auto& [bn, v] : b.origin_by_bone[m])
      if (!v.empty()) summarise(mc.name + "_origin_" + bn, bn, v);
    summarise(mc.name + "_insertion", mc.insertion_bone, b.insertion[m]);
  }
}

// 7. Fibres, and the line of action from the potential.
void Fibres(Build& b) {
  std::vector<std::vector<int>> elems(b.c.muscles.size());
  b.node_potential.assign(b.mesh.NumNodes(), 0.0);
  b.potential_elem.assign(b.c.muscles.size(), {});
  b.loa.assign(b.c.muscles.size(), {});
  for (size_t m = 0; m < b.c.muscles.size(); ++m) {
    for (int e = b.elem_range[m].first; e < b.elem_range[m].second; ++e) elems[m].push_back(e);
    const fem::FiberField f = fem::ComputeFiberField(b.mesh, elems[m], b.origin[m], b.insertion[m], b.c.muscles[m].name);
    fem::AssignFibers(f, elems[m], &b.mesh);
    for (int e : elems[m]) {
      double phi = 0;
      for (int k = 0; k < 4; ++k) phi += 0.25 * f.potential[b.mesh.Element(e)[k]];
      b.potential_elem[m].push_back(phi);
      for (int v : b.mesh.Element(e)) b.node_potential[v] = f.potential[v];
    }
    // Line of action: volume-weighted centroids of 12 potential slabs.
    const int nbins = 12;
    std::vector<Eigen::Vector3d> c(nbins, Eigen::Vector3d::Zero());
    std::vector<double> w(nbins, 0.0);
    for (size_t i = 0; i < elems[m].size(); ++i) {
      const int e = elems[m][i];
      const int bin = std::min(nbins - 1, static_cast<int>(b.potential_elem[m][i] * nbins));
      const double vol = CurvedVolume(b.mesh, e);
      c[bin] += vol * Centroid(b.mesh, e);
      w[bin] += vol;
    }
    for (int k = 0; k < nbins; ++k)
      if (w[k] > 0) b.loa[m].push_back(c[k] / w[k]);
  }
}

// 8. Regions: belly / tendon per MTU (tendon_length from the insertion along
// the line of action), then the fusion zones.
void Regions(Build& b) {
  std::vector<std::string> names;
  std::vector<int> region(b.mesh.NumElements(), -1);
  auto id_of = [&](const std::string& n) {
    auto it = std::find(names.begin(), names.end(), n);
    if (it != names.end()) return static_cast<int>(it - names.begin());
    names.push_back(n);
    return static_cast<int>(names.size()) - 1;
  };
  std::vector<double> phi_tendon(b.c.muscles.size(), 2.0);
  for (size_t m = 0; m < b.c.muscles.size(); ++m) {
    const MuscleConfig& mc = b.c.muscles[m];
    const auto& L = b.loa[m];
    // Arc length from the insertion end; potential of each slab centre.
    const int nbins = 12;
    double acc = 0;
    double phi_t = 1.0;
    for (int k = static_cast<int>(L.size()) - 1; k > 0; --k) {
      const double seg = (L[k] - L[k - 1]).norm();
      if (acc + seg >= mc.tendon_length) {
        const double frac = (mc.tendon_length - acc) / seg;
        // slab k centre potential (k + 0.5)/nbins (slabs are equal in potential).
        phi_t = ((k + 0.5) - frac) / nbins;
        break;
      }
      acc += seg;
      phi_t = (k - 0.5) / nbins;
    }
    if (mc.tendon_length <= 0) phi_t = 2.0;
    phi_tendon[m] = phi_t;
    const int belly = id_of(mc.name + "_belly"), tendon = id_of(mc.name + "_tendon");
    for (int e = b.elem_range[m].first; e < b.elem_range[m].second; ++e)
      region[e] = b.potential_elem[m][e - b.elem_range[m].first] >= phi_t ? tendon : belly;
    // Belly elements with a node in `nodes` become region `to`; returns how many.
    auto relabel_touching = [&](const std::vector<int>& nodes, int to) {
      const std::set<int> in(nodes.begin(), nodes.end());
      int n = 0;
      for (int e = b.elem_range[m].first; e < b.elem_range[m].second; ++e) {
        if (region[e] != belly) continue;
        for (int v : b.mesh.Element(e))
          if (in.count(v)) {
            region[e] = to;
            ++n;
            break;
          }
      }
      return n;
    };
    // A belly element with a node on the insertion attaches muscle fibres straight to the
    // humerus, bypassing the tendon: it is tendon (the tendon region's edge meets the bone).
    const int to_tendon = relabel_touching(b.insertion[m], tendon);
    if (to_tendon > 0)
      b.notes.push_back(mc.name + ": " + std::to_string(to_tendon) +
                        " belly elements with a node on the insertion made tendon");
    if (mc.origin_aponeurosis) {
      // A tendinous origin: the element layer on the origin attachment is aponeurosis. A rigid
      // attachment concentrates strain in the elements at its edge; in muscle past the fibre
      // law's stress peak (k2 < 0, stretch 1.66) such an element ruptures alone.
      const int n = relabel_touching(b.origin[m], id_of(mc.name + "_aponeurosis"));
      b.notes.push_back(mc.name + ": origin aponeurosis of " + std::to_string(n) +
                        " elements (every belly element with a node on the origin)");
    }
  }
  for (const FusionConfig& f : b.c.fusions) {
    const int fid = id_of(f.name);
    for (int a = 0; a < 2; ++a) {
      const int m = b.c.MuscleIndex(f.muscles[a]);
      const int o = b.MuscleStructure(b.c.MuscleIndex(f.muscles[1 - a]));
      const int tendon = id_of(f.muscles[a] + "_tendon");
      int n = 0;
      double closest = 1e300;
      for (int e = b.elem_range[m].first; e < b.elem_range[m].second; ++e) {
        if (region[e] != tendon) continue;
        // An element of the tendon with a corner within `distance` of the other
        // MTU's surface (so that a coarse element one layer thick still counts).
        double d = 1e300;
        for (int k = 0; k < 4; ++k) d = std::min(d, StructureField(b.all, o, b.c.gap, b.mesh.nodes[b.mesh.Element(e)[k]]));
        closest = std::min(closest, d);
        if (d < f.distance) {
          region[e] = fid;
          ++n;
        }
      }
      b.notes.push_back(f.name + ": " + std::to_string(n) + " " + f.muscles[a] + " tendon elements with a corner within " +
                        Fmt(f.distance, 1) + " mm of " + f.muscles[1 - a] + " (closest tendon corner " + Fmt(closest, 2) +
                        " mm)");
    }
  }
  // Drop regions without elements (e.g. no fusion zone at a coarse resolution) so
  // the region ids stay those a VTU reader sees.
  std::vector<int> count(names.size(), 0), new_id(names.size(), -1);
  for (int r : region) ++count[r];
  std::vector<std::string> kept;
  for (size_t i = 0; i < names.size(); ++i)
    if (count[i] > 0) {
      new_id[i] = static_cast<int>(kept.size());
      kept.push_back(names[i]);
    } else {
      b.notes.push_back("region '" + names[i] + "' has no elements at this resolution (not written)");
    }
  for (int& r : region) r = new_id[r];
  b.mesh.region_names = kept;
  b.mesh.element_region = region;
}

// Contact facet sets and the MTU surfaces.
void FacetSets(Build& b) {
  for (size_t m = 0; m < b.c.muscles.size(); ++m) {
    const std::string& mn = b.c.muscles[m].name;
    b.mesh.facet_sets[mn + "_surface"] = b.facets[m];
    auto near = [&](const fem::Facet& f, auto dist) {
      for (int k = 0; k < 3; ++k)
        if (!(dist(b.mesh.nodes[f.nodes[k]]) < b.c.contact_distance)) return false;
      return true;
    };
    for (int bi = 0; bi < b.num_bones; ++bi) {
      std::vector<fem::Facet> fs;
      for (const auto& f : b.facets[m])
        if (near(f, [&](const Eigen::Vector3d& p) { return b.BoneDistance(bi, p); })) fs.push_back(f);
      if (!fs.empty()) b.mesh.facet_sets[mn + "_on_" + b.all[bi].name] = fs;
    }
    for (size_t o = 0; o < b.c.muscles.size(); ++o) {
      if (o == m) continue;
      const int os = b.MuscleStructure(static_cast<int>(o));
      std::vector<fem::Facet> fs;
      for (const auto& f : b.facets[m])
        if (near(f, [&](const Eigen::Vector3d& p) { return StructureField(b.all, os, b.c.gap, p) + b.c.gap; }))
          fs.push_back(f);
      if (!fs.empty()) b.mesh.facet_sets[mn + "_on_" + b.c.muscles[o].name] = fs;
    }
    b.mesh.node_sets[mn + "_origin"] = b.origin[m];
    b.mesh.node_sets[mn + "_insertion"] = b.insertion[m];
    for (const auto& [bn, v] : b.origin_by_bone[m])
      if (!v.empty()) b.mesh.node_sets[mn + "_origin_" + bn] = v;
  }
}

// Checks and the per-MTU summary.
void Summaries(Build& b) {
  for (size_t m = 0; m < b.c.muscles.size(); ++m) {
    const MuscleConfig& mc = b.c.muscles[m];
    const Structure& s = b.all[b.MuscleStructure(static_cast<int>(m))];
    MtuSummary sm;
    sm.name = mc.name;
    sm.elements = b.elem_range[m].second - b.elem_range[m].first;
    std::set<int> nodes;
    double tendon_edge = 0;
    int tendon_n = 0;
    for (int e = b.elem_range[m].first; e < b.elem_range[m].second; ++e) {
      for (int v : b.mesh.Element(e)) nodes.insert(v);
      const double vol = CurvedVolume(b.mesh, e);
      sm.fe_volume += vol;
      const std::string& rn = b.mesh.region_names[b.mesh.element_region[e]];
      if (rn != mc.name + "_belly" && rn != mc.name + "_aponeurosis") {
        sm.tendon_volume += vol;
        const auto el = b.mesh.Element(e);
        for (int i = 0; i < 4; ++i)
          for (int j = i + 1; j < 4; ++j) tendon_edge += (b.mesh.nodes[el[i]] - b.mesh.nodes[el[j]]).norm();
        tendon_n += 6;
        sm.tendon_thickness_mm =
            std::max(sm.tendon_thickness_mm, -2.0 * StructureField(b.all, b.MuscleStructure(static_cast<int>(m)), b.c.gap,
                                                                   Centroid(b.mesh, e)));
      }
    }
    if (tendon_n > 0) sm.tendon_elements_through = sm.tendon_thickness_mm / (tendon_edge / tendon_n);
    sm.nodes = static_cast<int>(nodes.size());
    sm.source_volume = s.source_volume;
    sm.published_volume = mc.published_volume;
    sm.min_dihedral_deg = b.tet_quality[m].min_dihedral_deg;
    sm.max_radius_edge = b.tet_quality[m].max_radius_edge;
    sm.min_bone_distance = 1e300;
    for (int v : nodes)
      for (int bi = 0; bi < b.num_bones; ++bi) sm.min_bone_distance = std::min(sm.min_bone_distance, b.BoneDistance(bi, b.mesh.nodes[v]));
    sm.origin_nodes = static_cast<int>(b.origin[m].size());
    sm.insertion_nodes = static_cast<int>(b.insertion[m].size());
    // Line of action against the 1D paths (mean over the paths of the MTU):
    // angle between the end-to-end directions, distance at origin and insertion.
    const auto& L = b.loa[m];
    auto compare = [&](const std::vector<FePath>& paths, double* ang, double* dorg, double* dins) {
      if (L.size() < 2 || paths.empty()) return;
      *ang = *dorg = *dins = 0;
      for (const FePath& path : paths) {
        const auto& P = path.points;
        const Eigen::Vector3d u = (L.back() - L.front()).normalized(), w = (P.back() - P.front()).normalized();
        *ang += std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180 / M_PI;
        *dorg += (L.front() - P.front()).norm();
        *dins += (L.back() - P.back()).norm();
      }
      const double n = static_cast<double>(paths.size());
      *ang /= n;
      *dorg /= n;
      *dins /= n;
    };
    compare(b.wu_paths[m], &sm.loa_angle_deg, &sm.loa_origin_mm, &sm.loa_insertion_mm);
    compare(b.das3_paths[m], &sm.das3_angle_deg, &sm.das3_origin_mm, &sm.das3_insertion_mm);
    sm.das3_paths = static_cast<int>(b.das3_paths[m].size());
    sm.tendon_length_mm = mc.tendon_length;
    sm.tendon_source = mc.tendon_source;
    for (const FePath& p : b.wu_paths[m])
      if (auto it = b.wu_tendons.find(p.name); it != b.wu_tendons.end())
        sm.wu_tendon_slack += (sm.wu_tendon_slack.empty() ? "" : ", ") + p.name + " " +
                              Fmt(it->second.tendon_slack_length / kMetresPerMm, 1);
    if (!sm.wu_tendon_slack.empty()) sm.wu_tendon_slack += " mm";
    double wf = 0, wl = 0, lo = 1e300, hi = 0;
    for (const FePath& p : b.das3_paths[m])
      if (auto it = b.das3_tendons.find(p.name); it != b.das3_tendons.end()) {
        const double L = it->second.tendon_slack_length / kMetresPerMm, F = it->second.max_isometric_force;
        wf += F;
        wl += F * L;
        lo = std::min(lo, L);
        hi = std::max(hi, L);
      }
    if (wf > 0) {
      sm.das3_tendon_slack_mean_mm = wl / wf;
      sm.das3_tendon_slack_min_mm = lo;
      sm.das3_tendon_slack_max_mm = hi;
    }
    b.mtus.push_back(sm);
  }
}

std::string JoinInts(const std::vector<int>& v) {
  std::ostringstream os;
  for (size_t i = 0; i < v.size(); ++i) os << (i ? " " : "") << v[i];
  return os.str();
}

void WriteObj(const std::string& path, const fem::TriSurface& s, const std::vector<std::string>& header) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  for (const auto& h : header) out << "# " << h << "\n";
  out << "# " << s.name << ": " << s.vertices.size() << " vertices, " << s.triangles.size()
      << " triangles, mm, FE frame\n";
  out.setf(std::ios::fixed);
  out.precision(4);
  for (const auto& v : s.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : s.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

// The cosim problem file: the model at q_ref, attachments held (the co-simulation
// moves them with AttachmentMotion), contact with the bones and between MTUs.
void WriteProblem(const Build& b, const std::string& dir, const std::string& base, const std::string& vtu) {
  std::ofstream x(dir + "/" + base + ".xml");
  x << "<?xml version=\"1.0\"?>\n<!-- " << b.c.name << " (" << b.res.name
    << "), written by cosim model build. At q_ref: every attachment set is held where it is\n"
       "     (rigid with no motion); a co-simulation moves each set by X_bone(q) X_bone(q_ref)^-1\n"
       "     (meshing::AttachmentMotion). Units mm, N, MPa, s, tonne. -->\n";
  for (const auto& n : b.c.notice) x << "<!-- " << n << " -->\n";
  x << "<cosim_problem version=\"1\" title=\"" << b.c.name << " " << b.res.name << " at q_ref\">\n";
  x << "  <mesh file=\"" << vtu << "\">\n";
  for (const auto& [n, v] : b.mesh.node_sets) x << "    <node_set name=\"" << n << "\" nodes=\"" << JoinInts(v) << "\"/>\n";
  for (const auto& [n, fs] : b.mesh.facet_sets) {
    std::vector<int> corners;
    for (const auto& f : fs)
      for (int k = 0; k < 3; ++k) corners.push_back(f.nodes[k]);
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    x << "    <facet_set name=\"" << n << "\" nodes=\"" << JoinInts(corners) << "\"/>\n";
  }
  x << "  </mesh>\n  <element formulation=\"tet10\"/>\n  <materials>\n"
    << "    <!-- Table 1's Ogden numbers read in the " << b.c.ogden_convention
    << " convention (fem/MATERIALS.md) -->\n"
    << "    <material name=\"muscle\" preset=\"muscle\" ogden_convention=\"" << b.c.ogden_convention
    << "\" density=\"1.06e-9\"/>\n"
    << "    <material name=\"tendon\" preset=\"tendon\" ogden_convention=\"" << b.c.ogden_convention
    << "\" density=\"1.12e-9\"/>\n"
    << "    <!-- isotropic tendon (fusion zone): the tendon Ogden matrix of Table 1 without fibres -->\n"
    << "    <material name=\"tendon_isotropic\" density=\"1.12e-9\">\n"
    << "      <ogden mu=\"0.1522 0.3846 0.376 -2e-3\" alpha=\"2 -2 4 -4\" convention=\"" << b.c.ogden_convention
    << "\"/>\n"
    << "      <volumetric K=\"520\" form=\"log\"/>\n    </material>\n";
  auto ends_with = [](const std::string& s, const std::string& suffix) {
    return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  bool any_aponeurosis = false;
  for (const auto& rn : b.mesh.region_names) any_aponeurosis = any_aponeurosis || ends_with(rn, "_aponeurosis");
  if (any_aponeurosis)
    x << "    <!-- tendinous origins (origin_tissue=\"aponeurosis\"): Table 1's Yeoh aponeurosis -->\n"
      << "    <material name=\"aponeurosis\" preset=\"aponeurosis\" density=\"1.12e-9\"/>\n";
  x << "  </materials>\n  <regions>\n";
  for (const auto& rn : b.mesh.region_names) {
    std::string mat = "muscle";
    if (ends_with(rn, "_tendon")) mat = "tendon";
    if (ends_with(rn, "_aponeurosis")) mat = "aponeurosis";
    for (const auto& f : b.c.fusions)
      if (f.name == rn) mat = "tendon_isotropic";
    x << "    <region name=\"" << rn << "\" material=\"" << mat << "\"/>\n";
  }
  x << "  </regions>\n  <fibers source=\"mesh\"/>\n  <boundary>\n";
  for (size_t m = 0; m < b.c.muscles.size(); ++m) {
    const std::string& mn = b.c.muscles[m].name;
    for (const auto& [bn, v] : b.origin_by_bone[m])
      if (!v.empty()) x << "    <rigid name=\"" << mn << "_origin_" << bn << "\" node_set=\"" << mn << "_origin_" << bn << "\"/>\n";
    x << "    <rigid name=\"" << mn << "_insertion\" node_set=\"" << mn << "_insertion\"/>\n";
  }
  x << "  </boundary>\n  <contact>\n";
  for (int bi = 0; bi < b.num_bones; ++bi)
    x << "    <rigid_surface name=\"" << b.all[bi].name << "\" file=\"bones/" << b.all[bi].name << ".obj\"/>\n";
  for (const auto& [n, fs] : b.mesh.facet_sets) {
    const auto pos = n.find("_on_");
    if (pos == std::string::npos) continue;
    const std::string a = n.substr(0, pos), other = n.substr(pos + 4);
    if (b.BoneStructure(other) >= 0) {
      x << "    <pair name=\"" << n << "\" slave=\"" << n << "\" master_surface=\"" << other << "\"/>\n";
    } else if (a < other && b.mesh.facet_sets.count(other + "_on_" + a)) {
      x << "    <pair name=\"" << n << "\" slave=\"" << n << "\" master=\"" << other << "_on_" << a
        << "\" quadrature_level=\"1\"/>\n";
    }
  }
  x << "  </contact>\n"
    << "  <step analysis=\"static\" end_time=\"1\" dt=\"1\" dt_min=\"1e-3\" dt_max=\"1\" max_iterations=\"25\"/>\n"
    << "  <output every=\"1\" fields=\"displacement,J,stress,von_mises,fiber_stretch,region\"/>\n"
    << "</cosim_problem>\n";
}

void WriteReports(const Build& b, const BuildResult& r, const std::string& dir) {
  std::ofstream q(dir + "/quality.txt");
  q << b.c.name << " resolution " << b.res.name << " (voxel " << b.res.voxel << " mm, smoothing " << b.res.smoothing
    << " mm, muscle edge " << b.res.muscle_edge << " mm, bone edge " << b.res.bone_edge << " mm; TetGen -q"
    << b.res.radius_edge << "/" << b.res.min_dihedral << " then -O7/7)\n";
  q << "Tet10: " << r.mesh.NumElements() << " elements, " << r.mesh.NumNodes() << " nodes, " << r.dofs << " dofs\n";
  q << "achieved: min dihedral " << Fmt(r.min_dihedral_deg) << " deg, max radius-edge " << Fmt(r.max_radius_edge)
    << " (corner tetrahedra)\n\n";
  q << "surfaces:\n";
  for (const auto& s : b.all) q << s.log;
  q << "\nregistration (FE frame -> skeleton body frames; similarity fit per bone, then IK for q_ref):\n";
  q << "  (joint centres weigh " << Fmt(kJointCentreWeight, 0) << " x the skin-marker landmarks in the fits and the IK)\n";
  for (const auto& br : b.reg.bones)
    q << "  " << br.bone << " -> " << br.body << ": " << br.scale_decision << "; RMS " << Fmt(br.rms_mm)
      << " mm (rigid " << Fmt(br.rigid_rms_mm) << ", scaled " << Fmt(br.scaled_rms_mm) << ")\n";
  for (const auto& lr : b.reg.residuals)
    q << "  " << lr.bone << " " << lr.landmark << (lr.joint_centre ? " (joint centre)" : "") << ": fit "
      << Fmt(lr.fit_mm) << " mm, IK " << Fmt(lr.ik_mm) << " mm  (" << lr.rule << ")\n";
  q << "  IK RMS " << Fmt(b.reg.ik_rms_mm) << " mm; q_ref:";
  for (size_t i = 0; i < b.reg.coordinate_names.size(); ++i) {
    const double v = b.reg.q_ref[i];
    const bool rot = b.reg.system->coordinate(static_cast<int>(i)).rotational;
    q << " " << b.reg.coordinate_names[i] << "=" << Fmt(rot ? v * 180 / M_PI : v, rot ? 2 : 4) << (rot ? "deg" : "m");
  }
  if (!b.das3.bones.empty()) {
    q << "\n\nDAS3 check (" << b.c.das3 << "): DAS3 bones into the Wu body frames by their own joint centres (weight "
      << Fmt(kJointCentreWeight, 0) << ") and the landmark rules; surface distance to the registered BodyParts3D bone:\n";
    for (const Das3Bone& db : b.das3.bones) {
      q << "  " << db.bone << " (" << db.body << " -> " << db.fit.body << "): " << db.fit.scale_decision << "; RMS "
        << Fmt(db.fit.rms_mm) << " mm; surface distance mean " << Fmt(db.mean_mm) << " mm, 95 % " << Fmt(db.p95_mm)
        << " mm, max " << Fmt(db.max_mm) << " mm\n";
      for (const auto& n : db.notes) q << "    " << n << "\n";
      for (const auto& lr : db.residuals)
        q << "    " << lr.landmark << (lr.joint_centre ? " (joint centre)" : "") << ": fit " << Fmt(lr.fit_mm)
          << " mm  (" << lr.rule << ")\n";
    }
  }
  q << "\nattachments (node set: nodes, area; distance of each Wu / DAS3 path end on that bone to the nearest node "
       "of the set, mean (max) [mm]):\n";
  auto mean_max = [](const std::vector<double>& v) {
    if (v.empty()) return std::string("-");
    double s = 0, mx = 0;
    for (double x : v) {
      s += x;
      mx = std::max(mx, x);
    }
    return Fmt(s / v.size(), 1) + " (" + Fmt(mx, 1) + ", " + std::to_string(v.size()) + " paths)";
  };
  for (const auto& a : b.attachments)
    q << "  " << a.name << ": " << a.nodes << " nodes, " << Fmt(a.area_mm2, 0) << " mm^2; Wu " << mean_max(a.wu_mm)
      << ", DAS3 " << mean_max(a.das3_mm) << "; to the centroid: Wu " << mean_max(a.wu_centroid_mm) << ", DAS3 "
      << mean_max(a.das3_centroid_mm) << "  (" << a.rule << ")\n";
  q << "\nMTUs:\n";
  for (const auto& m : r.mtus) {
    q << "  " << m.name << ": " << m.elements << " Tet10, " << m.nodes << " nodes; volume FE " << Fmt(m.fe_volume / 1000)
      << " cm^3, source " << Fmt(m.source_volume / 1000) << " cm^3 (" << Fmt(100 * (m.fe_volume / m.source_volume - 1))
      << " %)";
    if (m.published_volume > 0)
      q << ", published " << Fmt(m.published_volume / 1000, 0) << " cm^3 (" << Fmt(100 * (m.fe_volume / m.published_volume - 1), 0) << " %)";
    q << "; min dihedral " << Fmt(m.min_dihedral_deg) << " deg, max radius-edge " << Fmt(m.max_radius_edge)
      << "; nearest bone " << Fmt(m.min_bone_distance) << " mm; origin " << m.origin_nodes << " / insertion "
      << m.insertion_nodes << " nodes; tendon " << Fmt(m.tendon_volume / 1000) << " cm^3, thickness "
      << Fmt(m.tendon_thickness_mm, 1) << " mm = " << Fmt(m.tendon_elements_through, 1)
      << " elements; line of action vs Wu path(s): angle " << Fmt(m.loa_angle_deg, 1) << " deg, origin "
      << Fmt(m.loa_origin_mm, 1) << " mm, insertion " << Fmt(m.loa_insertion_mm, 1) << " mm; vs the "
      << m.das3_paths << " DAS3 paths: angle " << Fmt(m.das3_angle_deg, 1) << " deg, origin "
      << Fmt(m.das3_origin_mm, 1) << " mm, insertion " << Fmt(m.das3_insertion_mm, 1) << " mm\n";
    q << "    tendon region: " << Fmt(m.tendon_length_mm, 1) << " mm from the insertion (" << m.tendon_source
      << "); 1D tendon slack lengths: Wu " << (m.wu_tendon_slack.empty() ? "-" : m.wu_tendon_slack);
    if (m.das3_tendon_slack_mean_mm > 0)
      q << ", DAS3 " << Fmt(m.das3_tendon_slack_mean_mm, 1) << " mm (force-weighted mean of " << m.das3_paths
        << ", " << Fmt(m.das3_tendon_slack_min_mm, 0) << "-" << Fmt(m.das3_tendon_slack_max_mm, 0) << " mm)";
    q << "\n";
  }
  q << "\nnotes:\n";
  for (const auto& n : b.notes) q << "  " << n << "\n";
  std::ofstream csv(dir + "/quality.csv");
  csv << "mtu,elements,nodes,fe_volume_mm3,source_volume_mm3,published_volume_mm3,min_dihedral_deg,max_radius_edge,"
         "min_bone_distance_mm,origin_nodes,insertion_nodes,tendon_volume_mm3,tendon_thickness_mm,"
         "tendon_elements_through,loa_angle_deg,loa_origin_mm,loa_insertion_mm,das3_angle_deg,das3_origin_mm,"
         "das3_insertion_mm\n";
  for (const auto& m : r.mtus)
    csv << m.name << "," << m.elements << "," << m.nodes << "," << m.fe_volume << "," << m.source_volume << ","
        << m.published_volume << "," << m.min_dihedral_deg << "," << m.max_radius_edge << "," << m.min_bone_distance
        << "," << m.origin_nodes << "," << m.insertion_nodes << "," << m.tendon_volume << "," << m.tendon_thickness_mm
        << "," << m.tendon_elements_through << "," << m.loa_angle_deg << "," << m.loa_origin_mm << ","
        << m.loa_insertion_mm << "," << m.das3_angle_deg << "," << m.das3_origin_mm << "," << m.das3_insertion_mm
        << "\n";
  std::ofstream ac(dir + "/attachments.csv");
  ac << "node_set,mtu,bone,nodes,area_mm2,centroid_x_mm,centroid_y_mm,centroid_z_mm,wu_paths,wu_mean_mm,"
        "das3_paths,das3_mean_mm,rule\n";
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? -1.0 : s / v.size();
  };
  for (const auto& a : b.attachments)
    ac << a.name << "," << a.mtu << "," << a.bone << "," << a.nodes << "," << a.area_mm2 << "," << a.centroid.x() << ","
       << a.centroid.y() << "," << a.centroid.z() << "," << a.wu_mm.size() << "," << mean(a.wu_mm) << ","
       << a.das3_mm.size() << "," << mean(a.das3_mm) << ",\"" << a.rule << "\"\n";
  std::ofstream lm(dir + "/registration.csv");
  lm << "source,bone,landmark,joint_centre,x_mm,y_mm,z_mm,fit_residual_mm,ik_residual_mm,rule\n";
  for (const auto& l : b.reg.residuals)
    lm << "BodyParts3D," << l.bone << "," << l.landmark << "," << l.joint_centre << "," << l.p_F.x() << "," << l.p_F.y()
       << "," << l.p_F.z() << "," << l.fit_mm << "," << l.ik_mm << ",\"" << l.rule << "\"\n";
  for (const Das3Bone& db : b.das3.bones)
    for (const auto& l : db.residuals)
      lm << "DAS3," << l.bone << "," << l.landmark << "," << l.joint_centre << "," << l.p_F.x() << "," << l.p_F.y()
         << "," << l.p_F.z() << "," << l.fit_mm << ",,\"" << l.rule << "\"\n";
  std::ofstream loa(dir + "/lines_of_action.csv");
  loa << "mtu,point,x_mm,y_mm,z_mm\n";
  for (size_t m = 0; m < b.loa.size(); ++m)
    for (size_t k = 0; k < b.loa[m].size(); ++k)
      loa << b.c.muscles[m].name << "," << k << "," << b.loa[m][k].x() << "," << b.loa[m][k].y() << "," << b.loa[m][k].z() << "\n";
  std::ofstream fr(dir + "/frames.txt");
  fr << "# FE frame [mm] -> OpenSim ground [m]: g = R (1e-3 x) + t\nR";
  for (int i = 0; i < 9; ++i) fr << " " << b.reg.X_GF.linear()(i / 3, i % 3);
  fr << "\nt " << b.reg.X_GF.translation().transpose() << "\n";
  for (const auto& br : b.reg.bones) {
    fr << "# " << br.bone << ": pose X_GB(q_ref) [m], rotation rows then translation\n" << br.bone;
    for (int i = 0; i < 9; ++i) fr << " " << br.X_GB_ref.linear()(i / 3, i % 3);
    fr << " " << br.X_GB_ref.translation().transpose() << "\n";
  }
  std::ofstream nt(dir + "/NOTICE.md");
  nt << "# Licence of these files\n\n";
  for (const auto& n : b.c.notice) nt << n << "\n\n";
}

}  // namespace

BuildResult BuildModel(const ModelConfig& config, const BuildOptions& opt) {
  const auto t0 = Clock::now();
  const ResolutionConfig& res = config.Resolution(opt.resolution);
  // A resolution may set its own gap (coarse elements need more room for the
  // sag of their straight edges around the humeral head).
  ModelConfig c = config;
  if (res.gap > 0) c.gap = res.gap;
  if (!(c.contact_distance > c.gap)) c.contact_distance = c.gap + 1.5;
  if (opt.out_dir.empty()) throw std::invalid_argument("model build: no output folder");
  std::filesystem::create_directories(opt.out_dir + "/bones");
  Build b(c, res, opt.log);
  b.num_bones = static_cast<int>(c.bones.size());
  // Registration first (it needs only the bone surfaces as read): the tendon
  // refinement zones sit around the registered 1D path insertions.
  b.Log("registration:");
  std::map<std::string, fem::TriSurface> bone_src;
  for (const BoneConfig& bc : c.bones) {
    std::string ignored;
    bone_src[bc.name] = LoadSurface(bc.surface, bc.name, &ignored);
  }
  b.reg = RegisterToSkeleton(c, bone_src);
  b.Log("  IK RMS " + Fmt(b.reg.ik_rms_mm) + " mm");
  b.das3 = RegisterDas3(c, b.reg, bone_src);
  b.wu_tendons = ReadTendonSlackLengths(c.skeleton);
  if (!c.das3.empty()) b.das3_tendons = ReadTendonSlackLengths(c.das3);
  for (const Das3Bone& db : b.das3.bones)
    b.Log("  DAS3 " + db.bone + ": landmark RMS " + Fmt(db.fit.rms_mm) + " mm, surface distance to BodyParts3D mean " +
          Fmt(db.mean_mm) + " mm, 95 % " + Fmt(db.p95_mm) + " mm");
  b.wu_paths.assign(c.muscles.size(), {});
  b.das3_paths.assign(c.muscles.size(), {});
  std::vector<RefinementZone> zones;
  for (size_t m = 0; m < c.muscles.size(); ++m) {
    for (const std::string& path : c.muscles[m].wu_paths) {
      FePath p = WuPathInFe(b.reg, c, c.muscles[m], path);
      if (p.points.size() < 2) throw std::runtime_error(c.muscles[m].name + ": 1D path '" + path + "' is not in " + c.skeleton);
      b.wu_paths[m].push_back(p);
    }
    if (!c.muscles[m].das3_paths.empty()) {
      b.das3_paths[m] = Das3PathsInFe(b.das3, b.reg, c, c.muscles[m]);
      if (b.das3_paths[m].empty())
        throw std::runtime_error(c.muscles[m].name + ": no DAS3 path matches das3_paths in " + c.das3);
    }
    for (const auto* paths : {&b.wu_paths[m], &b.das3_paths[m]})
      for (const FePath& p : *paths)
        zones.push_back({static_cast<int>(m), p.points.back(), c.muscles[m].tendon_length + res.tendon_margin});
  }
  b.Log("surfaces (" + res.name + "):");
  b.all = BuildSurfaces(c, res, opt.log, zones);
  std::filesystem::create_directories(opt.out_dir + "/surfaces");
  for (int i = b.num_bones; i < static_cast<int>(b.all.size()); ++i)
    WriteObj(opt.out_dir + "/surfaces/" + b.all[i].name + ".obj", b.all[i].surface, c.notice);
  b.Log("tetrahedra:");
  Tetrahedralise(b);
  SplitFacets(b);
  Attachments(b);
  Fibres(b);
  Regions(b);
  FacetSets(b);
  Summaries(b);
  fem::ValidateMesh(b.mesh, "model build (" + res.name + ")");
  BuildResult r;
  r.mesh = b.mesh;
  r.mtus = b.mtus;
  r.attachments = b.attachments;
  r.dofs = 3 * b.mesh.NumNodes();
  const TetQuality all_q = MeasureTets(b.mesh);
  r.min_dihedral_deg = all_q.min_dihedral_deg;
  r.max_radius_edge = all_q.max_radius_edge;
  // Outputs.
  const std::string base = "shoulder_" + res.name;
  const std::string vtu = base + ".vtu";
  std::vector<fem::io::Field> pf = {{"potential", 1, b.node_potential}};
  // (The MTU of an element is the prefix of its region name; no extra field, to keep
  // the committed files small.)
  fem::io::WriteVtu(opt.out_dir + "/" + vtu, b.mesh, Eigen::MatrixXd(), pf, {}, fem::io::VtuFormat::kBinaryZlib);
  {
    std::ofstream pvd(opt.out_dir + "/" + base + ".pvd");
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "  <Collection>\n    <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"" << vtu << "\"/>\n";
    for (int bi = 0; bi < b.num_bones; ++bi)
      pvd << "    <DataSet timestep=\"0\" group=\"\" part=\"" << bi + 1 << "\" file=\"bones/" << b.all[bi].name << ".vtp\"/>\n";
    pvd << "  </Collection>\n</VTKFile>\n";
  }
  for (int bi = 0; bi < b.num_bones; ++bi) {
    WriteObj(opt.out_dir + "/bones/" + b.all[bi].name + ".obj", b.all[bi].surface, c.notice);
    WriteVtp(opt.out_dir + "/bones/" + b.all[bi].name + ".vtp", b.all[bi].surface);
  }
  WriteProblem(b, opt.out_dir, base, vtu);
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  WriteReports(b, r, opt.out_dir);
  if (opt.render) {
    std::vector<fem::TriSurface> bones;
    for (int bi = 0; bi < b.num_bones; ++bi) bones.push_back(b.all[bi].surface);
    RenderModelPng(opt.out_dir + "/model.png", bones, b.mesh, b.elem_range, c.R_GF);
  }
  r.files = {vtu, base + ".pvd", base + ".xml", "quality.txt", "quality.csv", "registration.csv", "attachments.csv",
             "lines_of_action.csv",
             "frames.txt", "NOTICE.md"};
  if (opt.render) r.files.push_back("model.png");
  return r;
}

}  // namespace cosim::meshing
