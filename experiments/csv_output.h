// The experiments' CSV outputs never hold NaN or infinity: each row is checked before it is
// written, and a non-finite value is an error naming the file, the column and the row.
#pragma once

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cosim::experiments {

// `header` is the CSV header line ("a,b,c"); `values` the row's values in column order.
inline void CheckFiniteRow(const std::string& path, const std::string& header, std::size_t row,
                           std::initializer_list<double> values) {
  std::size_t column = 0;
  for (const double v : values) {
    if (!std::isfinite(v)) {
      std::string name;
      std::istringstream h(header);
      for (std::size_t i = 0; i <= column && std::getline(h, name, ',');) ++i;
      std::ostringstream s;
      s << path << ": column '" << name << "' row " << row << " is " << v
        << "; non-finite values are not written (a bug upstream)";
      throw std::runtime_error(s.str());
    }
    ++column;
  }
}

}  // namespace cosim::experiments
