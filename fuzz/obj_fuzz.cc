// OBJ surface reader (fem/io/surface_reader.h): every input parses or throws
// cosim::fem::MeshError.
#include "fem/io/surface_reader.h"
#include "fem/mesh.h"  // MeshError
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(cosim::fem::io::ParseObj(cosim::fuzz::AsText(data, size), "fuzz.obj"));
  } catch (const cosim::fem::MeshError&) {
  }
  return 0;
}
