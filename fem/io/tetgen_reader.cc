#include "fem/io/tetgen_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "fem/io/reader_util.h"
#include "fem/io/text_scanner.h"

namespace cosim::fem::io {
namespace {

// TetGen -o2 local position (4..9) of the node on VTK edge 4..9:
// TetGen order is (2,3) (0,3) (0,1) (1,2) (1,3) (0,2).
constexpr int kTetgenToVtk[10] = {0, 1, 2, 3, 6, 7, 9, 5, 8, 4};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string ValueName(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::string s = std::to_string(v);
  return s;
}

std::vector<int64_t> ReadHeader(TextScanner& s, size_t min_count, size_t max_count,
                                const std::string& what) {
  const auto tok = s.LineTokens();
  if (tok.empty()) s.Fail("empty file: missing " + what + " header");
  if (tok.size() < min_count || tok.size() > max_count) {
    s.Fail(what + " header has " + std::to_string(tok.size()) + " values, expected " +
           std::to_string(min_count) + (max_count > min_count ? std::string("-").append(std::to_string(max_count)) : std::string()));
  }
  std::vector<int64_t> v;
  for (auto t : tok) {
    int64_t x;
    if (!ParseInt(t, &x) || x < 0) s.Fail(what + " header: bad value '" + std::string(t) + "'");
    v.push_back(x);
  }
  return v;
}

int64_t ReadIndex(TextScanner& s, std::string_view t, const std::string& field) {
  int64_t v;
  if (!ParseInt(t, &v)) s.Fail(field + ": expected an integer, got '" + std::string(t) + "'");
  return v;
}

}  // namespace

Mesh ReadTetgen(const std::string& path) {
  std::string base = path;
  for (const char* ext : {".node", ".ele", ".face"}) {
    if (EndsWith(base, ext)) {
      base.resize(base.size() - std::string(ext).size());
      break;
    }
  }
  const std::string node = ReadFileBytes(base + ".node");
  const std::string ele = ReadFileBytes(base + ".ele");
  std::error_code ec;  // the .face file is optional; a path that cannot be looked up counts as absent
  const std::string face =
      std::filesystem::exists(base + ".face", ec) ? ReadFileBytes(base + ".face") : std::string();
  return ParseTetgen(node, ele, face, base);
}

Mesh ParseTetgen(std::string_view node_text, std::string_view ele_text, std::string_view face_text,
                 const std::string& base) {
  const std::string node_path = base + ".node";
  const std::string ele_path = base + ".ele";
  const std::string face_path = base + ".face";
  Mesh mesh;

  // .node
  TextScanner ns(node_text, node_path, '#');
  const auto nh = ReadHeader(ns, 1, 4, ".node");
  const int64_t nn = nh[0];
  const int64_t dim = nh.size() > 1 ? nh[1] : 3;
  const int64_t nattr = nh.size() > 2 ? nh[2] : 0;
  const int64_t nmark = nh.size() > 3 ? nh[3] : 0;
  if (dim != 3) ns.Fail("dimension must be 3, got " + std::to_string(dim));
  if (nmark > 1) ns.Fail("boundary marker flag must be 0 or 1, got " + std::to_string(nmark));
  if (nn > static_cast<int64_t>(node_text.size())) ns.Fail("node count " + std::to_string(nn) + " exceeds the file size");
  int64_t first = 0;
  std::map<int64_t, std::set<int>> node_markers;
  mesh.nodes.reserve(nn);
  for (int64_t i = 0; i < nn; ++i) {
    const auto tok = ns.LineTokens();
    if (tok.empty()) ns.Fail("file truncated: " + std::to_string(nn) + " nodes declared, " + std::to_string(i) + " found");
    const size_t want = 4 + nattr + nmark;
    if (tok.size() != want) {
      ns.Fail("node line has " + std::to_string(tok.size()) + " values, expected " + std::to_string(want) +
              " (index, x, y, z, " + std::to_string(nattr) + " attributes, " + std::to_string(nmark) + " marker)");
    }
    const int64_t idx = ReadIndex(ns, tok[0], "node index");
    if (i == 0) {
      if (idx != 0 && idx != 1) ns.Fail("first node index must be 0 or 1, got " + std::to_string(idx));
      first = idx;
    } else if (idx != first + i) {
      ns.Fail("node index " + std::to_string(idx) + " out of sequence (expected " + std::to_string(first + i) + ")");
    }
    Eigen::Vector3d x;
    for (int k = 0; k < 3; ++k) {
      if (!ParseDouble(tok[1 + k], &x[k])) ns.Fail("node " + std::to_string(idx) + " coordinate: expected a number, got '" + std::string(tok[1 + k]) + "'");
      if (!std::isfinite(x[k])) ns.Fail("node " + std::to_string(idx) + " has a non-finite coordinate '" + std::string(tok[1 + k]) + "'");
    }
    if (nmark) {
      const int64_t m = ReadIndex(ns, tok[want - 1], "node boundary marker");
      if (m != 0) node_markers[m].insert(static_cast<int>(i));
    }
    mesh.nodes.push_back(x);
  }
  if (!ns.LineTokens().empty()) ns.Fail("more node lines than the " + std::to_string(nn) + " declared");

  auto node_of = [&](TextScanner& s, std::string_view t, const std::string& what) {
    const int64_t v = ReadIndex(s, t, what);
    if (v < first || v >= first + nn) {
      s.Fail(what + " " + std::to_string(v) + " is out of range [" + std::to_string(first) + ", " +
             std::to_string(first + nn - 1) + "]");
    }
    return static_cast<int>(v - first);
  };

  // .ele
  TextScanner es(ele_text, ele_path, '#');
  const auto eh = ReadHeader(es, 1, 3, ".ele");
  const int64_t ne = eh[0];
  const int64_t npe = eh.size() > 1 ? eh[1] : 4;
  const int64_t eattr = eh.size() > 2 ? eh[2] : 0;
  if (npe != 4 && npe != 10) es.Fail("nodes per tetrahedron must be 4 or 10, got " + std::to_string(npe));
  if (ne > static_cast<int64_t>(ele_text.size())) es.Fail("element count exceeds the file size");
  mesh.element_type = npe == 10 ? ElementType::kTet10 : ElementType::kTet4;
  mesh.connectivity.reserve(ne * npe);
  std::vector<double> attr(ne, 0.0);
  for (int64_t i = 0; i < ne; ++i) {
    const auto tok = es.LineTokens();
    if (tok.empty()) es.Fail("file truncated: " + std::to_string(ne) + " tetrahedra declared, " + std::to_string(i) + " found");
    const size_t want = 1 + npe + eattr;
    if (tok.size() != want) {
      es.Fail("tetrahedron line has " + std::to_string(tok.size()) + " values, expected " + std::to_string(want));
    }
    const int64_t idx = ReadIndex(es, tok[0], "tetrahedron index");
    if (idx != first + i) {
      es.Fail("tetrahedron index " + std::to_string(idx) + " out of sequence (expected " + std::to_string(first + i) + ")");
    }
    int ids[10];
    for (int k = 0; k < npe; ++k) ids[k] = node_of(es, tok[1 + k], "tetrahedron " + std::to_string(idx) + " node");
    for (int k = 0; k < npe; ++k) mesh.connectivity.push_back(ids[npe == 10 ? kTetgenToVtk[k] : k]);
    if (eattr > 0 && !ParseDouble(tok[1 + npe], &attr[i])) {
      es.Fail("tetrahedron " + std::to_string(idx) + " attribute: expected a number, got '" + std::string(tok[1 + npe]) + "'");
    }
  }
  if (!es.LineTokens().empty()) es.Fail("more tetrahedron lines than the " + std::to_string(ne) + " declared");
  std::map<double, int> region_of;
  for (double a : attr) region_of.emplace(a, 0);
  for (auto& [value, id] : region_of) {
    id = static_cast<int>(mesh.region_names.size());
    mesh.region_names.push_back("region_" + ValueName(value));
  }
  mesh.element_region.reserve(ne);
  for (double a : attr) mesh.element_region.push_back(region_of.at(a));
  ValidateMesh(mesh, ele_path);

  // .face (optional)
  std::map<int64_t, std::set<int>> face_nodes;
  if (!face_text.empty()) {
    TextScanner fs(face_text, face_path, '#');
    const auto fh = ReadHeader(fs, 1, 2, ".face");
    const int64_t nf = fh[0];
    const int64_t fmark = fh.size() > 1 ? fh[1] : 0;
    if (fmark > 1) fs.Fail("boundary marker flag must be 0 or 1, got " + std::to_string(fmark));
    const FaceIndex faces(mesh);
    for (int64_t i = 0; i < nf; ++i) {
      const auto tok = fs.LineTokens();
      if (tok.empty()) fs.Fail("file truncated: " + std::to_string(nf) + " faces declared, " + std::to_string(i) + " found");
      // 3 or 6 nodes, optionally followed by a marker (and, with -nn, two adjacent tets).
      const int fn = mesh.element_type == ElementType::kTet10 && tok.size() >= 7 ? 6 : 3;
      if (tok.size() < static_cast<size_t>(1 + fn + fmark)) {
        fs.Fail("face line has " + std::to_string(tok.size()) + " values, expected at least " + std::to_string(1 + fn + fmark));
      }
      Facet f;
      for (int k = 0; k < fn; ++k) f.nodes[k] = node_of(fs, tok[1 + k], "face node");
      const int64_t m = fmark ? ReadIndex(fs, tok[1 + fn], "face boundary marker") : 0;
      if (m == 0) continue;
      const Facet given = f;
      if (!faces.Attach(f)) fs.Fail("face is not a face of any tetrahedron");
      if (fn == 6) {
        std::set<int> a(given.nodes.begin(), given.nodes.end()), b(f.nodes.begin(), f.nodes.end());
        if (a != b) fs.Fail("6-node face mid-edge nodes do not match its tetrahedron");
      }
      const std::string name = "face_marker_" + std::to_string(m);
      mesh.facet_sets[name].push_back(f);
      for (int k = 0; k < f.num_nodes; ++k) face_nodes[m].insert(f.nodes[k]);
    }
  }
  for (const auto& [m, set] : node_markers) {
    mesh.node_sets["node_marker_" + std::to_string(m)].assign(set.begin(), set.end());
  }
  for (const auto& [m, set] : face_nodes) {
    mesh.node_sets["face_marker_" + std::to_string(m)].assign(set.begin(), set.end());
  }
  CompactUnusedNodes(mesh, node_path, /*drop_from_node_sets=*/true);
  ValidateMesh(mesh, base + ".{node,ele,face}");
  return mesh;
}

}  // namespace cosim::fem::io
