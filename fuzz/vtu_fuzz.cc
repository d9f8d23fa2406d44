// VTU reader, ascii / binary / appended raw or base64 / zlib (fem/io/vtu_reader.h): every
// input parses or throws cosim::fem::MeshError.
#include "fem/io/vtu_reader.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cosim::fuzz::Consume(cosim::fem::io::ParseVtu(cosim::fuzz::AsText(data, size), "fuzz.vtu"));
  } catch (const cosim::fem::MeshError&) {
  }
  return 0;
}
