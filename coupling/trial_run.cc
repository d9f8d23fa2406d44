#include "coupling/trial_run.h"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "coupling/activation_excitation.h"
#include "coupling/co_simulation.h"
#include "coupling/muscle_lines.h"
#include "emg/analog_io.h"
#include "emg/cycles.h"
#include "emg/synthetic.h"
#include "fem/element.h"
#include "fem/ellipticity.h"
#include "fem/frames.h"
#include "fem/io/problem.h"
#include "mocap/sto.h"
#include "fem/io/problem_run.h"
#include "fem/io/problem_xml.h"
#include "fem/step_controller.h"
#include "multibody/ik.h"
#include "multibody/scale.h"
#include "multibody/skeleton.h"
#include "multibody/system.h"
#include "multibody/trial.h"

namespace cosim::coupling {

namespace fs = std::filesystem;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Fmt(double v, int digits = 10) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v == 0 ? 0.0 : v);
  return b;
}


// ------------------------------------------------------------- skeleton

struct PreparedSkeleton {
  std::shared_ptr<multibody::SkeletonSystem> system;
  std::unique_ptr<multibody::Skeleton> skeleton;
  multibody::IkResult ik;
  mocap::MarkerTrajectories trial;
  Eigen::VectorXd q_ref;
  // The unscaled model: the anatomy the FE model was registered to. The FE bones
  // move with its forward kinematics at the subject's joint coordinates, so the
  // joint centres stay where the FE bones articulate (the scaled model's joint
  // centres are the subject's, not the FE anatomy's).
  std::shared_ptr<multibody::SkeletonSystem> fe_system;
  std::map<std::string, Eigen::Isometry3d> X_GB_ref;  // on the unscaled skeleton at q_ref
  std::vector<std::string> notes;
};

// q_ref from the registered bone poses: IK on three virtual markers per bone
// (its origin and 50 mm along x and y) on the unscaled model.
Eigen::VectorXd CoordinatesOfPoses(multibody::Model model, const std::map<std::string, Eigen::Isometry3d>& poses,
                                   std::vector<std::string>* notes) {
  mocap::MarkerTrajectories t;
  t.rate_hz = 1;
  t.time_s = {0.0};
  t.positions.assign(1, {});
  const Eigen::Vector3d pts[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(0, 0.05, 0)};
  for (const auto& [body, X] : poses) {
    if (model.BodyIndex(body) < 0)
      throw std::runtime_error("registration: body '" + body + "' is not in the skeleton model");
    for (int k = 0; k < 3; ++k) {
      const std::string name = "__ref_" + body + "_" + std::to_string(k);
      model.markers.push_back(multibody::Marker{name, body, pts[k], true});
      t.names.push_back(name);
      t.positions[0].push_back(X * pts[k]);
    }
  }
  multibody::SkeletonSystem sys(model);
  multibody::IkOptions o;
  o.default_weight = 0;
  for (const std::string& n : t.names) o.marker_weights[n] = 1.0;
  o.accuracy = 1e-9;
  const multibody::IkResult r = multibody::SolveIk(sys, t, o);
  notes->push_back("q_ref from the registered bone poses (3 virtual markers per bone): RMS " +
                   Fmt(1e3 * r.rms_error[0], 3) + " mm, max " + Fmt(1e3 * r.max_error[0], 3) + " mm");
  return r.q.row(0).transpose();
}

// The joint coordinates of <skeleton coordinates="...">: every column a model coordinate
// (rotational ones in degrees if the file says inDegrees=yes), the others held at q_ref; with
// `offset`, the values are added to q_ref. The file must span [t0, t1]. No IK: the marker
// errors are zero.
multibody::IkResult CoordinatesFromFile(const SkeletonSpec& s, const multibody::SkeletonSystem& sys,
                                        const Eigen::VectorXd& q_ref, double t0, double t1,
                                        std::vector<std::string>* notes) {
  const mocap::Table t = mocap::ReadSto(s.coordinates);
  if (t.NumRows() < 2) throw std::runtime_error(s.coordinates + ": needs at least 2 rows of coordinates");
  std::vector<int> col_of(sys.NumCoordinates(), -1);
  std::vector<bool> rotational(sys.NumCoordinates(), true);
  for (int c = 0; c < sys.NumCoordinates(); ++c) rotational[c] = sys.coordinate(c).rotational;
  for (int j = 0; j < t.NumColumns(); ++j) {
    const int c = sys.CoordinateIndex(t.labels[j]);
    if (c < 0)
      throw std::runtime_error(s.coordinates + ": column '" + t.labels[j] + "' is not a coordinate of " + s.model);
    if (col_of[c] >= 0) throw std::runtime_error(s.coordinates + ": column '" + t.labels[j] + "' appears twice");
    col_of[c] = j;
  }
  for (int r = 1; r < t.NumRows(); ++r)
    if (!(t.time[r] > t.time[r - 1]))
      throw std::runtime_error(s.coordinates + ": time is not increasing at row " + std::to_string(r + 1) + " (t = " +
                               Fmt(t.time[r], 6) + " s)");
  if (t.time.front() > t0 + 1e-9 || t.time.back() < t1 - 1e-9)
    throw std::runtime_error(s.coordinates + ": covers " + Fmt(t.time.front(), 6) + "-" + Fmt(t.time.back(), 6) +
                             " s, the trial needs " + Fmt(t0, 6) + "-" + Fmt(t1, 6) + " s");
  multibody::IkResult r;
  r.coordinate_names = sys.coordinate_names();
  r.rotational = rotational;
  r.time = t.time;
  r.q.resize(t.NumRows(), sys.NumCoordinates());
  for (int f = 0; f < t.NumRows(); ++f)
    for (int c = 0; c < sys.NumCoordinates(); ++c) {
      if (col_of[c] < 0) {
        r.q(f, c) = q_ref(c);
        continue;
      }
      double v = t.data(f, col_of[c]);
      if (!std::isfinite(v))
        throw std::runtime_error(s.coordinates + ": " + t.labels[col_of[c]] + " is not finite at t = " + Fmt(t.time[f], 6) + " s");
      if (t.in_degrees && rotational[c]) v *= M_PI / 180.0;
      r.q(f, c) = s.coordinates_offset ? q_ref(c) + v : v;
    }
  r.rms_error.assign(t.NumRows(), 0.0);
  r.max_error.assign(t.NumRows(), 0.0);
  r.max_error_marker.assign(t.NumRows(), "");
  r.markers_observed.assign(t.NumRows(), 0);
  r.constraint_error.assign(t.NumRows(), 0.0);
  std::string given;
  for (int j = 0; j < t.NumColumns(); ++j) given += " " + t.labels[j];
  notes->push_back(s.coordinates + ": " + std::to_string(t.NumRows()) + " frames of" + given +
                   (s.coordinates_offset ? " (offsets from q_ref)" : "") + "; the other coordinates held at q_ref (no IK)");
  return r;
}

PreparedSkeleton PrepareSkeleton(const TrialSpec& spec, const Registration& reg, double t0, double t1) {
  const SkeletonSpec& s = spec.skeleton;
  PreparedSkeleton p;
  multibody::Model model = multibody::ReadModel(s.model, false);
  multibody::Model unscaled = model;
  // A marker trial in model ground with model marker names.
  auto load = [&](const std::string& path) {
    mocap::MarkerTrajectories t = multibody::LoadMarkerTrial(path);
    if (!s.rotate.isIdentity()) multibody::RotateTrial(t, s.rotate);
    for (std::string& n : t.names) {
      const auto it = s.rename.find(n);
      if (it != s.rename.end()) n = it->second;
    }
    if (s.strip_prefixes) {
      const int k = multibody::StripLabelPrefixes(t, model);
      if (k) p.notes.push_back(path + ": " + std::to_string(k) + " marker labels stripped of their prefix");
    }
    return t;
  };
  const bool markers = s.coordinates.empty();
  if (markers) p.trial = load(s.markers);
  multibody::IkOptions ik;
  ik.marker_weights = s.weights;
  ik.restrict_clamped_to_range = false;
  if (s.scale && markers) {
    multibody::ScaleOptions so;
    so.measurements = s.measurements;
    so.start_time = s.scale_start;
    so.end_time = s.scale_end;
    so.ik = ik;
    const multibody::ScaleResult sr =
        multibody::ScaleModel(model, s.scale_markers.empty() ? p.trial : load(s.scale_markers), so);
    model = sr.model;
    for (const multibody::MeasurementResult& m : sr.measurements)
      p.notes.push_back("scale '" + m.name + "': factor " + Fmt(m.factor, 4));
  }
  for (const ClusterSpec& c : markers ? s.clusters : std::vector<ClusterSpec>{}) {
    multibody::Model locked = model;
    for (const std::string& n : c.lock) {
      multibody::Coordinate* q = locked.FindCoordinate(n);
      if (!q) throw std::runtime_error(spec.source + ": cluster lock: no coordinate '" + n + "' in the model");
      q->locked = true;
    }
    const int b = model.BodyIndex(c.body);
    if (b < 0) throw std::runtime_error(spec.source + ": cluster on body '" + c.body + "': no such body");
    multibody::SkeletonSystem sys(locked);
    multibody::IkOptions o = ik;
    o.start_time = c.time - 0.5 / p.trial.rate_hz;
    o.end_time = c.time + 0.5 / p.trial.rate_hz;
    for (const std::string& m : c.markers) o.marker_weights[m] = 0.0;  // not yet on the model
    const multibody::IkResult r = multibody::SolveIk(sys, p.trial, o);
    const Eigen::Isometry3d X_GB = sys.BodyPoses(r.q.row(0).transpose())[b];
    const int f = static_cast<int>(std::lround((r.time[0] - p.trial.time_s[0]) * p.trial.rate_hz));
    for (const std::string& m : c.markers) {
      const int i = p.trial.MarkerIndex(m);
      if (i < 0) throw std::runtime_error(spec.source + ": cluster marker '" + m + "' is not in the trial");
      const Eigen::Vector3d pg = p.trial.positions[f][i];
      if (!pg.allFinite())
        throw std::runtime_error(spec.source + ": cluster marker '" + m + "' is missing at t = " + Fmt(r.time[0]) + " s");
      const int mi = model.MarkerIndex(m);
      multibody::Marker mk{m, c.body, X_GB.inverse() * pg, false};
      if (mi >= 0) model.markers[mi] = mk;
      else model.markers.push_back(mk);
    }
    p.notes.push_back("cluster " + fem::io::Trim(std::accumulate(c.markers.begin(), c.markers.end(), std::string(),
                                                                 [](std::string a, const std::string& b2) {
                                                                   return a + " " + b2;
                                                                 })) +
                      " placed on '" + c.body + "' at t = " + Fmt(r.time[0], 4) + " s (IK RMS " +
                      Fmt(1e3 * r.rms_error[0], 3) + " mm on the other markers)");
  }
  // q_ref on the unscaled model (where the bones were registered).
  bool have_q = !reg.q_ref.empty();
  p.system = std::make_shared<multibody::SkeletonSystem>(model);
  p.fe_system = std::make_shared<multibody::SkeletonSystem>(unscaled);
  if (have_q) {
    p.q_ref = p.system->DefaultCoordinates();
    for (const auto& [n, v] : reg.q_ref) {
      const int i = p.system->CoordinateIndex(n);
      if (i < 0) throw std::runtime_error(spec.frames + ": q_ref names '" + n + "', not a model coordinate");
      p.q_ref(i) = v;
    }
  } else {
    p.q_ref = CoordinatesOfPoses(unscaled, reg.X_GB_ref, &p.notes);
  }
  {
    // q_ref where it differs from the model's defaults (what a coordinates file's offsets add to).
    std::string q;
    const Eigen::VectorXd q0 = p.fe_system->DefaultCoordinates();
    for (int c = 0; c < p.fe_system->NumCoordinates(); ++c)
      if (std::abs(p.q_ref(c) - q0(c)) > 1e-12) {
        const bool rot = p.fe_system->coordinate(c).rotational;
        q += " " + p.fe_system->coordinate_names()[c] + "=" + Fmt(rot ? p.q_ref(c) * 180 / M_PI : p.q_ref(c), 4) +
             (rot ? "" : " m");
      }
    p.notes.push_back("q_ref (deg; coordinates at their defaults omitted):" + (q.empty() ? std::string(" all defaults") : q));
  }
  const std::vector<Eigen::Isometry3d> ref_poses = p.fe_system->BodyPoses(p.q_ref);
  for (const BoneSpec& b : spec.bones) {
    const int i = model.BodyIndex(b.body);
    if (i < 0) throw std::runtime_error(spec.source + ": bone '" + b.name + "': body '" + b.body + "' is not in the skeleton");
    p.X_GB_ref[b.name] = ref_poses[i];
  }
  if (!markers) {
    p.ik = CoordinatesFromFile(s, *p.system, p.q_ref, t0, t1, &p.notes);
    p.skeleton = std::make_unique<multibody::Skeleton>(multibody::Skeleton::FromIk(p.system, p.ik));
    return p;
  }
  // IK over the window (the model's own locks plus the trial's).
  multibody::Model locked = model;
  for (const std::string& n : s.lock) {
    multibody::Coordinate* q = locked.FindCoordinate(n);
    if (!q) throw std::runtime_error(spec.source + ": lock: no coordinate '" + n + "' in the model");
    q->locked = true;
    q->default_value = p.q_ref(p.system->CoordinateIndex(n));  // held where the FE model is
  }
  auto ik_sys = std::make_shared<multibody::SkeletonSystem>(locked);
  ik.start_time = t0;
  ik.end_time = t1;
  ik.marker_lowpass_hz = s.lowpass_hz;
  p.ik = multibody::SolveIk(*ik_sys, p.trial, ik);
  double rms = 0, worst = 0;
  for (size_t f = 0; f < p.ik.rms_error.size(); ++f) {
    rms += p.ik.rms_error[f] * p.ik.rms_error[f];
    worst = std::max(worst, p.ik.max_error[f]);
  }
  rms = std::sqrt(rms / std::max<size_t>(p.ik.rms_error.size(), 1));
  p.notes.push_back("IK " + std::to_string(p.ik.time.size()) + " frames, " + std::to_string(p.ik.markers.size()) +
                    " markers: RMS " + Fmt(1e3 * rms, 3) + " mm, worst " + Fmt(1e3 * worst, 3) + " mm");
  p.system = ik_sys;
  p.skeleton = std::make_unique<multibody::Skeleton>(multibody::Skeleton::FromIk(p.system, p.ik));
  return p;
}

// ---------------------------------------------------------------- cycle

struct CycleChoice {
  double start = 0, end = 0, push_end = std::nan("");
  std::vector<double> onsets;  // every cycle start found (push onsets)
  std::string how;
};

// Cycles between successive maxima of a marker coordinate (smoothed over
// 5 frames; maxima at least 0.2 s apart and above the coordinate's median).
CycleChoice MarkerCycles(const mocap::MarkerTrajectories& t, const CycleSpec& c, const std::string& source) {
  const int m = t.MarkerIndex(c.marker);
  if (m < 0) throw std::runtime_error(source + ": cycle marker '" + c.marker + "' is not in the trial");
  const int n = t.NumFrames();
  std::vector<double> y(n, std::nan(""));
  for (int f = 0; f < n; ++f) y[f] = t.positions[f][m](c.axis);
  std::vector<double> ys(n, std::nan(""));
  for (int f = 2; f + 2 < n; ++f) {
    double s = 0;
    int k = 0;
    for (int d = -2; d <= 2; ++d)
      if (std::isfinite(y[f + d])) {
        s += y[f + d];
        ++k;
      }
    if (k >= 3) ys[f] = s / k;
  }
  std::vector<double> finite;
  for (double v : ys)
    if (std::isfinite(v)) finite.push_back(v);
  if (finite.size() < 10) throw std::runtime_error(source + ": cycle marker '" + c.marker + "' is rarely observed");
  std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
  const double median = finite[finite.size() / 2];
  CycleChoice r;
  std::vector<int> minima;
  const int gap = std::max(1, static_cast<int>(0.2 * t.rate_hz));
  for (int f = 1; f + 1 < n; ++f) {
    if (!std::isfinite(ys[f]) || !std::isfinite(ys[f - 1]) || !std::isfinite(ys[f + 1])) continue;
    if (ys[f] > median && ys[f] >= ys[f - 1] && ys[f] > ys[f + 1]) {
      if (!r.onsets.empty() && t.time_s[f] - r.onsets.back() < gap / t.rate_hz) continue;
      r.onsets.push_back(t.time_s[f]);
    }
  }
  if (static_cast<int>(r.onsets.size()) < c.index + 2)
    throw std::runtime_error(source + ": " + std::to_string(r.onsets.size()) + " maxima of " + c.marker +
                             " found, cycle index " + std::to_string(c.index) + " needs " +
                             std::to_string(c.index + 2));
  r.start = r.onsets[c.index];
  r.end = r.onsets[c.index + 1];
  // Push end: the lowest point in between.
  double lo = 1e300;
  for (int f = 0; f < n; ++f)
    if (t.time_s[f] > r.start && t.time_s[f] < r.end && std::isfinite(ys[f]) && ys[f] < lo) {
      lo = ys[f];
      r.push_end = t.time_s[f];
    }
  std::ostringstream os;
  os << r.onsets.size() - 1 << " cycles between maxima of " << c.marker << " " << "xyz"[c.axis]
     << "; cycle " << c.index << ": " << Fmt(r.start, 5) << "-" << Fmt(r.end, 5) << " s, push (down to the lowest point) "
     << Fmt(100 * (r.push_end - r.start) / (r.end - r.start), 3) << " %";
  r.how = os.str();
  return r;
}

emg::CycleDetection WheelCycles(const WheelSpec& w) {
  const mocap::AnalogData a = emg::ReadAnalogFile(w.file);
  const int i = a.ChannelIndex(w.torque);
  if (i < 0)
    throw std::runtime_error(w.file + ": torque channel '" + w.torque + "' not found (" + emg::JoinNames(a.names) + ")");
  std::vector<double> t(a.samples[i].size());
  for (size_t k = 0; k < t.size(); ++k) t[k] = a.start_time_s + k / a.rate_hz;
  emg::CycleOptions o;
  o.on_threshold_nm = w.threshold;
  return emg::DetectCycles(t, a.samples[i], o);
}

// ---------------------------------------------------------------- outputs

// Throws std::runtime_error naming the file if it cannot be written whole.
void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw std::runtime_error(path + ": write failed (disk full?)");
}

struct Writers {
  std::ofstream muscles, fibres, lines, bones, paths;
  void Open(const std::string& dir, bool append, bool with_paths) {
    const auto mode = append ? std::ios::app : std::ios::trunc;
    if (with_paths) {
      paths.open(dir + "/muscle_paths.csv", mode);
      if (!paths) throw std::runtime_error(dir + ": cannot create muscle_paths.csv");
      if (!append)
        paths << "# per muscle (with <muscle paths>) and step: the FE MTU length (centroid line) and the mean "
                 "length of the skeleton model's 1D paths at the same joint coordinates [mm], each also over "
                 "its value at q_ref\n"
              << "time,muscle,mtu_length,path_length,mtu_stretch,path_stretch\n";
    }
    muscles.open(dir + "/muscles.csv", mode);
    fibres.open(dir + "/fiber_stretch.csv", mode);
    lines.open(dir + "/lines_of_action.csv", mode);
    bones.open(dir + "/bone_motions.csv", mode);
    if (!muscles || !fibres || !lines || !bones) throw std::runtime_error(dir + ": cannot create the CSV outputs");
    if (append) return;
    muscles << "# per muscle and step: activation [-], MTU length [mm] and stretch [-] (centroid line), force "
               "the MTU exerts on the humerus at its insertion [N] and its moment about the glenohumeral "
               "centre [N mm] (FE frame)\n"
            << "time,muscle,activation,mtu_length,mtu_stretch,Fx,Fy,Fz,Mx,My,Mz\n";
    fibres << "# per region and step: fibre stretch over the region's elements\n"
           << "time,region,min,p5,p50,p95,max\n";
    lines << "# per muscle, bundle (-1: the whole MTU) and step: the line of action, origin centroid first [mm]\n"
          << "time,muscle,bundle,point,x,y,z\n";
    bones << "# per bone and step: the motion from q_ref in the FE frame (rotation row-major, translation [mm])\n"
          << "time,bone,r00,r01,r02,r10,r11,r12,r20,r21,r22,tx,ty,tz\n";
    Flush();  // the headers at once: a run still positioning has well-formed, empty tables
  }
  void Flush() {
    if (paths.is_open() && !paths.flush()) throw std::runtime_error("writing muscle_paths.csv failed (disk full?)");
    muscles.flush();
    fibres.flush();
    lines.flush();
    bones.flush();
    if (!muscles || !fibres || !lines || !bones) throw std::runtime_error("writing the CSV outputs failed (disk full?)");
  }
};

}  // namespace

// ------------------------------------------------------------ registration

Registration ReadRegistration(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open the registration frames");
  Registration r;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool haveR = false, haveT = false;
  std::string line;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    const size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    auto numbers = [&](int n) {
      std::vector<double> v(n);
      for (double& x : v)
        if (!(in >> x) || !std::isfinite(x))
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": '" + key + "' needs " +
                                   std::to_string(n) + " finite numbers");
      return v;
    };
    if (key == "R") {
      const auto v = numbers(9);
      R << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
      haveR = true;
    } else if (key == "t") {
      const auto v = numbers(3);
      t = Eigen::Vector3d(v[0], v[1], v[2]);
      haveT = true;
    } else if (key == "q_ref") {
      std::string kv;
      while (in >> kv) {
        const size_t e = kv.find('=');
        if (e == std::string::npos)
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": q_ref entry '" + kv + "' is not NAME=VALUE");
        r.q_ref[kv.substr(0, e)] = std::stod(kv.substr(e + 1));
      }
    } else {
      const auto v = numbers(12);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
      X.translation() = Eigen::Vector3d(v[9], v[10], v[11]);
      if ((X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm() > 1e-4)
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": the pose of '" + key + "' is not a rotation");
      r.X_GB_ref[key] = X;
    }
  }
  if (!haveR || !haveT) throw std::runtime_error(path + ": needs the lines 'R ...' and 't ...' (X_GF)");
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6)
    throw std::runtime_error(path + ": R is not a rotation");
  r.X_GF.linear() = R;
  r.X_GF.translation() = t;
  return r;
}

// ------------------------------------------------------------------ run

TrialRunResult RunTrial(const TrialSpec& spec, const TrialRunOptions& opt, std::ostream& log) {
  const double wall0 = Now();
  TrialRunResult res;
  if (opt.out_dir.empty()) throw std::runtime_error("trial: no output folder");
  fs::create_directories(opt.out_dir);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  auto say = [&](const std::string& s) {
    if (!opt.quiet) {
      log << s << "\n";
      log.flush();
    }
  };

  // 1. FE model and registration.
  fem::io::Problem problem = fem::io::ReadProblem(spec.problem);
  problem.output.fields = spec.output.fields;
  problem.output.every = spec.output.every;
  problem.output.vtu = true;
  if (!spec.inversion_check.empty()) problem.model.tet10_vertex_check = spec.inversion_check == "vertices";
  // --no-contact: the bones' surfaces stay (they move and are written), the pairs go.
  if (opt.no_contact) problem.contact_pairs.clear();
  std::string fv_note;  // the summary names the active law's force-velocity factor
  if (spec.force_velocity) {
    int applied = 0;
    for (fem::Material& m : problem.model.materials)
      for (fem::IsochoricPart& part : m.parts)
        if (auto* a = std::get_if<fem::ActiveFiber>(&part)) a->force_velocity = *spec.force_velocity, ++applied;
    if (applied == 0)
      throw std::runtime_error(spec.source + ": <force_velocity>: the model " + spec.problem +
                               " has no active fibre part to act on");
    fv_note = "force-velocity: Hill, v_max " + Fmt(spec.force_velocity->v_max, 4) + " /s, curvature " +
              Fmt(spec.force_velocity->curvature, 4) + ", eccentric plateau " +
              Fmt(spec.force_velocity->eccentric_max, 4) + " on " + std::to_string(applied) + " active fibre part(s)";
    say(fv_note);
  }
  const Registration reg = ReadRegistration(spec.frames);
  const fem::Model& model = problem.model;
  const fem::Mesh& mesh = model.mesh;
  say(spec.problem + ": " + std::to_string(mesh.NumElements()) + " elements, " + std::to_string(mesh.NumNodes()) +
      " nodes (" + std::to_string(3 * mesh.NumNodes()) + " dofs)");

  // 2-3. Skeleton over the trial; the cycle.
  double t0 = Now();
  CycleChoice cyc;
  std::optional<emg::CycleDetection> wheel;
  if (spec.wheel) {
    wheel = WheelCycles(*spec.wheel);
    std::ostringstream os;
    os << spec.wheel->file << ": " << wheel->cycles.size() << " wheel cycles (torque " << spec.wheel->torque << " > "
       << spec.wheel->threshold << " N m)";
    if (!wheel->cycles.empty()) {
      double pf = 0, dur = 0;
      for (const auto& c : wheel->cycles) {
        pf += c.PushFraction();
        dur += c.Duration();
      }
      os << ", mean cycle " << Fmt(dur / wheel->cycles.size(), 3) << " s, push " << Fmt(100 * pf / wheel->cycles.size(), 3)
         << " % of the cycle";
    }
    say(os.str());
  }
  if (spec.cycle.source == CycleSpec::Source::kTimes) {
    cyc.start = spec.cycle.start;
    cyc.end = spec.cycle.end;
    cyc.onsets = {cyc.start, cyc.end};
    cyc.how = "cycle " + Fmt(cyc.start, 5) + "-" + Fmt(cyc.end, 5) + " s (given)";
  } else if (spec.cycle.source == CycleSpec::Source::kMarker) {
    mocap::MarkerTrajectories rotated = multibody::LoadMarkerTrial(spec.skeleton.markers);
    if (!spec.skeleton.rotate.isIdentity()) multibody::RotateTrial(rotated, spec.skeleton.rotate);
    cyc = MarkerCycles(rotated, spec.cycle, spec.source);
  } else {
    if (!wheel) throw std::runtime_error(spec.source + ": cycle source wheel needs a <wheel>");
    if (static_cast<int>(wheel->cycles.size()) <= spec.cycle.index)
      throw std::runtime_error(spec.source + ": wheel cycle " + std::to_string(spec.cycle.index) + " does not exist");
    const emg::Cycle& c = wheel->cycles[spec.cycle.index];
    cyc.start = c.Start();
    cyc.end = c.End();
    cyc.push_end = c.push.end_s;
    for (const auto& w : wheel->cycles) cyc.onsets.push_back(w.Start());
    cyc.how = "wheel cycle " + std::to_string(spec.cycle.index);
  }
  say(cyc.how);
  res.cycle_start = cyc.start;
  res.cycle_end = cyc.end;
  res.push_end = cyc.push_end;
  const double margin = 0.05;
  PreparedSkeleton sk = PrepareSkeleton(spec, reg, cyc.start - margin, cyc.end + margin);
  for (const std::string& n : sk.notes) say("skeleton: " + n);
  // The joint coordinates and marker errors of the IK, as OpenSim writes them.
  mocap::WriteSto(opt.out_dir + "/ik.mot", sk.ik.CoordinatesTable());
  mocap::WriteSto(opt.out_dir + "/ik_marker_errors.sto", sk.ik.ErrorsTable());
  res.skeleton_s += Now() - t0;

  // 4. EMG -> excitations.
  t0 = Now();
  std::string emg_file = spec.emg.file;
  std::vector<std::string> mvc_files = spec.emg.mvc;
  if (spec.emg.synthesize == "mulroy1996") {
    const std::string dir = opt.out_dir + "/emg";
    fs::create_directories(dir);
    const auto patterns = emg::Mulroy1996Patterns();
    std::vector<double> onsets = cyc.onsets;
    if (onsets.size() < 2) onsets = {cyc.start, cyc.end};
    // Over the whole recording (the marker trial, or the coordinates file).
    const std::vector<double>& rec = spec.skeleton.coordinates.empty() ? sk.trial.time_s : sk.ik.time;
    const double ts = std::min(rec.front(), onsets.front()), te = std::max(rec.back(), onsets.back());
    std::vector<std::string> notes = {"SYNTHETIC EMG (not measured): excitation patterns after Mulroy et al. 1996 "
                                      "(Arch Phys Med Rehabil 77:187), cosim emg/synthetic.h",
                                      "cycle starts (push onsets) [s]:"};
    for (double o : onsets) notes.back() += " " + Fmt(o, 6);
    for (const auto& p : patterns) notes.push_back(p.channel + ": " + p.source);
    emg_file = dir + "/synthetic_emg.csv";
    emg::WriteAnalogCsv(emg_file, emg::SynthesizeEmg(patterns, onsets, ts, te), notes);
    const std::string mvc = dir + "/synthetic_mvc.csv";
    emg::WriteAnalogCsv(mvc, emg::SynthesizeMvc(patterns), {"SYNTHETIC MVC trial: 1 s ramp, 3 s plateau at 100 % MVC"});
    mvc_files = {mvc};
    say("EMG: synthetic (Mulroy et al. 1996) written to " + emg_file + " and " + mvc);
  }
  const mocap::AnalogData emg_raw = emg::ReadAnalogFile(emg_file);
  std::vector<mocap::AnalogData> mvc;
  for (const std::string& f : mvc_files) mvc.push_back(emg::ReadAnalogFile(f));
  std::vector<emg::ChannelSpec> channels;
  for (const MuscleSpec& m : spec.emg.muscles) channels.push_back({m.name, m.channels, m.type});
  emg::ProcessOptions po;
  po.normalisation = spec.emg.normalisation;
  const emg::EnvelopeSet env = emg::ProcessEmg(emg_raw, emg_file, channels, mvc, mvc_files, po);
  std::vector<std::string> muscle_names;
  for (const MuscleSpec& m : spec.emg.muscles) muscle_names.push_back(m.name);
  std::vector<Excitation> u = ExcitationsFromEnvelopes(env, muscle_names, true);
  emg::WriteEnvelopesSto(opt.out_dir + "/excitation.sto", env,
                         spec.emg.normalisation == emg::Normalisation::kTrialPeak
                             ? "normalised by the trial's own peak (no MVC trial)"
                             : "normalised to MVC");
  res.emg_s += Now() - t0;
  say("EMG: " + std::to_string(env.names.size()) + " excitations (" + emg::JoinNames(env.names) + ")");

  if (opt.dry_run) {
    std::ostringstream s;
    s << spec.name << ": dry run (skeleton, cycle and EMG only; no FE steps)\n" << cyc.how << "\n";
    for (const std::string& n : sk.notes) s << "skeleton: " << n << "\n";
    log << s.str();
    WriteTextFile(opt.out_dir + "/summary.txt", s.str());
    res.completed = true;
    res.wall_s = Now() - wall0;
    return res;
  }

  // 5. FE session, channels, sources, loop.
  fem::io::RunOptions ro;
  ro.out_dir = opt.out_dir;
  ro.basename = spec.name;
  ro.threads = opt.threads;
  ro.quiet = true;
  ro.resume = opt.resume;
  fem::SolverOptions so = spec.solver;
  fem::io::FeSession fe(problem, ro, &so);
  std::vector<BoneChannel> bones;
  for (const BoneSpec& b : spec.bones) {
    BoneChannel ch{b.name, {}, {}};
    for (const std::string& pat : b.attachments) {
      bool any = false;
      for (size_t i = 0; i < model.rigid.size(); ++i)
        if (GlobMatch(pat, model.rigid[i].name)) {
          ch.attachments.push_back(static_cast<int>(i));
          any = true;
        }
      if (!any) throw std::runtime_error(spec.source + ": bone '" + b.name + "': no attachment matches '" + pat + "'");
    }
    for (const std::string& s : b.surfaces) {
      const int i = fe.RigidSurfaceIndex(s);
      if (i < 0) throw std::runtime_error(spec.source + ": bone '" + b.name + "': no rigid surface '" + s + "'");
      if (fe.contact()) ch.surfaces.push_back(i);
    }
    bones.push_back(ch);
  }
  std::vector<MuscleChannel> muscles;
  std::vector<MuscleLines> lines;
  std::vector<MuscleActivation> acts;
  for (size_t m = 0; m < spec.emg.muscles.size(); ++m) {
    const MuscleSpec& ms = spec.emg.muscles[m];
    MuscleChannel ch{ms.name, {}};
    for (const std::string& pat : ms.regions) {
      bool any = false;
      for (size_t r = 0; r < mesh.region_names.size(); ++r)
        if (GlobMatch(pat, mesh.region_names[r])) {
          ch.regions.push_back(static_cast<int>(r));
          any = true;
        }
      if (!any) throw std::runtime_error(spec.source + ": muscle '" + ms.name + "': no region matches '" + pat + "'");
    }
    muscles.push_back(ch);
    // The MTU: the elements connected (through shared nodes) to its belly, so that a
    // region shared by two muscles (the supraspinatus/infraspinatus fusion zone) gives
    // each MTU only its own part.
    const std::vector<int> mtu_elements = MtuElements(mesh, ms.name);
    auto set = [&](const std::string& n) {
      const auto it = mesh.node_sets.find(n);
      if (it == mesh.node_sets.end()) throw std::runtime_error(spec.problem + ": no node set '" + n + "'");
      return it->second;
    };
    lines.push_back(MakeMuscleLines(mesh, ms.name, mtu_elements, set(ms.name + "_origin"), set(ms.name + "_insertion"),
                                    spec.output.sections, spec.output.bundles));
    MuscleActivation a = spec.emg.activation;
    a.name = ms.name;
    acts.push_back(a);
  }
  // Times: positioning (bones from q_ref to the first pose, pseudo-time), then the cycle.
  const double t_cycle = cyc.start;
  const double t_pos = t_cycle - spec.cycle.positioning;
  std::vector<Excitation> u_held(u.size());
  // Positioning: the excitation ramps from zero to its value at the cycle start
  // while the bones move (a static FE step cannot take the full activation at
  // once), from the activation dynamics' resting state.
  const double t_pos_start = t_cycle - spec.cycle.positioning;
  for (size_t m = 0; m < u.size(); ++m) {
    const Excitation f = u[m];
    const double u0 = std::clamp(f(t_cycle), 0.0, 1.0);
    const double span = spec.cycle.positioning;
    u_held[m] = [f, t_cycle, t_pos_start, span, u0](double t) {
      return t >= t_cycle ? f(t) : u0 * std::clamp((t - t_pos_start) / span, 0.0, 1.0);
    };
    if (std::holds_alternative<ThelenActivation>(acts[m].model))
      acts[m].initial_state = std::get<ThelenActivation>(acts[m].model).a_min;
    else
      acts[m].initial_state = 0.0;
  }
  std::vector<Excitation> u_used = u_held;
  // Bone poses with the reference body (thorax) put back where it is at q_ref:
  // X_GB~(t) = X_GT(q_ref) X_GT(t)^-1 X_GB(t).
  const multibody::Model& skm = sk.fe_system->model();
  int thorax = -1;
  if (!spec.reference_body.empty()) {
    thorax = skm.BodyIndex(spec.reference_body);
    if (thorax < 0) throw std::runtime_error(spec.source + ": <bones relative_to>: no body '" + spec.reference_body + "'");
  }
  std::vector<int> bone_body(spec.bones.size());
  for (size_t b = 0; b < spec.bones.size(); ++b) {
    bone_body[b] = skm.BodyIndex(spec.bones[b].body);
    if (bone_body[b] < 0) throw std::runtime_error(spec.source + ": bone '" + spec.bones[b].name + "': no body '" + spec.bones[b].body + "'");
  }
  const std::vector<Eigen::Isometry3d> poses_ref = sk.fe_system->BodyPoses(sk.q_ref);
  // FE motions for skeleton coordinates q: forward kinematics, then the bones
  // relative to the reference body put back where that body is at q_ref,
  // X_GB~ = X_GT(q_ref) X_GT(q)^-1 X_GB(q).
  auto motion_of = [&](const Eigen::VectorXd& q) {
    const std::vector<Eigen::Isometry3d> X = sk.fe_system->BodyPoses(q);
    const Eigen::Isometry3d T =
        thorax < 0 ? Eigen::Isometry3d::Identity() : Eigen::Isometry3d(poses_ref[thorax] * X[thorax].inverse());
    std::vector<Eigen::Isometry3d> m(bones.size());
    for (size_t b = 0; b < bones.size(); ++b)
      m[b] = fem::ModelFrameMotion(T * X[bone_body[b]], sk.X_GB_ref.at(spec.bones[b].name), reg.X_GF);
    return m;
  };
  auto motion_at = [&](double t) { return motion_of(sk.skeleton->CoordinatesAt(t)); };
  // Positioning: the joint coordinates go linearly from q_ref to the cycle's first
  // frame, so every intermediate pose is one the skeleton can take (interpolating
  // each bone's pose on its own would move the bones relative to one another).
  const Eigen::VectorXd q_first = sk.skeleton->CoordinatesAt(t_cycle);
  // The glenohumeral centre for the moments [FE frame, mm]: given, or the origin of
  // the gh bone's body at q_ref (the Wu humerus frame sits at the joint centre).
  Eigen::Vector3d gh_centre = spec.gh_centre;
  if (!gh_centre.allFinite() && sk.X_GB_ref.count(spec.gh_bone)) {
    const Eigen::Vector3d g = sk.X_GB_ref.at(spec.gh_bone).translation();
    gh_centre = reg.X_GF.linear().transpose() * (g - reg.X_GF.translation()) / fem::kMetresPerMillimetre;
    say("glenohumeral centre: origin of '" + spec.gh_bone + "' at q_ref, (" + Fmt(gh_centre(0), 6) + ", " +
        Fmt(gh_centre(1), 6) + ", " + Fmt(gh_centre(2), 6) + ") mm in the FE frame");
  }
  const std::vector<Eigen::Isometry3d> first = motion_at(t_cycle);
  for (size_t b = 0; b < first.size(); ++b) {
    const Eigen::AngleAxisd aa(first[b].linear());
    std::string gh;
    if (gh_centre.allFinite())
      gh = ", moves the glenohumeral centre by " + Fmt((first[b] * gh_centre - gh_centre).norm(), 4) + " mm";
    say("bone '" + spec.bones[b].name + "' at the cycle start: rotation " + Fmt(aa.angle() * 180 / M_PI, 3) +
        " deg from q_ref" + gh);
  }
  const bool isometric = opt.isometric_activation.has_value();
  const bool hold_reference = isometric && opt.at_reference;
  // The skeleton's coordinates at FE time t: q_ref, the positioning ramp, then the cycle.
  auto q_at = [&](double t) -> Eigen::VectorXd {
    if (hold_reference) return sk.q_ref;
    if (isometric || t < t_cycle) {
      const double s = std::clamp((t - t_pos) / spec.cycle.positioning, 0.0, 1.0);
      return sk.q_ref + s * (q_first - sk.q_ref);
    }
    return sk.skeleton->CoordinatesAt(t);
  };
  FunctionPoses poses(static_cast<int>(bones.size()), [&](double t) { return motion_of(q_at(t)); });
  // The skeleton model's 1D muscle paths named per muscle (<muscle paths>): via-point
  // polylines on the unscaled skeleton, the one the FE bones move with.
  struct PathPoints {
    std::string name;
    std::vector<std::pair<int, Eigen::Vector3d>> points;  // (body index or -1 = ground, location [m])
  };
  std::vector<std::vector<PathPoints>> muscle_paths(spec.emg.muscles.size());
  bool any_paths = false;
  for (size_t m = 0; m < spec.emg.muscles.size(); ++m)
    for (const std::string& pn : spec.emg.muscles[m].paths) {
      PathPoints pp{pn, {}};
      for (const multibody::PathPoint& pt : skm.path_points)
        if (pt.muscle == pn) pp.points.emplace_back(skm.BodyIndex(pt.body), pt.location);
      if (pp.points.size() < 2)
        throw std::runtime_error(spec.source + ": muscle '" + spec.emg.muscles[m].name + "': path '" + pn + "' has " +
                                 std::to_string(pp.points.size()) + " path points in " + spec.skeleton.model +
                                 " (needs at least 2)");
      muscle_paths[m].push_back(std::move(pp));
      any_paths = true;
    }
  // Mean length of muscle m's paths [mm] at coordinates q.
  auto path_length = [&](size_t m, const std::vector<Eigen::Isometry3d>& X) {
    double sum = 0;
    for (const PathPoints& pp : muscle_paths[m]) {
      auto at = [&](const std::pair<int, Eigen::Vector3d>& p) {
        return Eigen::Vector3d(p.first < 0 ? p.second : Eigen::Vector3d(X[p.first] * p.second));
      };
      for (size_t k = 1; k < pp.points.size(); ++k) sum += (at(pp.points[k]) - at(pp.points[k - 1])).norm();
    }
    return sum / muscle_paths[m].size() / fem::kMetresPerMillimetre;
  };
  std::vector<double> path_ref(spec.emg.muscles.size(), 0.0);
  if (any_paths) {
    const std::vector<Eigen::Isometry3d> X = sk.fe_system->BodyPoses(sk.q_ref);
    for (size_t m = 0; m < muscle_paths.size(); ++m)
      if (!muscle_paths[m].empty()) {
        path_ref[m] = path_length(m, X);
        std::string names;
        for (const PathPoints& pp : muscle_paths[m]) names += (names.empty() ? "" : " ") + pp.name;
        say("muscle '" + spec.emg.muscles[m].name + "': skeleton path " + names + ", " + Fmt(path_ref[m], 4) +
            " mm at q_ref (muscle_paths.csv)");
      }
  }
  std::unique_ptr<CvodeActivation> cvode;
  std::unique_ptr<SuppliedActivation> supplied;
  ActivationSource* act_src = nullptr;
  if (isometric || opt.constant_activation) {
    supplied = std::make_unique<SuppliedActivation>(static_cast<int>(muscles.size()), t_pos);
    act_src = supplied.get();
  } else if (!opt.passive) {
    cvode = std::make_unique<CvodeActivation>(ActivationIntegrator(acts, u_used, t_pos));
    act_src = cvode.get();
  }
  CoSimOptions co;
  co.dt_min = so.step.dt_min;
  co.easy_iterations = so.step.easy_iterations;
  if (opt.verbose)
    co.on_attempt = [&log, &fe](const fem::StepReport& r) {
      log << "  FE t = " << Fmt(r.time, 8) << " dt = " << Fmt(r.dt, 4) << (r.converged ? " converged" : " FAILED")
          << ", " << r.iterations << " iterations, " << r.factorizations << " factorisations ("
          << (r.linear_method.empty() ? "-" : r.linear_method) << "), residual [N]:";
      for (double x : r.residual_history) log << " " << Fmt(x, 3);
      if (!r.converged) log << " (" << r.reason << ")";
      if (r.converged) {
        log << "; energy " << Fmt(r.energy, 4) << " mJ";
        if (r.stabilization_energy > 0) log << ", stabilisation dissipated " << Fmt(r.stabilization_energy, 3) << " mJ";
        // The contact pairs in touch (active points, deepest penetration).
        if (fe.contact())
          for (const fem::ContactPairReport& c : fe.contact()->PairReports())
            if (c.active_points > 0)
              log << "; " << c.name << " " << c.active_points << " points, " << Fmt(c.max_penetration, 3) << " mm";
      }
      log << "\n";
      log.flush();
    };
  fem::State initial = fem::State::Zero(model);
  initial.time = t_pos;
  CoSimulation loop(&fe.solver(), fe.contact(), bones, muscles, &poses, act_src, initial, co);

  // 6. Outputs of a converged state.
  Writers w;
  w.Open(opt.out_dir, opt.resume, any_paths);
  int gh_bone = -1;
  for (size_t b = 0; b < spec.bones.size(); ++b)
    if (spec.bones[b].name == spec.gh_bone) gh_bone = static_cast<int>(b);
  const int ne = mesh.NumElements();
  auto bone_surfaces = [&]() {
    const std::vector<Eigen::Isometry3d>& mot = loop.motions();
    std::vector<fem::TriSurface> surfaces;
    for (size_t b = 0; b < bones.size(); ++b)
      for (const std::string& name : spec.bones[b].surfaces) {
        const int i = fe.RigidSurfaceIndex(name);
        fem::TriSurface ts = fem::Transformed(problem.rigid_surfaces[i], mot[b]);
        ts.name = name;
        surfaces.push_back(std::move(ts));
      }
    return surfaces;
  };
  int last_folded = 0;
  auto write = [&](const fem::State& s, int step, bool fields) {
    const double tw = Now();
    const std::vector<Eigen::Isometry3d>& mot = loop.motions();
    fe.Write(s, step, fields, bone_surfaces());
    const double t = s.time;
    const std::vector<double>& a = loop.activation();
    const Eigen::Vector3d gh = gh_bone >= 0 && gh_centre.allFinite() ? Eigen::Vector3d(mot[gh_bone] * gh_centre)
                                                                          : Eigen::Vector3d::Zero();
    std::vector<Eigen::Isometry3d> X_paths;
    if (any_paths) X_paths = sk.fe_system->BodyPoses(q_at(t));
    for (size_t m = 0; m < muscles.size(); ++m) {
      const std::vector<Eigen::Vector3d> line = LineOfAction(mesh, lines[m], -1, s.u);
      const double L = PolylineLength(line);
      if (!muscle_paths[m].empty()) {
        const double P = path_length(m, X_paths);
        w.paths << Fmt(t) << "," << muscles[m].name << "," << Fmt(L) << "," << Fmt(P) << ","
                << Fmt(L / lines[m].reference_length) << "," << Fmt(P / path_ref[m]) << "\n";
      }
      fem::Reaction r;
      if (fe.solver().internal_force().size())
        r = fe.solver().ReactionOn(spec.emg.muscles[m].name + "_insertion", s, gh);
      // The MTU pulls the humerus with the opposite of the constraint force on it.
      w.muscles << Fmt(t) << "," << muscles[m].name << "," << Fmt(a.at(m)) << "," << Fmt(L) << ","
                << Fmt(L / lines[m].reference_length) << "," << Fmt(-r.force(0)) << "," << Fmt(-r.force(1)) << ","
                << Fmt(-r.force(2)) << "," << Fmt(-r.moment(0)) << "," << Fmt(-r.moment(1)) << ","
                << Fmt(-r.moment(2)) << "\n";
      for (int bd = -1; bd < lines[m].bundles; ++bd) {
        const std::vector<Eigen::Vector3d> l = bd < 0 ? line : LineOfAction(mesh, lines[m], bd, s.u);
        for (size_t k = 0; k < l.size(); ++k)
          w.lines << Fmt(t) << "," << muscles[m].name << "," << bd << "," << k << "," << Fmt(l[k](0)) << ","
                  << Fmt(l[k](1)) << "," << Fmt(l[k](2)) << "\n";
      }
    }
    // Fibre stretch per region.
    std::vector<double> stretch(ne);
    const std::vector<double> ea = fe.solver().AppliedElementActivation(s);
    int folded = 0;
#pragma omp parallel for schedule(static) reduction(+ : folded)
    for (int e = 0; e < ne; ++e) {
      Eigen::Vector3d X[fem::kMaxElementNodes], ue[fem::kMaxElementNodes], u0[fem::kMaxElementNodes];
      const fem::ElementInput in = fe.solver().assembler().MakeInput(e, s.u, ea[e], X, ue, fem::RateOf(s), u0);
      stretch[e] = fem::ComputeElementFields(in).fiber_stretch;
      if (!(fem::MinVertexJacobianRatio(in) > 0)) ++folded;
    }
    res.max_vertex_folded = std::max(res.max_vertex_folded, folded);
    last_folded = folded;
    for (size_t r = 0; r < mesh.region_names.size(); ++r) {
      std::vector<double> v;
      for (int e = 0; e < ne; ++e)
        if (mesh.element_region[e] == static_cast<int>(r)) v.push_back(stretch[e]);
      const Percentiles p = ComputePercentiles(v);
      w.fibres << Fmt(t) << "," << mesh.region_names[r] << "," << Fmt(p.min) << "," << Fmt(p.p5) << "," << Fmt(p.p50)
               << "," << Fmt(p.p95) << "," << Fmt(p.max) << "\n";
    }
    for (size_t b = 0; b < bones.size(); ++b) {
      const Eigen::Matrix3d& R = mot[b].linear();
      w.bones << Fmt(t) << "," << bones[b].name;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) w.bones << "," << Fmt(R(i, j));
      for (int i = 0; i < 3; ++i) w.bones << "," << Fmt(mot[b].translation()(i));
      w.bones << "\n";
    }
    w.Flush();
    res.output_s += Now() - tw;
  };

  // 7. The steps: positioning, then the cycle (or the isometric ramp and hold).
  const int n_pos = std::max(1, static_cast<int>(std::ceil(spec.cycle.positioning / spec.dt - 1e-9)));
  std::vector<double> times;
  for (int k = 1; k <= n_pos; ++k) times.push_back(t_pos + spec.cycle.positioning * k / n_pos);
  const double hold = opt.isometric_hold >= 0 ? opt.isometric_hold : spec.cycle.positioning;
  const double t_end = isometric ? t_cycle + spec.cycle.positioning + hold : cyc.end;
  const int n_cyc = std::max(1, static_cast<int>(std::ceil((t_end - t_cycle) / spec.dt - 1e-9)));
  for (int k = 1; k <= n_cyc; ++k) times.push_back(t_cycle + (t_end - t_cycle) * k / n_cyc);
  res.simulated_s = t_end - t_cycle;
  say(std::string(isometric ? "isometric activation " + Fmt(*opt.isometric_activation, 3) +
                                  (hold_reference ? " at the reference pose q_ref" : " at the cycle's first pose")
                            : opt.constant_activation ? "constant activation " + Fmt(*opt.constant_activation, 3) +
                                                            " through the motion"
                            : (opt.passive ? "passive run (activation 0)" : "active run")) +
      ": " + std::to_string(n_pos) + " positioning steps, then " + std::to_string(n_cyc) + " steps of " +
      Fmt((t_end - t_cycle) / n_cyc, 4) + " s (" + Fmt(t_cycle, 5) + "-" + Fmt(t_end, 5) + " s)");
  // Checkpoints: everything the loop carries from one step to the next (FE state,
  // bone motions, activations and their dynamics, the carried sub-step, contact
  // multipliers, the sparsity pattern, counters) and the sizes of the outputs.
  const std::string ckpt_path = opt.out_dir + "/checkpoint.bin";
  const int ckpt_every = opt.checkpoint_every >= 0 ? opt.checkpoint_every : spec.output.checkpoint;
  std::ostringstream optstr;
  optstr << "passive=" << opt.passive << " isometric="
         << (opt.isometric_activation ? Fmt(*opt.isometric_activation, 17) : std::string("none"))
         << " at_reference=" << opt.at_reference << " no_contact=" << opt.no_contact;
  if (isometric && opt.isometric_hold >= 0) optstr << " hold=" << Fmt(opt.isometric_hold, 17);
  if (opt.constant_activation) optstr << " activation=" << Fmt(*opt.constant_activation, 17);
  // A coordinates file is the motion itself: a changed one is a different trial.
  std::vector<std::string> fingerprinted = {spec.source, spec.problem};
  if (!spec.skeleton.coordinates.empty()) fingerprinted.push_back(spec.skeleton.coordinates);
  const std::string fingerprint = fem::io::FingerprintFiles(fingerprinted);
  std::vector<std::string> trial_outputs = {"muscles.csv", "fiber_stretch.csv", "lines_of_action.csv",
                                            "bone_motions.csv"};
  if (any_paths) trial_outputs.push_back("muscle_paths.csv");
  int step = 0;
  size_t i_start = 0;
  double wall_before = 0;  // a resumed run: the wall time before its checkpoint
  std::string resume_note;  // a resumed run with --allow-changes: what changed
  auto save_checkpoint = [&](size_t next) {
    const double tc = Now();
    fem::io::Checkpoint c;
    c.SetString("kind", "cosim trial");
    c.SetString("fingerprint", fingerprint);
    c.SetString("options", optstr.str());
    c.SetInt("threads", omp_get_max_threads());
    c.SetInt("next_index", static_cast<std::int64_t>(next));
    c.SetInt("steps_total", static_cast<std::int64_t>(times.size()));
    c.SetInt("step", step);
    c.SetInt("last_folded", last_folded);
    c.SetInts("counters", {res.steps, res.failed_attempts, res.iterations, res.factorizations, res.max_vertex_folded});
    c.SetDoubles("sums", {res.stabilization_energy, res.max_strain_energy, res.poses_s, res.activation_s,
                          res.assemble_s, res.factor_s, res.solve_s, res.fe_s, res.output_s,
                          wall_before + Now() - wall0});
    fem::io::SaveState(loop.state(), "state", &c);
    std::vector<double> mot;
    for (const Eigen::Isometry3d& m : loop.motions()) {
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) mot.push_back(m.linear()(r, k));
      for (int k = 0; k < 3; ++k) mot.push_back(m.translation()(k));
    }
    c.SetDoubles("motions", mot);
    c.SetDoubles("activation", loop.activation());
    c.SetDouble("next_substep", loop.next_substep());
    if (act_src) c.SetDoubles("activation_dynamics", act_src->Snapshot());
    fe.SaveSolverHistory(&c);
    fe.SaveOutputs(&c);
    fem::io::SaveFileSizes("trial_outputs", opt.out_dir, trial_outputs, &c);
    c.WriteAtomic(ckpt_path);
    // The uninterrupted run starts the next step from a new factorisation, as a resumed one must.
    fe.solver().ForgetFactorization();
    res.output_s += Now() - tc;
  };
  if (opt.resume) {
    const fem::io::Checkpoint c = fem::io::Checkpoint::Read(ckpt_path);
    auto refuse = [&](const std::string& why) {
      throw std::runtime_error(ckpt_path + ": cannot resume: " + why);
    };
    if (c.String("kind") != "cosim trial") refuse("it is a checkpoint of a '" + c.String("kind") + "' run");
    if (c.String("fingerprint") != fingerprint) {
      const std::string what = "the trial file or the FE model changed since the checkpoint was written (" +
                               spec.source + ", " + spec.problem + ")";
      if (!opt.allow_changes) refuse(what + "; --allow-changes continues with the new settings");
      resume_note = "resumed with changes: " + what;
      say("resume: " + what + ": continuing with the new settings (--allow-changes)");
    }
    if (c.String("options") != optstr.str())
      refuse("the run was started with options '" + c.String("options") + "', this one has '" + optstr.str() +
             "' (give the same --passive / --isometric / --at-reference / --no-contact)");
    if (c.Int("steps_total") != static_cast<std::int64_t>(times.size()))
      refuse("the checkpoint has " + std::to_string(c.Int("steps_total")) + " steps in all, this run " +
             std::to_string(times.size()));
    if (c.Int("threads") != omp_get_max_threads())
      say("resume: the checkpoint was written with " + std::to_string(c.Int("threads")) + " threads, this run has " +
          std::to_string(omp_get_max_threads()) + ": results agree to the solver tolerance, not bitwise");
    fe.RestoreOutputs(c);
    fem::io::TruncateToCheckpoint(c, "trial_outputs", opt.out_dir);
    fe.RestoreSolverHistory(c);
    const fem::State st = fem::io::LoadState(c, "state", model);
    const std::vector<double>& mot = c.Doubles("motions");
    if (mot.size() != 12 * bones.size()) refuse("it holds the motions of " + std::to_string(mot.size() / 12) + " bones");
    std::vector<Eigen::Isometry3d> motions(bones.size(), Eigen::Isometry3d::Identity());
    for (size_t b = 0; b < bones.size(); ++b) {
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) motions[b].linear()(r, k) = mot[12 * b + 3 * r + k];
      for (int k = 0; k < 3; ++k) motions[b].translation()(k) = mot[12 * b + 9 + k];
    }
    const std::vector<double>& act = c.Doubles("activation");
    if (act.size() != muscles.size()) refuse("it holds the activations of " + std::to_string(act.size()) + " muscles");
    loop.Reset(st, motions, act);
    loop.set_next_substep(c.Double("next_substep"));
    if (act_src) act_src->Restore(c.Doubles("activation_dynamics"));
    const std::vector<std::int64_t>& k = c.Ints("counters");
    const std::vector<double>& sums = c.Doubles("sums");
    if (k.size() != 5 || sums.size() != 10) refuse("its counters are malformed");
    res.steps = static_cast<int>(k[0]);
    res.failed_attempts = static_cast<int>(k[1]);
    res.iterations = static_cast<int>(k[2]);
    res.factorizations = static_cast<int>(k[3]);
    res.max_vertex_folded = static_cast<int>(k[4]);
    res.stabilization_energy = sums[0];
    res.max_strain_energy = sums[1];
    res.poses_s = sums[2];
    res.activation_s = sums[3];
    res.assemble_s = sums[4];
    res.factor_s = sums[5];
    res.solve_s = sums[6];
    res.fe_s = sums[7];
    res.output_s = sums[8];
    // The run's wall time: up to the checkpoint, then this process's steps (its own
    // skeleton and EMG stages, and the steps lost after the checkpoint, not counted).
    wall_before = sums[9] - (Now() - wall0);
    step = static_cast<int>(c.Int("step"));
    last_folded = static_cast<int>(c.Int("last_folded"));
    const std::int64_t next = c.Int("next_index");
    if (next < 0 || next > static_cast<std::int64_t>(times.size())) refuse("its step index is out of range");
    i_start = static_cast<size_t>(next);
    say("resumed from " + ckpt_path + " at t = " + Fmt(loop.state().time, 6) + " s (step " + std::to_string(i_start) +
        " of " + std::to_string(times.size()) + ", positioning included)");
  }
  const double run0 = Now();
  const double done0 = i_start > 0 ? std::max(0.0, (times[i_start - 1] - t_cycle) / (t_end - t_cycle)) : 0.0;
  for (size_t i = i_start; i < times.size(); ++i) {
    const double t = times[i];
    if (supplied && isometric) {
      const double a = *opt.isometric_activation;
      const double s = std::clamp((t - t_cycle) / spec.cycle.positioning, 0.0, 1.0);  // ramp after positioning
      supplied->Set(t, std::vector<double>(muscles.size(), a * s));
    } else if (supplied) {  // constant activation: ramped during the positioning, then held
      const double s = std::clamp((t - t_pos) / spec.cycle.positioning, 0.0, 1.0);
      supplied->Set(t, std::vector<double>(muscles.size(), *opt.constant_activation * s));
    }
    const CoStepReport r = loop.Advance(t);
    res.poses_s += r.poses_seconds;
    res.activation_s += r.activation_seconds;
    res.assemble_s += r.assemble_seconds;
    res.factor_s += r.factor_seconds;
    res.solve_s += r.solve_seconds;
    res.fe_s += r.fe_seconds;
    res.iterations += r.iterations;
    res.factorizations += r.factorizations;
    res.failed_attempts += r.failed_attempts;
    res.stabilization_energy += r.stabilization_energy;
    if (r.converged) res.max_strain_energy = std::max(res.max_strain_energy, r.last_fe.energy);
    if (!r.converged) {
      res.reason = "at t = " + Fmt(loop.state().time, 6) + " s: " + r.reason;
      say("FAILED " + res.reason);
      // The last converged state, for a look at what failed (fields only).
      fe.Write(loop.state(), step + 1, true, bone_surfaces());
      say("the last converged state (t = " + Fmt(loop.state().time, 6) + " s) is the last output of " + opt.out_dir + "/" + spec.name + ".pvd");
      // A stall with an indefinite tangent is often the material losing strong
      // ellipticity somewhere (a fibre past its stress peak, a matrix in
      // compression): say where, at the last converged state.
      const fem::ModelEllipticity me = fem::CheckModelEllipticity(fe.solver(), loop.state(), 60);
      res.ellipticity = "at the last converged state (t = " + Fmt(loop.state().time, 6) + " s): " + me.Describe(mesh.region_names);
      say("ellipticity " + res.ellipticity);
      break;
    }
    const bool checkpoint_now = ckpt_every > 0 && (i + 1) % static_cast<size_t>(ckpt_every) == 0 && i + 1 < times.size();
    const bool in_cycle = t > t_cycle - 1e-12;
    if (!in_cycle) {
      if (checkpoint_now) save_checkpoint(i + 1);
      continue;
    }
    const bool at_start = std::abs(t - t_cycle) < 1e-12;
    if (at_start) {
      write(loop.state(), 0, true);
      if (checkpoint_now) save_checkpoint(i + 1);
      continue;
    }
    ++step;
    const bool last = i + 1 == times.size();
    write(loop.state(), step, last || step % spec.output.every == 0);
    res.steps = step;
    if (checkpoint_now) save_checkpoint(i + 1);
    fem::io::KillPoint("step");
    if (!opt.quiet) {
      const double done = (t - t_cycle) / (t_end - t_cycle), wall = Now() - run0;
      char line[320];
      std::snprintf(line, sizeof line,
                    "step %d/%d  t = %.4f s (%.0f %%)  substeps %d, iterations %d, factorisations %d%s  elapsed %s  ETA %s\n",
                    step, n_cyc, t, 100 * done, r.substeps, r.iterations, r.factorizations,
                    last_folded ? (", " + std::to_string(last_folded) + " elements folded at a vertex").c_str() : "",
                    fem::FormatDuration(wall).c_str(),
                    fem::FormatDuration(wall * (1 - done) / std::max(done - done0, 1e-9)).c_str());
      log << line;
      log.flush();
    }
    if (opt.max_steps >= 0 && step >= opt.max_steps) break;
  }
  res.completed = res.reason.empty() && (opt.max_steps < 0 || step == n_cyc);
  res.simulated_s = std::max(0.0, loop.state().time - t_cycle);  // what was computed, not what was planned
  res.wall_s = wall_before + Now() - wall0;
  // Summary.
  std::ostringstream s;
  s << spec.name << ": " << (res.completed ? "completed" : (res.reason.empty() ? "stopped" : "FAILED " + res.reason))
    << ", " << res.steps << " steps over " << Fmt(res.simulated_s, 4) << " s simulated, " << res.failed_attempts
    << " cut-backs, " << res.iterations << " Newton iterations, " << res.factorizations << " factorisations; "
    << Fmt(res.wall_s, 4) << " s wall (skeleton " << Fmt(res.skeleton_s, 3) << ", EMG " << Fmt(res.emg_s, 3)
    << ", activation " << Fmt(res.activation_s, 3) << ", poses " << Fmt(res.poses_s, 3) << ", FE " << Fmt(res.fe_s, 4)
    << " [assembly " << Fmt(res.assemble_s, 4) << ", factorisation " << Fmt(res.factor_s, 4) << ", solves "
    << Fmt(res.solve_s, 4) << "], outputs " << Fmt(res.output_s, 3) << ")\n";
  s << cyc.how << "\n";
  {
    struct rusage ru {};
    if (getrusage(RUSAGE_SELF, &ru) == 0)  // ru_maxrss: KiB on Linux
      s << "peak memory (resident) " << Fmt(ru.ru_maxrss / 1024.0, 4) << " MiB" << (opt.resume ? " (this process, since the resume)" : "") << "\n";
  }
  if (!resume_note.empty()) s << resume_note << "\n";
  if (!res.ellipticity.empty()) s << "strong ellipticity " << res.ellipticity << "\n";
  if (!fv_note.empty()) s << fv_note << "\n";
  if (!model.tet10_vertex_check)
    s << "inversion check at the quadrature points only: at most " << res.max_vertex_folded
      << " Tet10 elements folded at a vertex in an output state\n";
  if (so.newton.stabilization_time > 0)
    s << "viscous stabilisation (tau_s = " << Fmt(so.newton.stabilization_time, 3) << " s): " << Fmt(res.stabilization_energy, 4)
      << " mJ dissipated, " << Fmt(100 * res.stabilization_energy / std::max(res.max_strain_energy, 1e-300), 3)
      << " % of the largest strain energy (" << Fmt(res.max_strain_energy, 4) << " mJ)\n";
  for (const std::string& n : sk.notes) s << "skeleton: " << n << "\n";
  s << "mesh: " << mesh.NumElements() << " elements, " << mesh.NumNodes() << " nodes, " << 3 * mesh.NumNodes()
    << " dofs; solver " << fem::Name(so.newton.method) << " + " << fem::Name(so.newton.predictor) << " predictor, "
    << fe.solver().linear().Name() << "\n";
  log << s.str();
  WriteTextFile(opt.out_dir + "/summary.txt", s.str());
  return res;
}

}  // namespace cosim::coupling
