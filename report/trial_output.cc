#include "report/trial_output.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <tinyxml2.h>

#include "fem/io/vtk_codec.h"

namespace cosim::report {
namespace fs = std::filesystem;

namespace {

std::string ReadAll(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportError(path + ": cannot open " + what + " (" + std::strerror(errno) + ")");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(Trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(Trim(cur));
  return out;
}

// A CSV with a header; rows handed to `row` with their 1-based line number. The header must
// name every column in `need`; `row` gets the fields in that order.
class Csv {
 public:
  Csv(const std::string& path, const std::vector<std::string>& need) : path_(path) {
    text_ = ReadAll(path, "the CSV file");
    need_ = need;
  }
  template <typename F>
  void Rows(F&& row, std::vector<std::string>* warnings) {
    std::vector<int> col;
    size_t pos = 0;
    int line_no = 0;
    bool header = false;
    while (pos < text_.size()) {
      size_t end = text_.find('\n', pos);
      const bool complete = end != std::string::npos;
      if (!complete) end = text_.size();
      const std::string line = Trim(text_.substr(pos, end - pos));
      pos = end + 1;
      ++line_no;
      if (line.empty() || line[0] == '#') continue;
      const std::vector<std::string> f = Split(line);
      if (!header) {
        for (const std::string& n : need_) {
          const auto it = std::find(f.begin(), f.end(), n);
          if (it == f.end())
            throw ReportError(path_ + ":" + std::to_string(line_no) + ": the header has no column '" + n + "' (" + line + ")");
          col.push_back(static_cast<int>(it - f.begin()));
        }
        ncols_ = f.size();
        header = true;
        continue;
      }
      try {
        if (f.size() != ncols_)
          throw ReportError(path_ + ":" + std::to_string(line_no) + ": " + std::to_string(f.size()) +
                            " fields, the header has " + std::to_string(ncols_));
        std::vector<std::string> v;
        for (int c : col) v.push_back(f[c]);
        line_ = line_no;
        row(v);
      } catch (const ReportError& e) {
        if (complete) throw;
        // A run killed while writing its last line: keep what came before.
        if (warnings) warnings->push_back(std::string(e.what()) + " (an incomplete last line, left out)");
      }
    }
    if (!header) {
      // The runner writes the headers with the first converged step's rows: a run that stopped
      // before it leaves the file empty.
      if (Trim(text_).empty()) {
        if (warnings) warnings->push_back(path_ + ": empty (no step was written)");
        return;
      }
      throw ReportError(path_ + ": no header line (expected the columns " + Join() + ")");
    }
  }
  double Num(const std::vector<std::string>& v, size_t i) const {
    const std::string& s = v[i];
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size())
      throw ReportError(path_ + ":" + std::to_string(line_) + ": column '" + need_[i] + "': expected a number, got '" +
                        s + "'");
    return x;
  }
  int Int(const std::vector<std::string>& v, size_t i) const {
    const double x = Num(v, i);
    if (x != std::floor(x) || std::abs(x) > 1e9)
      throw ReportError(path_ + ":" + std::to_string(line_) + ": column '" + need_[i] + "': expected an integer, got '" +
                        v[i] + "'");
    return static_cast<int>(x);
  }
  int line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string Join() const {
    std::string s;
    for (const std::string& n : need_) s += (s.empty() ? "" : ",") + n;
    return s;
  }
  std::string path_, text_;
  std::vector<std::string> need_;
  size_t ncols_ = 0;
  int line_ = 0;
};

}  // namespace

// ------------------------------------------------------------------ summary

TrialSummary ParseSummary(const std::string& text, const std::string& source) {
  TrialSummary s;
  s.path = source;
  s.present = true;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      s.first_line = line;
      first = false;
    } else if (!Trim(line).empty()) {
      s.lines.push_back(line);
    }
  }
  s.status = "unknown";
  const size_t colon = s.first_line.find(": ");
  if (colon == std::string::npos) return s;
  s.name = s.first_line.substr(0, colon);
  const std::string rest = s.first_line.substr(colon + 2);
  if (rest.rfind("dry run", 0) == 0) {
    s.status = "dry run";
    s.parsed = true;
    return s;
  }
  // "<status>, N steps over S s simulated, C cut-backs, I Newton iterations, F factorisations; W s wall
  //  (skeleton a, EMG b, activation c, poses d, FE e [assembly f, factorisation g, solves h], outputs i)"
  static const std::regex kNumbers(
      R"(, (\d+) steps over (\S+) s simulated, (\d+) cut-backs, (\d+) Newton iterations, (\d+) factorisations; (\S+) s wall \(skeleton ([^,]+), EMG ([^,]+), activation ([^,]+), poses ([^,]+), FE (\S+) \[assembly ([^,]+), factorisation ([^,]+), solves ([^\]]+)\], outputs ([^)]+)\)$)");
  std::smatch m;
  if (!std::regex_search(rest, m, kNumbers)) return s;
  const std::string head = rest.substr(0, m.position(0));
  if (head == "completed" || head == "stopped") {
    s.status = head;
  } else if (head.rfind("FAILED", 0) == 0) {
    s.status = "FAILED";
    s.reason = Trim(head.substr(6));
  } else {
    return s;
  }
  static const char* kNames[] = {"steps", "simulated [s]", "cut-backs", "Newton iterations", "factorisations",
                                 "wall [s]", "skeleton [s]", "EMG [s]", "activation [s]", "poses [s]", "FE [s]",
                                 "assembly [s]", "factorisation [s]", "solves [s]", "outputs [s]"};
  for (size_t i = 1; i < m.size(); ++i) s.numbers.emplace_back(kNames[i - 1], m[i].str());
  s.parsed = true;
  return s;
}

// Existence checks that never throw: a name the system cannot look up (longer than NAME_MAX, a
// file used as a folder) counts as missing, so the caller's own error message names it.
namespace {
bool Exists(const std::string& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}
}  // namespace

TrialSummary ReadSummary(const std::string& dir) {
  const std::string path = (fs::path(dir) / "summary.txt").string();
  if (!Exists(path)) {
    TrialSummary s;
    s.path = path;
    s.status = "interrupted";
    s.reason = "no summary.txt: the run was killed or is still running";
    return s;
  }
  return ParseSummary(ReadAll(path, "the trial summary"), path);
}

// ------------------------------------------------------------------ CSV files

std::vector<MuscleRow> ReadMuscles(const std::string& path, std::vector<std::string>* warnings) {
  Csv csv(path, {"time", "muscle", "activation", "mtu_length", "mtu_stretch", "Fx", "Fy", "Fz", "Mx", "My", "Mz"});
  std::vector<MuscleRow> out;
  csv.Rows(
      [&](const std::vector<std::string>& v) {
        MuscleRow r;
        r.time = csv.Num(v, 0);
        r.muscle = v[1];
        if (r.muscle.empty()) throw ReportError(path + ":" + std::to_string(csv.line()) + ": column 'muscle' is empty");
        r.activation = csv.Num(v, 2);
        r.mtu_length = csv.Num(v, 3);
        r.mtu_stretch = csv.Num(v, 4);
        for (int k = 0; k < 3; ++k) r.force(k) = csv.Num(v, 5 + k), r.moment(k) = csv.Num(v, 8 + k);
        out.push_back(r);
      },
      warnings);
  return out;
}

std::vector<FibreRow> ReadFibreStretch(const std::string& path, std::vector<std::string>* warnings) {
  Csv csv(path, {"time", "region", "min", "p5", "p50", "p95", "max"});
  std::vector<FibreRow> out;
  csv.Rows(
      [&](const std::vector<std::string>& v) {
        FibreRow r;
        r.time = csv.Num(v, 0);
        r.region = v[1];
        if (r.region.empty()) throw ReportError(path + ":" + std::to_string(csv.line()) + ": column 'region' is empty");
        r.min = csv.Num(v, 2), r.p5 = csv.Num(v, 3), r.p50 = csv.Num(v, 4), r.p95 = csv.Num(v, 5), r.max = csv.Num(v, 6);
        out.push_back(r);
      },
      warnings);
  return out;
}

std::vector<LineOfAction> ReadLinesOfAction(const std::string& path, std::vector<std::string>* warnings) {
  Csv csv(path, {"time", "muscle", "bundle", "point", "x", "y", "z"});
  std::vector<LineOfAction> out;
  csv.Rows(
      [&](const std::vector<std::string>& v) {
        const double t = csv.Num(v, 0);
        const int bundle = csv.Int(v, 2), point = csv.Int(v, 3);
        const Eigen::Vector3d p(csv.Num(v, 4), csv.Num(v, 5), csv.Num(v, 6));
        const std::string where = path + ":" + std::to_string(csv.line()) + ": ";
        if (v[1].empty()) throw ReportError(where + "column 'muscle' is empty");
        if (bundle < -1) throw ReportError(where + "column 'bundle': " + v[2] + " (-1 for the whole MTU, else >= 0)");
        const bool same = !out.empty() && out.back().time == t && out.back().muscle == v[1] && out.back().bundle == bundle;
        if (!same) {
          if (point != 0) throw ReportError(where + "a line of action starts at point " + v[3] + " (expected 0)");
          out.push_back({t, v[1], bundle, {}});
        } else if (point != static_cast<int>(out.back().points.size())) {
          throw ReportError(where + "point " + v[3] + " follows point " + std::to_string(out.back().points.size() - 1) +
                            " (points must be in order)");
        }
        out.back().points.push_back(p);
      },
      warnings);
  return out;
}

// ------------------------------------------------------------------ PVD

std::vector<PvdFrame> ReadPvd(const std::string& path) {
  const std::string text = ReadAll(path, "the PVD collection");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw ReportError(path + ":" + std::to_string(doc.ErrorLineNum()) + ": XML error: " + doc.ErrorStr());
  const tinyxml2::XMLElement* root = doc.FirstChildElement("VTKFile");
  const tinyxml2::XMLElement* col = root ? root->FirstChildElement("Collection") : nullptr;
  if (col == nullptr) throw ReportError(path + ": no <VTKFile><Collection>");
  const std::string base = fs::path(path).stem().string();
  std::vector<PvdFrame> frames;
  for (const auto* d = col->FirstChildElement("DataSet"); d; d = d->NextSiblingElement("DataSet")) {
    const std::string where = path + ":" + std::to_string(d->GetLineNum()) + ": <DataSet>: ";
    double t = 0;
    if (d->QueryDoubleAttribute("timestep", &t) != tinyxml2::XML_SUCCESS || !std::isfinite(t))
      throw ReportError(where + "missing or bad 'timestep'");
    const char* file = d->Attribute("file");
    if (file == nullptr || !*file) throw ReportError(where + "missing 'file'");
    const int part = d->IntAttribute("part", 0);
    if (part == 0) {
      frames.push_back({t, file, {}});
      continue;
    }
    if (frames.empty() || frames.back().time != t)
      throw ReportError(where + "part " + std::to_string(part) + " at t = " + d->Attribute("timestep") +
                        " does not follow its mesh (part 0)");
    // "<base>_<bone>_NNNNNN.vtu" -> bone
    std::string name = fs::path(file).stem().string();
    if (name.rfind(base + "_", 0) == 0) name = name.substr(base.size() + 1);
    const size_t us = name.rfind('_');
    if (us != std::string::npos && us + 1 < name.size() &&
        name.find_first_not_of("0123456789", us + 1) == std::string::npos)
      name = name.substr(0, us);
    frames.back().bones.emplace_back(name, file);
  }
  return frames;
}

// ------------------------------------------------------------------ surface VTU

namespace {

class SurfaceVtu {
 public:
  SurfaceVtu(std::string path) : path_(std::move(path)) {}
  fem::TriSurface Read();

 private:
  [[noreturn]] void Fail(const tinyxml2::XMLElement* e, const std::string& what) const {
    std::string where = path_;
    if (e) {
      where += ":" + std::to_string(e->GetLineNum()) + ": <" + e->Name();
      if (const char* n = e->Attribute("Name")) where += std::string(" Name=\"") + n + "\"";
      where += ">";
    }
    throw ReportError(where + ": " + what);
  }
  uint64_t Header(const std::string& b, size_t i) const {
    uint64_t v = 0;
    if (hs_ == 4) {
      uint32_t u;
      std::memcpy(&u, b.data() + 4 * i, 4);
      v = u;
    } else {
      std::memcpy(&v, b.data() + 8 * i, 8);
    }
    return v;
  }
  // The encoded bytes of a binary / appended array, from its start (enough for n bytes).
  std::string Encoded(const tinyxml2::XMLElement* da, const std::string& format, size_t n);
  std::string Bytes(const tinyxml2::XMLElement* da, const std::string& format);
  std::vector<double> Array(const tinyxml2::XMLElement* da);

  std::string path_, bytes_;
  std::string_view appended_;
  std::string encoding_ = "raw";
  size_t hs_ = 4;
  bool zlib_ = false;
};

std::string SurfaceVtu::Encoded(const tinyxml2::XMLElement* da, const std::string& format, size_t n) {
  std::string out;
  size_t bad = 0;
  if (format == "binary") {
    const char* t = da->GetText();
    if (!t || !fem::io::Base64Decode(t, n, &out, &bad)) Fail(da, "invalid base64 data");
  } else {
    int64_t off = -1;
    if (da->QueryInt64Attribute("offset", &off) != tinyxml2::XML_SUCCESS || off < 0 ||
        static_cast<size_t>(off) > appended_.size())
      Fail(da, "appended DataArray needs an 'offset' inside <AppendedData>");
    if (encoding_ == "raw") {
      out = std::string(appended_.substr(off, n));
    } else if (!fem::io::Base64Decode(appended_.substr(off), n, &out, &bad)) {
      Fail(da, "invalid base64 appended data");
    }
  }
  if (out.size() < n) Fail(da, "data truncated: " + std::to_string(out.size()) + " of " + std::to_string(n) + " bytes");
  return out;
}

std::string SurfaceVtu::Bytes(const tinyxml2::XMLElement* da, const std::string& format) {
  const size_t limit = bytes_.size() * 1100 + 4096;
  if (!zlib_) {
    const uint64_t n = Header(Encoded(da, format, hs_), 0);
    if (n > limit) Fail(da, "array header claims " + std::to_string(n) + " bytes");
    return Encoded(da, format, hs_ + n).substr(hs_);
  }
  const std::string h = Encoded(da, format, 3 * hs_);
  const uint64_t nb = Header(h, 0), block = Header(h, 1), last = Header(h, 2);
  if (nb > bytes_.size() || (nb > 0 && block == 0) || last > block) Fail(da, "bad compressed header");
  const std::string hf = Encoded(da, format, (3 + nb) * hs_);
  uint64_t csum = 0;
  for (uint64_t i = 0; i < nb; ++i) csum += Header(hf, 3 + i);
  if (csum > limit) Fail(da, "compressed block sizes exceed the file");
  const std::string p = Encoded(da, format, (3 + nb) * hs_ + csum);
  std::string out, buf;
  size_t pos = (3 + nb) * hs_;
  for (uint64_t i = 0; i < nb; ++i) {
    const uint64_t c = Header(hf, 3 + i), u = (i + 1 == nb && last != 0) ? last : block;
    if (!fem::io::ZlibDecompress(std::string_view(p).substr(pos, c), u, &buf))
      Fail(da, "zlib block " + std::to_string(i + 1) + " is corrupt");
    out += buf;
    pos += c;
  }
  return out;
}

std::vector<double> SurfaceVtu::Array(const tinyxml2::XMLElement* da) {
  const char* ty = da->Attribute("type");
  const std::string type = ty ? ty : "";
  const char* fm = da->Attribute("format");
  const std::string format = fm ? fm : "ascii";
  std::vector<double> v;
  if (format == "ascii") {
    std::istringstream in(da->GetText() ? da->GetText() : "");
    std::string tok;
    while (in >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end != tok.c_str() + tok.size()) Fail(da, "value " + std::to_string(v.size() + 1) + ": '" + tok + "' is not a number");
      v.push_back(x);
    }
    return v;
  }
  if (format != "binary" && format != "appended") Fail(da, "unknown format '" + format + "'");
  const std::string raw = Bytes(da, format);
  auto decode = [&](auto tag) {
    using T = decltype(tag);
    if (raw.size() % sizeof(T)) Fail(da, "data size is not a multiple of the type size");
    v.resize(raw.size() / sizeof(T));
    for (size_t i = 0; i < v.size(); ++i) {
      T x;
      std::memcpy(&x, raw.data() + i * sizeof(T), sizeof(T));
      v[i] = static_cast<double>(x);
    }
  };
  if (type == "Float64") decode(double{});
  else if (type == "Float32") decode(float{});
  else if (type == "Int32") decode(int32_t{});
  else if (type == "UInt32") decode(uint32_t{});
  else if (type == "Int64") decode(int64_t{});
  else if (type == "UInt64") decode(uint64_t{});
  else if (type == "UInt8") decode(uint8_t{});
  else if (type == "Int8") decode(int8_t{});
  else if (type == "Int16") decode(int16_t{});
  else if (type == "UInt16") decode(uint16_t{});
  else Fail(da, "unsupported type '" + type + "'");
  return v;
}

fem::TriSurface SurfaceVtu::Read() {
  bytes_ = ReadAll(path_, "the surface VTU");
  // Raw appended data is not XML: parse the XML before it.
  std::string xml = bytes_;
  const size_t app = bytes_.find("<AppendedData");
  if (app != std::string::npos) {
    const size_t close = bytes_.find('>', app);
    const size_t us = close == std::string::npos ? std::string::npos : bytes_.find('_', close);
    if (us == std::string::npos) throw ReportError(path_ + ": <AppendedData> without its '_' marker");
    appended_ = std::string_view(bytes_).substr(us + 1);
    const std::string tag = bytes_.substr(app, close - app);
    const size_t enc = tag.find("encoding=\"");
    if (enc != std::string::npos) encoding_ = tag.substr(enc + 10, tag.find('"', enc + 10) - enc - 10);
    if (encoding_ != "raw" && encoding_ != "base64") throw ReportError(path_ + ": <AppendedData> encoding '" + encoding_ + "'");
    xml = bytes_.substr(0, app) + "</VTKFile>";
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw ReportError(path_ + ":" + std::to_string(doc.ErrorLineNum()) + ": XML error: " + doc.ErrorStr());
  const auto* root = doc.FirstChildElement("VTKFile");
  if (!root) throw ReportError(path_ + ": no <VTKFile>");
  if (const char* bo = root->Attribute("byte_order"); bo && std::string(bo) != "LittleEndian")
    Fail(root, "only LittleEndian files are read");
  if (const char* ht = root->Attribute("header_type")) {
    if (std::string(ht) == "UInt64") hs_ = 8;
    else if (std::string(ht) != "UInt32") Fail(root, std::string("bad header_type '") + ht + "'");
  }
  if (const char* c = root->Attribute("compressor")) {
    if (std::string(c) != "vtkZLibDataCompressor") Fail(root, std::string("unsupported compressor '") + c + "'");
    zlib_ = true;
  }
  const auto* grid = root->FirstChildElement("UnstructuredGrid");
  const auto* piece = grid ? grid->FirstChildElement("Piece") : nullptr;
  if (!piece) Fail(root, "no <UnstructuredGrid><Piece>");
  const int64_t np = piece->Int64Attribute("NumberOfPoints", -1), nc = piece->Int64Attribute("NumberOfCells", -1);
  if (np < 0 || nc < 0) Fail(piece, "missing NumberOfPoints / NumberOfCells");
  const auto* pts = piece->FirstChildElement("Points");
  const auto* pda = pts ? pts->FirstChildElement("DataArray") : nullptr;
  if (!pda) Fail(piece, "no <Points><DataArray>");
  const std::vector<double> xyz = Array(pda);
  if (static_cast<int64_t>(xyz.size()) != 3 * np) Fail(pda, std::to_string(xyz.size()) + " coordinates for " + std::to_string(np) + " points");
  const auto* cells = piece->FirstChildElement("Cells");
  if (!cells) Fail(piece, "no <Cells>");
  const tinyxml2::XMLElement *conn = nullptr, *types = nullptr;
  for (const auto* da = cells->FirstChildElement("DataArray"); da; da = da->NextSiblingElement("DataArray")) {
    const char* n = da->Attribute("Name");
    if (n && std::string(n) == "connectivity") conn = da;
    if (n && std::string(n) == "types") types = da;
  }
  if (!conn || !types) Fail(cells, "needs the DataArrays connectivity and types");
  const std::vector<double> c = Array(conn), t = Array(types);
  if (static_cast<int64_t>(t.size()) != nc) Fail(types, std::to_string(t.size()) + " types for " + std::to_string(nc) + " cells");
  for (int64_t i = 0; i < nc; ++i)
    if (t[i] != 5) Fail(types, "cell " + std::to_string(i) + " (0-based) has VTK type " + std::to_string(static_cast<int>(t[i])) + "; a bone surface has triangles (5)");
  if (static_cast<int64_t>(c.size()) != 3 * nc) Fail(conn, std::to_string(c.size()) + " entries for " + std::to_string(nc) + " triangles");
  fem::TriSurface s;
  for (int64_t i = 0; i < np; ++i) s.vertices.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  for (int64_t i = 0; i < nc; ++i) {
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const double v = c[3 * i + k];
      if (!(v >= 0 && v < static_cast<double>(np))) Fail(conn, "triangle " + std::to_string(i) + " (0-based) refers to point " + std::to_string(v));
      tri[k] = static_cast<int>(v);
    }
    s.triangles.push_back(tri);
  }
  return s;
}

}  // namespace

fem::TriSurface ReadSurfaceVtu(const std::string& path) { return SurfaceVtu(path).Read(); }

// ------------------------------------------------------------------ the folder

TrialOutput ReadTrialOutput(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ReportError(dir + ": not a folder (the --out folder of `cosim trial run`)");
  TrialOutput o;
  o.dir = dir;
  auto file = [&](const std::string& name) { return (fs::path(dir) / name).string(); };
  o.summary = ReadSummary(dir);
  // The PVD: <name>.pvd by the summary, else the only .pvd in the folder.
  if (!o.summary.name.empty() && Exists(file(o.summary.name + ".pvd"))) {
    o.pvd_path = file(o.summary.name + ".pvd");
  } else {
    std::vector<std::string> pvds;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".pvd") pvds.push_back(e.path().string());
    std::sort(pvds.begin(), pvds.end());
    if (pvds.size() == 1) o.pvd_path = pvds[0];
    else if (pvds.size() > 1 && !o.dry_run())
      throw ReportError(dir + ": " + std::to_string(pvds.size()) + " .pvd files and no summary.txt naming the trial");
  }
  if (!o.summary.present && o.pvd_path.empty() && !Exists(file("muscles.csv")))
    throw ReportError(file("summary.txt") + ": missing (and no FE outputs either): not a trial output folder?");
  if (o.summary.name.empty() && !o.pvd_path.empty()) o.summary.name = fs::path(o.pvd_path).stem().string();
  auto need = [&](const std::string& name) {
    const std::string p = file(name);
    if (!Exists(p)) throw ReportError(p + ": missing (a trial output folder has it: coupling/TRIAL_FORMAT.md)");
    return p;
  };
  o.excitation = mocap::ReadSto(need("excitation.sto"));
  o.ik = mocap::ReadSto(need("ik.mot"));
  if (o.dry_run()) return o;
  o.muscles = ReadMuscles(need("muscles.csv"), &o.warnings);
  o.fibres = ReadFibreStretch(need("fiber_stretch.csv"), &o.warnings);
  o.lines = ReadLinesOfAction(need("lines_of_action.csv"), &o.warnings);
  if (o.pvd_path.empty()) {
    const std::string pvd = (o.summary.name.empty() ? std::string("<name>") : o.summary.name) + ".pvd";
    // A run killed (or failed) before its first output has no PVD yet: a page without snapshots.
    if (!o.summary.failed()) need(pvd);
    o.warnings.push_back((o.summary.name.empty() ? dir + ": no .pvd series" : file(pvd) + ": missing") +
                         " (the run stopped before its first output): no snapshots");
    return o;
  }
  o.frames = ReadPvd(o.pvd_path);
  return o;
}

}  // namespace cosim::report
