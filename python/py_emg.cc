// cosim.emg: EMG channels to excitations (the study's chain), cycle detection.
#include "emg/analog_io.h"
#include "emg/cycles.h"
#include "emg/emg_job.h"
#include "emg/pipeline.h"
#include "emg/processing.h"
#include "python/py_common.h"

namespace cosim::py {

using namespace pybind11::literals;

namespace {

mocap::AnalogData Analog(pyb::object a) {
  if (pyb::isinstance<pyb::str>(a)) return emg::ReadAnalogFile(a.cast<std::string>());
  return a.cast<mocap::AnalogData>();
}

std::string Source(pyb::object a) { return pyb::isinstance<pyb::str>(a) ? a.cast<std::string>() : "<Analog>"; }

}  // namespace

void BindEmg(pyb::module_& m) {
  m.def("read_analog", &emg::ReadAnalogFile, "path"_a, "analog channels of a .c3d, .csv/.txt or .sto/.mot file");
  m.def("analog", [](std::vector<double> time, std::map<std::string, std::vector<double>> channels) {
          std::vector<std::string> names;
          std::vector<std::vector<double>> samples;
          for (auto& [n, v] : channels) {
            names.push_back(n);
            samples.push_back(std::move(v));
          }
          return emg::AnalogFromTable(time, names, std::move(samples), "<python>");
        },
        "time"_a, "channels"_a, "analog data from a time array and {name: samples} (uniform sampling checked)");

  pyb::class_<emg::EnvelopeSet>(m, "Envelopes", "processed EMG: one envelope per output channel")
      .def_readonly("rate_hz", &emg::EnvelopeSet::rate_hz)
      .def_readonly("start_time", &emg::EnvelopeSet::start_s)
      .def_readonly("names", &emg::EnvelopeSet::names)
      .def_readonly("source_names", &emg::EnvelopeSet::source_names)
      .def_readonly("source_normalisers", &emg::EnvelopeSet::source_normalisers)
      .def_property_readonly("time", [](const emg::EnvelopeSet& e) { return Own(e.Times()); })
      .def_property_readonly("values", [](const emg::EnvelopeSet& e) {
        const pyb::ssize_t nc = static_cast<pyb::ssize_t>(e.values.size());
        const pyb::ssize_t ns = nc ? static_cast<pyb::ssize_t>(e.values[0].size()) : 0;
        std::vector<double> v(static_cast<size_t>(nc * ns));
        for (pyb::ssize_t c = 0; c < nc; ++c) std::copy(e.values[c].begin(), e.values[c].end(), v.begin() + c * ns);
        return Own(std::move(v), {nc, ns});
      }, "(channels, samples)")
      .def("channel", [](pyb::object self, const std::string& name) {
        const auto& e = self.cast<const emg::EnvelopeSet&>();
        for (size_t c = 0; c < e.names.size(); ++c)
          if (e.names[c] == name)
            return View<double>(self, e.values[c].data(), {static_cast<pyb::ssize_t>(e.values[c].size())});
        throw pyb::key_error("no envelope '" + name + "'");
      }, "name"_a, "one envelope (a read-only view)")
      .def("table", [](const emg::EnvelopeSet& e, const std::string& d) { return emg::EnvelopesToTable(e, d); },
           "description"_a = "EMG envelopes")
      .def("resample", [](const emg::EnvelopeSet& e, double rate_hz) {
        if (!(rate_hz > 0)) throw std::invalid_argument("rate_hz must be > 0");
        emg::EnvelopeSet r = e;  // as `cosim emg process --out-rate`: a uniform grid inside the record
        const auto t = e.Times();
        std::vector<double> grid;
        for (long k = 0;; ++k) {
          const double tk = e.start_s + static_cast<double>(k) / rate_hz;
          if (tk > t.back() + 1e-12) break;
          grid.push_back(tk);
        }
        for (auto& v : r.values) v = emg::ResampleLinear(v, e.rate_hz, e.start_s, grid);
        r.rate_hz = rate_hz;
        return r;
      }, "rate_hz"_a);

  m.def("process",
        [](pyb::object trial, std::vector<std::string> channels, std::map<std::string, std::vector<std::string>> combine,
           std::string type, std::map<std::string, std::string> types, std::vector<pyb::object> mvc,
           std::optional<std::string> normalise, std::optional<std::pair<double, double>> band,
           std::optional<double> envelope_hz, double mvc_window, std::string nyquist) {
          const mocap::AnalogData a = Analog(trial);
          std::vector<emg::ChannelSpec> specs;
          const emg::ChannelType t0 = emg::ParseChannelType(type);
          auto type_of = [&](const std::string& n) {
            auto it = types.find(n);
            return it == types.end() ? t0 : emg::ParseChannelType(it->second);
          };
          for (const std::string& c : channels) specs.push_back({c, {c}, type_of(c)});
          for (const auto& [name, sources] : combine) specs.push_back({name, sources, type_of(name)});
          if (specs.empty()) throw std::invalid_argument("no channels: give channels=[...] or combine={name: [...]}");
          std::vector<mocap::AnalogData> mv;
          std::vector<std::string> mv_names;
          for (const pyb::object& o : mvc) {
            mv.push_back(Analog(o));
            mv_names.push_back(Source(o));
          }
          emg::ProcessOptions o;
          o.normalisation = normalise ? emg::ParseNormalisation(*normalise)
                                      : (mv.empty() ? emg::Normalisation::kNone : emg::Normalisation::kMvc);
          if (band) o.band_low_hz = band->first, o.band_high_hz = band->second;
          if (envelope_hz) o.envelope_cutoff_hz = *envelope_hz;
          o.mvc_window_s = mvc_window;
          o.nyquist = emg::ParseNyquist(nyquist);
          pyb::gil_scoped_release release;
          return emg::ProcessEmg(a, Source(trial), specs, mv, mv_names, o);
        },
        "trial"_a, "channels"_a = std::vector<std::string>{},
        "combine"_a = std::map<std::string, std::vector<std::string>>{}, "type"_a = "surface",
        "types"_a = std::map<std::string, std::string>{}, "mvc"_a = std::vector<pyb::object>{},
        "normalise"_a = pyb::none(), "band"_a = pyb::none(), "envelope_hz"_a = pyb::none(), "mvc_window"_a = 0.5,
        "nyquist"_a = "error",
        "the study's chain (as `cosim emg process`): band-pass, rectify, envelope, normalise. trial and mvc "
        "entries are paths or Analog objects; combine={'deltoid': ['D1', 'D2', 'D3']} averages normalised channels; "
        "normalise: 'mvc', 'trial-peak' or 'none' (default mvc with MVC files, else none)");

  pyb::class_<emg::Cycle>(m, "Cycle")
      .def_property_readonly("push_start", [](const emg::Cycle& c) { return c.push.start_s; })
      .def_property_readonly("push_end", [](const emg::Cycle& c) { return c.push.end_s; })
      .def_property_readonly("end", [](const emg::Cycle& c) { return c.recovery.end_s; })
      .def_property_readonly("push_fraction", &emg::Cycle::PushFraction)
      .def("__repr__", [](const emg::Cycle& c) {
        return "<cosim.emg.Cycle push " + std::to_string(c.push.start_s) + "-" + std::to_string(c.push.end_s) +
               " s, end " + std::to_string(c.recovery.end_s) + " s>";
      });
  m.def("detect_cycles",
        [](const std::vector<double>& time, const std::vector<double>& torque, double threshold,
           double off_threshold, double min_push, double min_recovery, bool absolute) {
          emg::CycleOptions o;
          o.on_threshold_nm = threshold;
          o.off_threshold_nm = off_threshold;
          o.min_push_s = min_push;
          o.min_recovery_s = min_recovery;
          o.use_absolute = absolute;
          return emg::DetectCycles(time, torque, o).cycles;
        },
        "time"_a, "torque"_a, "threshold"_a = 0.5, "off_threshold"_a = -1.0, "min_push"_a = 0.1,
        "min_recovery"_a = 0.1, "absolute"_a = false,
        "push/recovery cycles from a wheel torque [N.m] (as `cosim emg cycles`)");
}

}  // namespace cosim::py
