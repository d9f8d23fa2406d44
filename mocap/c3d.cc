#include "mocap/c3d.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "mocap/c3d_binary.h"
#include "mocap/text_util.h"

namespace cosim::mocap {
namespace {

using c3d_binary::LoadFloat;
using c3d_binary::LoadI16;
using c3d_binary::LoadU16;

constexpr std::size_t kBlock = 512;
// A file with no point or analog values per frame still has a frame count; cap it so a
// corrupted count cannot allocate gigabytes of time stamps.
constexpr std::uint64_t kMaxEmptyFrames = 100000;

std::string Upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

std::string TrimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t' || s.back() == '\r' ||
                        s.back() == '\n'))
    s.pop_back();
  return s;
}

std::string Trim(std::string s) {
  s = TrimRight(std::move(s));
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\0' || s[i] == '\t')) ++i;
  return s.substr(i);
}

// Bounds-checked access to the file bytes in the file's processor format.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size, const std::string& source)
      : data_(data), size_(size), source_(source) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw MocapError("C3D " + source_ + ": " + what);
  }
  [[noreturn]] void FailAt(std::size_t offset, const std::string& what) const {
    Fail("byte offset " + std::to_string(offset) + ": " + what);
  }
  void Need(std::size_t offset, std::size_t n, const std::string& what) const {
    if (offset > size_ || n > size_ - offset)
      FailAt(offset, "file truncated: " + what + " needs " + std::to_string(n) + " bytes, file has " +
                         std::to_string(size_) + " bytes");
  }
  std::uint8_t U8(std::size_t o, const char* what) const {
    Need(o, 1, what);
    return data_[o];
  }
  std::int8_t I8(std::size_t o, const char* what) const { return static_cast<std::int8_t>(U8(o, what)); }
  std::uint16_t U16(std::size_t o, const char* what) const {
    Need(o, 2, what);
    return LoadU16(data_ + o, proc_);
  }
  std::int16_t I16(std::size_t o, const char* what) const {
    Need(o, 2, what);
    return LoadI16(data_ + o, proc_);
  }
  double F32(std::size_t o, const char* what) const {
    Need(o, 4, what);
    return LoadFloat(data_ + o, proc_);
  }
  const std::uint8_t* Ptr(std::size_t o) const { return data_ + o; }
  std::size_t size() const { return size_; }
  const std::string& source() const { return source_; }
  void set_processor(C3dProcessor p) { proc_ = p; }
  C3dProcessor processor() const { return proc_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  const std::string& source_;
  C3dProcessor proc_ = C3dProcessor::kIntel;
};

std::string ParamName(const C3dParameter& p) { return p.group + ":" + p.name; }

// The parameter section as read: the parameters, and where a broken parameter chain was
// cut (see ParseParameters).
struct ParameterSection {
  std::vector<C3dParameter> parameters;
  std::size_t broken_at = 0;  // byte offset of the item that could not be read; 0 = intact
  std::string broken_what;    // why
};

// Parses the parameter section starting at byte `start`, declared `num_blocks` blocks long.
// `hard_end` is the first byte that cannot belong to it (the data section start when that
// lies after the parameters, else the end of the file).
//
// Quirks read with a warning (in `warnings`):
//  - an item that starts inside the declared section but whose data runs past it (writers
//    that miscount the block count); the chain may then continue past the declared end, up
//    to hard_end;
//  - a character parameter (labels, units, descriptions) whose declared size runs past
//    hard_end: the whole strings before hard_end are kept and the section ends there;
//  - a broken chain (invalid type, an offset pointing backwards or inside the previous
//    item, an item past hard_end) after at least one parameter: the parameters before it are
//    kept and `broken_at` says where it broke; ParseC3d refuses the file if what was lost is
//    needed to interpret the data.
ParameterSection ParseParameters(const Bytes& b, std::size_t start, std::size_t num_blocks, std::size_t hard_end,
                                 std::vector<std::string>* warnings) {
  const std::size_t declared_end = std::min(b.size(), start + num_blocks * kBlock);
  hard_end = std::max(std::min(hard_end, b.size()), declared_end);
  std::size_t end = declared_end;  // grows to hard_end once an item runs past declared_end
  auto overrun = [&](std::size_t item_end, const std::string& name) {
    if (item_end <= end) return;
    if (end == declared_end)
      warnings->push_back("C3D " + b.source() + ": the parameter section is declared " + std::to_string(num_blocks) +
                          " blocks long (to byte " + std::to_string(declared_end) + ") but parameter " + name +
                          " ends at byte " + std::to_string(item_end) + "; reading parameters up to byte " +
                          std::to_string(hard_end) + " (" +
                          (hard_end < b.size() ? "the data section start" : "the end of the file") + ")");
    end = hard_end;
  };
  std::map<int, std::string> groups;
  struct Pending {
    C3dParameter p;
    int group_id;
  };
  std::vector<Pending> params;
  ParameterSection out;
  // Zero-length strings and overlapping chains could otherwise make a small section decode
  // into huge arrays: cap the total number of decoded elements by the section size.
  std::size_t budget = 4 * (hard_end > start ? hard_end - start : 0) + 65536;
  auto spend = [&](std::size_t n, std::size_t at, const std::string& name) {
    if (n > budget) b.FailAt(at, "parameter " + name + " has too many elements for the parameter section");
    budget -= n;
  };
  bool truncated = false;  // a character parameter was cut at hard_end: nothing follows
  std::size_t pos = start + 4;
  while (!truncated && pos + 2 <= end) {
    const int name_len_signed = b.I8(pos, "parameter name length");
    const int group_id = b.I8(pos + 1, "parameter group id");
    if (name_len_signed == 0 || group_id == 0) break;  // end of section
    std::string name;
    std::size_t off_pos = 0, item_end = 0;
    int next_offset = 0;
    try {
      const std::size_t name_len = static_cast<std::size_t>(std::abs(name_len_signed));
      b.Need(pos + 2, name_len + 2, "parameter name");
      name = std::string(reinterpret_cast<const char*>(b.Ptr(pos + 2)), name_len);
      off_pos = pos + 2 + name_len;
      next_offset = b.I16(off_pos, "offset to next parameter");
      if (off_pos + 2 > hard_end) b.FailAt(off_pos, "parameter " + name + " extends past the parameter section");
      std::size_t q = off_pos + 2;
      if (group_id < 0) {
        const std::size_t desc_len = b.U8(q, "group description length");
        b.Need(q + 1, desc_len, "group description");
        groups[-group_id] = Upper(Trim(name));
        item_end = q + 1 + desc_len;
      } else {
        Pending pend;
        pend.group_id = group_id;
        C3dParameter& p = pend.p;
        p.name = Upper(Trim(name));
        p.locked = name_len_signed < 0;
        p.type = b.I8(q, "parameter type");
        if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
          b.FailAt(q, "parameter " + p.name + " has invalid type " + std::to_string(p.type) +
                          " (expected -1, 1, 2 or 4)");
        const std::size_t ndims = b.U8(q + 1, "parameter dimension count");
        b.Need(q + 2, ndims, "parameter dimensions");
        std::size_t count = 1;
        const std::size_t elem = static_cast<std::size_t>(std::abs(p.type));
        for (std::size_t d = 0; d < ndims; ++d) {
          const int dim = b.Ptr(q + 2)[d];
          p.dims.push_back(dim);
          count *= static_cast<std::size_t>(dim);
          if (count * elem > b.size()) b.FailAt(q + 2 + d, "parameter " + p.name + " dimensions exceed the file size");
        }
        const std::size_t data_pos = q + 2 + ndims;
        std::size_t nbytes = count * elem;
        spend(count, q + 2, p.name);
        if (data_pos + nbytes > hard_end && p.type == -1 && data_pos <= hard_end) {
          // Declared longer than the room left: keep the whole strings before hard_end.
          const std::size_t room = hard_end - data_pos;
          const std::size_t len = ndims <= 1 ? room : static_cast<std::size_t>(p.dims[0]);
          const std::size_t strings = ndims <= 1 ? 1 : (len == 0 ? 0 : room / len);
          nbytes = ndims <= 1 ? room : strings * len;
          warnings->push_back("C3D " + b.source() + ": byte offset " + std::to_string(data_pos) + ": parameter " +
                              p.name + " declares " + std::to_string(count) + " characters but only " +
                              std::to_string(room) + " bytes are left before byte " + std::to_string(hard_end) +
                              "; kept " + (ndims <= 1 ? "them" : "its first " + std::to_string(strings) + " strings") +
                              " and ignored any parameter after it");
          truncated = true;
          if (ndims <= 1) {
            p.strings.push_back(TrimRight(std::string(reinterpret_cast<const char*>(b.Ptr(data_pos)), room)));
            p.dims.assign({static_cast<int>(std::min<std::size_t>(room, 255))});
          } else {
            for (std::size_t i = 0; i < strings; ++i)
              p.strings.push_back(TrimRight(std::string(reinterpret_cast<const char*>(b.Ptr(data_pos + i * len)), len)));
            p.dims.assign({static_cast<int>(len), static_cast<int>(strings)});
          }
          overrun(data_pos + nbytes, p.name);
          params.push_back(std::move(pend));
          break;
        }
        b.Need(data_pos, nbytes, "data of parameter " + p.name);
        if (data_pos + nbytes > hard_end)
          b.FailAt(data_pos, "data of parameter " + p.name + " extends past the parameter section");
        if (p.type == -1) {
          const char* c = reinterpret_cast<const char*>(b.Ptr(data_pos));
          if (ndims <= 1) {
            p.strings.push_back(TrimRight(std::string(c, nbytes)));
          } else {
            const std::size_t len = static_cast<std::size_t>(p.dims[0]);
            std::size_t n = 1;  // number of strings = product of dims[1..]
            for (std::size_t d = 1; d < ndims; ++d) {
              n *= static_cast<std::size_t>(p.dims[d]);
              if (n > b.size()) b.FailAt(q + 2, "parameter " + p.name + " has too many strings");
            }
            spend(n, q + 2, p.name);
            for (std::size_t i = 0; i < n; ++i)
              p.strings.push_back(len == 0 ? std::string() : TrimRight(std::string(c + i * len, len)));
          }
        } else if (p.type == 1) {
          for (std::size_t i = 0; i < count; ++i) p.ints.push_back(b.Ptr(data_pos)[i]);
        } else if (p.type == 2) {
          for (std::size_t i = 0; i < count; ++i) p.ints.push_back(b.I16(data_pos + 2 * i, "int16 parameter"));
        } else {
          for (std::size_t i = 0; i < count; ++i)
            p.floats.push_back(static_cast<float>(b.F32(data_pos + 4 * i, "float parameter")));
        }
        const std::size_t desc_pos = data_pos + nbytes;
        const std::size_t desc_len = b.U8(desc_pos, "parameter description length");
        b.Need(desc_pos + 1, desc_len, "parameter description");
        p.description = TrimRight(std::string(reinterpret_cast<const char*>(b.Ptr(desc_pos + 1)), desc_len));
        item_end = desc_pos + 1 + desc_len;
        if (item_end > hard_end) b.FailAt(desc_pos, "description of parameter " + p.name + " extends past the parameter section");
        params.push_back(std::move(pend));
      }
      overrun(item_end, Upper(Trim(name)));
      if (next_offset == 0) break;  // last parameter
      if (next_offset < 0)
        b.FailAt(off_pos, "negative offset " + std::to_string(next_offset) + " to the next parameter after " + name);
      // Items may not overlap (some writers leave padding between them, which is fine).
      if (off_pos + static_cast<std::size_t>(next_offset) < item_end)
        b.FailAt(off_pos, "offset " + std::to_string(next_offset) + " to the next parameter points inside " + name +
                              " (which ends at byte " + std::to_string(item_end) + ")");
    } catch (const MocapError& e) {
      // Keep what was read before a broken item; ParseC3d decides whether that is enough.
      if (params.empty() && groups.empty()) throw;
      out.broken_at = pos;
      out.broken_what = e.what();
      break;
    }
    pos = off_pos + static_cast<std::size_t>(next_offset);
  }
  out.parameters.reserve(params.size());
  for (Pending& pend : params) {
    auto it = groups.find(pend.group_id);
    pend.p.group = it != groups.end() ? it->second : "GROUP" + std::to_string(pend.group_id);
    out.parameters.push_back(std::move(pend.p));
  }
  if (out.broken_at > 0)
    warnings->push_back("C3D " + b.source() + ": the parameter section is broken at byte offset " +
                        std::to_string(out.broken_at) + " (" + out.broken_what + "); kept the " +
                        std::to_string(out.parameters.size()) + " parameters before it, ignored the rest");
  return out;
}

// Concatenates PREFIX, PREFIX2, PREFIX3, ... string parameters of group (e.g. POINT:LABELS).
std::vector<std::string> ConcatStrings(const C3dFile& f, const std::string& group, const std::string& prefix) {
  std::vector<std::string> all;
  for (int k = 1; k < 1000; ++k) {
    const std::string key = group + ":" + prefix + (k == 1 ? "" : std::to_string(k));
    const C3dParameter* p = f.FindParameter(key);
    if (!p) {
      if (k > 1) break;
      continue;
    }
    for (const std::string& s : p->strings) all.push_back(Trim(s));
  }
  return all;
}

// Non-negative count from a parameter that may be int16 (read as unsigned 16 bit) or float.
std::uint64_t CountParam(const Bytes& b, const C3dParameter& p) {
  if (p.type == 2 && !p.ints.empty()) return static_cast<std::uint16_t>(p.ints[0]);
  if (p.type == 1 && !p.ints.empty()) return static_cast<std::uint64_t>(p.ints[0]);
  if (p.type == 4 && !p.floats.empty()) {
    const double v = p.floats[0];
    if (!(v >= 0.0) || v > 4e9 || v != std::floor(v))
      b.Fail("parameter " + ParamName(p) + " = " + std::to_string(v) + " is not a valid count");
    return static_cast<std::uint64_t>(v);
  }
  b.Fail("parameter " + ParamName(p) + " has no numeric value");
}

// Element i of a numeric parameter; MocapError naming the file and parameter otherwise.
double NumberOf(const Bytes& b, const C3dParameter& p, std::size_t i) {
  const std::size_t n = p.type == 4 ? p.floats.size() : p.ints.size();
  if (p.type == -1) b.Fail("parameter " + ParamName(p) + " is a string, expected a number");
  if (i >= n) b.Fail("parameter " + ParamName(p) + " has " + std::to_string(n) + " elements, needs " + std::to_string(i + 1));
  return p.type == 4 ? static_cast<double>(p.floats[i]) : static_cast<double>(p.ints[i]);
}

// Units per metre (1000 for mm; dividing by it is exactly rounded), 0 if unknown.
double UnitsPerMetre(const std::string& units) {
  const std::string u = Upper(Trim(units));
  if (u == "MM" || u == "MILLIMETERS" || u == "MILLIMETRES") return 1000.0;
  if (u == "CM" || u == "CENTIMETERS" || u == "CENTIMETRES") return 100.0;
  if (u == "M" || u == "METERS" || u == "METRES") return 1.0;
  return 0.0;
}

struct FrameRange {
  std::uint64_t first = 1;
  std::uint64_t count = 0;
};

// The frame range. Sources, in order of precedence: TRIAL:ACTUAL_START_FIELD / END_FIELD
// (word pairs, for > 65535 frames), POINT:FRAMES when > 65535 or the header range is empty,
// the header's first / last frame words. When the sources disagree, the file size decides:
// the data section holds a whole number of frames, padded to a 512-byte block at most, and
// the one source whose count matches that is read, with a warning. A count that no source
// makes fit is a truncated file (MocapError with the byte offset).
FrameRange ResolveFrames(const Bytes& b, C3dFile& f, std::uint64_t h_first, std::uint64_t h_last,
                         std::uint64_t data_start, std::uint64_t bytes_per_frame) {
  struct Source {
    std::string name;
    FrameRange range;
  };
  std::vector<Source> sources;
  const C3dParameter* t_start = f.FindParameter("TRIAL:ACTUAL_START_FIELD");
  const C3dParameter* t_end = f.FindParameter("TRIAL:ACTUAL_END_FIELD");
  if (t_start && t_end && t_start->type == 2 && t_end->type == 2 && t_start->ints.size() >= 2 &&
      t_end->ints.size() >= 2) {
    auto field = [](const C3dParameter& p) {
      return static_cast<std::uint64_t>(static_cast<std::uint16_t>(p.ints[0])) +
             65536ull * static_cast<std::uint16_t>(p.ints[1]);
    };
    const std::uint64_t first = field(*t_start), last = field(*t_end);
    if (last < first)
      b.Fail("TRIAL:ACTUAL_END_FIELD " + std::to_string(last) + " < ACTUAL_START_FIELD " + std::to_string(first));
    sources.push_back({"TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD", {first, last - first + 1}});
  }
  const bool header_ok = h_last >= h_first;
  const Source header{"the header (frames " + std::to_string(h_first) + " to " + std::to_string(h_last) + ")",
                      {h_first, header_ok ? h_last - h_first + 1 : 0}};
  const C3dParameter* p_frames = f.FindParameter("POINT:FRAMES");
  const Source point_frames{"POINT:FRAMES", {h_first, p_frames ? CountParam(b, *p_frames) : 0}};
  const bool frames_first = p_frames && (point_frames.range.count > 65535 || !header_ok);
  if (frames_first) sources.push_back(point_frames);
  if (header_ok || sources.empty()) sources.push_back(header);
  if (p_frames && !frames_first) sources.push_back(point_frames);
  const FrameRange& r0 = sources[0].range;
  if (r0.first > 0x7fffffffull || r0.count > 0x7fffffffull || r0.first + r0.count > 0x80000000ull)
    b.Fail("frame numbers exceed 2^31 (first " + std::to_string(r0.first) + ", count " + std::to_string(r0.count) +
           ", from " + sources[0].name + ")");
  const Source& preferred = sources[0];
  if (bytes_per_frame == 0) {
    if (preferred.range.count > kMaxEmptyFrames)
      b.Fail("frame count " + std::to_string(preferred.range.count) + " with no data per frame");
    return preferred.range;
  }
  const std::uint64_t data_bytes = b.size() - data_start;
  const std::uint64_t available = data_bytes / bytes_per_frame;
  auto fits = [&](const Source& s) { return s.range.count <= available; };
  auto exact = [&](const Source& s) { return fits(s) && data_bytes - s.range.count * bytes_per_frame < kBlock; };
  const Source* chosen = fits(preferred) ? &preferred : nullptr;
  const Source* exact_one = nullptr;
  int n_exact = 0;
  for (const Source& s : sources)
    if (s.range.count != preferred.range.count && exact(s)) {
      exact_one = &s;
      ++n_exact;
    }
  if (!exact(preferred) && n_exact == 1) chosen = exact_one;
  if (!chosen)
    b.FailAt(data_start + available * bytes_per_frame,
             "file truncated: " + std::to_string(preferred.range.count) + " frames of " +
                 std::to_string(bytes_per_frame) + " bytes declared (" + preferred.name + "), room for " +
                 std::to_string(available));
  std::string others;
  for (const Source& s : sources)
    if (s.range.count != chosen->range.count)
      others += (others.empty() ? "" : ", ") + s.name + " says " + std::to_string(s.range.count);
  if (!others.empty())
    f.warnings.push_back("C3D " + b.source() + ": frame counts disagree: " + chosen->name + " says " +
                         std::to_string(chosen->range.count) + ", " + others + "; the data section (" +
                         std::to_string(data_bytes) + " bytes from byte " + std::to_string(data_start) + ", " +
                         std::to_string(bytes_per_frame) + " bytes per frame) holds " + std::to_string(available) +
                         ": read " + std::to_string(chosen->range.count) + " frames");
  return chosen->range;
}

}  // namespace

std::size_t C3dParameter::NumElements() const {
  std::size_t n = 1;
  for (int d : dims) n *= static_cast<std::size_t>(d);
  return n;
}

double C3dParameter::Number(std::size_t i) const {
  if (type == 4) {
    if (i < floats.size()) return floats[i];
  } else if (type == 1 || type == 2) {
    if (i < ints.size()) return ints[i];
  } else {
    throw MocapError("C3D parameter " + group + ":" + name + " is a string, not a number");
  }
  throw MocapError("C3D parameter " + group + ":" + name + ": index " + std::to_string(i) +
                   " out of range (" + std::to_string(type == 4 ? floats.size() : ints.size()) + " elements)");
}

const C3dParameter* C3dFile::FindParameter(const std::string& key) const {
  const std::size_t colon = key.find(':');
  if (colon == std::string::npos) return nullptr;
  const std::string g = Upper(key.substr(0, colon)), n = Upper(key.substr(colon + 1));
  for (const C3dParameter& p : parameters)
    if (p.group == g && p.name == n) return &p;
  return nullptr;
}

const C3dParameter& C3dFile::Parameter(const std::string& key) const {
  const C3dParameter* p = FindParameter(key);
  if (!p) throw MocapError("C3D: parameter " + key + " not found");
  return *p;
}

double C3dFile::GetNumber(const std::string& key, std::size_t index) const {
  return Parameter(key).Number(index);
}

std::string C3dFile::GetString(const std::string& key, std::size_t index) const {
  const C3dParameter& p = Parameter(key);
  if (p.type != -1) throw MocapError("C3D parameter " + key + " is not a string");
  if (index >= p.strings.size())
    throw MocapError("C3D parameter " + key + ": index " + std::to_string(index) + " out of range (" +
                     std::to_string(p.strings.size()) + " strings)");
  return p.strings[index];
}

std::vector<std::string> C3dFile::GetStrings(const std::string& key) const {
  const C3dParameter& p = Parameter(key);
  if (p.type != -1) throw MocapError("C3D parameter " + key + " is not a string");
  return p.strings;
}

C3dFile ParseC3d(const std::uint8_t* data, std::size_t size, const std::string& source) {
  Bytes b(data, size, source);
  C3dFile f;
  b.Need(0, kBlock, "header block");
  const std::size_t param_block = b.U8(0, "parameter block");
  if (b.U8(1, "key") != 0x50)
    b.FailAt(1, "not a C3D file (byte 2 is " + std::to_string(b.U8(1, "key")) + ", expected 80)");
  if (param_block == 0) b.FailAt(0, "parameter section block number is 0");
  const std::size_t param_start = (param_block - 1) * kBlock;
  b.Need(param_start, 4, "parameter section header");
  const int proc = b.U8(param_start + 3, "processor type");
  if (proc != 84 && proc != 85 && proc != 86)
    b.FailAt(param_start + 3, "unknown processor type " + std::to_string(proc) +
                                  " (expected 84 Intel, 85 DEC or 86 MIPS)");
  f.processor = static_cast<C3dProcessor>(proc);
  b.set_processor(f.processor);
  const std::size_t param_blocks = b.U8(param_start + 2, "parameter block count");

  // Header (word n at byte 2(n-1)).
  const std::uint64_t h_points = b.U16(2, "header point count");
  const std::uint64_t h_analog_per_frame = b.U16(4, "header analog count");
  const std::uint64_t h_first = b.U16(6, "header first frame");
  const std::uint64_t h_last = b.U16(8, "header last frame");
  const double h_scale = b.F32(12, "header scale");
  const std::uint64_t h_data_start = b.U16(16, "header data start");
  const std::uint64_t h_analog_spf = b.U16(18, "header analog samples per frame");
  const double h_rate = b.F32(20, "header frame rate");

  // The parameters may run past their declared block count up to the data section.
  const std::size_t data_start_hint = h_data_start > 0 ? (h_data_start - 1) * kBlock : 0;
  const std::size_t param_hard_end = data_start_hint > param_start ? data_start_hint : size;
  ParameterSection section = ParseParameters(b, param_start, param_blocks, param_hard_end, &f.warnings);
  f.parameters = std::move(section.parameters);
  if (section.broken_at > 0) {
    // Only the parameters before the break are known: enough if those that define the data
    // layout and scaling were among them.
    auto refuse = [&](const std::string& lost) {
      b.FailAt(section.broken_at, "the parameter section is broken before " + lost + " (" + section.broken_what + ")");
    };
    if (!f.FindParameter("POINT:USED")) refuse("POINT:USED");
    if (h_points > 0 && !f.FindParameter("POINT:UNITS")) refuse("POINT:UNITS, needed to convert the points");
    if (h_analog_per_frame > 0)
      for (const char* k : {"ANALOG:USED", "ANALOG:SCALE", "ANALOG:OFFSET", "ANALOG:GEN_SCALE", "ANALOG:FORMAT"})
        if (!f.FindParameter(k)) refuse(std::string(k) + ", needed to read the analog channels");
  }

  // Points.
  std::uint64_t n_points = h_points;
  if (const C3dParameter* p = f.FindParameter("POINT:USED")) {
    const std::uint64_t used = CountParam(b, *p);
    if (used != h_points)
      b.Fail("POINT:USED = " + std::to_string(used) + " disagrees with the header point count " +
             std::to_string(h_points) + " (byte offset 2)");
  }
  double scale = h_scale;
  if (const C3dParameter* p = f.FindParameter("POINT:SCALE")) {
    if (p->type == 4 && !p->floats.empty()) scale = p->floats[0];
  }
  if (!std::isfinite(scale)) b.Fail("POINT:SCALE is not finite");
  if (scale == 0.0) scale = h_scale;
  f.point_scale = scale;
  const bool float_storage = scale < 0.0;
  const std::size_t word = float_storage ? 4 : 2;
  double rate = h_rate;
  if (const C3dParameter* p = f.FindParameter("POINT:RATE")) {
    if (p->type == 4 && !p->floats.empty()) rate = p->floats[0];
    else if ((p->type == 2 || p->type == 1) && !p->ints.empty()) rate = p->ints[0];
  }
  std::uint64_t data_start_block = h_data_start;
  if (data_start_block == 0) {
    if (const C3dParameter* p = f.FindParameter("POINT:DATA_START")) data_start_block = CountParam(b, *p);
  }
  if (data_start_block == 0) b.FailAt(16, "data start block is 0");

  // Analog layout: the header's analog values per frame define the data layout.
  std::uint64_t n_channels = 0, spf = 0;
  if (h_analog_per_frame > 0) {
    if (const C3dParameter* p = f.FindParameter("ANALOG:USED")) n_channels = CountParam(b, *p);
    else if (h_analog_spf > 0) n_channels = h_analog_per_frame / h_analog_spf;
    if (n_channels == 0 || h_analog_per_frame % n_channels != 0)
      b.Fail("header says " + std::to_string(h_analog_per_frame) + " analog values per frame, not a multiple of " +
             "ANALOG:USED = " + std::to_string(n_channels));
    spf = h_analog_per_frame / n_channels;
  }
  double analog_rate = rate * static_cast<double>(spf);
  if (n_channels > 0) {
    if (const C3dParameter* p = f.FindParameter("ANALOG:RATE")) {
      const double ar = NumberOf(b, *p, 0);
      if (std::isfinite(ar) && ar > 0.0 && rate > 0.0) {
        const double ratio = ar / rate;
        if (std::abs(ratio - static_cast<double>(spf)) > 1e-6 * std::max(1.0, ratio)) {
          // The samples are stored spf per frame whatever ANALOG:RATE says (the data section
          // size is checked against that layout below): their rate is POINT:RATE * spf.
          f.warnings.push_back("C3D " + source + ": ANALOG:RATE / POINT:RATE = " + text::FormatDouble(ar) + " / " +
                               text::FormatDouble(rate) + " = " + text::FormatDouble(ratio) + " disagrees with the " +
                               std::to_string(spf) + " analog sample(s) per frame of the header (" +
                               std::to_string(h_analog_per_frame) + " values for " + std::to_string(n_channels) +
                               " channels); assumed " + std::to_string(spf) +
                               " per frame, analog rate = POINT:RATE * " + std::to_string(spf) + " = " +
                               text::FormatDouble(analog_rate) + " Hz");
        } else {
          analog_rate = ar;
        }
      }
    }
  }
  f.analog_samples_per_frame = static_cast<int>(spf);

  // Data section bounds.
  const std::uint64_t bytes_per_frame = (4 * n_points + h_analog_per_frame) * word;
  const std::uint64_t data_start = (data_start_block - 1) * kBlock;
  if (data_start > size) b.FailAt(16, "data section starts at byte " + std::to_string(data_start) + " beyond the file end");

  // Frame range.
  const FrameRange frames = ResolveFrames(b, f, h_first, h_last, data_start, bytes_per_frame);
  const std::uint64_t first = frames.first, n_frames = frames.count;
  f.first_frame = static_cast<int>(first);
  f.last_frame = static_cast<int>(first + n_frames) - 1;
  if (n_frames > 0 && !(rate > 0.0 && std::isfinite(rate)))
    b.Fail("POINT:RATE " + std::to_string(rate) + " must be positive and finite");
  if (scale == 0.0 && bytes_per_frame > 0 && n_frames > 0) b.Fail("POINT:SCALE and header scale are 0");

  // Point metadata.
  MarkerTrajectories& m = f.markers;
  const bool rate_ok = rate > 0.0 && std::isfinite(rate);  // else no frames (checked above)
  m.rate_hz = rate_ok ? rate : 0.0;
  double per_metre = 1000.0;
  m.source_units = "mm";
  if (const C3dParameter* p = f.FindParameter("POINT:UNITS")) {
    if (p->type == -1 && !p->strings.empty() && !Trim(p->strings[0]).empty()) {
      m.source_units = Trim(p->strings[0]);
      per_metre = UnitsPerMetre(m.source_units);
      if (per_metre == 0.0) b.Fail("POINT:UNITS '" + m.source_units.substr(0, 20) + "' is not mm, cm or m");
    }
  }
  {
    std::vector<std::string> labels = ConcatStrings(f, "POINT", "LABELS");
    for (std::uint64_t i = 0; i < n_points; ++i)
      m.names.push_back(i < labels.size() && !labels[i].empty() ? labels[i] : "POINT" + std::to_string(i + 1));
  }

  // Analog metadata.
  AnalogData& a = f.analog;
  a.rate_hz = rate_ok && std::isfinite(analog_rate) ? analog_rate : 0.0;
  std::vector<double> ch_scale(n_channels, 1.0), ch_offset(n_channels, 0.0);
  double gen_scale = 1.0;
  bool is_unsigned = false;
  if (n_channels > 0) {
    std::vector<std::string> labels = ConcatStrings(f, "ANALOG", "LABELS");
    std::vector<std::string> units = ConcatStrings(f, "ANALOG", "UNITS");
    for (std::uint64_t c = 0; c < n_channels; ++c) {
      a.names.push_back(c < labels.size() && !labels[c].empty() ? labels[c] : "Channel" + std::to_string(c + 1));
      a.units.push_back(c < units.size() ? units[c] : std::string());
    }
    if (const C3dParameter* p = f.FindParameter("ANALOG:FORMAT"))
      if (p->type == -1 && !p->strings.empty()) is_unsigned = Upper(Trim(p->strings[0])) == "UNSIGNED";
    if (const C3dParameter* p = f.FindParameter("ANALOG:GEN_SCALE")) gen_scale = NumberOf(b, *p, 0);
    if (!std::isfinite(gen_scale)) b.Fail("ANALOG:GEN_SCALE is not finite");
    if (const C3dParameter* p = f.FindParameter("ANALOG:SCALE")) {
      const std::size_t n = p->type == 4 ? p->floats.size() : p->ints.size();
      if (p->type == -1 || n < n_channels)
        b.Fail("ANALOG:SCALE has " + std::to_string(n) + " values for " + std::to_string(n_channels) + " channels");
      for (std::uint64_t c = 0; c < n_channels; ++c) {
        ch_scale[c] = NumberOf(b, *p, c);
        if (!std::isfinite(ch_scale[c])) b.Fail("ANALOG:SCALE[" + std::to_string(c) + "] is not finite");
      }
    }
    if (const C3dParameter* p = f.FindParameter("ANALOG:OFFSET")) {
      const std::size_t n = p->type == 4 ? p->floats.size() : p->ints.size();
      if (p->type == -1 || n < n_channels)
        b.Fail("ANALOG:OFFSET has " + std::to_string(n) + " values for " + std::to_string(n_channels) + " channels");
      for (std::uint64_t c = 0; c < n_channels; ++c) {
        double o = NumberOf(b, *p, c);
        if (is_unsigned && p->type == 2) o = static_cast<std::uint16_t>(p->ints[c]);
        if (!std::isfinite(o)) b.Fail("ANALOG:OFFSET[" + std::to_string(c) + "] is not finite");
        ch_offset[c] = o;
      }
    }
  }

  // Data.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double abs_scale = std::abs(scale);
  m.time_s.resize(n_frames);
  m.positions.assign(n_frames, std::vector<Eigen::Vector3d>(n_points));
  f.residuals.assign(n_frames, std::vector<float>(n_points));
  a.samples.assign(n_channels, std::vector<double>(n_frames * spf));
  const C3dProcessor pr = f.processor;
  for (std::uint64_t fr = 0; fr < n_frames; ++fr) {
    m.time_s[fr] = static_cast<double>(fr) / rate;
    const std::uint8_t* q = data + data_start + fr * bytes_per_frame;
    for (std::uint64_t k = 0; k < n_points; ++k) {
      Eigen::Vector3d p;
      double res_word;
      if (float_storage) {
        p = Eigen::Vector3d(LoadFloat(q, pr), LoadFloat(q + 4, pr), LoadFloat(q + 8, pr));
        res_word = LoadFloat(q + 12, pr);
        q += 16;
      } else {
        p = Eigen::Vector3d(LoadI16(q, pr), LoadI16(q + 2, pr), LoadI16(q + 4, pr)) * scale;
        res_word = LoadI16(q + 6, pr);
        q += 8;
      }
      if (!(res_word >= 0.0) || !p.allFinite()) {  // negative residual (or NaN): invalid
        m.positions[fr][k] = Eigen::Vector3d(nan, nan, nan);
        f.residuals[fr][k] = -1.0f;
      } else {
        m.positions[fr][k] = p / per_metre;
        const std::uint64_t w = res_word > 65535.0 ? 65535u : static_cast<std::uint64_t>(res_word);
        f.residuals[fr][k] = static_cast<float>(static_cast<double>(w & 0xFF) * abs_scale);
      }
    }
    for (std::uint64_t s = 0; s < spf; ++s) {
      for (std::uint64_t c = 0; c < n_channels; ++c) {
        double raw;
        if (float_storage) {
          raw = LoadFloat(q, pr);
          q += 4;
        } else {
          raw = is_unsigned ? static_cast<double>(LoadU16(q, pr)) : static_cast<double>(LoadI16(q, pr));
          q += 2;
        }
        const double v = (raw - ch_offset[c]) * ch_scale[c] * gen_scale;
        if (!std::isfinite(v))
          b.FailAt(static_cast<std::size_t>(q - data) - word,
                   "analog channel " + a.names[c] + " sample " + std::to_string(fr * spf + s) + " is not finite");
        a.samples[c][fr * spf + s] = v;
      }
    }
  }
  m.warnings = f.warnings;
  a.warnings = f.warnings;
  return f;
}

C3dFile ReadC3d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MocapError("C3D " + path + ": cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw MocapError("C3D " + path + ": cannot determine the file size");
  in.seekg(0, std::ios::beg);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (size > 0) in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!in) throw MocapError("C3D " + path + ": read error");
  return ParseC3d(bytes.data(), bytes.size(), path);
}

}  // namespace cosim::mocap
