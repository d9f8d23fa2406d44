// The co-simulation trial file (<cosim_trial>): which FE model, which
// skeleton and motion capture, which EMG, which part of the trial, and the
// step and outputs. Format: coupling/TRIAL_FORMAT.md. Paths are relative to
// the file. Every error is a fem::io::ProblemError "<file>:<line>: ...".
#pragma once

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coupling/activation_dynamics.h"
#include "emg/pipeline.h"
#include "fem/active.h"
#include "fem/solver_options.h"
#include "multibody/scale.h"

namespace cosim::coupling {

struct ClusterSpec {
  std::string body;                  // model body the markers are fixed to
  std::vector<std::string> markers;  // trial marker names
  double time = 0.0;                 // frame used to place them [s]
  // Coordinates held at their defaults while placing (e.g. the scapula's AC
  // angles, when no scapula landmark observes its orientation).
  std::vector<std::string> lock;
};

struct SkeletonSpec {
  std::string model;                     // .osim / .urdf
  std::string markers;                   // .c3d / .trc ("" when `coordinates` is given)
  // Or the joint coordinates themselves (.mot/.sto, OpenSim's IK output format): no IK. Columns
  // name model coordinates (inDegrees=yes: rotational ones in degrees); the others stay at q_ref.
  // coordinates_offset: the values are offsets from q_ref instead of absolute values.
  std::string coordinates;
  bool coordinates_offset = false;
  Eigen::Matrix3d rotate = Eigen::Matrix3d::Identity();  // lab -> model ground
  std::map<std::string, std::string> rename;  // trial marker name -> model marker name
  bool strip_prefixes = true;            // "Subject:STER" -> "STER"
  bool scale = false;
  double scale_start = 0.0, scale_end = 0.0;  // static window of the trial [s]
  std::string scale_markers;             // a separate static trial ("" = the trial itself)
  std::vector<multibody::Measurement> measurements;  // empty: per body, from its markers
  std::vector<ClusterSpec> clusters;
  std::vector<std::string> lock;         // coordinates held at their defaults in IK
  std::map<std::string, double> weights;  // IK marker weights
  double lowpass_hz = 0.0;               // marker low-pass before IK (0 = off)
};

struct BoneSpec {
  std::string name;
  std::string body;                      // skeleton body
  std::vector<std::string> attachments;  // patterns ('*') over the model's <rigid> names
  std::vector<std::string> surfaces;     // rigid contact surface names
};

struct MuscleSpec {
  std::string name;
  std::vector<std::string> regions;      // patterns over region names: activated
  std::vector<std::string> channels;     // EMG channels (mean of several after normalisation)
  emg::ChannelType type = emg::ChannelType::kSurface;
  // Muscle paths of the skeleton model (OpenSim via points, e.g. "SUPSP"; several: their mean)
  // whose length is written next to the FE MTU length at every step (muscle_paths.csv).
  std::vector<std::string> paths;
};

struct EmgSpec {
  std::string file;                      // analog file (.c3d, .csv, .sto)
  std::vector<std::string> mvc;          // MVC recordings
  emg::Normalisation normalisation = emg::Normalisation::kMvc;
  std::string synthesize;                // "" or "mulroy1996": write file/mvc first
  std::vector<MuscleSpec> muscles;
  MuscleActivation activation;           // dynamics of every muscle (name set per muscle)
};

struct CycleSpec {
  // kTimes: [start, end]; kMarker: cycles between successive maxima of a
  // marker coordinate (e.g. the hand's height: push from the top), the
  // index-th one; kWheel: cycles of the wheel torque (threshold), index-th.
  enum class Source { kTimes, kMarker, kWheel };
  Source source = Source::kTimes;
  double start = 0.0, end = 0.0;         // [s]
  std::string marker;
  int axis = 1;                          // 0 x, 1 y, 2 z (model ground after rotate)
  int index = 0;
  double positioning = 0.1;              // pseudo-time to move the bones from q_ref [s]
};

struct WheelSpec {
  std::string file;                      // SmartWheel export / analog file
  std::string torque = "Mz";
  double threshold = 0.5;                // [N m]
};

struct TrialOutputSpec {
  int every = 1;                         // VTU every N steps
  std::vector<std::string> fields = {"displacement", "fiber_stretch", "fiber_stress_active",
                                     "fiber_stress_passive", "von_mises", "activation",
                                     "contact_pressure", "region"};
  int sections = 20;                     // cross-sections per line of action
  int bundles = 6;                       // fibre bundles (lines of action) per muscle
  int checkpoint = 10;                   // a checkpoint every N steps (0: none; --resume continues from it)
};

struct TrialSpec {
  std::string source;                    // the trial file
  std::string name;
  std::string problem;                   // FE model: cosim problem file
  std::string frames;                    // registration: frames.txt of cosim model build
  Eigen::Vector3d gh_centre = Eigen::Vector3d::Constant(std::nan(""));  // FE frame [mm]
  std::string gh_bone = "humerus";
  // <model><force_velocity v_max=".." curvature=".." eccentric_max=".."/>: Hill's
  // force-velocity factor on every active fibre of the model's materials
  // (the study's law has none; fem/active.h HillForceVelocity).
  std::optional<fem::HillForceVelocity> force_velocity;
  // Bone motions relative to this skeleton body (the thorax): the FE model
  // does not move with the trunk; quasi-static FE steps are invariant to a
  // rigid motion of the whole. "" = ground.
  std::string reference_body = "thorax";
  SkeletonSpec skeleton;
  std::vector<BoneSpec> bones;
  EmgSpec emg;
  CycleSpec cycle;
  std::optional<WheelSpec> wheel;
  double dt = 0.01;                      // FE step [s]
  fem::SolverOptions solver;             // <step method=... predictor=...>
  std::string inversion_check;           // <step inversion_check="vertices|quadrature">: "" = the problem's
  TrialOutputSpec output;
};

TrialSpec ReadTrialFile(const std::string& path);
TrialSpec ParseTrialFile(const std::string& text, const std::string& source, const std::string& base_dir);

// '*' matches any run of characters.
bool GlobMatch(const std::string& pattern, const std::string& name);

}  // namespace cosim::coupling
