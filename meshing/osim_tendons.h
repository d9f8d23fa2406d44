// Tendon slack lengths and maximal isometric forces of the muscles in an
// OpenSim model file, read directly from the XML (the multibody reader keeps
// only the path points): the 1D models' tendon lengths that the model builder
// reports next to the FE tendon lengths it uses.
//
// Units: lengths in metres, forces in newtons (as in the file).
#pragma once

#include <map>
#include <string>

namespace cosim::meshing {

struct MuscleTendon {
  double tendon_slack_length = 0;  // [m]
  double max_isometric_force = 0;  // [N]
};

// Every element with a name attribute and a <tendon_slack_length> child.
// Throws std::runtime_error naming the file when it cannot be parsed.
std::map<std::string, MuscleTendon> ReadTendonSlackLengths(const std::string& osim);

}  // namespace cosim::meshing
