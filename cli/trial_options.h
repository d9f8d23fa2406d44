// Marker-trial options shared by `cosim ik` and `cosim scale`:
//   --map TRIAL=MODEL     use trial marker TRIAL as model marker MODEL (repeatable)
//   --rotate AX,AY,AZ     rotate the lab frame into the model frame, body-fixed X-Y-Z [deg]
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mocap/marker_data.h"

namespace cosim::cli {

struct TrialOptions {
  std::vector<std::pair<std::string, std::string>> renames;  // trial name -> model name
  bool rotate = false;
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();  // body-fixed X-Y-Z [rad]

  // Handles `flag` (with its value) if it is one of the options above and
  // returns true; false for any other flag. Throws std::invalid_argument on a
  // malformed value.
  bool Parse(const std::string& flag, const std::string& value);
  // Rotates the trial, then renames its markers. Throws std::invalid_argument
  // if a --map name is not in the trial.
  void Apply(mocap::MarkerTrajectories* trial) const;
};

}  // namespace cosim::cli
