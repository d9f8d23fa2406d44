#include "sweep/sweep_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <tinyxml2.h>

namespace cosim::sweep {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

namespace {

std::string ReadText(const std::string& path, const std::string& what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw SweepError(path + ": cannot read the " + what);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> SplitList(const std::string& s) {  // commas and/or white space
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',' || c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::string Fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.12g", std::abs(v) < 1e-300 ? 0.0 : v);
  return b;
}

// Element-level reader of the sweep file: every error names file, line, element, attribute.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void Fail(const XMLElement* e, const std::string& msg) const {
    throw SweepError(source_ + ":" + std::to_string(e ? e->GetLineNum() : 0) + ": " +
                     (e ? "<" + std::string(e->Name()) + "> " : "") + msg);
  }
  void CheckAttributes(const XMLElement* e, const std::set<std::string>& allowed) const {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
      if (!allowed.count(a->Name())) {
        std::string list;
        for (const auto& s : allowed) list += (list.empty() ? "" : ", ") + s;
        Fail(e, "unknown attribute '" + std::string(a->Name()) + "' (allowed: " + list + ")");
      }
  }
  bool Has(const XMLElement* e, const char* a) const { return e->Attribute(a) != nullptr; }
  std::string Str(const XMLElement* e, const char* a) const {
    const char* v = e->Attribute(a);
    if (!v) Fail(e, std::string("attribute '") + a + "' is required");
    return v;
  }
  std::string Str(const XMLElement* e, const char* a, const std::string& def) const {
    const char* v = e->Attribute(a);
    return v ? v : def;
  }
  double Num(const XMLElement* e, const char* a) const {
    const std::string v = Str(e, a);
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end || errno == ERANGE || !std::isfinite(d))
      Fail(e, std::string("attribute '") + a + "': expected a finite number, got '" + v + "'");
    return d;
  }
  long Int(const XMLElement* e, const char* a, long min) const {
    const std::string v = Str(e, a);
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end || n < min)
      Fail(e, std::string("attribute '") + a + "': expected an integer >= " + std::to_string(min) +
                  ", got '" + v + "'");
    return n;
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string KindOf(const std::string& path, const std::string& sweep_source, int line) {
  if (fs::path(path).extension() == ".feb") return "feb";
  XMLDocument doc;
  const std::string text = ReadText(path, "base file");
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw SweepError(path + ":" + std::to_string(doc.ErrorLineNum()) + ": not valid XML: " +
                     doc.ErrorStr());
  const std::string root = doc.RootElement() ? doc.RootElement()->Name() : "";
  if (root == "cosim_problem") return "problem";
  if (root == "cosim_experiment") return "experiment";
  if (root == "cosim_trial") return "trial";
  throw SweepError(sweep_source + ":" + std::to_string(line) + ": <base> file '" + path +
                   "': root element <" + root +
                   "> is not a cosim problem, experiment or trial (<cosim_problem>, <cosim_experiment>, "
                   "<cosim_trial>, or an FEBio .feb)");
}

// Values of a <parameter>: values="...", or from/to with count or step.
std::vector<std::string> ParameterValues(const Reader& r, const XMLElement* e) {
  const bool list = r.Has(e, "values");
  const bool range = r.Has(e, "from") || r.Has(e, "to");
  if (list && range) r.Fail(e, "give either values=\"...\" or from/to with count or step, not both");
  if (list) {
    std::vector<std::string> v = SplitList(r.Str(e, "values"));
    if (v.empty()) r.Fail(e, "attribute 'values' is empty");
    return v;
  }
  if (!range) return {};
  const double a = r.Num(e, "from"), b = r.Num(e, "to");
  if (r.Has(e, "count") == r.Has(e, "step")) r.Fail(e, "a range needs exactly one of 'count' and 'step'");
  std::vector<std::string> out;
  if (r.Has(e, "count")) {
    const long n = r.Int(e, "count", 1);
    if (n == 1 && a != b) r.Fail(e, "count=\"1\" needs from == to");
    for (long i = 0; i < n; ++i) out.push_back(Fmt(n == 1 ? a : a + (b - a) * double(i) / double(n - 1)));
  } else {
    const double h = r.Num(e, "step");
    if (h == 0 || (b - a) / h < 0) r.Fail(e, "attribute 'step': must be non-zero and lead from 'from' to 'to'");
    const double n = std::floor((b - a) / h + 1e-9);
    if (n > 1e6) r.Fail(e, "attribute 'step': more than a million values");
    for (long i = 0; i <= static_cast<long>(n); ++i) out.push_back(Fmt(a + h * double(i)));
  }
  return out;
}

// Simple CSV: a header of parameter names, one case per line; '#' lines and blank lines skipped.
std::vector<std::vector<std::string>> ReadCasesCsv(const std::string& path,
                                                   const std::vector<Parameter>& params,
                                                   const std::string& where) {
  std::istringstream in(ReadText(path, "cases CSV"));
  std::string line;
  int ln = 0;
  std::vector<int> column_of;  // parameter -> CSV column
  size_t ncols = 0;
  std::vector<std::vector<std::string>> cases;
  auto split = [](const std::string& s) { return SplitCsvLine(s); };
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    if (column_of.empty()) {
      ncols = f.size();
      for (const Parameter& p : params) {
        int c = -1;
        for (size_t i = 0; i < f.size(); ++i)
          if (f[i] == p.name) c = static_cast<int>(i);
        if (c < 0)
          throw SweepError(path + ":" + std::to_string(ln) + ": header has no column '" + p.name +
                           "' (parameter of " + where + ")");
        column_of.push_back(c);
      }
      continue;
    }
    if (f.size() != ncols)
      throw SweepError(path + ":" + std::to_string(ln) + ": " + std::to_string(f.size()) +
                       " fields, the header has " + std::to_string(ncols));
    std::vector<std::string> c;
    for (size_t i = 0; i < params.size(); ++i) {
      const std::string& v = f[column_of[i]];
      if (v.empty())
        throw SweepError(path + ":" + std::to_string(ln) + ": column '" + params[i].name + "' is empty");
      c.push_back(v);
    }
    cases.push_back(std::move(c));
  }
  if (column_of.empty()) throw SweepError(path + ": no header line (parameter names)");
  if (cases.empty()) throw SweepError(path + ": no cases (only a header)");
  return cases;
}

Output ReadOutput(const Reader& r, const XMLElement* e) {
  r.CheckAttributes(e, {"name", "file", "column", "row", "where", "reduce", "after"});
  Output o;
  o.line = e->GetLineNum();
  o.name = r.Str(e, "name");
  o.file = r.Str(e, "file");
  if (fs::path(o.file).is_absolute() || o.file.find("..") != std::string::npos)
    r.Fail(e, "attribute 'file': must be relative to the case folder, got '" + o.file + "'");
  const bool csv = r.Has(e, "column"), text = r.Has(e, "after");
  if (csv == text) r.Fail(e, "give exactly one of column=\"...\" (a CSV output) and after=\"...\" (a text output)");
  if (text) {
    if (r.Has(e, "row") || r.Has(e, "where") || r.Has(e, "reduce"))
      r.Fail(e, "row, where and reduce apply to CSV outputs (column=...) only");
    o.after = r.Str(e, "after");
    if (o.after.empty()) r.Fail(e, "attribute 'after' is empty");
    return o;
  }
  o.column = r.Str(e, "column");
  int selectors = r.Has(e, "row") + r.Has(e, "where") + r.Has(e, "reduce");
  if (selectors > 1) r.Fail(e, "give at most one of row, where and reduce");
  if (r.Has(e, "row")) {
    o.row = r.Str(e, "row");
    if (o.row != "last" && o.row != "first") {
      char* end = nullptr;
      const long n = std::strtol(o.row.c_str(), &end, 10);
      if (o.row.empty() || *end || n < 1)
        r.Fail(e, "attribute 'row': expected last, first or a 1-based row number, got '" + o.row + "'");
    }
  }
  if (r.Has(e, "where")) {
    const std::string w = r.Str(e, "where");
    const size_t eq = w.find('=');
    char* end = nullptr;
    const std::string num = eq == std::string::npos ? "" : Trim(w.substr(eq + 1));
    const double v = std::strtod(num.c_str(), &end);
    if (eq == std::string::npos || eq == 0 || num.empty() || *end || !std::isfinite(v))
      r.Fail(e, "attribute 'where': expected COLUMN=NUMBER, got '" + w + "'");
    o.where_column = Trim(w.substr(0, eq));
    o.where_value = v;
  }
  if (r.Has(e, "reduce")) {
    o.reduce = r.Str(e, "reduce");
    if (o.reduce != "min" && o.reduce != "max" && o.reduce != "mean")
      r.Fail(e, "attribute 'reduce': expected min, max or mean, got '" + o.reduce + "'");
  }
  return o;
}

}  // namespace

std::string CaseName(int index) {
  char b[32];
  std::snprintf(b, sizeof b, "case_%04d", index);
  return b;
}

SweepSpec ReadSweepFile(const std::string& path) {
  const std::string text = ReadText(path, "sweep file");
  std::string dir = fs::absolute(fs::path(path)).parent_path().string();
  return ParseSweep(text, path, dir);
}

SweepSpec ParseSweep(const std::string& xml, const std::string& source, const std::string& base_dir) {
  XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw SweepError(source + ":" + std::to_string(doc.ErrorLineNum()) + ": not valid XML: " + doc.ErrorStr());
  Reader r(source);
  const XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "cosim_sweep")
    r.Fail(root, "the root element must be <cosim_sweep version=\"1\">");
  r.CheckAttributes(root, {"version", "name"});
  if (r.Str(root, "version", "1") != "1") r.Fail(root, "attribute 'version': only version=\"1\" is known");
  SweepSpec s;
  s.path = source;
  s.name = r.Str(root, "name", fs::path(source).stem().string());
  const std::set<std::string> known = {"base", "parameters", "cases", "run", "outputs"};
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement())
    if (!known.count(e->Name())) r.Fail(e, "unknown element (allowed: base, parameters, cases, run, outputs)");
  auto single = [&](const char* name, bool required) -> const XMLElement* {
    const XMLElement* e = root->FirstChildElement(name);
    if (!e && required) r.Fail(root, std::string("needs a <") + name + "> element");
    if (e && e->NextSiblingElement(name)) r.Fail(e->NextSiblingElement(name), "given twice");
    return e;
  };

  const XMLElement* base = single("base", true);
  r.CheckAttributes(base, {"file", "absolutize"});
  {
    fs::path p = r.Str(base, "file");
    if (p.is_relative()) p = fs::path(base_dir) / p;
    p = p.lexically_normal();
    std::error_code ec;  // never throws: a path that cannot be looked up is "no such file"
    if (!fs::is_regular_file(p, ec)) r.Fail(base, "attribute 'file': no such file '" + p.string() + "'");
    s.base = p.string();
    const std::string a = r.Str(base, "absolutize", "true");
    if (a != "true" && a != "false") r.Fail(base, "attribute 'absolutize': expected true or false, got '" + a + "'");
    s.absolutize = a == "true";
    s.base_kind = KindOf(s.base, source, base->GetLineNum());
  }

  const XMLElement* params = single("parameters", true);
  r.CheckAttributes(params, {"combine"});
  s.combine = r.Str(params, "combine", "grid");
  if (s.combine != "grid" && s.combine != "zip")
    r.Fail(params, "attribute 'combine': expected grid or zip, got '" + s.combine + "'");
  std::set<std::string> names;
  for (const XMLElement* e = params->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) != "parameter") r.Fail(e, "unknown element (allowed: parameter)");
    r.CheckAttributes(e, {"name", "path", "values", "from", "to", "count", "step"});
    Parameter p;
    p.line = e->GetLineNum();
    p.name = r.Str(e, "name");
    if (p.name.empty() || p.name.find_first_of(",\"\n") != std::string::npos || p.name == "case" ||
        p.name == "status")
      r.Fail(e, "attribute 'name': '" + p.name + "' cannot be a CSV column (empty, a comma, a quote, "
                "or the reserved 'case' / 'status')");
    if (!names.insert(p.name).second) r.Fail(e, "parameter '" + p.name + "' given twice");
    std::string paths = r.Str(e, "path");
    std::string cur;
    for (char c : paths + ";") {
      if (c == ';') {
        if (!Trim(cur).empty()) p.paths.push_back(Trim(cur));
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (p.paths.empty()) r.Fail(e, "attribute 'path' is empty");
    p.values = ParameterValues(r, e);
    s.parameters.push_back(std::move(p));
  }
  if (s.parameters.empty()) r.Fail(params, "needs at least one <parameter>");

  const XMLElement* cases = single("cases", false);
  int with_values = 0;
  for (const Parameter& p : s.parameters) with_values += !p.values.empty();
  if (cases) {
    r.CheckAttributes(cases, {"file"});
    if (with_values) r.Fail(cases, "with <cases file>, the parameters take their values from the CSV "
                                   "(no values/from/to on <parameter>)");
    if (r.Has(params, "combine")) r.Fail(params, "attribute 'combine' does not apply with <cases file>");
    fs::path p = r.Str(cases, "file");
    if (p.is_relative()) p = fs::path(base_dir) / p;
    s.cases = ReadCasesCsv(p.lexically_normal().string(), s.parameters,
                           source + ":" + std::to_string(cases->GetLineNum()));
    s.combine = "cases";
  } else {
    for (const Parameter& p : s.parameters)
      if (p.values.empty())
        throw SweepError(source + ":" + std::to_string(p.line) + ": <parameter name='" + p.name +
                         "'> needs values=\"...\" or from/to with count or step (or a <cases file>)");
    if (s.combine == "zip") {
      for (const Parameter& p : s.parameters)
        if (p.values.size() != s.parameters[0].values.size())
          throw SweepError(source + ":" + std::to_string(p.line) + ": <parameter name='" + p.name +
                           "'>: combine=\"zip\" needs equally many values (" +
                           std::to_string(p.values.size()) + " here, " +
                           std::to_string(s.parameters[0].values.size()) + " for '" +
                           s.parameters[0].name + "')");
      for (size_t i = 0; i < s.parameters[0].values.size(); ++i) {
        std::vector<std::string> c;
        for (const Parameter& p : s.parameters) c.push_back(p.values[i]);
        s.cases.push_back(std::move(c));
      }
    } else {  // grid: the first parameter varies slowest
      double n = 1;
      for (const Parameter& p : s.parameters) n *= double(p.values.size());
      if (n > 1e6) r.Fail(params, "the grid has more than a million cases");
      std::vector<size_t> idx(s.parameters.size(), 0);
      for (long k = 0; k < static_cast<long>(n); ++k) {
        std::vector<std::string> c;
        for (size_t i = 0; i < s.parameters.size(); ++i) c.push_back(s.parameters[i].values[idx[i]]);
        s.cases.push_back(std::move(c));
        for (size_t i = s.parameters.size(); i-- > 0;) {
          if (++idx[i] < s.parameters[i].values.size()) break;
          idx[i] = 0;
        }
      }
    }
  }

  if (const XMLElement* run = single("run", false)) {
    r.CheckAttributes(run, {"args", "threads", "timeout"});
    s.extra_args = SplitList(r.Str(run, "args", ""));
    for (const std::string& a : s.extra_args)
      if (a == "--out") r.Fail(run, "attribute 'args': --out is set by the sweep (each case's folder)");
    if (r.Has(run, "threads")) s.threads = static_cast<int>(r.Int(run, "threads", 1));
    if (r.Has(run, "timeout")) {
      s.timeout_s = r.Num(run, "timeout");
      if (s.timeout_s <= 0) r.Fail(run, "attribute 'timeout': must be > 0 [s]");
    }
  }
  const XMLElement* outs = single("outputs", true);
  r.CheckAttributes(outs, {});
  std::set<std::string> out_names(names);
  for (const XMLElement* e = outs->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) != "output") r.Fail(e, "unknown element (allowed: output)");
    Output o = ReadOutput(r, e);
    if (o.name.empty() || o.name.find_first_of(",\"\n") != std::string::npos || o.name == "case" ||
        o.name == "status")
      r.Fail(e, "attribute 'name': '" + o.name + "' cannot be a CSV column");
    if (!out_names.insert(o.name).second) r.Fail(e, "column '" + o.name + "' given twice (outputs and parameters share the summary)");
    s.outputs.push_back(std::move(o));
  }
  if (s.outputs.empty()) r.Fail(outs, "needs at least one <output>");
  // Every path must match in the base file: checked now, with the first case's values.
  for (size_t i = 0; i < s.cases.size() && i < 1; ++i) (void)CaseInput(s, 0);
  return s;
}

namespace {

struct Step {
  std::string name;
  std::string attr, attr_value;  // [@attr='value']
  int index = 0;                 // [n], 1-based; 0 = none
};

std::vector<Step> ParsePath(const std::string& path, std::string* final_attr, const std::string& where) {
  std::vector<Step> steps;
  std::string p = path;
  if (!p.empty() && p[0] == '/') p = p.substr(1);
  std::vector<std::string> parts;
  {
    std::string cur;
    int depth = 0;
    char quote = 0;
    for (char c : p) {
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '\'' || c == '"') {
        quote = c;
      } else if (c == '[') {
        ++depth;
      } else if (c == ']') {
        --depth;
      }
      if (c == '/' && depth == 0 && !quote) {
        parts.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    parts.push_back(cur);
  }
  auto bad = [&](const std::string& why) {
    throw SweepError(where + ": path '" + path + "': " + why);
  };
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string s = Trim(parts[i]);
    if (s.empty()) bad("empty step");
    if (s[0] == '@') {
      if (i + 1 != parts.size()) bad("an attribute step '@...' must be the last");
      *final_attr = s.substr(1);
      if (final_attr->empty()) bad("empty attribute name");
      break;
    }
    Step st;
    const size_t br = s.find('[');
    st.name = Trim(s.substr(0, br));
    if (st.name.empty()) bad("empty element name in '" + s + "'");
    if (br != std::string::npos) {
      if (s.back() != ']') bad("'" + s + "': expected [@attr='value'] or [n]");
      const std::string pred = Trim(s.substr(br + 1, s.size() - br - 2));
      if (!pred.empty() && pred[0] == '@') {
        const size_t eq = pred.find('=');
        if (eq == std::string::npos) bad("'" + s + "': expected [@attr='value']");
        st.attr = Trim(pred.substr(1, eq - 1));
        std::string v = Trim(pred.substr(eq + 1));
        if (v.size() < 2 || (v[0] != '\'' && v[0] != '"') || v.back() != v[0])
          bad("'" + s + "': the value must be quoted, [@" + st.attr + "='...']");
        st.attr_value = v.substr(1, v.size() - 2);
      } else {
        char* end = nullptr;
        const long n = std::strtol(pred.c_str(), &end, 10);
        if (pred.empty() || *end || n < 1) bad("'" + s + "': expected [@attr='value'] or a 1-based index [n]");
        st.index = static_cast<int>(n);
      }
    }
    steps.push_back(st);
  }
  if (steps.empty()) bad("no element step");
  return steps;
}

std::vector<XMLElement*> Matching(XMLElement* parent, const Step& st) {
  std::vector<XMLElement*> m;
  for (XMLElement* c = parent->FirstChildElement(st.name.c_str()); c; c = c->NextSiblingElement(st.name.c_str())) {
    if (!st.attr.empty()) {
      const char* v = c->Attribute(st.attr.c_str());
      if (!v || st.attr_value != v) continue;
    }
    m.push_back(c);
  }
  if (st.index > 0) {
    if (static_cast<int>(m.size()) < st.index) return {};
    return {m[st.index - 1]};
  }
  return m;
}

std::string StepText(const Step& st) {
  std::string s = st.name;
  if (!st.attr.empty()) s += "[@" + st.attr + "='" + st.attr_value + "']";
  if (st.index) s += "[" + std::to_string(st.index) + "]";
  return s;
}

XMLElement* Resolve(XMLDocument& doc, const std::string& path, std::string* attr, const std::string& where,
                    const std::string& source) {
  std::vector<Step> steps = ParsePath(path, attr, where);
  XMLElement* root = doc.RootElement();
  size_t first = 0;
  if (steps[0].name == root->Name() && steps[0].attr.empty() && steps[0].index <= 1) {
    // The path may start with the root element's name (a child of the same name is not
    // possible in the cosim formats).
    first = 1;
  }
  XMLElement* cur = root;
  std::string walked = root->Name();
  for (size_t i = first; i < steps.size(); ++i) {
    std::vector<XMLElement*> m = Matching(cur, steps[i]);
    if (m.empty()) {
      std::string have;
      std::set<std::string> seen;
      for (XMLElement* c = cur->FirstChildElement(); c; c = c->NextSiblingElement())
        if (seen.insert(c->Name()).second) have += (have.empty() ? "" : ", ") + std::string(c->Name());
      throw SweepError(where + ": path '" + path + "': no element " + StepText(steps[i]) + " under <" +
                       walked + "> (line " + std::to_string(cur->GetLineNum()) + " of " + source +
                       "; children: " + (have.empty() ? "none" : have) + ")");
    }
    if (m.size() > 1)
      throw SweepError(where + ": path '" + path + "': " + std::to_string(m.size()) + " elements " +
                       StepText(steps[i]) + " under <" + walked +
                       "> (lines " + std::to_string(m[0]->GetLineNum()) + ", " +
                       std::to_string(m[1]->GetLineNum()) + ", ...); select one with [@attr='value'] or [n]");
    cur = m[0];
    walked += "/" + StepText(steps[i]);
  }
  if (!attr->empty() && !cur->Attribute(attr->c_str()))
    throw SweepError(where + ": path '" + path + "': <" + walked + "> (line " + std::to_string(cur->GetLineNum()) +
                     " of " + source + ") has no attribute '" + *attr +
                     "' (the sweep changes values, it does not add attributes)");
  return cur;
}

// Relative paths to existing files or folders (relative to the base file's folder) made absolute.
void Absolutize(XMLElement* e, const fs::path& dir) {
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    const std::string v = a->Value();
    if (v.empty() || v.find_first_of(" \t\n;,") != std::string::npos) continue;
    const fs::path p(v);
    if (p.is_absolute()) continue;
    std::error_code ec;
    const fs::path full = (dir / p).lexically_normal();
    if (fs::exists(full, ec) && p.has_filename() && p.filename() != "." && p.filename() != "..")
      e->SetAttribute(a->Name(), full.string().c_str());
  }
  for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) Absolutize(c, dir);
}

}  // namespace

std::string SetXmlValue(const std::string& xml, const std::string& source, const std::string& path,
                        const std::string& value, const std::string& where) {
  XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw SweepError(source + ":" + std::to_string(doc.ErrorLineNum()) + ": not valid XML: " + doc.ErrorStr());
  std::string attr;
  XMLElement* e = Resolve(doc, path, &attr, where, source);
  if (attr.empty()) e->SetText(value.c_str());
  else e->SetAttribute(attr.c_str(), value.c_str());
  tinyxml2::XMLPrinter pr;
  doc.Print(&pr);
  return pr.CStr();
}

std::string CaseInput(const SweepSpec& spec, int index) {
  if (index < 0 || index >= static_cast<int>(spec.cases.size()))
    throw SweepError(spec.path + ": no case " + std::to_string(index) + " (the sweep has " +
                     std::to_string(spec.cases.size()) + ", 0-based)");
  const std::string text = ReadText(spec.base, "base file");
  XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw SweepError(spec.base + ":" + std::to_string(doc.ErrorLineNum()) + ": not valid XML: " + doc.ErrorStr());
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    const Parameter& p = spec.parameters[i];
    const std::string where = spec.path + ":" + std::to_string(p.line) + ": <parameter name='" + p.name + "'>";
    for (const std::string& path : p.paths) {
      std::string attr;
      XMLElement* e = Resolve(doc, path, &attr, where, spec.base);
      if (attr.empty()) e->SetText(spec.cases[index][i].c_str());
      else e->SetAttribute(attr.c_str(), spec.cases[index][i].c_str());
    }
  }
  if (spec.absolutize) Absolutize(doc.RootElement(), fs::path(spec.base).parent_path());
  tinyxml2::XMLPrinter pr;
  doc.Print(&pr);
  return pr.CStr();
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(Trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(Trim(cur));
  return f;
}

}  // namespace cosim::sweep
