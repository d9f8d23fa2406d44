// URDF reader (multibody/model.h, through urdfdom): every input parses or throws
// cosim::multibody::ModelError.
#include "fuzz/fuzz_util.h"
#include "multibody/model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = cosim::fuzz::WriteInputFile(data, size, ".urdf");
  try {
    cosim::fuzz::Consume(cosim::multibody::ReadUrdf(path, false));
  } catch (const cosim::multibody::ModelError&) {
  }
  return 0;
}
