#include "fem/io/vtu_writer.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <span>
#include <sstream>
#include <stdexcept>

#include "fem/io/vtk_codec.h"

namespace cosim::fem::io {
namespace {

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string FormatDouble(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// Builds the XML text; for raw appended output it records (pointer, size)
// pieces that are streamed to the file afterwards, without copying.
class VtuBuilder {
 public:
  explicit VtuBuilder(VtuFormat f) : format_(f) {}

  template <typename T>
  void Array(std::ostringstream& xml, const char* type, const std::string& name, int components,
             std::span<const T> values, const std::string& indent) {
    xml << indent << "<DataArray type=\"" << type << "\" Name=\"" << XmlEscape(name) << "\"";
    if (components != 1) xml << " NumberOfComponents=\"" << components << "\"";
    // VTK needs NumberOfTuples for FieldData arrays (they have no piece size).
    xml << " NumberOfTuples=\"" << values.size() / components << "\"";
    const uint64_t n = values.size() * sizeof(T);  // host is little endian (checked)
    switch (format_) {
      case VtuFormat::kAppendedRaw:
        xml << " format=\"appended\" offset=\"" << offset_ << "\"/>\n";
        pieces_.push_back({n, reinterpret_cast<const char*>(values.data())});
        offset_ += sizeof(n) + n;
        break;
      case VtuFormat::kBinary: {
        std::string bytes(sizeof(n) + n, '\0');
        std::memcpy(bytes.data(), &n, sizeof(n));
        if (n > 0) std::memcpy(bytes.data() + sizeof(n), values.data(), n);
        xml << " format=\"binary\">\n" << indent << "  " << Base64Encode(bytes) << "\n" << indent << "</DataArray>\n";
        break;
      }
      case VtuFormat::kBinaryZlib: {
        const std::string block = ZlibCompress(std::string_view(reinterpret_cast<const char*>(values.data()), n));
        const uint64_t header[4] = {1, n, n, block.size()};
        xml << " format=\"binary\">\n" << indent << "  "
            << Base64Encode(std::string_view(reinterpret_cast<const char*>(header), sizeof(header)))
            << Base64Encode(block) << "\n" << indent << "</DataArray>\n";
        break;
      }
      case VtuFormat::kAscii:
        xml << " format=\"ascii\">\n" << indent << " ";
        for (size_t i = 0; i < values.size(); ++i) {
          if constexpr (std::is_floating_point_v<T>) {
            xml << ' ' << FormatDouble(values[i]);
          } else {
            xml << ' ' << static_cast<int64_t>(values[i]);
          }
          if (i % 12 == 11 && i + 1 < values.size()) xml << "\n" << indent << " ";
        }
        xml << "\n" << indent << "</DataArray>\n";
        break;
    }
  }
  template <typename T>
  void Array(std::ostringstream& xml, const char* type, const std::string& name, int components,
             const std::vector<T>& values, const std::string& indent) {
    Array(xml, type, name, components, std::span<const T>(values), indent);
  }
  // A temporary: keep a copy alive until the file is written.
  template <typename T>
  void Array(std::ostringstream& xml, const char* type, const std::string& name, int components,
             std::vector<T>&& values, const std::string& indent) {
    owned_.emplace_back(values.size() * sizeof(T));
    if (!values.empty()) std::memcpy(owned_.back().data(), values.data(), values.size() * sizeof(T));
    Array(xml, type, name, components,
          std::span<const T>(reinterpret_cast<const T*>(owned_.back().data()), values.size()), indent);
  }
  // Streams the appended pieces (each: UInt64 byte count, then the bytes).
  void WriteAppended(std::ostream& out) const {
    for (const Piece& p : pieces_) {
      out.write(reinterpret_cast<const char*>(&p.bytes), sizeof(p.bytes));
      out.write(p.data, static_cast<std::streamsize>(p.bytes));
    }
  }

 private:
  struct Piece {
    uint64_t bytes;
    const char* data;
  };
  VtuFormat format_;
  std::vector<Piece> pieces_;
  std::deque<std::vector<char>> owned_;
  uint64_t offset_ = 0;
};

void CheckFinite(const std::string& path, const std::string& what, const char* item,
                 const std::vector<double>& v, int components) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(path + ": " + what + " has a non-finite value (" + FormatDouble(v[i]) +
                                  ") at " + item + " " + std::to_string(i / components) +
                                  " (0-based), component " + std::to_string(i % components) +
                                  "; NaN in output is a bug upstream");
    }
  }
}

// Writes `path` via a temporary file renamed into place; `body` streams the content.
void WriteAtomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what) {  // leaves neither a partial file nor the temporary
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(path + ": " + what);
  };
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(std::string("cannot open for writing: ") + std::strerror(errno ? errno : EACCES));
    body(out);
    errno = 0;
    out.flush();
    if (!out) fail(std::string("write failed: ") + std::strerror(errno ? errno : EIO));
    out.close();
    if (!out) fail(std::string("write failed on close: ") + std::strerror(errno ? errno : EIO));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail("cannot rename " + tmp + ": " + ec.message());
}

}  // namespace

void WriteVtu(const std::string& path, const Mesh& mesh, const Eigen::MatrixXd& displacement,
              const std::vector<Field>& point_fields, const std::vector<Field>& cell_fields,
              VtuFormat format, double time) {
  const uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  if (first != 1) throw std::runtime_error("WriteVtu: big-endian hosts are not supported");
  const int nn = mesh.NumNodes();
  const int ne = mesh.NumElements();
  const int npe = mesh.NodesPerElem();
  std::vector<double> xyz(3 * static_cast<size_t>(nn));
  for (int i = 0; i < nn; ++i) {
    for (int k = 0; k < 3; ++k) xyz[3 * i + k] = mesh.nodes[i][k];
  }
  CheckFinite(path, "node coordinates", "node", xyz, 3);
  Field disp_field;
  std::vector<const Field*> points;
  if (displacement.size() > 0) {
    if (displacement.rows() != nn || displacement.cols() != 3) {
      throw std::invalid_argument(path + ": displacement is " + std::to_string(displacement.rows()) + " x " +
                                  std::to_string(displacement.cols()) + ", expected " + std::to_string(nn) +
                                  " x 3");
    }
    Field d{"displacement", 3, std::vector<double>(3 * static_cast<size_t>(nn))};
    for (int i = 0; i < nn; ++i) {
      for (int k = 0; k < 3; ++k) d.values[3 * i + k] = displacement(i, k);
    }
    disp_field = std::move(d);
    points.push_back(&disp_field);
  }
  for (const Field& f : point_fields) points.push_back(&f);
  Field fiber_field;
  std::vector<const Field*> cells;
  if (!mesh.element_fiber.empty()) {
    fiber_field = Field{"fiber", 3, {}};
    fiber_field.values.reserve(3 * mesh.element_fiber.size());
    for (const auto& v : mesh.element_fiber) fiber_field.values.insert(fiber_field.values.end(), {v.x(), v.y(), v.z()});
    cells.push_back(&fiber_field);
  }
  for (const Field& f : cell_fields) cells.push_back(&f);
  for (const Field* fp : points) {
    const Field& f = *fp;
    if (f.components < 1 || f.values.size() != static_cast<size_t>(nn) * f.components) {
      throw std::invalid_argument(path + ": point field '" + f.name + "' has " + std::to_string(f.values.size()) +
                                  " values, expected " + std::to_string(nn) + " x " + std::to_string(f.components));
    }
    CheckFinite(path, "point field '" + f.name + "'", "node", f.values, f.components);
  }
  for (const Field* fp : cells) {
    const Field& f = *fp;
    if (f.components < 1 || f.values.size() != static_cast<size_t>(ne) * f.components) {
      throw std::invalid_argument(path + ": cell field '" + f.name + "' has " + std::to_string(f.values.size()) +
                                  " values, expected " + std::to_string(ne) + " x " + std::to_string(f.components));
    }
    CheckFinite(path, "cell field '" + f.name + "'", "element", f.values, f.components);
  }

  VtuBuilder b(format);
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\""
      << (format == VtuFormat::kBinaryZlib ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n"
      << "  <UnstructuredGrid>\n";
  if (!mesh.region_names.empty() || std::isfinite(time)) {
    xml << "    <FieldData>\n";
    if (std::isfinite(time)) b.Array(xml, "Float64", "TimeValue", 1, std::vector<double>{time}, "      ");
    for (size_t r = 0; r < mesh.region_names.size(); ++r) {
      b.Array(xml, "Int32", "region_name:" + mesh.region_names[r], 1,
              std::vector<int32_t>{static_cast<int32_t>(r)}, "      ");
    }
    xml << "    </FieldData>\n";
  }
  xml << "    <Piece NumberOfPoints=\"" << nn << "\" NumberOfCells=\"" << ne << "\">\n";
  xml << "      <PointData>\n";
  for (const Field* f : points) b.Array(xml, "Float64", f->name, f->components, f->values, "        ");
  xml << "      </PointData>\n      <CellData>\n";
  std::vector<int32_t> region(ne, 0);
  for (int e = 0; e < ne && e < static_cast<int>(mesh.element_region.size()); ++e) region[e] = mesh.element_region[e];
  b.Array(xml, "Int32", "region", 1, region, "        ");
  for (const Field* f : cells) b.Array(xml, "Float64", f->name, f->components, f->values, "        ");
  xml << "      </CellData>\n      <Points>\n";
  b.Array(xml, "Float64", "Points", 3, xyz, "        ");
  xml << "      </Points>\n      <Cells>\n";
  static_assert(sizeof(int) == 4, "connectivity is written as Int32");
  const std::vector<int32_t>& conn = mesh.connectivity;
  std::vector<int64_t> offsets(ne);
  for (int e = 0; e < ne; ++e) offsets[e] = static_cast<int64_t>(e + 1) * npe;
  std::vector<uint8_t> types(ne, mesh.element_type == ElementType::kTet10 ? 24 : 10);
  b.Array(xml, "Int32", "connectivity", 1, conn, "        ");
  b.Array(xml, "Int64", "offsets", 1, offsets, "        ");
  b.Array(xml, "UInt8", "types", 1, types, "        ");
  xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  if (format == VtuFormat::kAppendedRaw) {
    xml << "  <AppendedData encoding=\"raw\">\n   _";
  } else {
    xml << "</VTKFile>\n";
  }
  const std::string head = xml.str();
  WriteAtomically(path, [&](std::ostream& out) {
    out << head;
    if (format == VtuFormat::kAppendedRaw) {
      b.WriteAppended(out);
      out << "\n  </AppendedData>\n</VTKFile>\n";
    }
  });
}

void WriteSurfaceVtu(const std::string& path, const TriSurface& surface, VtuFormat format, double time) {
  const int nv = static_cast<int>(surface.vertices.size());
  const int nt = static_cast<int>(surface.triangles.size());
  std::vector<double> xyz(3 * static_cast<size_t>(nv));
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) xyz[3 * i + k] = surface.vertices[i][k];
  CheckFinite(path, "surface '" + surface.name + "' vertices", "vertex", xyz, 3);
  std::vector<int32_t> conn(3 * static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = surface.triangles[t][k];
      if (v < 0 || v >= nv)
        throw std::invalid_argument(path + ": surface '" + surface.name + "' triangle " +
                                    std::to_string(t + 1) + " refers to vertex " + std::to_string(v + 1) +
                                    " of " + std::to_string(nv));
      conn[3 * t + k] = v;
    }
  std::vector<int64_t> offsets(nt);
  for (int t = 0; t < nt; ++t) offsets[t] = 3 * static_cast<int64_t>(t + 1);
  std::vector<uint8_t> types(nt, 5);  // VTK_TRIANGLE
  VtuBuilder b(format);
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\""
      << (format == VtuFormat::kBinaryZlib ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n"
      << "  <UnstructuredGrid>\n";
  if (std::isfinite(time)) {
    xml << "    <FieldData>\n";
    b.Array(xml, "Float64", "TimeValue", 1, std::vector<double>{time}, "      ");
    xml << "    </FieldData>\n";
  }
  xml << "    <Piece NumberOfPoints=\"" << nv << "\" NumberOfCells=\"" << nt << "\">\n      <Points>\n";
  b.Array(xml, "Float64", "Points", 3, xyz, "        ");
  xml << "      </Points>\n      <Cells>\n";
  b.Array(xml, "Int32", "connectivity", 1, conn, "        ");
  b.Array(xml, "Int64", "offsets", 1, offsets, "        ");
  b.Array(xml, "UInt8", "types", 1, types, "        ");
  xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  if (format == VtuFormat::kAppendedRaw) xml << "  <AppendedData encoding=\"raw\">\n   _";
  else xml << "</VTKFile>\n";
  const std::string head = xml.str();
  WriteAtomically(path, [&](std::ostream& out) {
    out << head;
    if (format == VtuFormat::kAppendedRaw) {
      b.WriteAppended(out);
      out << "\n  </AppendedData>\n</VTKFile>\n";
    }
  });
}

VtuSeriesWriter::VtuSeriesWriter(std::string dir, std::string basename, VtuFormat format)
    : dir_(std::move(dir)), basename_(std::move(basename)), format_(format) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error(dir_ + ": cannot create output directory: " + ec.message());
}

std::string VtuSeriesWriter::pvd_path() const {
  return (std::filesystem::path(dir_) / (basename_ + ".pvd")).string();
}

std::string VtuSeriesWriter::Write(double time, const Mesh& mesh, const Eigen::MatrixXd& displacement,
                                   const std::vector<Field>& point_fields,
                                   const std::vector<Field>& cell_fields,
                                   const std::vector<TriSurface>& surfaces) {
  if (!std::isfinite(time)) throw std::invalid_argument(pvd_path() + ": output time is not finite");
  char num[32];
  std::snprintf(num, sizeof(num), "_%06zu.vtu", entries_.size());
  const std::string name = basename_ + num;
  const std::string path = (std::filesystem::path(dir_) / name).string();
  WriteVtu(path, mesh, displacement, point_fields, cell_fields, format_, time);
  std::vector<std::string> parts;
  for (size_t k = 0; k < surfaces.size(); ++k) {
    std::string label = surfaces[k].name.empty() ? "surface" + std::to_string(k + 1) : surfaces[k].name;
    for (char& c : label)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
    const std::string file = basename_ + "_" + label + num;
    WriteSurfaceVtu((std::filesystem::path(dir_) / file).string(), surfaces[k], format_, time);
    parts.push_back(file);
  }
  entries_.emplace_back(time, name);
  surface_files_.push_back(std::move(parts));
  WritePvd();
  return path;
}

void VtuSeriesWriter::Restore(std::vector<std::pair<double, std::string>> entries,
                              std::vector<std::vector<std::string>> surface_files) {
  if (entries.size() != surface_files.size())
    throw std::invalid_argument(pvd_path() + ": restoring " + std::to_string(entries.size()) + " entries with " +
                                std::to_string(surface_files.size()) + " surface lists");
  entries_ = std::move(entries);
  surface_files_ = std::move(surface_files);
  WritePvd();
}

void VtuSeriesWriter::WritePvd() const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (size_t i = 0; i < entries_.size(); ++i) {
    const auto& [t, file] = entries_[i];
    x << "    <DataSet timestep=\"" << FormatDouble(t) << "\" group=\"\" part=\"0\" file=\"" << XmlEscape(file)
      << "\"/>\n";
    for (size_t k = 0; k < surface_files_[i].size(); ++k)
      x << "    <DataSet timestep=\"" << FormatDouble(t) << "\" group=\"\" part=\"" << k + 1 << "\" file=\""
        << XmlEscape(surface_files_[i][k]) << "\"/>\n";
  }
  x << "  </Collection>\n</VTKFile>\n";
  const std::string text = x.str();
  WriteAtomically(pvd_path(), [&](std::ostream& out) { out << text; });
}

}  // namespace cosim::fem::io
