// cosim.multibody: OpenSim/URDF models, scaling, IK, bone poses (SI units).
#include <optional>

#include "multibody/ik.h"
#include "multibody/model.h"
#include "multibody/scale.h"
#include "multibody/skeleton.h"
#include "multibody/system.h"
#include "multibody/trial.h"
#include "python/py_common.h"

namespace cosim::py {

using namespace pybind11::literals;
using namespace cosim::multibody;

namespace {

mocap::MarkerTrajectories Trial(pyb::object markers, const Model& model, bool strip_prefixes,
                                std::optional<Eigen::Matrix3d> rotate) {
  mocap::MarkerTrajectories t = pyb::isinstance<pyb::str>(markers)
                                    ? LoadMarkerTrial(markers.cast<std::string>())
                                    : markers.cast<mocap::MarkerTrajectories>();
  if (rotate) RotateTrial(t, *rotate);
  if (strip_prefixes) StripLabelPrefixes(t, model);
  return t;
}

pyb::dict Poses(const std::vector<std::string>& names, const std::vector<Eigen::Isometry3d>& poses) {
  pyb::dict d;
  for (size_t i = 0; i < names.size() && i < poses.size(); ++i) d[pyb::str(names[i])] = ToMatrix(poses[i]);
  return d;
}

}  // namespace

void BindMultibody(pyb::module_& m) {
  pyb::class_<Model>(m, "Model", "a skeleton model read from .osim (OpenSim 3.x / 4.0) or .urdf")
      .def_readonly("name", &Model::name)
      .def_readonly("source_path", &Model::source_path)
      .def_readonly("ignored", &Model::ignored)
      .def_property_readonly("bodies", [](const Model& mo) {
        std::vector<std::string> n;
        for (const Body& b : mo.bodies) n.push_back(b.name);
        return n;
      })
      .def_property_readonly("markers", [](const Model& mo) {
        std::vector<std::string> n;
        for (const Marker& k : mo.markers) n.push_back(k.name);
        return n;
      })
      .def_property_readonly("coordinates", &Model::CoordinateNames)
      .def("marker_location", [](const Model& mo, const std::string& name) {
        const int k = mo.MarkerIndex(name);
        if (k < 0) throw pyb::key_error("no marker '" + name + "'");
        return std::make_pair(mo.markers[k].body, Eigen::Vector3d(mo.markers[k].location));
      }, "name"_a, "(body, location in the body frame [m])")
      .def("__repr__", [](const Model& mo) {
        return "<cosim.multibody.Model '" + mo.name + "' " + std::to_string(mo.bodies.size()) + " bodies, " +
               std::to_string(mo.markers.size()) + " markers>";
      });
  m.def("read_model", [](const std::string& path) { return ReadModel(path, false); }, "path"_a,
        "reads .osim or .urdf (by extension); what is not modelled is in Model.ignored");
  m.def("write_osim", &WriteOsim, "model"_a, "path"_a, "an OpenSim 4.0 .osim of what cosim models");
  m.def("load_markers", &LoadMarkerTrial, "path"_a, "a .trc or .c3d marker trial (metres)");

  pyb::class_<SkeletonSystem, std::shared_ptr<SkeletonSystem>>(m, "System", "the Simbody system of a model")
      .def(pyb::init([](const Model& mo) { return std::make_shared<SkeletonSystem>(mo); }), "model"_a)
      .def_property_readonly("model", &SkeletonSystem::model, pyb::return_value_policy::reference_internal)
      .def_property_readonly("coordinates", &SkeletonSystem::coordinate_names)
      .def("default_coordinates", &SkeletonSystem::DefaultCoordinates)
      .def("body_poses", [](const SkeletonSystem& s, const Eigen::VectorXd& q) {
        if (q.size() != s.NumCoordinates())
          throw std::invalid_argument("q has " + std::to_string(q.size()) + " entries, the model " +
                                      std::to_string(s.NumCoordinates()) + " coordinates");
        std::vector<std::string> names;
        for (const Body& b : s.model().bodies) names.push_back(b.name);
        return Poses(names, s.BodyPoses(q));
      }, "q"_a, "{body: 4x4 pose in ground [m]} at coordinates q [rad | m]")
      .def("marker_positions", [](const SkeletonSystem& s, const Eigen::VectorXd& q) {
        if (q.size() != s.NumCoordinates()) throw std::invalid_argument("q has the wrong size");
        return Points(s.MarkerPositions(q));
      }, "q"_a, "(markers, 3) in ground [m], Model.markers order");

  pyb::class_<IkResult>(m, "IkResult", "inverse kinematics: coordinates per frame and marker errors")
      .def_readonly("coordinates", &IkResult::coordinate_names)
      .def_readonly("markers", &IkResult::markers)
      .def_readonly("warnings", &IkResult::warnings)
      .def_property_readonly("time", [](pyb::object self) {
        const auto& r = self.cast<const IkResult&>();
        return View<double>(self, r.time.data(), {static_cast<pyb::ssize_t>(r.time.size())});
      })
      .def_property_readonly("q", [](pyb::object self) {
        const auto& r = self.cast<const IkResult&>();
        const pyb::ssize_t s = sizeof(double);
        return View<double>(self, r.q.data(), {r.q.rows(), r.q.cols()}, {s, s * r.q.rows()});
      }, "(frames, coordinates) [rad | m] (a read-only view)")
      .def_property_readonly("rms_error", [](pyb::object self) {
        const auto& r = self.cast<const IkResult&>();
        return View<double>(self, r.rms_error.data(), {static_cast<pyb::ssize_t>(r.rms_error.size())});
      }, "per frame [m]")
      .def_property_readonly("max_error", [](pyb::object self) {
        const auto& r = self.cast<const IkResult&>();
        return View<double>(self, r.max_error.data(), {static_cast<pyb::ssize_t>(r.max_error.size())});
      }, "per frame [m]")
      .def("coordinates_table", &IkResult::CoordinatesTable, "as `cosim ik` writes it (rotations in degrees)")
      .def("errors_table", &IkResult::ErrorsTable)
      .def("write_mot", [](const IkResult& r, const std::string& path) { mocap::WriteSto(path, r.CoordinatesTable()); },
           "path"_a);

  m.def("ik", [](std::shared_ptr<SkeletonSystem> sys, pyb::object markers, std::optional<std::string> setup,
                 std::optional<double> start, std::optional<double> end, std::optional<double> accuracy,
                 std::optional<double> lowpass_hz, std::map<std::string, double> weights, bool strip_prefixes,
                 std::optional<Eigen::Matrix3d> rotate) {
          IkOptions opt;
          if (setup) opt = ReadIkSetup(*setup);
          if (start) opt.start_time = *start;
          if (end) opt.end_time = *end;
          if (accuracy) opt.accuracy = *accuracy;
          if (lowpass_hz) opt.marker_lowpass_hz = *lowpass_hz;
          for (const auto& [n, w] : weights) opt.marker_weights[n] = w;
          if (opt.start_time > opt.end_time) throw std::invalid_argument("start is after end");
          const mocap::MarkerTrajectories t = Trial(markers, sys->model(), strip_prefixes, rotate);
          pyb::gil_scoped_release release;
          return SolveIk(*sys, t, opt);
        },
        "system"_a, "markers"_a, "setup"_a = pyb::none(), "start"_a = pyb::none(), "end"_a = pyb::none(),
        "accuracy"_a = pyb::none(), "lowpass_hz"_a = pyb::none(), "weights"_a = std::map<std::string, double>{},
        "strip_prefixes"_a = true, "rotate"_a = pyb::none(),
        "marker IK (as `cosim ik`): markers is a path (.trc/.c3d) or a Markers object; setup an OpenSim IK "
        "setup file; rotate a 3x3 lab -> ground rotation");

  pyb::class_<ScaleResult>(m, "ScaleResult")
      .def_readonly("model", &ScaleResult::model)
      .def_readonly("body_scale", &ScaleResult::body_scale)
      .def_readonly("static_pose", &ScaleResult::static_pose)
      .def_readonly("marker_error_before", &ScaleResult::marker_error_before)
      .def_readonly("marker_error_after", &ScaleResult::marker_error_after)
      .def_readonly("warnings", &ScaleResult::warnings)
      .def("report", &ScaleResult::ReportText);
  m.def("scale", [](const Model& model, pyb::object static_trial, std::optional<std::string> setup,
                    std::optional<double> start, std::optional<double> end, bool place_markers,
                    bool strip_prefixes, std::optional<Eigen::Matrix3d> rotate) {
          ScaleOptions opt;
          if (setup) opt = ReadScaleSetup(*setup);
          if (start) opt.start_time = *start;
          if (end) opt.end_time = *end;
          if (!place_markers) opt.place_markers = false;
          const mocap::MarkerTrajectories t = Trial(static_trial, model, strip_prefixes, rotate);
          pyb::gil_scoped_release release;
          return ScaleModel(model, t, opt);
        },
        "model"_a, "static"_a, "setup"_a = pyb::none(), "start"_a = pyb::none(), "end"_a = pyb::none(),
        "place_markers"_a = true, "strip_prefixes"_a = true, "rotate"_a = pyb::none(),
        "scales a model on a static trial (as `cosim scale`); static is a path or a Markers object");

  pyb::class_<Skeleton>(m, "Skeleton", "bone poses over time from IK (natural cubic splines of the coordinates)")
      .def(pyb::init([](std::shared_ptr<SkeletonSystem> sys, const IkResult& ik) {
             return Skeleton::FromIk(sys, ik);
           }),
           "system"_a, "ik"_a, pyb::keep_alive<1, 2>())
      .def(pyb::init([](std::shared_ptr<SkeletonSystem> sys, std::vector<double> time, const Eigen::MatrixXd& q) {
             return Skeleton(sys, std::move(time), q);
           }),
           "system"_a, "time"_a, "q"_a, pyb::keep_alive<1, 2>())
      .def_property_readonly("start_time", &Skeleton::start_time)
      .def_property_readonly("end_time", &Skeleton::end_time)
      .def_property_readonly("bodies", &Skeleton::body_names)
      .def("coordinates_at", &Skeleton::CoordinatesAt, "t"_a)
      .def("poses_at", [](const Skeleton& s, double t) { return Poses(s.body_names(), s.PosesAt(t)); }, "t"_a,
           "{body: 4x4 pose in ground [m]} at time t [s]")
      .def("pose_at", [](const Skeleton& s, double t, const std::string& body) { return ToMatrix(s.PoseAt(t, body)); },
           "t"_a, "body"_a);
}

}  // namespace cosim::py
