// Helpers shared by the libFuzzer targets in fuzz/ (see fuzz/README.md).
//
// Contract of every target: each input either parses or throws the reader's documented
// exception type(s) (named in its header); any other exception, a crash, a sanitizer report,
// a leak or a hang is a bug in the reader. Exceptions not listed in the target escape, and
// libFuzzer reports them as a crash (std::terminate -> abort).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace cosim::fuzz {

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// For the readers that only take a path: writes the input to
// <tmp>/cosim_fuzz_<pid>/input<extension> (the same file for every input of a process) and
// returns that path. The folder is empty apart from this file, so a reader that resolves
// relative paths (mesh or surface files) finds nothing next to it.
inline std::string WriteInputFile(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("cosim_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::string path = (dir / ("input" + extension)).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Keeps a parsed result alive until here, so that the parse is not optimised away.
template <class T>
void Consume(const T& value) {
  const void* volatile p = &value;
  (void)p;
}

}  // namespace cosim::fuzz
