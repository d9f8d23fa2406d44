#include "fem/io/surface_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <tinyxml2.h>

#include "fem/io/vtk_codec.h"
#include "fem/mesh.h"

namespace cosim::fem::io {
namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw MeshError(source + ": " + what);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot open file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void CheckTriangles(TriSurface& s, const std::string& source) {
  for (size_t i = 0; i < s.vertices.size(); ++i)
    if (!s.vertices[i].allFinite())
      Fail(source, "vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
  if (s.triangles.empty()) Fail(source, "no triangles");
}

float LoadFloat(const char* p) {
  float f;
  std::memcpy(&f, p, 4);
  return f;
}

// Vertex merging for STL: bitwise-equal coordinates are one vertex.
struct Merger {
  std::map<std::array<double, 3>, int> index;
  int Add(TriSurface* s, const Eigen::Vector3d& x) {
    const std::array<double, 3> key{x.x(), x.y(), x.z()};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    s->vertices.push_back(x);
    const int id = static_cast<int>(s->vertices.size()) - 1;
    index.emplace(key, id);
    return id;
  }
};

void AddTriangle(TriSurface* s, const std::array<int, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return;  // degenerate (collapsed) triangle
  s->triangles.push_back(t);
}

}  // namespace

TriSurface ParseStl(std::string_view bytes, const std::string& source) {
  TriSurface s;
  Merger m;
  // Binary: 80-byte header, uint32 count, 50 bytes per triangle. A binary
  // file may begin with "solid", so the size decides.
  if (bytes.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n) {
      for (uint32_t i = 0; i < n; ++i) {
        const char* p = bytes.data() + 84 + 50ull * i + 12;
        std::array<int, 3> t;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d x(LoadFloat(p + 12 * k), LoadFloat(p + 12 * k + 4), LoadFloat(p + 12 * k + 8));
          if (!x.allFinite())
            Fail(source, "binary STL triangle " + std::to_string(i + 1) + " (byte offset " +
                             std::to_string(84 + 50ull * i + 12 + 12 * k) + ") has a non-finite vertex");
          t[k] = m.Add(&s, x);
        }
        AddTriangle(&s, t);
      }
      CheckTriangles(s, source);
      return s;
    }
  }
  // ASCII.
  std::istringstream in{std::string(bytes)};
  std::string line;
  int line_no = 0;
  std::vector<int> corners;
  bool solid = false;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    std::transform(word.begin(), word.end(), word.begin(), [](unsigned char c) { return std::tolower(c); });
    if (word == "solid") {
      solid = true;
    } else if (word == "vertex") {
      double x, y, z;
      if (!(ls >> x >> y >> z))
        Fail(source, "line " + std::to_string(line_no) + ": 'vertex' needs 3 numbers: '" + line + "'");
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        Fail(source, "line " + std::to_string(line_no) + ": non-finite vertex '" + line + "'");
      corners.push_back(m.Add(&s, Eigen::Vector3d(x, y, z)));
    } else if (word == "endloop") {
      if (corners.size() != 3)
        Fail(source, "line " + std::to_string(line_no) + ": a facet loop has " +
                         std::to_string(corners.size()) + " vertices, 3 expected");
      AddTriangle(&s, {corners[0], corners[1], corners[2]});
      corners.clear();
    } else if (word == "facet" || word == "outer" || word == "endfacet" || word == "endsolid") {
    } else {
      Fail(source, "line " + std::to_string(line_no) + ": unexpected '" + word +
                       "' (not an ASCII STL keyword; a binary STL whose size is not 84 + 50 n bytes?)");
    }
  }
  if (!solid) Fail(source, "neither a binary STL (size " + std::to_string(bytes.size()) +
                               " bytes is not 84 + 50 n) nor an ASCII one ('solid' missing)");
  CheckTriangles(s, source);
  return s;
}

TriSurface ParseObj(std::string_view text, const std::string& source) {
  TriSurface s;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word) || word[0] == '#') continue;
    if (word == "v") {
      double x, y, z;
      if (!(ls >> x >> y >> z))
        Fail(source, "line " + std::to_string(line_no) + ": 'v' needs 3 numbers: '" + line + "'");
      s.vertices.emplace_back(x, y, z);
      if (!s.vertices.back().allFinite())
        Fail(source, "line " + std::to_string(line_no) + ": non-finite vertex '" + line + "'");
    } else if (word == "f") {
      std::vector<int> poly;
      std::string tok;
      while (ls >> tok) {
        const std::string idx = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        const long v = std::strtol(idx.c_str(), &end, 10);
        if (idx.empty() || *end != '\0' || v == 0)
          Fail(source, "line " + std::to_string(line_no) + ": bad face index '" + tok + "'");
        const long n = static_cast<long>(s.vertices.size());
        const long i = v > 0 ? v - 1 : n + v;
        if (i < 0 || i >= n)
          Fail(source, "line " + std::to_string(line_no) + ": face index " + tok + " out of range (" +
                           std::to_string(n) + " vertices so far)");
        poly.push_back(static_cast<int>(i));
      }
      if (poly.size() < 3)
        Fail(source, "line " + std::to_string(line_no) + ": a face needs at least 3 vertices");
      for (size_t k = 1; k + 1 < poly.size(); ++k) AddTriangle(&s, {poly[0], poly[k], poly[k + 1]});
    }
    // vt, vn, o, g, s, usemtl, mtllib, l: ignored.
  }
  CheckTriangles(s, source);
  return s;
}

namespace {

using tinyxml2::XMLElement;

struct VtpContext {
  std::string source;
  int header_size = 4;
  bool compressed = false;
  bool swap = false;
  std::string_view appended;  // after '_'
  std::string appended_encoding = "raw";
};

// Bytes of a binary/appended array after its header (uncompressed).
std::string ArrayBytes(const XMLElement* da, const std::string& format, const VtpContext& c,
                       const std::string& where) {
  // The first `nbytes` bytes (header + data) of the array, decoded.
  std::string_view text;
  int64_t offset = 0;
  if (format == "binary") {
    const char* t = da->GetText();
    if (!t) Fail(c.source, where + ": binary DataArray has no data");
    text = t;
  } else {
    offset = -1;
    if (da->QueryInt64Attribute("offset", &offset) != tinyxml2::XML_SUCCESS || offset < 0)
      Fail(c.source, where + ": appended DataArray needs a non-negative 'offset'");
    if (c.appended.data() == nullptr) Fail(c.source, where + ": no <AppendedData> in the file");
    if (static_cast<size_t>(offset) > c.appended.size())
      Fail(c.source, where + ": offset " + std::to_string(offset) + " past the end of <AppendedData>");
  }
  auto get = [&](size_t nbytes) {
    std::string out;
    if (format == "appended" && c.appended_encoding == "raw") {
      out = std::string(c.appended.substr(offset, nbytes));
    } else {
      size_t bad = 0;
      const std::string_view src = format == "binary" ? text : c.appended.substr(offset);
      if (!Base64Decode(src, nbytes, &out, &bad))
        Fail(c.source, where + ": invalid base64 at character " + std::to_string(bad));
    }
    if (out.size() < nbytes)
      Fail(c.source, where + ": data truncated (" + std::to_string(out.size()) + " of " +
                         std::to_string(nbytes) + " bytes)");
    return out;
  };
  return DecodeVtkBinaryArray(get, {c.header_size, c.swap, c.compressed}, c.appended.size() + text.size(),
                              [&](const std::string& what) { Fail(c.source, where + ": " + what); });
}

std::vector<double> ReadArray(const XMLElement* da, const VtpContext& c, const std::string& where) {
  const char* type = da->Attribute("type");
  const std::string t = type ? type : "";
  const std::string format = da->Attribute("format") ? da->Attribute("format") : "ascii";
  std::vector<double> v;
  if (format == "ascii") {
    const char* text = da->GetText();
    std::istringstream in(text ? text : "");
    std::string tok;
    while (in >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (*end != '\0' || !std::isfinite(x))
        Fail(c.source, where + ": bad number '" + tok + "' (value " + std::to_string(v.size() + 1) + ")");
      v.push_back(x);
    }
    return v;
  }
  if (format != "binary" && format != "appended")
    Fail(c.source, where + ": unknown format '" + format + "'");
  int size = 0;
  bool is_float = false, is_signed = true;
  if (t == "Float32") { size = 4; is_float = true; }
  else if (t == "Float64") { size = 8; is_float = true; }
  else if (t == "Int8" || t == "UInt8") { size = 1; is_signed = t[0] == 'I'; }
  else if (t == "Int16" || t == "UInt16") { size = 2; is_signed = t[0] == 'I'; }
  else if (t == "Int32" || t == "UInt32") { size = 4; is_signed = t[0] == 'I'; }
  else if (t == "Int64" || t == "UInt64") { size = 8; is_signed = t[0] == 'I'; }
  else Fail(c.source, where + ": unsupported type '" + t + "'");
  const std::string b = ArrayBytes(da, format, c, where);
  if (b.size() % size) Fail(c.source, where + ": " + std::to_string(b.size()) + " bytes is not a multiple of " + t);
  v.reserve(b.size() / size);
  for (size_t i = 0; i < b.size(); i += size) {
    unsigned char w[8] = {};
    std::memcpy(w, b.data() + i, size);
    if (c.swap) std::reverse(w, w + size);
    double x = 0;
    if (is_float) {
      if (size == 4) { float f; std::memcpy(&f, w, 4); x = f; }
      else std::memcpy(&x, w, 8);
      if (!std::isfinite(x)) Fail(c.source, where + ": non-finite value at index " + std::to_string(i / size));
    } else {
      uint64_t u = 0;
      std::memcpy(&u, w, size);
      if (is_signed && size < 8 && (u >> (8 * size - 1)) & 1) u |= ~uint64_t(0) << (8 * size);
      x = is_signed ? static_cast<double>(static_cast<int64_t>(u)) : static_cast<double>(u);
    }
    v.push_back(x);
  }
  return v;
}

}  // namespace

TriSurface ParseVtp(std::string_view bytes, const std::string& source) {
  VtpContext c;
  c.source = source;
  // Raw appended data is not XML: parse the part before it.
  std::string xml(bytes);
  const size_t app = bytes.find("<AppendedData");
  if (app != std::string_view::npos) {
    const size_t gt = bytes.find('>', app);
    const size_t us = gt == std::string_view::npos ? gt : bytes.find('_', gt);
    if (us == std::string_view::npos) Fail(source, "<AppendedData> without its '_' marker");
    const std::string tag(bytes.substr(app, gt - app));
    c.appended_encoding = tag.find("base64") != std::string::npos ? "base64" : "raw";
    c.appended = bytes.substr(us + 1);
    xml = std::string(bytes.substr(0, app)) + "</VTKFile>";
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    Fail(source, std::string("XML error: ") + doc.ErrorStr());
  const XMLElement* root = doc.FirstChildElement("VTKFile");
  if (!root) Fail(source, "no <VTKFile> element");
  const char* type = root->Attribute("type");
  if (!type || std::string(type) != "PolyData")
    Fail(source, std::string("<VTKFile type=\"") + (type ? type : "") + "\">: PolyData expected");
  const char* ht = root->Attribute("header_type");
  if (ht && std::string(ht) == "UInt64") c.header_size = 8;
  else if (ht && std::string(ht) != "UInt32") Fail(source, std::string("unsupported header_type '") + ht + "'");
  const char* bo = root->Attribute("byte_order");
  c.swap = bo && std::string(bo) == "BigEndian";
  const char* comp = root->Attribute("compressor");
  if (comp && *comp) {
    if (std::string(comp) != "vtkZLibDataCompressor")
      Fail(source, std::string("unsupported compressor '") + comp + "'");
    c.compressed = true;
  }
  const XMLElement* piece = root->FirstChildElement("PolyData")
                                ? root->FirstChildElement("PolyData")->FirstChildElement("Piece")
                                : nullptr;
  if (!piece) Fail(source, "no <PolyData><Piece>");
  if (piece->IntAttribute("NumberOfStrips", 0) > 0)
    Fail(source, "<Piece>: triangle strips (NumberOfStrips = " +
                     std::to_string(piece->IntAttribute("NumberOfStrips")) + ") are not supported");
  const int np = piece->IntAttribute("NumberOfPoints", -1);
  const XMLElement* pts = piece->FirstChildElement("Points");
  const XMLElement* pda = pts ? pts->FirstChildElement("DataArray") : nullptr;
  if (!pda) Fail(source, "<Points> has no <DataArray>");
  const std::vector<double> xyz = ReadArray(pda, c, "<Points><DataArray>");
  if (np < 0 || xyz.size() != 3ull * np)
    Fail(source, "<Points>: " + std::to_string(xyz.size()) + " values for NumberOfPoints = " + std::to_string(np));
  TriSurface s;
  for (int i = 0; i < np; ++i) s.vertices.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  const XMLElement* polys = piece->FirstChildElement("Polys");
  if (!polys) Fail(source, "no <Polys> (only polygon surfaces are read)");
  std::vector<double> conn, offs;
  for (const XMLElement* da = polys->FirstChildElement("DataArray"); da; da = da->NextSiblingElement("DataArray")) {
    const std::string name = da->Attribute("Name") ? da->Attribute("Name") : "";
    if (name == "connectivity") conn = ReadArray(da, c, "<Polys><DataArray Name=\"connectivity\">");
    else if (name == "offsets") offs = ReadArray(da, c, "<Polys><DataArray Name=\"offsets\">");
  }
  size_t begin = 0;
  for (size_t p = 0; p < offs.size(); ++p) {
    const double e = offs[p];
    // Negated comparisons: a NaN offset fails them too (and is never converted to size_t).
    if (!(e >= static_cast<double>(begin) && e <= static_cast<double>(conn.size())) || e != std::floor(e))
      Fail(source, "<Polys> offsets[" + std::to_string(p) + "] = " + std::to_string(e) + " out of range");
    const size_t end = static_cast<size_t>(e);
    std::vector<int> poly;
    for (size_t k = begin; k < end; ++k) {
      if (!(conn[k] >= 0 && conn[k] < np) || conn[k] != std::floor(conn[k]))
        Fail(source, "<Polys> connectivity[" + std::to_string(k) + "] = " + std::to_string(conn[k]) +
                         " is not a point index (" + std::to_string(np) + " points)");
      poly.push_back(static_cast<int>(conn[k]));
    }
    if (poly.size() < 3) Fail(source, "<Polys> polygon " + std::to_string(p) + " has fewer than 3 points");
    for (size_t k = 1; k + 1 < poly.size(); ++k) AddTriangle(&s, {poly[0], poly[k], poly[k + 1]});
    begin = end;
  }
  CheckTriangles(s, source);
  return s;
}

TriSurface ReadSurface(const std::string& path) {
  std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  const std::string bytes = ReadAll(path);
  if (ext == ".stl") return ParseStl(bytes, path);
  if (ext == ".obj") return ParseObj(bytes, path);
  if (ext == ".vtp") return ParseVtp(bytes, path);
  throw MeshError(path + ": unknown surface format '" + ext + "' (.stl, .obj or .vtp)");
}

}  // namespace cosim::fem::io
