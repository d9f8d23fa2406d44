// VTU reader. Format reference: "VTK File Formats" (VTK User's Guide, XML
// formats), and files written by VTK 9.1's vtkXMLUnstructuredGridWriter.
#include "fem/io/vtu_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include <tinyxml2.h>

#include "fem/io/text_scanner.h"
#include "fem/io/vtk_codec.h"

namespace cosim::fem::io {
namespace {

using tinyxml2::XMLElement;

struct TypeDesc {
  int size = 0;  // bytes
  bool is_float = false;
  bool is_signed = false;
};

bool LookupType(const std::string& t, TypeDesc* d) {
  static const std::map<std::string, TypeDesc> kTypes = {
      {"Int8", {1, false, true}},    {"UInt8", {1, false, false}},  {"Int16", {2, false, true}},
      {"UInt16", {2, false, false}}, {"Int32", {4, false, true}},   {"UInt32", {4, false, false}},
      {"Int64", {8, false, true}},   {"UInt64", {8, false, false}}, {"Float32", {4, true, true}},
      {"Float64", {8, true, true}}};
  auto it = kTypes.find(t);
  if (it == kTypes.end()) return false;
  *d = it->second;
  return true;
}

template <typename T>
void DecodeAs(std::string_view raw, bool swap, std::vector<double>* out) {
  const size_t n = raw.size() / sizeof(T);
  out->resize(n);
  for (size_t i = 0; i < n; ++i) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, raw.data() + i * sizeof(T), sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    (*out)[i] = static_cast<double>(v);
  }
}

void DecodeAll(std::string_view raw, const TypeDesc& t, bool swap, std::vector<double>* out) {
  if (t.is_float) {
    if (t.size == 4) return DecodeAs<float>(raw, swap, out);
    return DecodeAs<double>(raw, swap, out);
  }
  switch (t.size * (t.is_signed ? -1 : 1)) {
    case -1: return DecodeAs<int8_t>(raw, swap, out);
    case 1: return DecodeAs<uint8_t>(raw, swap, out);
    case -2: return DecodeAs<int16_t>(raw, swap, out);
    case 2: return DecodeAs<uint16_t>(raw, swap, out);
    case -4: return DecodeAs<int32_t>(raw, swap, out);
    case 4: return DecodeAs<uint32_t>(raw, swap, out);
    case -8: return DecodeAs<int64_t>(raw, swap, out);
    default: return DecodeAs<uint64_t>(raw, swap, out);
  }
}

class VtuParser {
 public:
  VtuParser(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}
  VtuData Parse();

 private:
  [[noreturn]] void Fail(const XMLElement* e, const std::string& what) const {
    std::string where = source_;
    if (e != nullptr) {
      where += ":" + std::to_string(e->GetLineNum()) + ": <" + e->Name();
      if (const char* n = e->Attribute("Name")) where += std::string(" Name=\"") + n + "\"";
      where += ">";
    }
    throw MeshError(where + ": " + what);
  }
  std::vector<double> ReadArray(const XMLElement* da, int* components);
  std::string Payload(const XMLElement* da, const std::string& format, size_t nbytes);
  std::string_view DecodeBinary(const XMLElement* da, const std::string& format, std::string* owned);
  std::string_view bytes_;
  std::string source_;
  bool swap_ = false;
  int header_size_ = 4;
  bool compressed_ = false;
  std::string appended_encoding_;
  std::string_view appended_;  // bytes after '_'
};

std::string VtuParser::Payload(const XMLElement* da, const std::string& format, size_t nbytes) {
  if (format == "binary") {
    const char* text = da->GetText();
    if (text == nullptr) Fail(da, "binary DataArray has no data");
    std::string out;
    size_t bad = 0;
    if (!Base64Decode(text, nbytes, &out, &bad)) {
      Fail(da, "invalid base64 data at character " + std::to_string(bad) + " of the array text");
    }
    if (out.size() < nbytes) {
      Fail(da, "binary data truncated: " + std::to_string(out.size()) + " bytes, " +
                   std::to_string(nbytes) + " needed");
    }
    return out;
  }
  // appended
  int64_t offset = -1;
  if (da->QueryInt64Attribute("offset", &offset) != tinyxml2::XML_SUCCESS || offset < 0) {
    Fail(da, "appended DataArray needs a non-negative 'offset' attribute");
  }
  if (appended_.data() == nullptr) Fail(da, "format=\"appended\" but the file has no <AppendedData>");
  if (static_cast<size_t>(offset) > appended_.size()) {
    Fail(da, "offset " + std::to_string(offset) + " is past the end of <AppendedData> (" +
                 std::to_string(appended_.size()) + " bytes)");
  }
  if (appended_encoding_ == "raw") {
    if (nbytes > appended_.size() - offset) {
      Fail(da, "appended data truncated at byte offset " + std::to_string(offset) + " of <AppendedData>: " +
                   std::to_string(nbytes) + " bytes needed, " + std::to_string(appended_.size() - offset) +
                   " left");
    }
    return std::string(appended_.substr(offset, nbytes));
  }
  std::string out;
  size_t bad = 0;
  if (!Base64Decode(appended_.substr(offset), nbytes, &out, &bad) || out.size() < nbytes) {
    Fail(da, "appended base64 data invalid or truncated at offset " + std::to_string(offset) +
                 (out.size() < nbytes ? "" : " (character " + std::to_string(bad) + ")"));
  }
  return out;
}

// Returns the uncompressed array bytes of a binary or appended DataArray: a
// view into the file (raw appended, uncompressed) or into *owned.
std::string_view VtuParser::DecodeBinary(const XMLElement* da, const std::string& format,
                                         std::string* owned) {
  const VtkBinaryLayout layout{header_size_, swap_, compressed_};
  if (!compressed_ && format == "appended" && appended_encoding_ == "raw") {
    // Raw uncompressed: a view into the file, no copy.
    const size_t hs = header_size_;
    const uint64_t n = VtkHeaderWord(Payload(da, format, hs), 0, layout);
    if (n > bytes_.size()) Fail(da, "array header claims " + std::to_string(n) + " bytes, more than the file can hold");
    const int64_t offset = da->Int64Attribute("offset");
    if (hs + n > appended_.size() - offset) {
      Fail(da, "appended data truncated at byte offset " + std::to_string(offset) + " of <AppendedData>: " +
                   std::to_string(hs + n) + " bytes needed, " + std::to_string(appended_.size() - offset) +
                   " left");
    }
    return appended_.substr(offset + hs, n);
  }
  *owned = DecodeVtkBinaryArray([&](size_t n) { return Payload(da, format, n); }, layout, bytes_.size(),
                                [&](const std::string& what) { Fail(da, what); });
  return *owned;
}

std::vector<double> VtuParser::ReadArray(const XMLElement* da, int* components) {
  const char* type_attr = da->Attribute("type");
  TypeDesc t;
  if (type_attr == nullptr || !LookupType(type_attr, &t)) {
    Fail(da, std::string("unsupported or missing DataArray type '") + (type_attr ? type_attr : "") + "'");
  }
  int nc = 1;
  if (da->QueryIntAttribute("NumberOfComponents", &nc) == tinyxml2::XML_WRONG_ATTRIBUTE_TYPE || nc < 1) {
    Fail(da, "bad NumberOfComponents");
  }
  *components = nc;
  const char* fmt = da->Attribute("format");
  const std::string format = fmt ? fmt : "ascii";
  std::vector<double> v;
  if (format == "ascii") {
    const char* text = da->GetText();
    TextScanner s(text ? text : "", source_);
    while (!s.AtEnd()) {
      const std::string_view tok = s.Token("value");
      double x;
      if (!ParseDouble(tok, &x)) {
        Fail(da, "value " + std::to_string(v.size() + 1) + ": expected a number, got '" + std::string(tok) + "'");
      }
      v.push_back(x);
    }
  } else if (format == "binary" || format == "appended") {
    std::string owned;
    const std::string_view raw = DecodeBinary(da, format, &owned);
    if (raw.size() % t.size != 0) {
      Fail(da, "data size " + std::to_string(raw.size()) + " bytes is not a multiple of the " +
                   std::to_string(t.size) + "-byte type");
    }
    DecodeAll(raw, t, swap_, &v);
  } else {
    Fail(da, "unknown format '" + format + "'");
  }
  if (v.size() % nc != 0) {
    Fail(da, std::to_string(v.size()) + " values, not a multiple of NumberOfComponents " + std::to_string(nc));
  }
  return v;
}

VtuData VtuParser::Parse() {
  // Raw appended data is not XML: cut it off and parse only the XML part.
  std::string xml;
  const size_t app = bytes_.find("<AppendedData");
  if (app != std::string_view::npos) {
    const size_t close = bytes_.find('>', app);
    if (close == std::string_view::npos) throw MeshError(source_ + ": truncated <AppendedData> tag");
    std::string tag(bytes_.substr(app, close - app));
    if (!tag.empty() && tag.back() == '/') tag.pop_back();
    const size_t underscore = bytes_.find('_', close);
    if (underscore == std::string_view::npos) {
      throw MeshError(source_ + ": <AppendedData> has no '_' marker before its data");
    }
    appended_ = bytes_.substr(underscore + 1);
    const size_t end = appended_.rfind("</AppendedData>");
    if (end != std::string_view::npos) appended_ = appended_.substr(0, end);
    xml = std::string(bytes_.substr(0, app)) + tag + "/></VTKFile>";
  } else {
    xml = std::string(bytes_);
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw MeshError(source_ + ":" + std::to_string(doc.ErrorLineNum()) + ": XML error: " + doc.ErrorStr());
  }
  const XMLElement* root = doc.FirstChildElement("VTKFile");
  if (root == nullptr) throw MeshError(source_ + ": no <VTKFile> root element");
  const char* type = root->Attribute("type");
  if (type == nullptr || std::string(type) != "UnstructuredGrid") {
    Fail(root, std::string("type must be \"UnstructuredGrid\", got \"") + (type ? type : "") + "\"");
  }
  const char* bo = root->Attribute("byte_order");
  const std::string byte_order = bo ? bo : "LittleEndian";
  if (byte_order != "LittleEndian" && byte_order != "BigEndian") Fail(root, "bad byte_order '" + byte_order + "'");
  const uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  const bool host_little = first == 1;
  swap_ = (byte_order == "LittleEndian") != host_little;
  const char* ht = root->Attribute("header_type");
  const std::string header_type = ht ? ht : "UInt32";
  if (header_type == "UInt32") {
    header_size_ = 4;
  } else if (header_type == "UInt64") {
    header_size_ = 8;
  } else {
    Fail(root, "bad header_type '" + header_type + "' (UInt32 or UInt64)");
  }
  if (const char* c = root->Attribute("compressor")) {
    if (std::string(c) != "vtkZLibDataCompressor") {
      Fail(root, std::string("unsupported compressor '") + c + "' (only vtkZLibDataCompressor)");
    }
    compressed_ = true;
  }
  if (const XMLElement* ad = root->FirstChildElement("AppendedData")) {
    const char* enc = ad->Attribute("encoding");
    appended_encoding_ = enc ? enc : "raw";
    if (appended_encoding_ != "raw" && appended_encoding_ != "base64") {
      Fail(ad, "bad encoding '" + appended_encoding_ + "'");
    }
  }
  const XMLElement* grid = root->FirstChildElement("UnstructuredGrid");
  if (grid == nullptr) Fail(root, "no <UnstructuredGrid>");
  const XMLElement* piece = grid->FirstChildElement("Piece");
  if (piece == nullptr) Fail(grid, "no <Piece>");
  if (piece->NextSiblingElement("Piece") != nullptr) Fail(grid, "more than one <Piece> is not supported");
  int64_t np = -1, nc = -1;
  if (piece->QueryInt64Attribute("NumberOfPoints", &np) != tinyxml2::XML_SUCCESS || np < 0) {
    Fail(piece, "missing or bad NumberOfPoints");
  }
  if (piece->QueryInt64Attribute("NumberOfCells", &nc) != tinyxml2::XML_SUCCESS || nc < 0) {
    Fail(piece, "missing or bad NumberOfCells");
  }

  VtuData out;
  Mesh& mesh = out.mesh;
  // Points.
  const XMLElement* pts = piece->FirstChildElement("Points");
  const XMLElement* pda = pts ? pts->FirstChildElement("DataArray") : nullptr;
  if (pda == nullptr) Fail(piece, "no <Points><DataArray>");
  int comps = 0;
  const std::vector<double> xyz = ReadArray(pda, &comps);
  if (comps != 3) Fail(pda, "points need NumberOfComponents=\"3\", got " + std::to_string(comps));
  // (xyz.size() / 3 against np: 3 * np overflows for a damaged NumberOfPoints)
  if (static_cast<int64_t>(xyz.size() / 3) != np) {
    Fail(pda, std::to_string(xyz.size() / 3) + " points, NumberOfPoints says " + std::to_string(np));
  }
  mesh.nodes.resize(np);
  for (int64_t i = 0; i < np; ++i) {
    mesh.nodes[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!mesh.nodes[i].allFinite()) {
      Fail(pda, "point " + std::to_string(i) + " (0-based) has a non-finite coordinate");
    }
  }
  // Cells.
  const XMLElement* cells = piece->FirstChildElement("Cells");
  if (cells == nullptr) Fail(piece, "no <Cells>");
  const XMLElement *conn_da = nullptr, *off_da = nullptr, *type_da = nullptr;
  for (const XMLElement* da = cells->FirstChildElement("DataArray"); da; da = da->NextSiblingElement("DataArray")) {
    const char* n = da->Attribute("Name");
    const std::string name = n ? n : "";
    if (name == "connectivity") conn_da = da;
    if (name == "offsets") off_da = da;
    if (name == "types") type_da = da;
  }
  if (!conn_da || !off_da || !type_da) Fail(cells, "needs DataArrays connectivity, offsets and types");
  std::vector<double> types = ReadArray(type_da, &comps);
  if (static_cast<int64_t>(types.size()) != nc) {
    Fail(type_da, std::to_string(types.size()) + " types, NumberOfCells says " + std::to_string(nc));
  }
  std::vector<double> offsets = ReadArray(off_da, &comps);
  if (static_cast<int64_t>(offsets.size()) == nc + 1 && nc >= 0 && offsets[0] == 0) {
    offsets.erase(offsets.begin());  // leading 0 (VTK >= 9 cell array layout)
  }
  if (static_cast<int64_t>(offsets.size()) != nc) {
    Fail(off_da, std::to_string(offsets.size()) + " offsets, NumberOfCells says " + std::to_string(nc));
  }
  const std::vector<double> conn = ReadArray(conn_da, &comps);
  int cell_type = 0;
  double prev = 0;
  mesh.connectivity.reserve(conn.size());
  for (int64_t c = 0; c < nc; ++c) {
    // Compared as read: a type like 1e108 or NaN must not be converted to int first.
    if (types[c] != 10 && types[c] != 24) {
      std::ostringstream v;
      v << types[c];
      Fail(type_da, "cell " + std::to_string(c) + " (0-based) has VTK cell type " + v.str() +
                        "; only 10 (tetra) and 24 (quadratic tetra) are supported");
    }
    const int t = static_cast<int>(types[c]);
    if (cell_type == 0) cell_type = t;
    if (t != cell_type) Fail(type_da, "cell " + std::to_string(c) + " (0-based) mixes linear and quadratic tetrahedra");
    const int npe = t == 10 ? 4 : 10;
    if (offsets[c] != prev + npe) {
      Fail(off_da, "offset of cell " + std::to_string(c) + " (0-based) is " + std::to_string(offsets[c]) +
                       ", expected " + std::to_string(prev + npe) + " for " + std::to_string(npe) + " nodes");
    }
    if (offsets[c] > static_cast<double>(conn.size())) {
      Fail(conn_da, "connectivity has " + std::to_string(conn.size()) + " entries, offsets need " +
                        std::to_string(offsets[c]));
    }
    for (int k = 0; k < npe; ++k) {
      const double v = conn[static_cast<size_t>(prev) + k];
      if (v < 0 || v >= static_cast<double>(np) || v != std::floor(v)) {
        Fail(conn_da, "cell " + std::to_string(c) + " (0-based) refers to point " + std::to_string(v) +
                          ", outside [0, " + std::to_string(np) + ")");
      }
      mesh.connectivity.push_back(static_cast<int>(v));
    }
    prev = offsets[c];
  }
  if (static_cast<double>(conn.size()) != prev) {
    Fail(conn_da, std::to_string(conn.size()) + " entries, offsets use " + std::to_string(prev));
  }
  if (nc == 0) Fail(piece, "no cells");
  mesh.element_type = cell_type == 24 ? ElementType::kTet10 : ElementType::kTet4;

  // Point and cell data.
  auto read_data = [&](const char* tag, int64_t count, std::vector<Field>* fields) {
    const XMLElement* d = piece->FirstChildElement(tag);
    if (d == nullptr) return;
    for (const XMLElement* da = d->FirstChildElement("DataArray"); da; da = da->NextSiblingElement("DataArray")) {
      const char* n = da->Attribute("Name");
      Field f;
      f.name = n ? n : "";
      f.values = ReadArray(da, &f.components);
      if (static_cast<int64_t>(f.values.size()) != count * f.components) {
        Fail(da, std::to_string(f.values.size() / f.components) + " tuples, expected " + std::to_string(count));
      }
      fields->push_back(std::move(f));
    }
  };
  read_data("PointData", np, &out.point_data);
  read_data("CellData", nc, &out.cell_data);
  std::map<double, std::string> names;
  if (const XMLElement* fd = grid->FirstChildElement("FieldData")) {
    for (const XMLElement* da = fd->FirstChildElement("DataArray"); da; da = da->NextSiblingElement("DataArray")) {
      const char* n = da->Attribute("Name");
      const std::string name = n ? n : "";
      const std::string prefix = "region_name:";
      if (name.compare(0, prefix.size(), prefix) != 0) continue;
      int c = 0;
      const std::vector<double> v = ReadArray(da, &c);
      if (v.size() != 1) Fail(da, "region name array needs exactly one value");
      names[v[0]] = name.substr(prefix.size());
    }
  }
  const Field* region = nullptr;
  for (const char* n : {"region", "RegionId", "gmsh:physical"}) {
    if ((region = out.CellField(n)) != nullptr) break;
  }
  if (region != nullptr) {
    if (region->components != 1) throw MeshError(source_ + ": CellData '" + region->name + "' must have 1 component");
    std::map<double, int> id_of;
    for (double v : region->values) {
      if (!std::isfinite(v)) throw MeshError(source_ + ": CellData '" + region->name + "' has a non-finite value");
      id_of.emplace(v, 0);
    }
    for (auto& [value, id] : id_of) {
      id = static_cast<int>(mesh.region_names.size());
      auto it = names.find(value);
      std::ostringstream label;  // an integer id as such; any other finite value as printed
      if (value == std::floor(value) && std::abs(value) < 9e15) label << static_cast<long long>(value);
      else label << value;
      mesh.region_names.push_back(it != names.end() ? it->second : "region_" + label.str());
    }
    for (double v : region->values) mesh.element_region.push_back(id_of.at(v));
  } else {
    mesh.region_names = {"region_0"};
    mesh.element_region.assign(nc, 0);
  }
  if (const Field* fiber = out.CellField("fiber")) {
    if (fiber->components != 3) throw MeshError(source_ + ": CellData 'fiber' must have 3 components");
    mesh.element_fiber.resize(nc);
    for (int64_t c = 0; c < nc; ++c) {
      mesh.element_fiber[c] = Eigen::Vector3d(fiber->values[3 * c], fiber->values[3 * c + 1], fiber->values[3 * c + 2]);
    }
  }
  ValidateMesh(mesh, source_);
  return out;
}

}  // namespace

const Field* VtuData::PointField(const std::string& name) const {
  for (const Field& f : point_data) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

const Field* VtuData::CellField(const std::string& name) const {
  for (const Field& f : cell_data) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

VtuData ParseVtu(std::string_view bytes, const std::string& source) {
  return VtuParser(bytes, source).Parse();
}

VtuData ReadVtuData(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  return ParseVtu(bytes, path);
}

Mesh ReadVtu(const std::string& path) { return ReadVtuData(path).mesh; }

}  // namespace cosim::fem::io
