// The cosim Python module: `import cosim` (pybind11). Submodules mirror the
// libraries: cosim.mocap, cosim.multibody, cosim.emg, cosim.fem,
// cosim.experiments, cosim.coupling, cosim.sweep. numpy arrays in and out; large
// arrays view the C++ memory (read-only, kept alive by their Python owner) or own a
// moved C++ buffer. C++ errors become Python exceptions with the same message
// (file and line): cosim.Error (a RuntimeError) and its subclasses MocapError,
// ModelError, ProblemError, MeshError, SweepError; std::invalid_argument is ValueError.
#include <stdexcept>

#include "fem/io/problem_error.h"
#include "fem/mesh.h"
#include "mocap/marker_data.h"
#include "multibody/model.h"
#include "python/py_common.h"
#include "sweep/sweep_file.h"

namespace cosim::py {

Eigen::Isometry3d ToIsometry(const Eigen::Matrix4d& m, const std::string& what) {
  if (!m.allFinite()) throw std::invalid_argument(what + ": the pose has non-finite entries");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12)
    throw std::invalid_argument(what + ": the last row of a 4x4 pose must be 0 0 0 1");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-9 || R.determinant() < 0)
    throw std::invalid_argument(what + ": the upper-left 3x3 block is not a rotation (orthonormal, det 1)");
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = R;
  x.translation() = m.topRightCorner<3, 1>();
  return x;
}

}  // namespace cosim::py

PYBIND11_MODULE(cosim, m) {
  namespace py = pybind11;
  m.doc() = "cosim: hybrid multibody / finite-element musculoskeletal simulation (Python bindings)";
  m.attr("__version__") = "0.1.0";
  static py::exception<std::runtime_error> base(m, "Error", PyExc_RuntimeError);
  py::register_exception<cosim::mocap::MocapError>(m, "MocapError", base.ptr());
  py::register_exception<cosim::multibody::ModelError>(m, "ModelError", base.ptr());
  py::register_exception<cosim::fem::io::ProblemError>(m, "ProblemError", base.ptr());
  py::register_exception<cosim::fem::MeshError>(m, "MeshError", base.ptr());
  py::register_exception<cosim::sweep::SweepError>(m, "SweepError", base.ptr());

  auto mocap = m.def_submodule("mocap", "C3D, TRC and MOT/STO files (metres, seconds)");
  cosim::py::BindMocap(mocap);
  auto mb = m.def_submodule("multibody", "OpenSim/URDF skeletons: scaling, IK, bone poses (SI units)");
  cosim::py::BindMultibody(mb);
  auto emg = m.def_submodule("emg", "EMG processing to excitations, cycle detection");
  cosim::py::BindEmg(emg);
  auto fem = m.def_submodule("fem", "FE problems: read or build, run step by step, fields, reactions (mm, N, MPa, s)");
  cosim::py::BindFem(fem);
  auto ex = m.def_submodule("experiments", "the study's simple-muscle experiments and material checks");
  cosim::py::BindExperiments(ex);
  auto cp = m.def_submodule("coupling", "the co-simulation: trials, and stepping with supplied poses and activations");
  cosim::py::BindCoupling(cp);
  auto sw = m.def_submodule("sweep", "parameter sweeps (sweep/SWEEP_FORMAT.md)");
  cosim::py::BindSweep(sw);
}
