// C3D reader (mocap/c3d.h): every input parses or throws cosim::mocap::MocapError.
#include "fuzz/fuzz_util.h"
#include "mocap/c3d.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(cosim::mocap::ParseC3d(data, size, "fuzz.c3d"));
  } catch (const cosim::mocap::MocapError&) {
  }
  return 0;
}
