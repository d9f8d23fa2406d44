#include "cli/trial_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "multibody/trial.h"

namespace cosim::cli {

bool TrialOptions::Parse(const std::string& flag, const std::string& v) {
  if (flag == "--map") {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
      throw std::invalid_argument("--map expects TRIAL=MODEL, got '" + v + "'");
    renames.emplace_back(v.substr(0, eq), v.substr(eq + 1));
    return true;
  }
  if (flag == "--rotate") {
    double x, y, z;
    char c1, c2;
    std::istringstream is(v);
    if (!(is >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',' || !(is >> std::ws).eof() ||
        !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw std::invalid_argument("--rotate expects AX,AY,AZ in degrees, got '" + v + "'");
    rotation = Eigen::Vector3d(x, y, z) * M_PI / 180.0;
    rotate = true;
    return true;
  }
  return false;
}

void TrialOptions::Apply(mocap::MarkerTrajectories* trial) const {
  if (rotate) multibody::RotateTrial(*trial, multibody::BodyFixedXyz(rotation));
  for (const auto& [from, to] : renames) {
    const int k = trial->MarkerIndex(from);
    if (k < 0) throw std::invalid_argument("--map: trial has no marker '" + from + "'");
    trial->names[k] = to;
  }
}

}  // namespace cosim::cli
