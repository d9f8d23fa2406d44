#include "emg/smartwheel.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace cosim::emg {

namespace {

std::vector<std::string> SplitSemicolon(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ';') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool ParseNumber(const std::string& s, double* v) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  if (b == std::string::npos) return false;
  const std::string t = s.substr(b, e - b + 1);
  char* end = nullptr;
  *v = std::strtod(t.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

constexpr int kMinFields = 24;

}  // namespace

bool LooksLikeSmartWheel(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) return false;  // an incomplete last line of a text prefix
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = SplitSemicolon(line);
    if (static_cast<int>(f.size()) < kMinFields) return false;
    double v;
    for (const std::string& s : f)
      if (!ParseNumber(s, &v)) return false;
    return true;
  }
  return false;
}

mocap::AnalogData ParseSmartWheelCsv(const std::string& text, const std::string& source, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw mocap::MocapError(source + ": SmartWheel rate must be > 0 Hz");
  static const struct {
    int column;
    const char* name;
    const char* unit;
  } kChannels[] = {{0, "index", ""},   {3, "angle", "deg"}, {6, "raw1", ""},   {7, "raw2", ""},
                   {8, "raw3", ""},    {9, "raw4", ""},     {10, "raw5", ""},  {11, "raw6", ""},
                   {18, "Fx", "N"},    {19, "Fy", "N"},     {20, "Fz", "N"},   {21, "Mx", "N m"},
                   {22, "My", "N m"},  {23, "Mz", "N m"}};
  mocap::AnalogData a;
  a.rate_hz = rate_hz;
  for (const auto& c : kChannels) {
    a.names.push_back(c.name);
    a.units.push_back(c.unit);
  }
  a.samples.assign(a.names.size(), {});
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  double last_index = std::nan("");
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = SplitSemicolon(line);
    if (static_cast<int>(f.size()) < kMinFields)
      throw mocap::MocapError(source + ":" + std::to_string(lineno) + ": SmartWheel row has " +
                              std::to_string(f.size()) + " fields, expected at least " +
                              std::to_string(kMinFields));
    double row[32];
    for (int k = 0; k < kMinFields; ++k)
      if (!ParseNumber(f[k], &row[k]))
        throw mocap::MocapError(source + ":" + std::to_string(lineno) + ": field " + std::to_string(k + 1) +
                                " ('" + f[k] + "') is not a finite number");
    if (std::isfinite(last_index) && row[0] != last_index + 1)
      throw mocap::MocapError(source + ":" + std::to_string(lineno) + ": sample index " +
                              std::to_string(static_cast<long>(row[0])) + " does not follow " +
                              std::to_string(static_cast<long>(last_index)) + " (missing samples?)");
    last_index = row[0];
    for (size_t c = 0; c < a.names.size(); ++c) a.samples[c].push_back(row[kChannels[c].column]);
  }
  if (a.samples[0].size() < 2) throw mocap::MocapError(source + ": fewer than 2 SmartWheel rows");
  return a;
}

mocap::AnalogData ReadSmartWheelCsv(const std::string& path, double rate_hz) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw mocap::MocapError(path + ": cannot open");
  std::ostringstream s;
  s << f.rdbuf();
  return ParseSmartWheelCsv(s.str(), path, rate_hz);
}

}  // namespace cosim::emg
