// EMG analog CSV reader (emg/analog_io.h): every input parses or throws
// cosim::mocap::MocapError.
#include "emg/analog_io.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(cosim::emg::ParseAnalogCsv(std::string(cosim::fuzz::AsText(data, size)), "fuzz.csv"));
  } catch (const cosim::mocap::MocapError&) {
  }
  return 0;
}
