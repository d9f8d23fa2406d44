#include "fem/io/problem_xml.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cosim::fem::io {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',' || c == ';' || std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

XmlSource::XmlSource(const std::string& path) : source_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProblemError(path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (doc_.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw ProblemError(path + ":" + std::to_string(doc_.ErrorLineNum()) +
                       ": malformed XML: " + doc_.ErrorStr());
  if (!doc_.RootElement()) throw ProblemError(path + ": no XML root element");
}

XmlSource::XmlSource(const std::string& text, const std::string& source) : source_(source) {
  if (doc_.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw ProblemError(source + ":" + std::to_string(doc_.ErrorLineNum()) +
                       ": malformed XML: " + doc_.ErrorStr());
  if (!doc_.RootElement()) throw ProblemError(source + ": no XML root element");
}

std::string XmlSource::Where(const XMLNode* at) const {
  std::string w = source_;
  if (at) {
    w += ':';
    w += std::to_string(at->GetLineNum());
    if (const XMLElement* e = at->ToElement()) {
      w += ": <";
      w += e->Name();
      w += '>';
    }
  }
  return w;
}

void XmlSource::Fail(const XMLNode* at, const std::string& what) const {
  throw ProblemError(Where(at) + ": " + what);
}

void XmlSource::FailAttr(const XMLElement* e, const char* name, const std::string& what) const {
  const XMLAttribute* a = e->FindAttribute(name);
  const int line = a ? a->GetLineNum() : e->GetLineNum();
  throw ProblemError(source_ + ":" + std::to_string(line) + ": <" + e->Name() + "> attribute '" +
                     name + "': " + what);
}

bool XmlSource::Has(const XMLElement* e, const char* name) const {
  return e->FindAttribute(name) != nullptr;
}

std::string XmlSource::Str(const XMLElement* e, const char* name) const {
  const char* v = e->Attribute(name);
  if (!v) FailAttr(e, name, "required attribute is missing");
  return v;
}

std::string XmlSource::Str(const XMLElement* e, const char* name, const std::string& def) const {
  const char* v = e->Attribute(name);
  return v ? std::string(v) : def;
}

double XmlSource::ParseNum(const XMLNode* at, const std::string& field,
                           const std::string& text) const {
  const std::string t = Trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    Fail(at, field + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) Fail(at, field + ": '" + text + "' is not finite");
  return v;
}

long XmlSource::ParseInt(const XMLNode* at, const std::string& field,
                         const std::string& text) const {
  const std::string t = Trim(text);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    Fail(at, field + ": '" + text + "' is not an integer");
  return v;
}

std::vector<double> XmlSource::ParseNumList(const XMLNode* at, const std::string& field,
                                            const std::string& text) const {
  std::vector<double> out;
  for (const std::string& p : SplitList(text)) out.push_back(ParseNum(at, field, p));
  return out;
}

double XmlSource::Num(const XMLElement* e, const char* name) const {
  const std::string v = Str(e, name);
  const std::string t = Trim(v);
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    FailAttr(e, name, "'" + v + "' is not a number");
  if (!std::isfinite(d)) FailAttr(e, name, "'" + v + "' is not finite");
  return d;
}

double XmlSource::Num(const XMLElement* e, const char* name, double def) const {
  return Has(e, name) ? Num(e, name) : def;
}

int XmlSource::Int(const XMLElement* e, const char* name) const {
  const std::string v = Str(e, name);
  const std::string t = Trim(v);
  char* end = nullptr;
  errno = 0;
  const long d = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || d > 2147483647L ||
      d < -2147483647L)
    FailAttr(e, name, "'" + v + "' is not an integer");
  return static_cast<int>(d);
}

int XmlSource::Int(const XMLElement* e, const char* name, int def) const {
  return Has(e, name) ? Int(e, name) : def;
}

bool XmlSource::Bool(const XMLElement* e, const char* name, bool def) const {
  if (!Has(e, name)) return def;
  const std::string v = Lower(Trim(Str(e, name)));
  if (v == "true" || v == "1" || v == "yes") return true;
  if (v == "false" || v == "0" || v == "no") return false;
  FailAttr(e, name, "'" + v + "' is not true/false");
}

std::vector<double> XmlSource::NumList(const XMLElement* e, const char* name) const {
  const std::string v = Str(e, name);
  std::vector<double> out;
  for (const std::string& p : SplitList(v)) {
    char* end = nullptr;
    const double d = std::strtod(p.c_str(), &end);
    if (end != p.c_str() + p.size()) FailAttr(e, name, "'" + p + "' is not a number");
    if (!std::isfinite(d)) FailAttr(e, name, "'" + p + "' is not finite");
    out.push_back(d);
  }
  return out;
}

Eigen::Vector3d XmlSource::Vec3(const XMLElement* e, const char* name) const {
  const std::vector<double> v = NumList(e, name);
  if (v.size() != 3)
    FailAttr(e, name, "needs 3 numbers, got " + std::to_string(v.size()) + " ('" + Str(e, name) +
                          "')");
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d XmlSource::Vec3(const XMLElement* e, const char* name,
                                const Eigen::Vector3d& def) const {
  return Has(e, name) ? Vec3(e, name) : def;
}

std::string XmlSource::Text(const XMLElement* e) const {
  const char* t = e->GetText();
  return t ? Trim(t) : std::string();
}

double XmlSource::TextNum(const XMLElement* e) const {
  return ParseNum(e, "value", Text(e));
}

int XmlSource::TextInt(const XMLElement* e) const {
  const long v = ParseInt(e, "value", Text(e));
  return static_cast<int>(v);
}

std::vector<double> XmlSource::TextNumList(const XMLElement* e) const {
  return ParseNumList(e, "value", Text(e));
}

std::vector<long> XmlSource::TextIntList(const XMLElement* e) const {
  std::vector<long> out;
  for (const std::string& p : SplitList(Text(e))) out.push_back(ParseInt(e, "value", p));
  return out;
}

void XmlSource::CheckAttributes(const XMLElement* e, const std::set<std::string>& allowed) const {
  for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    if (allowed.count(a->Name())) continue;
    std::string list;
    for (const std::string& s : allowed) list += (list.empty() ? "" : ", ") + s;
    throw ProblemError(source_ + ":" + std::to_string(a->GetLineNum()) + ": <" + e->Name() +
                       ">: unknown attribute '" + a->Name() + "' (allowed: " +
                       (list.empty() ? "none" : list) + ")");
  }
}

void XmlSource::CheckChildren(const XMLElement* e, const std::set<std::string>& allowed) const {
  for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (allowed.count(c->Name())) continue;
    std::string list;
    for (const std::string& s : allowed) list += (list.empty() ? "" : ", ") + s;
    Fail(c, "unknown element inside <" + std::string(e->Name()) + "> (allowed: " +
                (list.empty() ? "none" : list) + ")");
  }
}

HillForceVelocity ReadForceVelocity(const XmlSource& x, const tinyxml2::XMLElement* e) {
  x.CheckAttributes(e, {"v_max", "curvature", "eccentric_max"});
  HillForceVelocity h;
  h.enabled = true;
  h.v_max = x.Num(e, "v_max", h.v_max);
  h.curvature = x.Num(e, "curvature", h.curvature);
  h.eccentric_max = x.Num(e, "eccentric_max", h.eccentric_max);
  try {
    h.Validate();
  } catch (const std::exception& ex) {
    x.Fail(e, ex.what());
  }
  return h;
}

}  // namespace cosim::fem::io
