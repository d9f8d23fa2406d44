// cosim XML problem reader (fem/io/problem.h): every input parses or throws
// cosim::fem::io::ProblemError (or cosim::fem::MeshError for a referenced mesh file; the
// base folder is empty, so relative mesh paths are not found).
#include "fem/io/problem.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string base_dir = [] {
    const std::string p = cosim::fuzz::WriteInputFile(nullptr, 0, ".xml");
    return p.substr(0, p.find_last_of('/'));
  }();
  try {
    cosim::fuzz::Consume(
        cosim::fem::io::ParseCosimProblem(std::string(cosim::fuzz::AsText(data, size)), "fuzz.xml", base_dir));
  } catch (const cosim::fem::io::ProblemError&) {
  } catch (const cosim::fem::MeshError&) {
  }
  return 0;
}
