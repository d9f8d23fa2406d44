# libFuzzer targets, one per reader (COSIM_BUILD_FUZZERS=ON; see fuzz/README.md).
# `cmake --build build-fuzz --target fuzzers` builds them all into build-fuzz/fuzz/.
add_custom_target(fuzzers)

# cosim_add_fuzzer(NAME [LIBS ...] [SOURCES ...]): fuzz/NAME_fuzz.cc -> NAME_fuzz.
function(cosim_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cc ${F_SOURCES})
  target_compile_options(${name}_fuzz PRIVATE ${COSIM_WARNINGS})
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzzers ${name}_fuzz)
endfunction()

foreach(t c3d trc sto)
  cosim_add_fuzzer(${t} LIBS cosim_mocap)
endforeach()
foreach(t emg_csv emg_xml)
  cosim_add_fuzzer(${t} LIBS cosim_emg)
endforeach()
foreach(t gmsh vtu tetgen stl obj vtp problem feb checkpoint)
  cosim_add_fuzzer(${t} LIBS cosim_fem_io)
endforeach()
cosim_add_fuzzer(experiment LIBS cosim_experiments)

# The model readers need no Simbody: compile them alone rather than instrumenting the
# whole Simbody-based cosim::multibody (C++17 like that module, see the top CMakeLists).
set(mb ${PROJECT_SOURCE_DIR}/multibody)
foreach(t osim urdf)
  cosim_add_fuzzer(${t} LIBS cosim_mocap tinyxml2::tinyxml2 ${urdfdom_LIBRARIES}
    SOURCES ${mb}/osim_reader.cc ${mb}/urdf_reader.cc ${mb}/model.cc)
  target_include_directories(${t}_fuzz PRIVATE ${urdfdom_INCLUDE_DIRS})
  set_target_properties(${t}_fuzz PROPERTIES CXX_STANDARD 17)
endforeach()
# Likewise the model-builder XML reader without the TetGen-based builder.
cosim_add_fuzzer(model_config LIBS cosim_fem_io SOURCES ${PROJECT_SOURCE_DIR}/meshing/model_config.cc)
