// TetGen .node / .ele / .face reader (fem/io/tetgen_reader.h): every input parses or throws
// cosim::fem::MeshError. The input is the three files separated by NUL bytes
// (node \0 ele [\0 face]); seeds are made that way from fem/io/testdata/tetgen_box.*.
#include "fem/io/tetgen_reader.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = cosim::fuzz::AsText(data, size);
  const std::size_t a = all.find('\0');
  const std::string_view node = all.substr(0, a);
  std::string_view ele, face;
  if (a != std::string_view::npos) {
    const std::size_t b = all.find('\0', a + 1);
    ele = all.substr(a + 1, b == std::string_view::npos ? std::string_view::npos : b - a - 1);
    if (b != std::string_view::npos) face = all.substr(b + 1);
  }
  try {
    cosim::fuzz::Consume(cosim::fem::io::ParseTetgen(node, ele, face, "fuzz"));
  } catch (const cosim::fem::MeshError&) {
  }
  return 0;
}
