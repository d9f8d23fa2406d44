// Byte-level helpers for VTK XML files: base64 and zlib.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace cosim::fem::io {

std::string Base64Encode(std::string_view bytes);

// Decodes base64 text in 4-character groups, skipping whitespace. '=' padding
// may end any group, so concatenated, separately padded streams (as VTK writes
// a header and its data) decode as one byte sequence. Stops once `max_bytes`
// bytes are decoded (all if max_bytes == npos). Returns false on a character
// outside the base64 alphabet or a malformed group; *error_at is then its
// index in `text`.
bool Base64Decode(std::string_view text, size_t max_bytes, std::string* out, size_t* error_at);

// zlib (RFC 1950) compress / decompress one block. Decompress returns false
// unless the block inflates to exactly `out_size` bytes.
std::string ZlibCompress(std::string_view bytes);
bool ZlibDecompress(std::string_view block, size_t out_size, std::string* out);

// A binary DataArray of a VTK XML file (format "binary" or "appended"): a header of UInt32 or
// UInt64 words in the file's byte order, then the data, either whole (header: its byte count)
// or zlib-compressed in blocks (header: number of blocks, block size, size of the last block,
// then each block's compressed size).
struct VtkBinaryLayout {
  int header_size = 4;  // 4 (header_type UInt32) or 8 (UInt64)
  bool swap = false;    // the file's byte order is not this machine's
  bool compressed = false;
};

// Header word `i` of `bytes`, read as the integer it is: not through a double, which rounds
// above 2^53 and cannot hold 2^64 - 1 (a damaged size). The caller provides enough bytes.
uint64_t VtkHeaderWord(std::string_view bytes, size_t i, const VtkBinaryLayout& layout);

// The uncompressed data of one binary DataArray (without its header). `prefix(n)` returns
// the first n decoded bytes of the array (header and data), failing if there are fewer;
// `fail(what)` throws the caller's error, naming the array. Every size the header claims is
// bounded on its own before sums or products are formed (no wrap-around): by 1100 x
// `file_bytes` + 4096 for data (zlib inflates at most ~1032 x) and by `file_bytes` for the
// block count.
std::string DecodeVtkBinaryArray(const std::function<std::string(size_t)>& prefix, const VtkBinaryLayout& layout,
                                 size_t file_bytes, const std::function<void(const std::string&)>& fail);

}  // namespace cosim::fem::io
