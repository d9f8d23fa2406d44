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
#include <system_error>

namespace cosim::fuzz {

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// For the readers that only take a path: writes the input to
// <tmp>/cosim_fuzz_<pid>/input<extension> (the same file for every input of a process) and
// returns that path. The folder is empty apart from this file, so a reader that resolves
// relative paths (mesh or surface files) finds nothing next to it. It is removed when the
// process exits normally (libFuzzer's -max_total_time / -runs end), so runs leave no folders
// in /tmp; after a crash the input is in libFuzzer's artifact anyway.
inline std::string WriteInputFile(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  struct ScratchFolder {
    std::filesystem::path path;
    ScratchFolder()
        : path(std::filesystem::temp_directory_path() / ("cosim_fuzz_" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~ScratchFolder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const ScratchFolder dir;
  const std::string path = (dir.path / ("input" + extension)).string();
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
