# Embedding cosim in another program through the installed package:
#   cmake -S examples/embedding -B build-embed -DCMAKE_PREFIX_PATH=<cosim install prefix>
#   cmake --build build-embed && build-embed/embed examples/embedding/block.xml /tmp/embed-out
cmake_minimum_required(VERSION 3.20)
project(cosim_embedding CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cosim REQUIRED)
add_executable(embed embed.cc)
target_link_libraries(embed PRIVATE cosim::coupling cosim::fem_io cosim::fem)
