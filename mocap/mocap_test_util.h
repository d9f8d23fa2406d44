// Helpers shared by the mocap tests (header only, tests only; not installed).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/marker_data.h"

namespace cosim::mocap::testing {

inline const std::string kData = std::string(COSIM_SOURCE_DIR) + "/mocap/testdata/";

inline std::vector<std::uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Expects `fn` to throw MocapError whose message contains every string in `parts`.
template <typename Fn>
void ExpectMocapError(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception";
  } catch (const MocapError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

// The warning containing every string in `parts` (ADD_FAILURE and "" if none does).
inline std::string WarningWith(const std::vector<std::string>& warnings, const std::vector<std::string>& parts) {
  for (const std::string& w : warnings) {
    bool all = true;
    for (const std::string& p : parts) all = all && w.find(p) != std::string::npos;
    if (all) return w;
  }
  std::string list;
  for (const std::string& w : warnings) list += "\n  " + w;
  ADD_FAILURE() << "no warning with all of the expected parts; warnings:" << list;
  return "";
}

// Test-side walk of an Intel C3D parameter section (independent of the reader): where each
// parameter is, to corrupt specific values.
struct ParamLoc {
  std::string key;            // GROUP:NAME
  std::size_t item = 0;       // byte offset of the item (its name length byte)
  std::size_t offset_word = 0;  // byte offset of its "offset to the next item" word
  std::size_t type_byte = 0;  // byte offset of the type
  std::size_t dims = 0;       // byte offset of the first dimension
  std::size_t data = 0;       // byte offset of the first element
  int type = 0;               // -1, 1, 2, 4
  int ndims = 0;
  std::size_t count = 0;      // number of elements
};

inline std::vector<ParamLoc> LocateParameters(const std::vector<std::uint8_t>& b) {
  std::vector<ParamLoc> out;
  std::map<int, std::string> groups;
  std::vector<std::pair<int, ParamLoc>> pending;
  std::size_t pos = (b[0] - 1) * 512 + 4;
  while (pos + 4 < b.size()) {
    const int len = std::abs(static_cast<std::int8_t>(b[pos]));
    const int gid = static_cast<std::int8_t>(b[pos + 1]);
    if (len == 0 || gid == 0) break;
    const std::string name(reinterpret_cast<const char*>(&b[pos + 2]), len);
    const std::size_t off = pos + 2 + len;
    const int next = static_cast<std::int16_t>(b[off] | (b[off + 1] << 8));
    if (gid < 0) {
      groups[-gid] = name;
    } else {
      ParamLoc l;
      l.item = pos;
      l.offset_word = off;
      l.type_byte = off + 2;
      l.type = static_cast<std::int8_t>(b[off + 2]);
      l.ndims = b[off + 3];
      l.dims = off + 4;
      l.count = 1;
      for (int d = 0; d < l.ndims; ++d) l.count *= b[off + 4 + d];
      l.data = off + 4 + l.ndims;
      l.key = name;
      pending.emplace_back(gid, l);
    }
    if (next <= 0) break;
    pos = off + next;
  }
  for (auto& [gid, l] : pending) {
    l.key = groups[gid] + ":" + l.key;
    out.push_back(l);
  }
  return out;
}

inline ParamLoc FindLoc(const std::vector<std::uint8_t>& b, const std::string& key) {
  for (const ParamLoc& l : LocateParameters(b))
    if (l.key == key) return l;
  ADD_FAILURE() << key << " not found";
  return {};
}

}  // namespace cosim::mocap::testing
