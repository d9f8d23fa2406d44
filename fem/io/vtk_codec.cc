#include "fem/io/vtk_codec.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace cosim::fem::io {
namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int Value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}
}  // namespace

std::string Base64Encode(std::string_view in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 3 <= in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const size_t rest = in.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

bool Base64Decode(std::string_view text, size_t max_bytes, std::string* out, size_t* error_at) {
  out->clear();
  if (max_bytes != std::string::npos) out->reserve(max_bytes);
  int group[4];
  size_t group_start = 0;
  int n = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (max_bytes != std::string::npos && out->size() >= max_bytes) break;
    const char c = text[i];
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (n == 0) group_start = i;
    if (c == '=') {
      if (n < 2) {
        *error_at = i;
        return false;
      }
      group[n++] = -1;
    } else {
      const int v = Value(c);
      if (v < 0 || (n > 0 && group[n - 1] == -1)) {
        *error_at = i;
        return false;
      }
      group[n++] = v;
    }
    if (n == 4) {
      const int pads = (group[2] == -1) + (group[3] == -1);
      const unsigned v = (group[0] << 18) | (group[1] << 12) | ((group[2] < 0 ? 0 : group[2]) << 6) |
                         (group[3] < 0 ? 0 : group[3]);
      out->push_back(static_cast<char>((v >> 16) & 0xff));
      if (pads < 2) out->push_back(static_cast<char>((v >> 8) & 0xff));
      if (pads < 1) out->push_back(static_cast<char>(v & 0xff));
      n = 0;
    }
  }
  if (max_bytes != std::string::npos && out->size() > max_bytes) out->resize(max_bytes);
  if (n != 0 && (max_bytes == std::string::npos || out->size() < max_bytes)) {
    *error_at = group_start;  // incomplete final group
    return false;
  }
  return true;
}

std::string ZlibCompress(std::string_view in) {
  uLongf size = compressBound(static_cast<uLong>(in.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                reinterpret_cast<const Bytef*>(in.data()), static_cast<uLong>(in.size()),
                Z_DEFAULT_COMPRESSION) != Z_OK) {
    return {};
  }
  out.resize(size);
  return out;
}

bool ZlibDecompress(std::string_view block, size_t out_size, std::string* out) {
  out->assign(out_size, '\0');
  uLongf size = static_cast<uLongf>(out_size);
  const int rc = uncompress(reinterpret_cast<Bytef*>(out->data()), &size,
                            reinterpret_cast<const Bytef*>(block.data()),
                            static_cast<uLong>(block.size()));
  return rc == Z_OK && size == out_size;
}

uint64_t VtkHeaderWord(std::string_view bytes, size_t i, const VtkBinaryLayout& layout) {
  const size_t hs = layout.header_size;
  unsigned char b[8] = {};
  std::memcpy(b, bytes.data() + i * hs, hs);
  if (layout.swap) std::reverse(b, b + hs);
  if (hs == 8) {
    uint64_t v;
    std::memcpy(&v, b, 8);
    return v;
  }
  uint32_t v;
  std::memcpy(&v, b, 4);
  return v;
}

std::string DecodeVtkBinaryArray(const std::function<std::string(size_t)>& prefix, const VtkBinaryLayout& layout,
                                 size_t file_bytes, const std::function<void(const std::string&)>& fail_cb) {
  auto fail = [&](const std::string& what) {
    fail_cb(what);
    throw std::logic_error(what);  // fail_cb must throw; this keeps garbage from flowing on if it does not
  };
  const size_t hs = layout.header_size;
  const uint64_t limit = static_cast<uint64_t>(file_bytes) * 1100 + 4096;
  if (!layout.compressed) {
    const uint64_t n = VtkHeaderWord(prefix(hs), 0, layout);
    if (n > limit) fail("array header claims " + std::to_string(n) + " bytes, more than the file can hold");
    return prefix(hs + n).substr(hs);
  }
  const std::string h3 = prefix(3 * hs);
  const uint64_t nb = VtkHeaderWord(h3, 0, layout);
  const uint64_t block = VtkHeaderWord(h3, 1, layout);
  const uint64_t last = VtkHeaderWord(h3, 2, layout);
  if (nb > file_bytes) fail("compressed header claims " + std::to_string(nb) + " blocks");
  if (nb > 0 && block == 0) fail("compressed header has block size 0");
  if (block > limit || last > limit)
    fail("compressed header claims blocks of " + std::to_string(std::max(block, last)) +
         " bytes, more than the file can inflate to");
  const uint64_t total = nb == 0 ? 0 : (nb - 1) * block + (last == 0 ? block : last);
  if (total > limit || last > block) fail("compressed header sizes are inconsistent");
  const std::string hfull = prefix((3 + nb) * hs);
  uint64_t csum = 0;
  for (uint64_t i = 0; i < nb; ++i) {
    const uint64_t c = VtkHeaderWord(hfull, 3 + i, layout);
    if (c > limit) fail("compressed block " + std::to_string(i + 1) + " claims " + std::to_string(c) + " bytes");
    csum += c;
    if (csum > limit) fail("compressed block sizes exceed the file size");
  }
  const std::string p = prefix((3 + nb) * hs + csum);
  std::string out, buf;
  out.reserve(total);
  size_t pos = (3 + nb) * hs;
  for (uint64_t i = 0; i < nb; ++i) {
    const uint64_t c = VtkHeaderWord(hfull, 3 + i, layout);
    const uint64_t u = (i + 1 == nb && last != 0) ? last : block;
    if (!ZlibDecompress(std::string_view(p).substr(pos, c), u, &buf)) {
      fail("zlib block " + std::to_string(i + 1) + " of " + std::to_string(nb) + " does not inflate to " +
           std::to_string(u) + " bytes (corrupt data)");
    }
    out += buf;
    pos += c;
  }
  return out;
}

}  // namespace cosim::fem::io
