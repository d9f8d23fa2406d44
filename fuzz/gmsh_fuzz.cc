// Gmsh .msh reader, MSH 2.2 / 4.1 ASCII and 4.1 binary (fem/io/gmsh_reader.h): every input
// parses or throws cosim::fem::MeshError.
#include "fem/io/gmsh_reader.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(cosim::fem::io::ParseGmsh(cosim::fuzz::AsText(data, size), "fuzz.msh"));
  } catch (const cosim::fem::MeshError&) {
  }
  return 0;
}
