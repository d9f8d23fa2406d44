// ReadAnalogFile: kept apart from analog_io.cc so that the CSV / STO code links without the
// C3D reader.
#include <cctype>

#include <fstream>

#include "emg/analog_io.h"
#include "emg/smartwheel.h"
#include "mocap/c3d.h"

namespace cosim::emg {
namespace {
std::string LowerExt(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

mocap::AnalogData ReadAnalogFile(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : LowerExt(path.substr(dot + 1));
  if (ext == "c3d") {
    mocap::AnalogData a = mocap::ReadC3d(path).analog;
    if (a.NumChannels() == 0) throw mocap::MocapError(path + ": the C3D file has no analog channels");
    return a;
  }
  if (ext == "csv" || ext == "txt") {
    // A SmartWheel's own export has no header row: recognise it by its rows.
    std::ifstream f(path, std::ios::binary);
    std::string head(4096, '\0');
    if (f) {
      f.read(head.data(), static_cast<std::streamsize>(head.size()));
      head.resize(static_cast<size_t>(f.gcount()));
      if (LooksLikeSmartWheel(head)) return ReadSmartWheelCsv(path);
    }
    return ReadAnalogCsv(path);
  }
  if (ext == "sto" || ext == "mot") {
    const mocap::Table t = mocap::ReadSto(path);
    std::vector<std::vector<double>> cols(static_cast<size_t>(t.NumColumns()));
    for (int c = 0; c < t.NumColumns(); ++c)
      for (int r = 0; r < t.NumRows(); ++r) cols[c].push_back(t.data(r, c));
    return AnalogFromTable(t.time, t.labels, std::move(cols), path);
  }
  throw mocap::MocapError(path + ": unknown analog file type '." + ext + "' (expected .c3d, .csv, .sto or .mot)");
}

}  // namespace cosim::emg
