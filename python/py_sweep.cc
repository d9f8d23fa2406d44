// cosim.sweep: read a sweep file and its cases, write a case's input (sweep/SWEEP_FORMAT.md).
// Running a sweep is the `cosim sweep` command's (cases are child processes of the executable).
#include "python/py_common.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_run.h"

namespace cosim::py {

using namespace pybind11::literals;

void BindSweep(pyb::module_& m) {
  pyb::class_<sweep::SweepSpec>(m, "Sweep", "a sweep file: the base file, the parameters, the cases, the outputs")
      .def_readonly("path", &sweep::SweepSpec::path)
      .def_readonly("name", &sweep::SweepSpec::name)
      .def_readonly("base", &sweep::SweepSpec::base)
      .def_readonly("base_kind", &sweep::SweepSpec::base_kind)
      .def_property_readonly("parameters", [](const sweep::SweepSpec& s) {
        std::vector<std::string> n;
        for (const auto& p : s.parameters) n.push_back(p.name);
        return n;
      })
      .def_property_readonly("outputs", [](const sweep::SweepSpec& s) {
        std::vector<std::string> n;
        for (const auto& o : s.outputs) n.push_back(o.name);
        return n;
      })
      .def_readonly("cases", &sweep::SweepSpec::cases, "values[case][parameter] as written in the case files")
      .def("case_input", &sweep::CaseInput, "index"_a, "the base file's text with case `index`'s values");
  m.def("read_sweep", &sweep::ReadSweepFile, "path"_a);
  m.def("set_xml_value", [](const std::string& xml, const std::string& path, const std::string& value) {
          return sweep::SetXmlValue(xml, "<string>", path, value, "set_xml_value");
        },
        "xml"_a, "path"_a, "value"_a,
        "an XML text with the attribute or element text at `path` (sweep path syntax) set to value");
  m.def("case_name", &sweep::CaseName, "index"_a);
}

}  // namespace cosim::py
