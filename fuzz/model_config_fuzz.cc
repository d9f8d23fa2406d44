// Model-builder XML reader (meshing/model_config.h, `cosim model build`): every input
// parses or throws cosim::fem::io::ProblemError (std::invalid_argument only for a missing
// file, which cannot happen here). Surface files named by the input are looked up next to
// it, in an empty folder.
#include "fem/io/problem_error.h"
#include "fuzz/fuzz_util.h"
#include "meshing/model_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = cosim::fuzz::WriteInputFile(data, size, ".xml");
  try {
    cosim::fuzz::Consume(cosim::meshing::ReadModelConfig(path));
  } catch (const cosim::fem::io::ProblemError&) {
  }
  return 0;
}
