// C3D writer: produces files for every processor type and storage format (used by the tests
// to exercise the reader, and by users to export data).
#include <cmath>
#include <fstream>

#include "mocap/c3d.h"
#include "mocap/c3d_binary.h"
#include "mocap/file_output.h"

namespace cosim::mocap {
namespace {

constexpr std::size_t kBlock = 512;

[[noreturn]] void Fail(const std::string& what) { throw MocapError("C3D writer: " + what); }

// Serialises the parameter section in the file's processor format.
class ParamWriter {
 public:
  explicit ParamWriter(C3dProcessor proc) : proc_(proc) {}

  void Group(int id, const std::string& name) {
    Header(name, static_cast<std::int8_t>(-id));
    const std::size_t off = Offset();
    bytes_.push_back(0);  // description length
    Close(off);
  }
  void Int16(int group, const std::string& name, const std::vector<int>& v, bool scalar = false) {
    const std::size_t off = Start(group, name, 2, scalar ? std::vector<int>{} : std::vector<int>{int(v.size())});
    for (int x : v) {
      if (x < -32768 || x > 65535) Fail("parameter " + name + " value " + std::to_string(x) + " does not fit 16 bits");
      Put16(static_cast<std::uint16_t>(x & 0xFFFF));
    }
    Finish(off);
  }
  void Float(int group, const std::string& name, const std::vector<float>& v, bool scalar = false) {
    const std::size_t off = Start(group, name, 4, scalar ? std::vector<int>{} : std::vector<int>{int(v.size())});
    for (float x : v) {
      std::uint8_t b[4];
      if (!c3d_binary::StoreFloat(b, x, proc_)) Fail("parameter " + name + " value not representable as a DEC float");
      bytes_.insert(bytes_.end(), b, b + 4);
    }
    Finish(off);
  }
  // Strings padded to a common length; a 1-D char array if `one` (single string).
  void Chars(int group, const std::string& name, const std::vector<std::string>& s, bool one = false) {
    std::size_t len = 0;
    for (const auto& x : s) len = std::max(len, x.size());
    if (len > 255 || s.size() > 255) Fail("parameter " + name + " strings too long or too many");
    const std::size_t off = Start(group, name, -1, one ? std::vector<int>{int(len)} : std::vector<int>{int(len), int(s.size())});
    for (const auto& x : s) {
      std::string p = x;
      p.resize(len, ' ');
      bytes_.insert(bytes_.end(), p.begin(), p.end());
    }
    Finish(off);
  }
  std::vector<std::uint8_t> Finalize() {
    bytes_.push_back(0);  // name length 0: end of parameters
    bytes_.push_back(0);
    return bytes_;
  }

 private:
  void Header(const std::string& name, std::int8_t id) {
    bytes_.push_back(static_cast<std::uint8_t>(name.size()));
    bytes_.push_back(static_cast<std::uint8_t>(id));
    bytes_.insert(bytes_.end(), name.begin(), name.end());
  }
  std::size_t Offset() {  // reserve the offset word, return its position
    const std::size_t pos = bytes_.size();
    bytes_.push_back(0);
    bytes_.push_back(0);
    return pos;
  }
  void Close(std::size_t off_pos) {
    const std::size_t delta = bytes_.size() - off_pos;
    if (delta > 32767) Fail("parameter too large");
    c3d_binary::StoreU16(&bytes_[off_pos], static_cast<std::uint16_t>(delta), proc_);
  }
  std::size_t Start(int group, const std::string& name, int type, const std::vector<int>& dims) {
    Header(name, static_cast<std::int8_t>(group));
    const std::size_t off = Offset();
    bytes_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(type)));
    bytes_.push_back(static_cast<std::uint8_t>(dims.size()));
    for (int d : dims) {
      if (d < 0 || d > 255) Fail("parameter " + name + " dimension " + std::to_string(d) + " exceeds 255");
      bytes_.push_back(static_cast<std::uint8_t>(d));
    }
    return off;
  }
  void Finish(std::size_t off) {
    bytes_.push_back(0);  // description length
    Close(off);
  }
  void Put16(std::uint16_t v) {
    std::uint8_t b[2];
    c3d_binary::StoreU16(b, v, proc_);
    bytes_.insert(bytes_.end(), b, b + 2);
  }

  C3dProcessor proc_;
  std::vector<std::uint8_t> bytes_;
};

double MetresToUnits(const std::string& units) {
  if (units == "mm") return 1000.0;
  if (units == "cm") return 100.0;
  if (units == "m") return 1.0;
  Fail("units '" + units + "' must be mm, cm or m");
}

}  // namespace

std::vector<std::uint8_t> EncodeC3d(const MarkerTrajectories& markers, const AnalogData& analog,
                                    const C3dWriteOptions& o) {
  const C3dProcessor proc = o.processor;
  const std::size_t n_frames = markers.time_s.size();
  const std::size_t n_points = markers.names.size();
  const std::size_t n_channels = analog.names.size();
  if (markers.positions.size() != n_frames) Fail("positions and time_s sizes differ");
  for (const auto& row : markers.positions)
    if (row.size() != n_points) Fail("a positions row has the wrong number of markers");
  if (!(markers.rate_hz > 0.0)) Fail("markers.rate_hz must be > 0");
  if (n_points > 65535) Fail("more than 65535 points");
  std::size_t spf = 0;
  if (n_channels > 0) {
    const double ratio = analog.rate_hz / markers.rate_hz;
    spf = static_cast<std::size_t>(std::lround(ratio));
    if (spf == 0 || std::abs(ratio - static_cast<double>(spf)) > 1e-9 * ratio)
      Fail("analog rate must be an integer multiple of the marker rate");
    if (analog.samples.size() != n_channels) Fail("analog.samples size differs from names");
    for (const auto& s : analog.samples)
      if (s.size() != n_frames * spf) Fail("analog channel length must be frames * samples per frame");
    if (n_channels * spf > 65535) Fail("too many analog values per frame");
  }
  if (!o.float_storage && !(o.point_scale > 0.0)) Fail("point_scale must be > 0 for int16 storage");
  if (o.first_frame < 1) Fail("first_frame must be >= 1");
  const double per_metre = MetresToUnits(o.units);
  const float scale = o.float_storage ? -static_cast<float>(std::abs(o.point_scale)) : static_cast<float>(o.point_scale);
  std::vector<float> a_scale(n_channels, 1.0f);
  std::vector<int> a_offset(n_channels, 0);
  if (!o.analog_scale.empty()) {
    if (o.analog_scale.size() != n_channels) Fail("analog_scale size differs from the channel count");
    for (std::size_t c = 0; c < n_channels; ++c) a_scale[c] = static_cast<float>(o.analog_scale[c]);
  }
  if (!o.analog_offset.empty()) {
    if (o.analog_offset.size() != n_channels) Fail("analog_offset size differs from the channel count");
    a_offset = o.analog_offset;
  }
  const float gen_scale = static_cast<float>(o.analog_gen_scale);
  const std::uint64_t last = static_cast<std::uint64_t>(o.first_frame) + n_frames - 1;

  // Parameter section (built twice: POINT:DATA_START depends on its own size).
  auto build_params = [&](int data_start_block) {
    ParamWriter pw(proc);
    pw.Group(1, "POINT");
    pw.Int16(1, "USED", {int(n_points)}, true);
    pw.Float(1, "SCALE", {scale}, true);
    pw.Float(1, "RATE", {static_cast<float>(markers.rate_hz)}, true);
    pw.Int16(1, "DATA_START", {data_start_block}, true);
    if (n_frames > 65535) pw.Float(1, "FRAMES", {static_cast<float>(n_frames)}, true);
    else pw.Int16(1, "FRAMES", {int(n_frames)}, true);
    pw.Chars(1, "UNITS", {o.units}, true);
    // 255 labels per parameter: LABELS, LABELS2, LABELS3, ...
    for (std::size_t start = 0, k = 1; k == 1 || start < n_points; start += 255, ++k) {
      std::vector<std::string> labels(markers.names.begin() + std::min(start, n_points),
                                      markers.names.begin() + std::min(start + 255, n_points));
      pw.Chars(1, k == 1 ? "LABELS" : "LABELS" + std::to_string(k), labels);
    }
    pw.Group(2, "ANALOG");
    pw.Int16(2, "USED", {int(n_channels)}, true);
    pw.Float(2, "RATE", {static_cast<float>(n_channels > 0 ? analog.rate_hz : 0.0)}, true);
    pw.Float(2, "GEN_SCALE", {gen_scale}, true);
    pw.Float(2, "SCALE", a_scale);
    pw.Int16(2, "OFFSET", a_offset);
    pw.Chars(2, "FORMAT", {o.analog_unsigned ? "UNSIGNED" : "SIGNED"}, true);
    if (n_channels > 0) {
      pw.Chars(2, "LABELS", analog.names);
      std::vector<std::string> units = analog.units;
      units.resize(n_channels);
      pw.Chars(2, "UNITS", units);
    }
    if (o.write_trial_fields && (last > 65535 || n_frames > 65535)) {
      pw.Group(3, "TRIAL");
      auto words = [](std::uint64_t v) { return std::vector<int>{int(v & 0xFFFF), int((v >> 16) & 0xFFFF)}; };
      pw.Int16(3, "ACTUAL_START_FIELD", words(static_cast<std::uint64_t>(o.first_frame)));
      pw.Int16(3, "ACTUAL_END_FIELD", words(last));
    }
    return pw.Finalize();
  };
  std::vector<std::uint8_t> params = build_params(0);
  const std::size_t param_blocks = (params.size() + 4 + kBlock - 1) / kBlock;
  if (param_blocks > 255) Fail("parameter section exceeds 255 blocks");
  const std::size_t data_block = 2 + param_blocks;  // 1-based block number
  if (data_block > 32767) Fail("data start block too large");
  params = build_params(static_cast<int>(data_block));

  const std::size_t word = o.float_storage ? 4 : 2;
  const std::size_t frame_bytes = (4 * n_points + n_channels * spf) * word;
  std::vector<std::uint8_t> out((data_block - 1) * kBlock + frame_bytes * n_frames, 0);

  // Header block.
  auto put16 = [&](std::size_t pos, std::uint64_t v) {
    c3d_binary::StoreU16(&out[pos], static_cast<std::uint16_t>(v & 0xFFFF), proc);
  };
  out[0] = 2;
  out[1] = 0x50;
  put16(2, n_points);
  put16(4, n_channels * spf);
  put16(6, std::min<std::uint64_t>(o.first_frame, 65535));
  put16(8, std::min<std::uint64_t>(last, 65535));
  put16(10, 10);
  if (!c3d_binary::StoreFloat(&out[12], scale, proc)) Fail("scale not representable");
  put16(16, data_block);
  put16(18, spf);
  if (!c3d_binary::StoreFloat(&out[20], static_cast<float>(markers.rate_hz), proc)) Fail("rate not representable");
  // Parameter section header + parameters.
  const std::size_t ps = kBlock;
  out[ps + 0] = 1;
  out[ps + 1] = 0x50;
  out[ps + 2] = static_cast<std::uint8_t>(param_blocks);
  out[ps + 3] = static_cast<std::uint8_t>(static_cast<int>(proc));
  std::copy(params.begin(), params.end(), out.begin() + ps + 4);

  // Data.
  std::uint8_t* q = out.data() + (data_block - 1) * kBlock;
  auto put_float = [&](double v, const char* what) {
    if (!std::isfinite(v) || std::abs(v) > 3.0e38) Fail(std::string(what) + " value " + std::to_string(v) + " not representable");
    if (!c3d_binary::StoreFloat(q, static_cast<float>(v), proc))
      Fail(std::string(what) + " value " + std::to_string(v) + " not representable as a DEC float");
    q += 4;
  };
  auto put_int = [&](double v, double lo, double hi, const char* what) {
    const double r = std::round(v);
    if (!(r >= lo && r <= hi)) Fail(std::string(what) + " value " + std::to_string(v) + " does not fit 16 bits");
    c3d_binary::StoreU16(q, static_cast<std::uint16_t>(static_cast<std::int64_t>(r) & 0xFFFF), proc);
    q += 2;
  };
  // Nothing non-finite is written: a missing marker (NaN in all three coordinates) is stored
  // invalid (residual -1, coordinates 0); any other non-finite value is an error.
  for (std::size_t f = 0; f < n_frames; ++f) {
    for (std::size_t k = 0; k < n_points; ++k) {
      const Eigen::Vector3d& p = markers.positions[f][k];
      if (!p.allFinite() && !p.array().isNaN().all())
        Fail("marker " + markers.names[k] + " frame " + std::to_string(f) +
             " has a non-finite coordinate; only a wholly missing marker (NaN NaN NaN) is allowed");
    }
    for (std::size_t c = 0; c < n_channels; ++c)
      for (std::size_t s = 0; s < spf; ++s)
        if (!std::isfinite(analog.samples[c][f * spf + s]))
          Fail("analog channel " + analog.names[c] + " sample " + std::to_string(f * spf + s) + " is not finite");
  }
  for (std::size_t f = 0; f < n_frames; ++f) {
    for (std::size_t k = 0; k < n_points; ++k) {
      const Eigen::Vector3d& p = markers.positions[f][k];
      const bool valid = p.allFinite();
      for (int c = 0; c < 3; ++c) {
        const double u = valid ? p[c] * per_metre : 0.0;
        if (o.float_storage) put_float(u, "coordinate");
        else put_int(u / static_cast<double>(scale), -32768, 32767, "coordinate");
      }
      if (o.float_storage) put_float(valid ? 0.0 : -1.0, "residual");
      else put_int(valid ? 0.0 : -1.0, -32768, 32767, "residual");
    }
    for (std::size_t s = 0; s < spf; ++s)
      for (std::size_t c = 0; c < n_channels; ++c) {
        const double v = analog.samples[c][f * spf + s];
        const double raw = v / (static_cast<double>(a_scale[c]) * static_cast<double>(gen_scale)) + a_offset[c];
        if (o.float_storage) put_float(raw, "analog");
        else if (o.analog_unsigned) put_int(raw, 0, 65535, "analog");
        else put_int(raw, -32768, 32767, "analog");
      }
  }
  return out;
}

void WriteC3d(const std::string& path, const MarkerTrajectories& markers, const AnalogData& analog,
              const C3dWriteOptions& options) {
  const std::vector<std::uint8_t> bytes = EncodeC3d(markers, analog, options);
  WriteFileAtomically(path, "C3D", [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace cosim::mocap
