// Experiment file reader (experiments/experiment_file.h): every input parses or throws
// std::runtime_error "FILE:LINE: message".
#include <stdexcept>

#include "experiments/experiment_file.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = cosim::fuzz::WriteInputFile(data, size, ".xml");
  try {
    cosim::fuzz::Consume(cosim::experiments::ReadExperimentFile(path));
  } catch (const std::runtime_error&) {
  }
  return 0;
}
