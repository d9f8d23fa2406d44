// cosim.mocap: marker trajectories, analog data, C3D, TRC, MOT/STO.
#include <cmath>
#include <limits>

#include "mocap/c3d.h"
#include "mocap/sto.h"
#include "mocap/trc.h"
#include "python/py_common.h"

namespace cosim::py {

using namespace pybind11::literals;
using mocap::AnalogData;
using mocap::MarkerTrajectories;

namespace {

pyb::array_t<double> MarkerPositions(const MarkerTrajectories& t) {
  const pyb::ssize_t nf = t.NumFrames(), nm = t.NumMarkers();
  std::vector<double> v(static_cast<size_t>(nf * nm * 3));
  for (pyb::ssize_t f = 0; f < nf; ++f)
    for (pyb::ssize_t k = 0; k < nm; ++k)
      for (int c = 0; c < 3; ++c) v[(f * nm + k) * 3 + c] = t.positions[f][k][c];
  return Own(std::move(v), {nf, nm, 3});
}

pyb::array_t<double> Samples(const AnalogData& a) {
  const pyb::ssize_t nc = a.NumChannels();
  const pyb::ssize_t ns = nc ? static_cast<pyb::ssize_t>(a.samples[0].size()) : 0;
  std::vector<double> v(static_cast<size_t>(nc * ns));
  for (pyb::ssize_t c = 0; c < nc; ++c) std::copy(a.samples[c].begin(), a.samples[c].end(), v.begin() + c * ns);
  return Own(std::move(v), {nc, ns});
}

MarkerTrajectories MakeMarkers(const std::vector<std::string>& names, const std::vector<double>& time,
                               pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast> pos,
                               double rate_hz) {
  if (pos.ndim() != 3 || pos.shape(2) != 3 || pos.shape(0) != static_cast<pyb::ssize_t>(time.size()) ||
      pos.shape(1) != static_cast<pyb::ssize_t>(names.size()))
    throw std::invalid_argument("positions must be an array (frames, markers, 3) matching time and names");
  MarkerTrajectories t;
  t.names = names;
  t.time_s = time;
  t.rate_hz = rate_hz;
  auto p = pos.unchecked<3>();
  t.positions.resize(time.size());
  for (size_t f = 0; f < time.size(); ++f) {
    t.positions[f].resize(names.size());
    for (size_t k = 0; k < names.size(); ++k) t.positions[f][k] = {p(f, k, 0), p(f, k, 1), p(f, k, 2)};
  }
  return t;
}

}  // namespace

void BindMocap(pyb::module_& m) {
  pyb::class_<MarkerTrajectories>(m, "Markers", "marker trajectories [m] (NaN where missing)")
      .def(pyb::init(&MakeMarkers), "names"_a, "time"_a, "positions"_a, "rate_hz"_a)
      .def_readonly("rate_hz", &MarkerTrajectories::rate_hz)
      .def_readonly("names", &MarkerTrajectories::names)
      .def_readonly("source_units", &MarkerTrajectories::source_units)
      .def_readonly("warnings", &MarkerTrajectories::warnings)
      .def_property_readonly("time", [](pyb::object self) {
        const auto& t = self.cast<const MarkerTrajectories&>();
        return View<double>(self, t.time_s.data(), {t.NumFrames()});
      }, "frame times [s] (a read-only view)")
      .def_property_readonly("positions", &MarkerPositions, "(frames, markers, 3) [m]")
      .def("marker", [](const MarkerTrajectories& t, const std::string& name) {
        const int k = t.MarkerIndex(name);
        if (k < 0) throw pyb::key_error("no marker '" + name + "'");
        std::vector<Eigen::Vector3d> p(t.NumFrames());
        for (int f = 0; f < t.NumFrames(); ++f) p[f] = t.positions[f][k];
        return Points(p);
      }, "name"_a, "(frames, 3) positions of one marker [m]")
      .def_property_readonly("num_frames", &MarkerTrajectories::NumFrames)
      .def("__repr__", [](const MarkerTrajectories& t) {
        return "<cosim.mocap.Markers " + std::to_string(t.NumMarkers()) + " markers, " +
               std::to_string(t.NumFrames()) + " frames>";
      });

  pyb::class_<AnalogData>(m, "Analog", "analog channels in physical units")
      .def_readonly("rate_hz", &AnalogData::rate_hz)
      .def_readonly("start_time", &AnalogData::start_time_s)
      .def_readonly("names", &AnalogData::names)
      .def_readonly("units", &AnalogData::units)
      .def_readonly("warnings", &AnalogData::warnings)
      .def_property_readonly("samples", &Samples, "(channels, samples)")
      .def_property_readonly("time", [](const AnalogData& a) {
        const size_t n = a.samples.empty() ? 0 : a.samples[0].size();
        std::vector<double> t(n);
        for (size_t i = 0; i < n; ++i) t[i] = a.start_time_s + static_cast<double>(i) / a.rate_hz;
        return Own(std::move(t));
      })
      .def("channel", [](pyb::object self, const std::string& name) {
        const auto& a = self.cast<const AnalogData&>();
        const int c = a.ChannelIndex(name);
        if (c < 0) throw pyb::key_error("no analog channel '" + name + "'");
        return View<double>(self, a.samples[c].data(), {static_cast<pyb::ssize_t>(a.samples[c].size())});
      }, "name"_a, "one channel (a read-only view)")
      .def("__repr__", [](const AnalogData& a) {
        return "<cosim.mocap.Analog " + std::to_string(a.NumChannels()) + " channels at " +
               std::to_string(a.rate_hz) + " Hz>";
      });

  pyb::class_<mocap::C3dFile>(m, "C3d", "a C3D file: markers, analog channels, parameters")
      .def_readonly("markers", &mocap::C3dFile::markers)
      .def_readonly("analog", &mocap::C3dFile::analog)
      .def_readonly("first_frame", &mocap::C3dFile::first_frame)
      .def_readonly("last_frame", &mocap::C3dFile::last_frame)
      .def_readonly("warnings", &mocap::C3dFile::warnings)
      .def("parameter", [](const mocap::C3dFile& f, const std::string& name) -> pyb::object {
        const mocap::C3dParameter& p = f.Parameter(name);
        if (!p.strings.empty()) return pyb::cast(p.strings);
        if (!p.floats.empty()) return pyb::cast(std::vector<double>(p.floats.begin(), p.floats.end()));
        return pyb::cast(p.ints);
      }, "group_colon_name"_a, "a parameter's values, e.g. parameter('POINT:RATE')")
      .def_property_readonly("parameter_names", [](const mocap::C3dFile& f) {
        std::vector<std::string> n;
        for (const auto& p : f.parameters) n.push_back(p.group + ":" + p.name);
        return n;
      });

  pyb::class_<mocap::Table>(m, "Table", "an OpenSim MOT/STO table (rows = times)")
      .def(pyb::init([](std::vector<std::string> labels, std::vector<double> time, Eigen::MatrixXd data,
                        bool in_degrees, std::string name) {
             mocap::Table t;
             t.labels = std::move(labels);
             t.time = std::move(time);
             t.data = std::move(data);
             t.in_degrees = in_degrees;
             t.name = std::move(name);
             return t;
           }),
           "labels"_a, "time"_a, "data"_a, "in_degrees"_a = false, "name"_a = "")
      .def_readonly("name", &mocap::Table::name)
      .def_readonly("labels", &mocap::Table::labels)
      .def_readonly("in_degrees", &mocap::Table::in_degrees)
      .def_readonly("comments", &mocap::Table::comments)
      .def_property_readonly("header", [](const mocap::Table& t) {
        pyb::dict d;
        for (const auto& [k, v] : t.header) d[pyb::str(k)] = v;
        return d;
      })
      .def_property_readonly("time", [](pyb::object self) {
        const auto& t = self.cast<const mocap::Table&>();
        return View<double>(self, t.time.data(), {t.NumRows()});
      }, "times [s] (a read-only view)")
      .def_property_readonly("data", [](pyb::object self) {
        const auto& t = self.cast<const mocap::Table&>();
        const pyb::ssize_t s = sizeof(double);
        return View<double>(self, t.data.data(), {t.data.rows(), t.data.cols()}, {s, s * t.data.rows()});
      }, "(rows, columns) values (a read-only view of the table's memory)")
      .def("column", [](pyb::object self, const std::string& label) {
        const auto& t = self.cast<const mocap::Table&>();
        const int c = t.ColumnIndex(label);
        if (c < 0) throw pyb::key_error("no column '" + label + "'");
        return View<double>(self, t.data.data() + static_cast<size_t>(c) * t.data.rows(), {t.data.rows()});
      }, "label"_a, "one column (a read-only view)")
      .def("__repr__", [](const mocap::Table& t) {
        return "<cosim.mocap.Table '" + t.name + "' " + std::to_string(t.NumRows()) + " rows x " +
               std::to_string(t.NumColumns()) + " columns>";
      });

  m.def("read_trc", &mocap::ReadTrc, "path"_a, "a TRC marker file (positions in metres)");
  m.def("read_c3d", &mocap::ReadC3d, "path"_a, "a C3D file");
  m.def("read_sto", &mocap::ReadSto, "path"_a, "an OpenSim .mot or .sto file");
  m.def("write_sto", &mocap::WriteSto, "path"_a, "table"_a, "an OpenSim storage file (atomic)");
  m.def("write_trc", &mocap::WriteTrc, "path"_a, "markers"_a, "units"_a = "mm", "a TRC file (atomic)");
}

}  // namespace cosim::py
