// TRC reader (mocap/trc.h): every input parses or throws cosim::mocap::MocapError.
#include <sstream>

#include "fuzz/fuzz_util.h"
#include "mocap/trc.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(cosim::fuzz::AsText(data, size)));
  try {
    cosim::fuzz::Consume(cosim::mocap::ParseTrc(in, "fuzz.trc"));
  } catch (const cosim::mocap::MocapError&) {
  }
  return 0;
}
