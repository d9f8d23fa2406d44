// Checkpoint reader (fem/io/checkpoint.h): every input parses or throws std::runtime_error;
// a parsed checkpoint, written again, reads back to the same checkpoint.
#include <stdexcept>

#include "fem/io/checkpoint.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(cosim::fuzz::AsText(data, size));
  try {
    const cosim::fem::io::Checkpoint c = cosim::fem::io::Checkpoint::Parse(bytes, "fuzz.bin");
    const std::string again = c.Serialize();
    if (cosim::fem::io::Checkpoint::Parse(again, "again").Serialize() != again) __builtin_trap();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
