// EMG XML job reader (emg/emg_job.h, `cosim emg process --config`): every input parses or
// throws std::invalid_argument.
#include <stdexcept>

#include "emg/emg_job.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(cosim::emg::ParseEmgJob(std::string(cosim::fuzz::AsText(data, size)), "fuzz.xml", "/nonexistent"));
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
