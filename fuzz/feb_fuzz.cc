// FEBio .feb reader (fem/io/feb_reader.h): every input parses or throws
// cosim::fem::io::ProblemError (or cosim::fem::MeshError).
#include "fem/io/feb_reader.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(cosim::fem::io::ParseFeb(std::string(cosim::fuzz::AsText(data, size)), "fuzz.feb"));
  } catch (const cosim::fem::io::ProblemError&) {
  } catch (const cosim::fem::MeshError&) {
  }
  return 0;
}
