// `cosim mocap info FILE`: what a motion or analog file holds, before it is used.
//   C3D: header and parameter layout, markers (valid frames each), analog channels (units,
//        rate), events, and every quirk the reader accepted.
//   TRC: markers with valid frames, rate, units.   MOT/STO: columns with finite values.
//   CSV (EMG / analog): channels, rate, samples.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "emg/analog_io.h"
#include "mocap/c3d.h"
#include "mocap/sto.h"
#include "mocap/text_util.h"
#include "mocap/trc.h"

namespace cosim::cli {
namespace {

const char* kUsage = R"(usage:
  cosim mocap info FILE

Reads FILE (.c3d, .trc, .mot / .sto, .csv / .txt analog or EMG table) and prints what it
holds: rates, frame counts and times, markers with the number of frames in which each is
valid, analog channels with units and rate, C3D events, and every quirk of the file that
the reader accepted (as "warning:" lines, each naming what was odd and what was assumed).
Exit status: 0 read (with or without warnings), 1 the file cannot be read (the message names
the line or byte offset), 2 usage error.
)";

void PrintTime(const std::vector<double>& t) {
  if (t.empty()) return;
  std::printf("  time %.6g to %.6g s\n", t.front(), t.back());
}

void PrintMarkers(const mocap::MarkerTrajectories& m) {
  std::printf("markers: %d at %g Hz, %d frames, file units %s\n", m.NumMarkers(), m.rate_hz, m.NumFrames(),
              m.source_units.c_str());
  PrintTime(m.time_s);
  for (int k = 0; k < m.NumMarkers(); ++k) {
    int valid = 0;
    for (const auto& row : m.positions)
      if (row[k].allFinite()) ++valid;
    std::printf("  %-28s %6d / %d frames valid\n", m.names[k].c_str(), valid, m.NumFrames());
  }
}

void PrintAnalog(const mocap::AnalogData& a) {
  const std::size_t n = a.samples.empty() ? 0 : a.samples[0].size();
  std::printf("analog: %d channels at %g Hz, %zu samples (%.6g s)\n", a.NumChannels(), a.rate_hz, n,
              a.rate_hz > 0 ? static_cast<double>(n) / a.rate_hz : 0.0);
  for (int c = 0; c < a.NumChannels(); ++c) {
    const std::string units = c < static_cast<int>(a.units.size()) && !a.units[c].empty() ? a.units[c] : "-";
    std::printf("  %-28s %-8s\n", a.names[c].c_str(), units.c_str());
  }
}

// C3D events from the EVENT group: LABELS, CONTEXTS, TIMES (minutes, seconds pairs).
void PrintC3dEvents(const mocap::C3dFile& f) {
  const mocap::C3dParameter* times = f.FindParameter("EVENT:TIMES");
  const mocap::C3dParameter* labels = f.FindParameter("EVENT:LABELS");
  const mocap::C3dParameter* contexts = f.FindParameter("EVENT:CONTEXTS");
  std::size_t n = 0;
  if (const mocap::C3dParameter* used = f.FindParameter("EVENT:USED"); used && used->type != -1 && used->NumElements() > 0)
    n = static_cast<std::size_t>(std::max(0.0, used->Number(0)));
  else if (times && times->type == 4)
    n = times->floats.size() / 2;
  std::printf("events: %zu\n", n);
  for (std::size_t i = 0; i < n; ++i) {
    std::string when = "?";
    if (times && times->type == 4 && 2 * i + 1 < times->floats.size()) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.6g s", 60.0 * times->floats[2 * i] + times->floats[2 * i + 1]);
      when = buf;
    }
    const std::string label = labels && labels->type == -1 && i < labels->strings.size() ? labels->strings[i] : "";
    const std::string ctx = contexts && contexts->type == -1 && i < contexts->strings.size() ? contexts->strings[i] : "";
    std::printf("  %-12s %-16s %s\n", ctx.c_str(), label.c_str(), when.c_str());
  }
}

void PrintWarningLines(const std::vector<std::string>& warnings) {
  std::printf("quirks: %zu\n", warnings.size());
  for (const std::string& w : warnings) std::printf("  warning: %s\n", w.c_str());
}

int InfoC3d(const std::string& path) {
  const mocap::C3dFile f = mocap::ReadC3d(path);
  const char* proc = f.processor == mocap::C3dProcessor::kIntel ? "Intel"
                     : f.processor == mocap::C3dProcessor::kDec ? "DEC"
                                                                 : "MIPS";
  std::printf("%s: C3D, %s, %s storage (POINT:SCALE %g), frames %d to %d, %zu parameters\n", path.c_str(), proc,
              f.point_scale < 0 ? "float" : "integer", f.point_scale, f.first_frame, f.last_frame,
              f.parameters.size());
  PrintMarkers(f.markers);
  PrintAnalog(f.analog);
  if (f.analog.NumChannels() > 0) std::printf("  %d analog samples per frame\n", f.analog_samples_per_frame);
  PrintC3dEvents(f);
  PrintWarningLines(f.warnings);
  return 0;
}

int InfoTrc(const std::string& path) {
  const mocap::MarkerTrajectories m = mocap::ReadTrc(path);
  std::printf("%s: TRC\n", path.c_str());
  PrintMarkers(m);
  PrintWarningLines(m.warnings);
  return 0;
}

int InfoSto(const std::string& path) {
  const mocap::Table t = mocap::ReadSto(path);
  std::printf("%s: OpenSim table '%s', %d rows, %d columns, %s\n", path.c_str(), t.name.c_str(), t.NumRows(),
              t.NumColumns(), t.in_degrees ? "angles in degrees" : "angles in radians (inDegrees=no or absent)");
  PrintTime(t.time);
  if (t.NumRows() > 1)
    std::printf("  mean rate %.6g Hz\n", (t.NumRows() - 1) / (t.time.back() - t.time.front()));
  for (int c = 0; c < t.NumColumns(); ++c) {
    int finite = 0;
    for (int r = 0; r < t.NumRows(); ++r)
      if (std::isfinite(t.data(r, c))) ++finite;
    std::printf("  %-28s %6d / %d rows finite\n", t.labels[c].c_str(), finite, t.NumRows());
  }
  PrintWarningLines({});
  return 0;
}

int InfoCsv(const std::string& path) {
  const mocap::AnalogData a = emg::ReadAnalogCsv(path);
  std::printf("%s: analog CSV, start %g s\n", path.c_str(), a.start_time_s);
  PrintAnalog(a);
  PrintWarningLines(a.warnings);
  return 0;
}

}  // namespace

int MocapCommand(const Args& args) {
  if (args.empty() || WantsHelp(args)) {
    std::printf("%s", kUsage);
    return args.empty() ? 2 : 0;
  }
  if (args[0] != "info") {
    std::fprintf(stderr, "cosim mocap: unknown sub-command '%s'\n%s", args[0].c_str(), kUsage);
    return 2;
  }
  if (args.size() != 2) {
    std::fprintf(stderr, "cosim mocap info: needs exactly one FILE\n%s", kUsage);
    return 2;
  }
  const std::string& path = args[1];
  const std::size_t dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : mocap::text::Lower(path.substr(dot + 1));
  if (ext == "c3d") return InfoC3d(path);
  if (ext == "trc") return InfoTrc(path);
  if (ext == "mot" || ext == "sto") return InfoSto(path);
  if (ext == "csv" || ext == "txt") return InfoCsv(path);
  std::fprintf(stderr, "cosim mocap info: %s: unknown file type '.%s' (expected .c3d, .trc, .mot, .sto, .csv)\n",
               path.c_str(), ext.c_str());
  return 2;
}

}  // namespace cosim::cli
