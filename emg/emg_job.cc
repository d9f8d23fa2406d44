#include "emg/emg_job.h"

#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cosim::emg {

std::vector<std::string> SplitList(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep))
    if (!cur.empty()) out.push_back(cur);
  return out;
}

double ParseJobNumber(const std::string& s, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw std::invalid_argument(what + ": '" + s + "' is not a number");
  return v;
}

Normalisation ParseNormalisation(const std::string& s) {
  if (s == "mvc") return Normalisation::kMvc;
  if (s == "trial-peak" || s == "peak") return Normalisation::kTrialPeak;
  if (s == "none") return Normalisation::kNone;
  throw std::invalid_argument("normalisation '" + s + "' (expected mvc, trial-peak or none)");
}

NyquistPolicy ParseNyquist(const std::string& s) {
  if (s == "error") return NyquistPolicy::kError;
  if (s == "highpass" || s == "high-pass") return NyquistPolicy::kHighPassOnly;
  throw std::invalid_argument("nyquist policy '" + s + "' (expected error or highpass)");
}

namespace {

class JobReader {
 public:
  JobReader(const std::string& source, const std::string& base_dir) : source_(source), dir_(base_dir) {}

  std::string Where(const tinyxml2::XMLElement* e) const {
    return source_ + ":" + std::to_string(e->GetLineNum()) + ": <" + e->Name() + ">";
  }
  std::string Attr(const tinyxml2::XMLElement* e, const char* name) const {
    const char* v = e->Attribute(name);
    if (!v) throw std::invalid_argument(Where(e) + ": missing attribute '" + name + "'");
    return v;
  }
  std::string Resolve(const std::string& p) const {
    const std::filesystem::path q(p);
    return (q.is_absolute() ? q : dir_ / q).string();
  }

  void Element(const tinyxml2::XMLElement* e, EmgJob* j) const {
    const std::string tag = e->Name();
    if (tag == "input") {
      j->input = Resolve(Attr(e, "file"));
    } else if (tag == "mvc") {
      j->mvc_files.push_back(Resolve(Attr(e, "file")));
    } else if (tag == "channel") {
      ChannelSpec c;
      c.output = Attr(e, "name");
      c.sources = SplitList(e->Attribute("sources") ? e->Attribute("sources") : c.output);
      c.type = ParseChannelType(e->Attribute("type") ? e->Attribute("type") : "surface");
      j->channels.push_back(c);
    } else if (tag == "options") {
      for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
        const std::string k = a->Name(), v = a->Value();
        if (k == "normalise") {
          j->options.normalisation = ParseNormalisation(v);
          j->normalise_given = true;
        } else if (k == "nyquist") j->options.nyquist = ParseNyquist(v);
        else if (k == "band_low") j->options.band_low_hz = ParseJobNumber(v, k);
        else if (k == "band_high") j->options.band_high_hz = ParseJobNumber(v, k);
        else if (k == "envelope") j->options.envelope_cutoff_hz = ParseJobNumber(v, k);
        else if (k == "mvc_window") j->options.mvc_window_s = ParseJobNumber(v, k);
        else if (k == "out_rate") j->out_rate_hz = ParseJobNumber(v, k);
        else throw std::invalid_argument("unknown attribute '" + k + "'");
      }
    } else if (tag == "output") {
      if (e->Attribute("sto")) j->out_sto = Resolve(e->Attribute("sto"));
      if (e->Attribute("svg")) j->out_svg = Resolve(e->Attribute("svg"));
    } else {
      throw std::invalid_argument("unknown element (expected input, mvc, channel, options, output)");
    }
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::filesystem::path dir_;
};

}  // namespace

EmgJob ParseEmgJob(const std::string& xml, const std::string& source, const std::string& base_dir) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw std::invalid_argument(source + ":" + std::to_string(doc.ErrorLineNum()) + ": " +
                                (doc.ErrorStr() ? doc.ErrorStr() : "cannot read XML"));
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "emg")
    throw std::invalid_argument(source + ": the root element must be <emg>");
  const JobReader r(source, base_dir);
  EmgJob j;
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    try {
      r.Element(e, &j);
    } catch (const std::invalid_argument& ex) {
      const std::string m = ex.what();
      if (m.rfind(source, 0) == 0) throw;  // already located
      throw std::invalid_argument(r.Where(e) + ": " + m);
    }
  }
  if (j.input.empty()) throw std::invalid_argument(source + ": no <input file=.../>");
  if (j.channels.empty()) throw std::invalid_argument(source + ": no <channel .../>");
  return j;
}

EmgJob ReadEmgJob(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the EMG job file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseEmgJob(text.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace cosim::emg
