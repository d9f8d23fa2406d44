// XML reading helpers shared by the cosim problem reader and the FEBio .feb
// reader (tinyxml2). Every error is a ProblemError whose message starts with
// "<file>:<line>: " (the line of the XML element or attribute) and names the
// element, the attribute / field and the offending value.
#pragma once

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <tinyxml2.h>

#include "fem/active.h"
#include "fem/io/problem_error.h"

namespace cosim::fem::io {

class XmlSource {
 public:
  // Parses `path`; ProblemError with the file and line on malformed XML.
  explicit XmlSource(const std::string& path);
  // Parses `text`; `source` names it in errors.
  XmlSource(const std::string& text, const std::string& source);

  const tinyxml2::XMLElement* Root() const { return doc_.RootElement(); }
  const std::string& source() const { return source_; }

  // "<file>:<line>: <element-name>: <what>".
  [[noreturn]] void Fail(const tinyxml2::XMLNode* at, const std::string& what) const;
  std::string Where(const tinyxml2::XMLNode* at) const;

  // Attributes. Required ones fail when missing; optional ones return the
  // default. Numbers must parse completely and be finite ("nan", "inf", "1.5x"
  // are errors naming the attribute and its value).
  bool Has(const tinyxml2::XMLElement* e, const char* name) const;
  std::string Str(const tinyxml2::XMLElement* e, const char* name) const;
  std::string Str(const tinyxml2::XMLElement* e, const char* name, const std::string& def) const;
  double Num(const tinyxml2::XMLElement* e, const char* name) const;
  double Num(const tinyxml2::XMLElement* e, const char* name, double def) const;
  int Int(const tinyxml2::XMLElement* e, const char* name) const;
  int Int(const tinyxml2::XMLElement* e, const char* name, int def) const;
  bool Bool(const tinyxml2::XMLElement* e, const char* name, bool def) const;
  Eigen::Vector3d Vec3(const tinyxml2::XMLElement* e, const char* name) const;
  Eigen::Vector3d Vec3(const tinyxml2::XMLElement* e, const char* name,
                       const Eigen::Vector3d& def) const;
  // A list of numbers separated by spaces, commas or semicolons.
  std::vector<double> NumList(const tinyxml2::XMLElement* e, const char* name) const;

  // Element text.
  std::string Text(const tinyxml2::XMLElement* e) const;  // trimmed, "" if none
  double TextNum(const tinyxml2::XMLElement* e) const;
  int TextInt(const tinyxml2::XMLElement* e) const;
  std::vector<double> TextNumList(const tinyxml2::XMLElement* e) const;
  std::vector<long> TextIntList(const tinyxml2::XMLElement* e) const;

  // Parses a whole string as a finite number; fails naming `field`.
  double ParseNum(const tinyxml2::XMLNode* at, const std::string& field,
                  const std::string& text) const;
  long ParseInt(const tinyxml2::XMLNode* at, const std::string& field,
                const std::string& text) const;
  std::vector<double> ParseNumList(const tinyxml2::XMLNode* at, const std::string& field,
                                   const std::string& text) const;

  // Fails on any attribute of `e` that is not in `allowed` (typos in physics
  // inputs must not be silently ignored).
  void CheckAttributes(const tinyxml2::XMLElement* e, const std::set<std::string>& allowed) const;
  // Fails on a child element that is not in `allowed`.
  void CheckChildren(const tinyxml2::XMLElement* e, const std::set<std::string>& allowed) const;

 private:
  [[noreturn]] void FailAttr(const tinyxml2::XMLElement* e, const char* name,
                             const std::string& what) const;
  tinyxml2::XMLDocument doc_;
  std::string source_;
};

// <force_velocity v_max="10" curvature="0.25" eccentric_max="1.5"/> (problem and
// trial files): an enabled HillForceVelocity, the defaults for missing attributes;
// fails naming the line on other attributes or values out of range.
HillForceVelocity ReadForceVelocity(const XmlSource& x, const tinyxml2::XMLElement* e);

// Splits on spaces, commas and semicolons (empty pieces dropped).
std::vector<std::string> SplitList(const std::string& s);
std::string Lower(std::string s);
std::string Trim(const std::string& s);

}  // namespace cosim::fem::io
