#include "meshing/osim_tendons.h"

#include <cstdlib>
#include <stdexcept>

#include <tinyxml2.h>

namespace cosim::meshing {
namespace {

void Walk(const tinyxml2::XMLElement* e, std::map<std::string, MuscleTendon>* out) {
  for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const char* name = c->Attribute("name");
    const tinyxml2::XMLElement* ts = c->FirstChildElement("tendon_slack_length");
    if (name && ts && ts->GetText()) {
      MuscleTendon mt;
      mt.tendon_slack_length = std::strtod(ts->GetText(), nullptr);
      if (const tinyxml2::XMLElement* f = c->FirstChildElement("max_isometric_force"); f && f->GetText())
        mt.max_isometric_force = std::strtod(f->GetText(), nullptr);
      (*out)[name] = mt;
    } else {
      Walk(c, out);
    }
  }
}

}  // namespace

std::map<std::string, MuscleTendon> ReadTendonSlackLengths(const std::string& osim) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(osim.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(osim + ": cannot read as XML (" + std::string(doc.ErrorStr()) + ")");
  std::map<std::string, MuscleTendon> out;
  if (doc.RootElement()) Walk(doc.RootElement(), &out);
  return out;
}

}  // namespace cosim::meshing
