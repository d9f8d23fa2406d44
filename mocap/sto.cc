#include "mocap/sto.h"

#include <fstream>
#include <optional>

#include "mocap/file_output.h"
#include "mocap/text_util.h"

namespace cosim::mocap {
namespace {

using text::ParseDouble;
using text::Quote;
using text::Trim;

[[noreturn]] void Fail(const std::string& source, int line, const std::string& what) {
  throw MocapError("STO/MOT " + source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

std::optional<long long> HeaderCount(const std::string& source, int line, std::string_view key,
                                     std::string_view value) {
  auto v = text::ParseInt(value);
  if (!v || *v < 0 || *v > 2000000000LL)
    Fail(source, line, std::string(key) + " must be a non-negative integer, found " + Quote(value));
  return v;
}

}  // namespace

Table ParseSto(std::istream& in, const std::string& source) {
  Table t;
  std::optional<long long> n_rows, n_cols;
  std::string line;
  int line_no = 0;
  bool ended = false;
  while (std::getline(in, line)) {
    ++line_no;
    text::StripCr(line);
    const std::string_view s = Trim(line);
    if (s == "endheader") {
      ended = true;
      break;
    }
    if (s.empty()) continue;
    std::string key, value;
    const std::size_t eq = s.find('=');
    if (eq != std::string_view::npos) {
      key = std::string(Trim(s.substr(0, eq)));
      value = std::string(Trim(s.substr(eq + 1)));
    } else {
      auto words = text::SplitWhitespace(s);
      const std::string w0 = text::Lower(words[0]);
      if (w0 == "datarows" || w0 == "datacolumns" || w0 == "range") {  // OpenSim 1.x
        key = std::string(words[0]);
        value = std::string(Trim(s.substr(words[0].size())));
      } else if (line_no == 1) {
        t.name = std::string(s);
        continue;
      } else {
        t.comments.emplace_back(s);
        continue;
      }
    }
    const std::string lk = text::Lower(key);
    if (lk == "nrows" || lk == "datarows") {
      n_rows = HeaderCount(source, line_no, key, value);
    } else if (lk == "ncolumns" || lk == "datacolumns") {
      n_cols = HeaderCount(source, line_no, key, value);
    } else if (lk == "indegrees") {
      const std::string lv = text::Lower(value);
      if (lv == "yes" || lv == "true") t.in_degrees = true;
      else if (lv == "no" || lv == "false") t.in_degrees = false;
      else Fail(source, line_no, "inDegrees must be yes or no, found " + Quote(value));
    } else {
      t.header.emplace_back(key, value);
    }
  }
  if (!ended) Fail(source, line_no, "no 'endheader' line found");

  // Column labels.
  bool have_labels = false;
  while (std::getline(in, line)) {
    ++line_no;
    text::StripCr(line);
    if (Trim(line).empty()) continue;
    std::vector<std::string_view> f =
        line.find('\t') != std::string::npos ? text::SplitTabs(line) : text::SplitWhitespace(line);
    while (!f.empty() && Trim(f.back()).empty()) f.pop_back();
    if (f.empty()) continue;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::string_view l = Trim(f[i]);
      if (l.empty()) Fail(source, line_no, "column label " + std::to_string(i + 1) + " is empty");
      if (i > 0) t.labels.emplace_back(l);
    }
    have_labels = true;
    break;
  }
  if (!have_labels) Fail(source, line_no, "no column label line after endheader");
  const std::size_t ncols = t.labels.size() + 1;
  if (n_cols && static_cast<std::size_t>(*n_cols) != ncols)
    Fail(source, line_no, "header says " + std::to_string(*n_cols) + " columns (including time) but " +
                              std::to_string(ncols) + " labels are given");

  std::vector<double> values;
  const int labels_line = line_no;
  while (std::getline(in, line)) {
    ++line_no;
    text::StripCr(line);
    if (Trim(line).empty()) continue;
    const auto f = text::SplitWhitespace(line);
    if (f.size() != ncols)
      Fail(source, line_no, "row has " + std::to_string(f.size()) + " values, expected " +
                                std::to_string(ncols) + " (labels on line " + std::to_string(labels_line) + ")");
    for (std::size_t i = 0; i < ncols; ++i) {
      auto v = ParseDouble(f[i]);
      if (!v) Fail(source, line_no, "column " + std::to_string(i + 1) + " is not a number: " + Quote(f[i]));
      if (i == 0) {
        if (!std::isfinite(*v)) Fail(source, line_no, "time is not finite: " + Quote(f[i]));
        t.time.push_back(*v);
      } else {
        values.push_back(*v);
      }
    }
  }
  if (n_rows && static_cast<std::size_t>(*n_rows) != t.time.size())
    Fail(source, line_no, "header says " + std::to_string(*n_rows) + " rows but the file has " +
                              std::to_string(t.time.size()) + " (truncated?)");
  const Eigen::Index rows = static_cast<Eigen::Index>(t.time.size());
  const Eigen::Index cols = static_cast<Eigen::Index>(t.labels.size());
  t.data = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), rows, cols);
  return t;
}

Table ReadSto(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MocapError("STO/MOT " + path + ": cannot open file");
  return ParseSto(in, path);
}

void WriteSto(const std::string& path, const Table& t) {
  auto fail = [&](const std::string& what) { throw MocapError("STO/MOT " + path + ": " + what); };
  if (t.data.rows() != static_cast<Eigen::Index>(t.time.size()))
    fail("data has " + std::to_string(t.data.rows()) + " rows but time has " + std::to_string(t.time.size()));
  if (t.data.cols() != static_cast<Eigen::Index>(t.labels.size()))
    fail("data has " + std::to_string(t.data.cols()) + " columns but there are " +
         std::to_string(t.labels.size()) + " labels");
  auto bad_text = [](const std::string& s) { return s.find_first_of("\r\n") != std::string::npos; };
  for (const std::string& l : t.labels)
    if (Trim(l).empty() || Trim(l) != l || l.find_first_of("\t\r\n") != std::string::npos)
      fail("column label " + Quote(l) + " is empty, has a tab/newline or leading/trailing blanks");
  for (const auto& [k, v] : t.header)
    if (k.empty() || k.find('=') != std::string::npos || bad_text(k) || bad_text(v))
      fail("header entry " + Quote(k) + " must be a non-empty key without '=' or newlines");
  if (bad_text(t.name) || t.name.find('=') != std::string::npos) fail("name " + Quote(t.name) + " is invalid");

  // No NaN or infinity is ever written: a non-finite value is a bug upstream.
  for (std::size_t r = 0; r < t.time.size(); ++r)
    if (!std::isfinite(t.time[r])) fail("time of row " + std::to_string(r) + " is " + text::FormatDouble(t.time[r]));
  for (Eigen::Index c = 0; c < t.data.cols(); ++c)
    for (Eigen::Index r = 0; r < t.data.rows(); ++r)
      if (!std::isfinite(t.data(r, c)))
        fail("column " + Quote(t.labels[c]) + " row " + std::to_string(r) + " (time " +
             text::FormatDouble(t.time[r]) + ") is " + text::FormatDouble(t.data(r, c)) +
             "; non-finite values are not written");
  WriteFileAtomically(path, "STO/MOT", [&](std::ostream& out) {
  out << (t.name.empty() ? std::string("table") : t.name) << "\n";
  const std::string version = t.HeaderValue("version");
  out << "version=" << (version.empty() ? std::string("1") : version) << "\n";
  out << "nRows=" << t.time.size() << "\n";
  out << "nColumns=" << t.labels.size() + 1 << "\n";
  out << "inDegrees=" << (t.in_degrees ? "yes" : "no") << "\n";
  for (const auto& [k, v] : t.header)
    if (k != "version") out << k << "=" << v << "\n";
  for (const std::string& c : t.comments)
    if (!bad_text(c) && c != "endheader") out << c << "\n";
  out << "endheader\n";
  out << "time";
  for (const std::string& l : t.labels) out << "\t" << l;
  out << "\n";
  for (Eigen::Index r = 0; r < t.data.rows(); ++r) {
    out << text::FormatDouble(t.time[r]);
    for (Eigen::Index c = 0; c < t.data.cols(); ++c) out << "\t" << text::FormatDouble(t.data(r, c));
    out << "\n";
  }
  });
}

}  // namespace cosim::mocap
