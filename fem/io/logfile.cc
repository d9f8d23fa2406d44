#include "fem/io/logfile.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace cosim::fem::io {

const std::vector<std::string>& KnownLogVariables(LogRecord::Kind kind) {
  static const std::vector<std::string> node = {"ux", "uy", "uz", "x", "y", "z", "Rx", "Ry", "Rz"};
  static const std::vector<std::string> elem = {"sx", "sy", "sz", "sxy", "syz", "sxz", "J"};
  return kind == LogRecord::Kind::kNode ? node : elem;
}

bool IsKnownLogVariable(LogRecord::Kind kind, const std::string& name) {
  const auto& k = KnownLogVariables(kind);
  return std::find(k.begin(), k.end(), name) != k.end();
}

LogfileWriter::LogfileWriter(const std::vector<LogRecord>& records, const std::string& out_dir,
                             const std::string& main_file, std::vector<long> node_ids,
                             std::vector<long> element_ids, int num_nodes, int num_elements, bool append)
    : records_(records),
      node_ids_(std::move(node_ids)),
      element_ids_(std::move(element_ids)),
      num_nodes_(num_nodes),
      num_elements_(num_elements) {
  namespace fs = std::filesystem;
  for (const LogRecord& r : records_) {
    if (r.file.empty()) {
      if (main_stream_ < 0) {
        const std::string name = main_file.empty() ? "cosim.log" : main_file;
        Open((fs::path(out_dir) / fs::path(name).filename()).string(), append);
        main_stream_ = static_cast<int>(streams_.size()) - 1;
      }
      record_stream_.push_back(main_stream_);
    } else {
      const std::string path = (fs::path(out_dir) / fs::path(r.file).filename()).string();
      int idx = -1;
      for (size_t s = 0; s < streams_.size(); ++s)
        if (streams_[s].path == path) idx = static_cast<int>(s);
      if (idx < 0) {
        Open(path, append);
        idx = static_cast<int>(streams_.size()) - 1;
      }
      record_stream_.push_back(idx);
    }
  }
}

std::ofstream& LogfileWriter::Open(const std::string& path, bool append) {
  Stream s;
  s.path = path;
  s.out = std::make_unique<std::ofstream>(path, append ? std::ios::app : std::ios::trunc);
  if (!*s.out) throw std::runtime_error(path + ": cannot create the logfile");
  streams_.push_back(std::move(s));
  return *streams_.back().out;
}

std::vector<std::string> LogfileWriter::paths() const {
  std::vector<std::string> p;
  for (const Stream& s : streams_) p.push_back(s.path);
  return p;
}

void LogfileWriter::Write(int step, double time, const Evaluator& value) {
  char tbuf[64];
  std::snprintf(tbuf, sizeof tbuf, "%.9g", time);
  // Everything is formatted first, so a non-finite value leaves no partial record.
  std::vector<std::ostringstream> text(streams_.size());
  for (size_t r = 0; r < records_.size(); ++r) {
    const LogRecord& rec = records_[r];
    std::ostringstream& out = text[record_stream_[r]];
    const bool own = !rec.file.empty();
    std::string data_name = rec.name;
    if (data_name.empty())
      for (size_t i = 0; i < rec.data.size(); ++i) data_name += (i ? ";" : "") + rec.data[i];
    if (own) {
      out << "*Step  = " << step << "\n*Time  = " << tbuf << "\n*Data  = " << data_name << "\n";
    } else {
      out << "\nData Record #" << r + 1 << "\n"
          << "===========================================================================\n"
          << "Step = " << step << "\nTime = " << tbuf << "\nData = " << data_name << "\n";
    }
    const bool node = rec.kind == LogRecord::Kind::kNode;
    const int count = node ? num_nodes_ : num_elements_;
    const std::vector<long>& ids = node ? node_ids_ : element_ids_;
    std::vector<int> items = rec.items;
    if (items.empty()) {
      items.resize(count);
      for (int i = 0; i < count; ++i) items[i] = i;
    }
    std::ostringstream ss;
    ss.precision(12);
    for (int i : items) {
      ss << (i < static_cast<int>(ids.size()) ? ids[i] : static_cast<long>(i) + 1);
      for (const std::string& v : rec.data) {
        double x = value(rec.kind, i, v);
        if (!std::isfinite(x))
          throw std::runtime_error("logfile: non-finite value of '" + v + "' at item " +
                                   std::to_string(i + 1));
        if (x == 0) x = 0;  // no "-0"
        ss << rec.delim << x;
      }
      ss << "\n";
    }
    out << ss.str();
  }
  for (size_t i = 0; i < streams_.size(); ++i) {
    errno = 0;
    *streams_[i].out << text[i].str();
    streams_[i].out->flush();
    if (!*streams_[i].out)  // disk full, I/O error: an error, not a silently short logfile
      throw std::runtime_error(streams_[i].path + ": write failed at step " + std::to_string(step) + ": " +
                               std::strerror(errno ? errno : EIO));
  }
}

}  // namespace cosim::fem::io
