#include "meshing/model_builder.h"

#include <algorithm>
#include <chrono>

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
#include "meshing/model_geometry.h"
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

// det J > 0 at the corners, the mid-edge points and the quadrature points of a Tet10.
bool PositiveJacobian(const fem::Mesh& m, int e) {
  static const std::vector<Eigen::Vector3d> pts = [] {
    std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0, 0}, {0.5, 0.5, 0},
                                      {0, 0.5, 0}, {0, 0, 0.5}, {0.5, 0, 0.5}, {0, 0.5, 0.5}, {0.25, 0.25, 0.25}};
    for (const auto& q : fem::StiffnessRule(fem::ElementType::kTet10)) p.push_back(q.xi);
    return p;
  }();
  const auto el = m.Element(e);
  const int n = m.NodesPerElem();
  std::vector<double> N(n);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(n, 3);
  for (const auto& xi : pts) {
    fem::ShapeFunctions(m.element_type, xi, N.data(), &dN);
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int a = 0; a < n; ++a) J += m.nodes[el[a]] * dN.row(a);
    if (!(J.determinant() > 0)) return false;
  }
  return true;
}

// 5. TetGen per MTU, merged; Tet10.
void Tetrahedralise(Build& b) {
  fem::Mesh tet4;
  tet4.element_type = fem::ElementType::kTet4;
  TetMeshOptions o;
  o.radius_edge = b.res.radius_edge;
  o.min_dihedral_deg = b.res.min_dihedral;
  o.max_volume = b.res.max_volume;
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
    std::vector<Eigen::Vector3d> o_pts, i_pts;
    for (const std::string& path : mc.wu_paths) {
      const auto pts = PathInFe(b.reg, b.c, mc, path);
      if (pts.size() < 2) throw std::runtime_error(mc.name + ": 1D path '" + path + "' is not in " + b.c.skeleton);
      o_pts.push_back(pts.front());
      i_pts.push_back(pts.back());
    }
    auto pick = [&](const std::vector<std::string>& bones, const std::vector<Eigen::Vector3d>& ends, double radius,
                    const char* what, std::map<std::string, std::vector<int>>* by_bone) {
      std::vector<int> set;
      std::string rule = "contact";
      for (int v : surf) {
        const Eigen::Vector3d& p = b.mesh.nodes[v];
        double dmin = 1e300;
        for (const auto& e : ends) dmin = std::min(dmin, (p - e).norm());
        if (!ends.empty() && dmin > radius) continue;
        for (const std::string& bn : bones) {
          const int bi = b.BoneStructure(bn);
          if (b.BoneDistance(bi, p) < b.c.contact_distance) {
            set.push_back(v);
            if (by_bone) (*by_bone)[bn].push_back(v);
            break;
          }
        }
      }
      if (set.size() < 6) {
        // No contact near the path end (e.g. a tendon that stops short of the bone in the
        // segmentation): the surface nodes within 4 mm of the nearest one to the path end.
        rule = "nearest to the path end (no bone contact within " + Fmt(b.c.contact_distance, 1) + " mm)";
        set.clear();
        // The surface nodes within 4 mm of the one nearest the path end, and at
        // least the 12 nearest (a coarse mesh would otherwise attach at a point).
        for (const auto& e : ends) {
          std::vector<std::pair<double, int>> by_distance;
          for (int v : surf) by_distance.emplace_back((b.mesh.nodes[v] - e).norm(), v);
          std::sort(by_distance.begin(), by_distance.end());
          for (size_t i = 0; i < by_distance.size(); ++i)
            if (i < 12 || by_distance[i].first < by_distance.front().first + 4.0) set.push_back(by_distance[i].second);
        }
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
        if (by_bone) {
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
        }
      }
      if (set.empty()) throw std::runtime_error(mc.name + ": empty " + what + " attachment set");
      b.notes.push_back(mc.name + " " + what + ": " + std::to_string(set.size()) + " nodes (" + rule + ")");
      return set;
    };
    b.insertion[m] = pick({mc.insertion_bone}, i_pts, mc.insertion_radius, "insertion", nullptr);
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
      const double vol = fem::SignedVolume(b.mesh, e);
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
  }
  for (const FusionConfig& f : b.c.fusions) {
    const int fid = id_of(f.name);
    for (int a = 0; a < 2; ++a) {
      const int m = b.c.MuscleIndex(f.muscles[a]);
      const int o = b.MuscleStructure(b.c.MuscleIndex(f.muscles[1 - a]));
      const int tendon = id_of(f.muscles[a] + "_tendon");
      for (int e = b.elem_range[m].first; e < b.elem_range[m].second; ++e)
        if (region[e] == tendon && StructureField(b.all, o, b.c.gap, Centroid(b.mesh, e)) < f.distance) region[e] = fid;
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
      const double vol = fem::SignedVolume(b.mesh, e);
      sm.fe_volume += vol;
      const std::string& rn = b.mesh.region_names[b.mesh.element_region[e]];
      if (rn != mc.name + "_belly") {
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
    // Line of action against the 1D paths (mean over the paths of the MTU).
    const auto& L = b.loa[m];
    if (L.size() >= 2 && !mc.wu_paths.empty()) {
      double ang = 0, dorg = 0, dins = 0;
      for (const std::string& path : mc.wu_paths) {
        const auto P = PathInFe(b.reg, b.c, mc, path);
        const Eigen::Vector3d u = (L.back() - L.front()).normalized(), w = (P.back() - P.front()).normalized();
        ang += std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180 / M_PI;
        dorg += (L.front() - P.front()).norm();
        dins += (L.back() - P.back()).norm();
      }
      const double n = static_cast<double>(mc.wu_paths.size());
      sm.loa_angle_deg = ang / n;
      sm.loa_origin_mm = dorg / n;
      sm.loa_insertion_mm = dins / n;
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
    << "    <material name=\"muscle\" preset=\"muscle\" density=\"1.06e-9\"/>\n"
    << "    <material name=\"tendon\" preset=\"tendon\" density=\"1.12e-9\"/>\n"
    << "    <!-- isotropic tendon (fusion zone): the tendon Ogden matrix of Table 1 without fibres -->\n"
    << "    <material name=\"tendon_isotropic\" density=\"1.12e-9\">\n"
    << "      <ogden mu=\"0.1522 0.3846 0.376 -2e-3\" alpha=\"2 -2 4 -4\" convention=\"classic\"/>\n"
    << "      <volumetric K=\"520\" form=\"log\"/>\n    </material>\n  </materials>\n  <regions>\n";
  for (const auto& rn : b.mesh.region_names) {
    std::string mat = "muscle";
    if (rn.size() > 7 && rn.compare(rn.size() - 7, 7, "_tendon") == 0) mat = "tendon";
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
  for (const auto& br : b.reg.bones)
    q << "  " << br.bone << " -> " << br.body << ": scale " << Fmt(br.S.s, 4) << ", RMS " << Fmt(br.rms_mm) << " mm\n";
  for (const auto& lr : b.reg.residuals)
    q << "  " << lr.bone << " " << lr.landmark << ": fit " << Fmt(lr.fit_mm) << " mm, IK " << Fmt(lr.ik_mm)
      << " mm  (" << lr.rule << ")\n";
  q << "  IK RMS " << Fmt(b.reg.ik_rms_mm) << " mm; q_ref:";
  for (size_t i = 0; i < b.reg.coordinate_names.size(); ++i) {
    const double v = b.reg.q_ref[i];
    const bool rot = b.reg.system->coordinate(static_cast<int>(i)).rotational;
    q << " " << b.reg.coordinate_names[i] << "=" << Fmt(rot ? v * 180 / M_PI : v, rot ? 2 : 4) << (rot ? "deg" : "m");
  }
  q << "\n\nMTUs:\n";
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
      << Fmt(m.loa_origin_mm, 1) << " mm, insertion " << Fmt(m.loa_insertion_mm, 1) << " mm\n";
  }
  q << "\nnotes:\n";
  for (const auto& n : b.notes) q << "  " << n << "\n";
  std::ofstream csv(dir + "/quality.csv");
  csv << "mtu,elements,nodes,fe_volume_mm3,source_volume_mm3,published_volume_mm3,min_dihedral_deg,max_radius_edge,"
         "min_bone_distance_mm,origin_nodes,insertion_nodes,tendon_volume_mm3,tendon_thickness_mm,"
         "tendon_elements_through,loa_angle_deg,loa_origin_mm,loa_insertion_mm\n";
  for (const auto& m : r.mtus)
    csv << m.name << "," << m.elements << "," << m.nodes << "," << m.fe_volume << "," << m.source_volume << ","
        << m.published_volume << "," << m.min_dihedral_deg << "," << m.max_radius_edge << "," << m.min_bone_distance
        << "," << m.origin_nodes << "," << m.insertion_nodes << "," << m.tendon_volume << "," << m.tendon_thickness_mm
        << "," << m.tendon_elements_through << "," << m.loa_angle_deg << "," << m.loa_origin_mm << ","
        << m.loa_insertion_mm << "\n";
  std::ofstream lm(dir + "/registration.csv");
  lm << "bone,landmark,x_mm,y_mm,z_mm,fit_residual_mm,ik_residual_mm,rule\n";
  for (const auto& l : b.reg.residuals)
    lm << l.bone << "," << l.landmark << "," << l.p_F.x() << "," << l.p_F.y() << "," << l.p_F.z() << "," << l.fit_mm << ","
       << l.ik_mm << ",\"" << l.rule << "\"\n";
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
  b.Log("surfaces (" + res.name + "):");
  b.all = BuildSurfaces(c, res, opt.log);
  b.Log("registration:");
  std::map<std::string, fem::TriSurface> bone_src;
  for (int i = 0; i < b.num_bones; ++i) bone_src[b.all[i].name] = b.all[i].parts.front();
  b.reg = RegisterToSkeleton(c, bone_src);
  b.Log("  IK RMS " + Fmt(b.reg.ik_rms_mm) + " mm");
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
  r.files = {vtu, base + ".pvd", base + ".xml", "quality.txt", "quality.csv", "registration.csv", "lines_of_action.csv",
             "frames.txt", "NOTICE.md"};
  if (opt.render) r.files.push_back("model.png");
  return r;
}

}  // namespace cosim::meshing
