#include "mocap/trc.h"

#include <fstream>
#include <map>
#include <sstream>

#include "mocap/file_output.h"
#include "mocap/text_util.h"

namespace cosim::mocap {
namespace {

using text::ParseDouble;
using text::Quote;
using text::Trim;

[[noreturn]] void Fail(const std::string& source, int line, const std::string& what) {
  throw MocapError("TRC " + source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  if (line.find('\t') != std::string_view::npos) return text::SplitTabs(line);
  return text::SplitWhitespace(line);
}

// File units per metre (1000 for mm); 0 if unknown. Dividing by it is exactly rounded.
double UnitsPerMetre(std::string_view units) {
  const std::string u = text::Lower(Trim(units));
  if (u == "mm" || u == "millimeters" || u == "millimetres" || u == "millimeter") return 1000.0;
  if (u == "cm" || u == "centimeters" || u == "centimetres") return 100.0;
  if (u == "m" || u == "meters" || u == "metres" || u == "meter") return 1.0;
  return 0.0;
}

}  // namespace

MarkerTrajectories ParseTrc(std::istream& in, const std::string& source) {
  std::string line;
  int line_no = 0;
  auto next_line = [&](const char* what) {
    if (!std::getline(in, line)) Fail(source, line_no + 1, std::string("file ends before ") + what);
    ++line_no;
    text::StripCr(line);
  };

  next_line("the PathFileType line");
  if (Trim(line).substr(0, 12) != "PathFileType")
    Fail(source, line_no, "first line must start with PathFileType, found " + Quote(line));

  next_line("the header keys line");
  const std::string keys_line = line;
  const std::vector<std::string_view> keys = SplitFields(keys_line);
  next_line("the header values line");
  const std::vector<std::string_view> values = SplitFields(line);
  std::map<std::string, std::string> header;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string key(Trim(keys[i]));
    if (key.empty()) continue;
    header[key] = i < values.size() ? std::string(Trim(values[i])) : std::string();
  }
  auto header_number = [&](const std::string& key) -> double {
    auto it = header.find(key);
    if (it == header.end()) Fail(source, 2, "header has no " + key + " field");
    auto v = ParseDouble(it->second);
    if (!v || !std::isfinite(*v)) Fail(source, 3, key + " is not a number: " + Quote(it->second));
    return *v;
  };

  MarkerTrajectories m;
  m.rate_hz = header.count("DataRate") ? header_number("DataRate") : header_number("CameraRate");
  if (!(m.rate_hz > 0.0)) Fail(source, 3, "DataRate must be > 0, found " + std::to_string(m.rate_hz));
  const double num_frames_d = header_number("NumFrames");
  const double num_markers_d = header_number("NumMarkers");
  if (num_frames_d < 0 || num_frames_d != std::floor(num_frames_d) || num_frames_d > 1e9)
    Fail(source, 3, "NumFrames must be a non-negative integer, found " + header["NumFrames"]);
  if (num_markers_d < 0 || num_markers_d != std::floor(num_markers_d) || num_markers_d > 1e6)
    Fail(source, 3, "NumMarkers must be a non-negative integer, found " + header["NumMarkers"]);
  const long long num_frames = static_cast<long long>(num_frames_d);
  const int num_markers = static_cast<int>(num_markers_d);
  auto units_it = header.find("Units");
  if (units_it == header.end()) Fail(source, 2, "header has no Units field");
  const double per_metre = UnitsPerMetre(units_it->second);
  if (per_metre == 0.0) Fail(source, 3, "unknown Units " + Quote(units_it->second) + " (mm, cm or m)");
  m.source_units = units_it->second;

  next_line("the marker names line");
  const int names_line = line_no;
  // Names and their tab-separated field index (a name heads its X column: field 2 + 3k).
  std::vector<std::pair<std::string, std::size_t>> named;
  {
    const std::vector<std::string_view> f = text::SplitTabs(line);
    if (f.size() < 2 || Trim(f[0]).substr(0, 5) != "Frame")
      Fail(source, line_no, "marker names line must start with Frame# and Time, found " + Quote(line));
    for (std::size_t i = 2; i < f.size(); ++i) {
      std::string_view name = Trim(f[i]);
      if (!name.empty()) named.emplace_back(std::string(name), i);
    }
  }
  const int num_names = static_cast<int>(named.size());
  if (num_names < num_markers)
    Fail(source, line_no, "NumMarkers is " + std::to_string(num_markers) + " but " + std::to_string(num_names) +
                              " marker names are given");
  for (int k = 0; k < num_markers; ++k) m.names.push_back(named[k].first);
  next_line("the X1 Y1 Z1 line");
  {
    int coords = 0;
    for (std::string_view f : SplitFields(line))
      if (!Trim(f).empty()) ++coords;
    if (coords != 3 * num_markers)
      Fail(source, line_no, "coordinate label line has " + std::to_string(coords) +
                                " labels, expected 3 * NumMarkers = " + std::to_string(3 * num_markers));
  }
  if (num_names > num_markers) {
    // More names than markers with data (Motion Analysis exports list virtual markers that
    // have no columns). Unambiguous only if the names sit in the X/Y/Z column layout, so that
    // the first NumMarkers head the data columns and the rest lie beyond the last one.
    for (int k = 0; k < num_markers; ++k)
      if (named[k].second != 2 + 3 * static_cast<std::size_t>(k))
        Fail(source, names_line,
             "NumMarkers is " + std::to_string(num_markers) + " (and line " + std::to_string(line_no) + " has " +
                 std::to_string(3 * num_markers) + " coordinate labels) but " + std::to_string(num_names) +
                 " marker names are given, and name " + Quote(named[k].first) + " is not above column X" +
                 std::to_string(k + 1) + ": cannot tell which names have data");
    std::string extra;
    for (int k = num_markers; k < num_names; ++k) extra += (extra.empty() ? "" : ", ") + named[k].first;
    m.warnings.push_back("TRC " + source + ":" + std::to_string(names_line) + ": " + std::to_string(num_names) +
                         " marker names for NumMarkers " + std::to_string(num_markers) + " (and " +
                         std::to_string(num_markers) + " markers of X/Y/Z columns): the last " +
                         std::to_string(num_names - num_markers) +
                         " have no data columns and are ignored (virtual markers?): " + extra);
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t expected_fields = 2 + 3 * static_cast<std::size_t>(num_markers);
  while (std::getline(in, line)) {
    ++line_no;
    text::StripCr(line);
    if (Trim(line).empty()) continue;
    const std::vector<std::string_view> f = SplitFields(line);
    if (f.size() < 2) Fail(source, line_no, "data row needs Frame# and Time, found " + Quote(line));
    if (!ParseDouble(f[0])) Fail(source, line_no, "field 1 (Frame#) is not a number: " + Quote(f[0]));
    auto t = ParseDouble(f[1]);
    if (!t || !std::isfinite(*t)) Fail(source, line_no, "field 2 (Time) is not a finite number: " + Quote(f[1]));
    m.time_s.push_back(*t);
    std::vector<Eigen::Vector3d> row(num_markers);
    for (int k = 0; k < num_markers; ++k) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      bool missing = false;
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = 2 + 3 * static_cast<std::size_t>(k) + c;
        if (i >= f.size() || Trim(f[i]).empty()) {
          missing = true;
          continue;
        }
        auto v = ParseDouble(f[i]);
        if (!v) Fail(source, line_no, "field " + std::to_string(i + 1) + " (marker " + m.names[k] +
                                          ") is not a number: " + Quote(f[i]));
        if (!std::isfinite(*v)) missing = true;
        p[c] = *v / per_metre;
      }
      row[k] = missing ? Eigen::Vector3d(nan, nan, nan) : p;
    }
    for (std::size_t i = expected_fields; i < f.size(); ++i)
      if (!Trim(f[i]).empty())
        Fail(source, line_no, "extra field " + std::to_string(i + 1) + " " + Quote(f[i]) +
                                  " beyond the " + std::to_string(num_markers) + " markers");
    m.positions.push_back(std::move(row));
  }
  // NumFrames is not enforced: OpenSim's own test data (abdbonepin.trc: NumFrames 3514,
  // 1991 rows) disagrees with it and OpenSim reads the rows present. A file without any
  // data row is an error.
  if (m.time_s.empty()) Fail(source, line_no, "no data rows (NumFrames is " + std::to_string(num_frames) + ")");
  if (static_cast<long long>(m.time_s.size()) != num_frames)
    m.warnings.push_back("TRC " + source + ":3: NumFrames is " + std::to_string(num_frames) + " but the file has " +
                         std::to_string(m.time_s.size()) + " data rows; the rows present are read");
  return m;
}

MarkerTrajectories ReadTrc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MocapError("TRC " + path + ": cannot open file");
  return ParseTrc(in, path);
}

void WriteTrc(const std::string& path, const MarkerTrajectories& m, const std::string& units) {
  const double per_metre = UnitsPerMetre(units);
  if (per_metre == 0.0) throw MocapError("TRC " + path + ": unknown units " + Quote(units));
  if (m.positions.size() != m.time_s.size())
    throw MocapError("TRC " + path + ": positions has " + std::to_string(m.positions.size()) +
                     " frames but time_s has " + std::to_string(m.time_s.size()));
  for (std::size_t f = 0; f < m.positions.size(); ++f)
    if (m.positions[f].size() != m.names.size())
      throw MocapError("TRC " + path + ": frame " + std::to_string(f) + " has " +
                       std::to_string(m.positions[f].size()) + " markers, expected " +
                       std::to_string(m.names.size()));
  for (const std::string& n : m.names)
    if (n.empty() || n.find_first_of("\t\r\n") != std::string::npos)
      throw MocapError("TRC " + path + ": marker name " + Quote(n) + " is empty or has a tab/newline");
  if (!(m.rate_hz > 0.0) || !std::isfinite(m.rate_hz)) throw MocapError("TRC " + path + ": rate_hz must be > 0");
  // No NaN or infinity is written: a missing marker (NaN in all three coordinates, the
  // readers' convention) is written as three empty fields; anything else non-finite is a bug.
  for (std::size_t f = 0; f < m.positions.size(); ++f) {
    if (!std::isfinite(m.time_s[f]))
      throw MocapError("TRC " + path + ": time of frame " + std::to_string(f) + " is " + text::FormatDouble(m.time_s[f]));
    for (std::size_t k = 0; k < m.names.size(); ++k) {
      const Eigen::Vector3d& p = m.positions[f][k];
      if (!p.allFinite() && !p.array().isNaN().all())
        throw MocapError("TRC " + path + ": marker " + Quote(m.names[k]) + " frame " + std::to_string(f) +
                         " has a non-finite coordinate (" + text::FormatDouble(p.x()) + " " +
                         text::FormatDouble(p.y()) + " " + text::FormatDouble(p.z()) +
                         "); only a wholly missing marker (NaN NaN NaN) is allowed, and it is written empty");
    }
  }
  WriteFileAtomically(path, "TRC", [&](std::ostream& out) {
  const std::string base = path.substr(path.find_last_of("/\\") + 1);
  const std::string rate = text::FormatDouble(m.rate_hz);
  const std::string nf = std::to_string(m.NumFrames());
  out << "PathFileType\t4\t(X/Y/Z)\t" << base << "\n";
  out << "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  out << rate << "\t" << rate << "\t" << nf << "\t" << m.NumMarkers() << "\t" << units << "\t" << rate
      << "\t1\t" << nf << "\n";
  out << "Frame#\tTime";
  for (const std::string& n : m.names) out << "\t" << n << "\t\t";
  out << "\n\t";
  for (int k = 1; k <= m.NumMarkers(); ++k) out << "\tX" << k << "\tY" << k << "\tZ" << k;
  out << "\n\n";
    for (int f = 0; f < m.NumFrames(); ++f) {
    out << (f + 1) << "\t" << text::FormatDouble(m.time_s[f]);
    for (const Eigen::Vector3d& p : m.positions[f]) {
      if (!p.allFinite()) {  // missing: empty fields (OpenSim reads them as missing)
        out << "\t\t\t";
        continue;
      }
      for (int c = 0; c < 3; ++c) out << "\t" << text::FormatDouble(p[c] * per_metre);
    }
    out << "\n";
  }
  });
}

}  // namespace cosim::mocap
