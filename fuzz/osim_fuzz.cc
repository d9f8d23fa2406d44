// OpenSim .osim reader (multibody/model.h): every input parses or throws
// cosim::multibody::ModelError.
#include "fuzz/fuzz_util.h"
#include "multibody/model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(
        cosim::multibody::ParseOsim(std::string(cosim::fuzz::AsText(data, size)), "fuzz.osim", false));
  } catch (const cosim::multibody::ModelError&) {
  }
  return 0;
}
