// Command-line number parsing shared by the cosim sub-commands.
#pragma once

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace cosim::cli {

// The whole of `v` as a finite double; otherwise std::invalid_argument
// "FLAG: not a finite number: 'v'".
inline double ParseFiniteNumber(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d))
    throw std::invalid_argument(flag + ": not a finite number: '" + v + "'");
  return d;
}

}  // namespace cosim::cli
