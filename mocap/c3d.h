// C3D motion-capture files (https://www.c3d.org), reader and writer.
//
// Supported: processor types Intel (84), DEC (85, VAX F-floats) and MIPS (86, big-endian);
// integer (POINT:SCALE > 0) and float (POINT:SCALE < 0) storage; the full parameter section
// (char / byte / int16 / float parameters of any dimension); 3D points with the residual word
// (negative residual = invalid sample -> NaN); point labels (POINT:LABELS, LABELS2, ...),
// POINT:UNITS (mm, cm, m -> metres); analog channels with ANALOG:SCALE, ANALOG:OFFSET,
// ANALOG:GEN_SCALE, ANALOG:FORMAT (SIGNED/UNSIGNED), ANALOG:USED, ANALOG:RATE, labels, units;
// more than 65535 frames (TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD, or POINT:FRAMES).
//
// The reader treats files as untrusted: every offset and size is bounds-checked against the
// file, allocation is capped by the file size, and any inconsistency throws MocapError naming
// the file and the byte offset / parameter / frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mocap/marker_data.h"

namespace cosim::mocap {

enum class C3dProcessor : int { kIntel = 84, kDec = 85, kMips = 86 };

// One parameter of the parameter section, decoded to host values.
struct C3dParameter {
  std::string group;        // group name, upper case as in file (e.g. "POINT")
  std::string name;         // parameter name (e.g. "LABELS")
  std::string description;
  int type = 0;             // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;    // dimensions, first varies fastest (empty = scalar)
  bool locked = false;      // negative name length in the file
  // Exactly one of these is filled, by type:
  //  char:  strings = the array split along dims[0] (string length), trailing blanks trimmed;
  //         a 1-D char parameter is one string.
  //  byte:  ints (unsigned 0..255);  int16: ints (signed);  float: floats.
  std::vector<std::string> strings;
  std::vector<int> ints;
  std::vector<float> floats;

  std::size_t NumElements() const;  // product of dims (1 for scalar)
  // Element i as a number (ints or floats). Throws MocapError if out of range or char.
  double Number(std::size_t i = 0) const;
};

struct C3dFile {
  MarkerTrajectories markers;  // metres; time_s[f] = f / POINT:RATE (0 at first_frame)
  AnalogData analog;           // scaled: (raw - offset) * channel_scale * gen_scale
  // residuals[f][m]: the residual of point m at frame f in file units (|POINT:SCALE| * low
  // byte of the residual word); -1 if invalid. Same shape as markers.positions.
  std::vector<std::vector<float>> residuals;
  std::vector<C3dParameter> parameters;
  int first_frame = 1;                      // 1-based, as in the file
  int last_frame = 0;                       // inclusive
  C3dProcessor processor = C3dProcessor::kIntel;
  double point_scale = -1.0;                // POINT:SCALE (negative = float storage)
  int analog_samples_per_frame = 0;         // header analog values per frame / ANALOG:USED
  // Quirks read anyway, each naming the file, what was odd and what was assumed (parameter
  // section longer than declared, frame counts that disagree, ANALOG:RATE against the header
  // layout, ...). Also copied into markers.warnings and analog.warnings.
  std::vector<std::string> warnings;

  // "GROUP:NAME" (case-insensitive) -> parameter, nullptr if absent.
  const C3dParameter* FindParameter(const std::string& group_colon_name) const;
  // Same but throws MocapError if absent.
  const C3dParameter& Parameter(const std::string& group_colon_name) const;
  // Convenience getters; throw MocapError if absent / wrong type / index out of range.
  double GetNumber(const std::string& group_colon_name, std::size_t index = 0) const;
  std::string GetString(const std::string& group_colon_name, std::size_t index = 0) const;
  std::vector<std::string> GetStrings(const std::string& group_colon_name) const;
};

// Reads a C3D file. Throws MocapError on any malformed, truncated or inconsistent input.
C3dFile ReadC3d(const std::string& path);

// Same from memory; `source_name` is used in error messages.
C3dFile ParseC3d(const std::uint8_t* data, std::size_t size, const std::string& source_name);

// Options for writing a C3D (mainly to produce test files for every storage variant).
struct C3dWriteOptions {
  C3dProcessor processor = C3dProcessor::kIntel;
  bool float_storage = true;      // false: int16 storage with |point_scale|
  double point_scale = 0.1;       // [file units per integer step] for int16 storage (> 0)
  std::string units = "mm";       // POINT:UNITS; positions are converted from metres
  int first_frame = 1;
  // > 65535 frames are always supported: the writer sets TRIAL:ACTUAL_START_FIELD /
  // ACTUAL_END_FIELD and a float POINT:FRAMES when needed.
  bool write_trial_fields = true;  // false: rely on float POINT:FRAMES alone
  // Analog encoding: raw = value / (scale[c] * gen_scale) + offset[c]; empty = 1 and 0.
  std::vector<double> analog_scale;
  std::vector<int> analog_offset;
  double analog_gen_scale = 1.0;
  bool analog_unsigned = false;   // ANALOG:FORMAT "UNSIGNED" (int16 storage only)
};

// Encodes markers (+ analog; analog.samples[c].size() must equal
// markers.NumFrames() * (analog.rate_hz / markers.rate_hz)) as C3D bytes. NaN markers are
// written invalid (residual -1, coordinates 0). Throws MocapError on inconsistent input or a
// value that does not fit int16 storage.
std::vector<std::uint8_t> EncodeC3d(const MarkerTrajectories& markers, const AnalogData& analog,
                                    const C3dWriteOptions& options = {});
void WriteC3d(const std::string& path, const MarkerTrajectories& markers,
              const AnalogData& analog, const C3dWriteOptions& options = {});

}  // namespace cosim::mocap
