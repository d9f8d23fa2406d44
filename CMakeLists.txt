cmake_minimum_required(VERSION 3.20)
project(cosim VERSION 0.1.0 LANGUAGES C CXX)

# cosim: hybrid multibody / finite-element musculoskeletal simulation.
# Modules (see shared DESIGN notes and README.md):
#   cosim::fem        finite-strain FE core           (Eigen, CHOLMOD only)
#   cosim::fem_io     mesh / problem-file readers and VTU writers (fem + tinyxml2)
#   cosim::mocap      C3D, TRC, MOT/STO readers and writers (no other deps)
#   cosim::multibody  Simbody skeleton, OpenSim/URDF models, scaling, IK
#   cosim::emg        EMG signal processing (no FE, no Simbody)
#   cosim::coupling   activation dynamics (SUNDIALS) and the co-simulation loop
#   cosim::meshing    model builder: surface repair, remeshing, TetGen, registration
#   cosim::report     the per-run HTML report of a trial (plots, snapshots)
#   cosim             one command-line executable over the libraries

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COSIM_BUILD_TESTS "Build the test suite" ON)
option(COSIM_BUILD_BENCH "Build the benchmarks" ON)
# Sanitizers for every target (e.g. "address,undefined": the CI sanitizer job, build-asan/).
set(COSIM_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for all targets (empty: none)")
# libFuzzer targets in fuzz/ (clang only; a separate build folder, see fuzz/README.md):
# every library is then built with ASan + UBSan and libFuzzer's coverage instrumentation.
option(COSIM_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang, ASan + UBSan)" OFF)
if(COSIM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COSIM_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  set(COSIM_SANITIZE "address,undefined")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(COSIM_SANITIZE)
  # No recovery: a UBSan report fails the test / stops the fuzzer like an ASan one.
  add_compile_options(-fsanitize=${COSIM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${COSIM_SANITIZE})
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)  # parallel element assembly (compiler feature)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(ZLIB REQUIRED)  # compressed VTU (vtkZLibDataCompressor) in fem_io
find_package(Simbody REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode)
find_package(urdfdom REQUIRED)

# CHOLMOD (SuiteSparse) has no CMake config on Debian 12: find it by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(cosim_cholmod INTERFACE)
target_include_directories(cosim_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(cosim_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
install(TARGETS cosim_cholmod EXPORT cosimTargets)

set(COSIM_WARNINGS -Wall -Wextra)

# cosim_add_module(NAME DIR [DEPS ...]): a library from every DIR/*.cc that is
# not a *_test.cc, plus (with tests on) one GoogleTest executable DIR_tests
# from every DIR/*_test.cc. Globbing lets each module grow without editing
# this file; CONFIGURE_DEPENDS re-globs on every build.
function(cosim_add_module name dir)
  cmake_parse_arguments(M "" "" "DEPS;TEST_DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  if(tests)
    list(REMOVE_ITEM srcs ${tests})
  endif()
  if(srcs)
    add_library(cosim_${name} ${srcs})
    target_compile_options(cosim_${name} PRIVATE ${COSIM_WARNINGS})
    set(scope PUBLIC)
  else()  # a module that has only headers so far
    add_library(cosim_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(cosim::${name} ALIAS cosim_${name})
  set_target_properties(cosim_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(cosim_${name} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cosim>)
  target_link_libraries(cosim_${name} ${scope} ${M_DEPS})
  install(TARGETS cosim_${name} EXPORT cosimTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(GLOB hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.h)
  # Test helpers (*_test_util.h: need GoogleTest) and internal headers (*_internal.h: need
  # the module's private dependencies, e.g. Simbody) are not part of the installed API.
  list(FILTER hdrs EXCLUDE REGEX "(_test_util|_internal)\\.h$")
  install(FILES ${hdrs} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cosim/${dir})
  if(COSIM_BUILD_TESTS AND tests)
    add_executable(${name}_tests ${tests})
    target_compile_options(${name}_tests PRIVATE ${COSIM_WARNINGS})
    target_link_libraries(${name}_tests PRIVATE cosim_${name} ${M_TEST_DEPS}
      GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name}_tests PRIVATE
      COSIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      COSIM_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()

if(COSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

cosim_add_module(fem fem DEPS Eigen3::Eigen cosim_cholmod Threads::Threads OpenMP::OpenMP_CXX)
cosim_add_module(fem_io fem/io DEPS cosim_fem tinyxml2::tinyxml2 ZLIB::ZLIB)
# Optional PETSc backend (iterative solvers with AMG, MUMPS, MPI): its own
# library, so that cosim::fem stays Eigen + CHOLMOD; the CLI links it.
set(COSIM_WITH_PETSC AUTO CACHE STRING "Build the PETSc linear-solver backend (AUTO, ON, OFF)")
set(COSIM_HAVE_PETSC OFF)
if(NOT COSIM_WITH_PETSC STREQUAL "OFF")
  find_package(PkgConfig)
  find_package(MPI COMPONENTS CXX)
  if(PkgConfig_FOUND)
    set(ENV{PKG_CONFIG_PATH} "$ENV{PKG_CONFIG_PATH}:/usr/lib/petsc/lib/pkgconfig")
    pkg_check_modules(PETSC IMPORTED_TARGET PETSc)
  endif()
  if(PETSC_FOUND AND MPI_CXX_FOUND)
    set(COSIM_HAVE_PETSC ON)
  elseif(COSIM_WITH_PETSC STREQUAL "ON")
    message(FATAL_ERROR "COSIM_WITH_PETSC=ON but PETSc (pkg-config PETSc) or MPI was not found")
  endif()
endif()
if(COSIM_HAVE_PETSC)
  cosim_add_module(fem_petsc fem/petsc DEPS cosim_fem PkgConfig::PETSC MPI::MPI_CXX)
  target_compile_definitions(cosim_fem_petsc PUBLIC COSIM_HAVE_PETSC=1 PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "cosim: PETSc backend ON (${PETSC_VERSION})")
else()
  message(STATUS "cosim: PETSc backend OFF")
endif()
cosim_add_module(mocap mocap DEPS Eigen3::Eigen)
cosim_add_module(multibody multibody DEPS cosim_mocap SimTKsimbody ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
# Simbody 3.7's headers are not valid C++20 (ambiguous rewritten operator== on its index
# types), so the multibody sources are compiled as C++17; its public headers hide Simbody.
set_target_properties(cosim_multibody PROPERTIES CXX_STANDARD 17)
# Debian's Simbody libraries are built without NDEBUG, and some Simbody classes (StateImpl's
# CacheEntryInfo) have debug-only members: compile these sources without NDEBUG too so that
# the inline code here sees the same class layout as the libraries (else heap corruption).
target_compile_options(cosim_multibody PRIVATE -UNDEBUG)
get_target_property(_mbtype cosim_multibody TYPE)
if(_mbtype STREQUAL "INTERFACE_LIBRARY")
  target_include_directories(cosim_multibody INTERFACE ${urdfdom_INCLUDE_DIRS})
else()
  target_include_directories(cosim_multibody PUBLIC ${urdfdom_INCLUDE_DIRS})
endif()
cosim_add_module(emg emg DEPS cosim_mocap Eigen3::Eigen tinyxml2::tinyxml2)
cosim_add_module(experiments experiments DEPS cosim_fem cosim_fem_io cosim_emg cosim_mocap tinyxml2::tinyxml2)
# SUNDIALS is linked statically and before Simbody: libSimTKmath exports its own copy of
# SUNDIALS 2.x N_Vector functions (bundled CPodes) that would otherwise interpose on
# SUNDIALS 6's (N_VNew_Serial etc. -> wrong struct layout -> NULL solver / crash). Static
# SUNDIALS objects bind inside the executable and are not exported, so both coexist.
cosim_add_module(coupling coupling DEPS
  SUNDIALS::cvode_static SUNDIALS::nvecserial_static SUNDIALS::sunlinsoldense_static
  SUNDIALS::sunmatrixdense_static
  cosim_fem cosim_fem_io cosim_multibody cosim_emg)

# Parameter sweeps (cosim sweep, sweep/SWEEP_FORMAT.md): cases run as child processes of the
# cosim executable. With MPI (found above, or here when PETSc is off) the cases are handed
# out over the ranks of `mpirun -np N cosim sweep ...`; without MPI the sweep runs serially.
cosim_add_module(sweep sweep DEPS tinyxml2::tinyxml2)
set(COSIM_WITH_MPI AUTO CACHE STRING "MPI for cosim sweep under mpirun (AUTO, ON, OFF)")
set(COSIM_HAVE_MPI OFF)
if(NOT COSIM_WITH_MPI STREQUAL "OFF")
  if(NOT MPI_CXX_FOUND)
    find_package(MPI COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(COSIM_HAVE_MPI ON)
  elseif(COSIM_WITH_MPI STREQUAL "ON")
    message(FATAL_ERROR "COSIM_WITH_MPI=ON but MPI was not found")
  endif()
endif()
if(COSIM_HAVE_MPI)
  target_link_libraries(cosim_sweep PUBLIC MPI::MPI_CXX)
  target_compile_definitions(cosim_sweep PRIVATE COSIM_SWEEP_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "cosim: sweeps under MPI ON")
else()
  message(STATUS "cosim: sweeps under MPI OFF (serial and Slurm only)")
endif()

# The model builder (cosim model build). TetGen (AGPL-3.0, Debian libtet1.5-dev) is
# linked here only, never into cosim::fem.
find_library(TETGEN_LIBRARY tet REQUIRED)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
cosim_add_module(meshing meshing DEPS cosim_fem cosim_fem_io cosim_multibody ${TETGEN_LIBRARY})
target_include_directories(cosim_meshing PRIVATE ${TETGEN_INCLUDE_DIR})
# The per-run HTML report of a trial (cosim trial report): SVG plots and model snapshots.
cosim_add_module(report report DEPS cosim_coupling cosim_meshing cosim_emg cosim_mocap cosim_fem_io tinyxml2::tinyxml2)

# The command-line tool.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(cosim ${cli_srcs})
target_compile_options(cosim PRIVATE ${COSIM_WARNINGS})
target_link_libraries(cosim PRIVATE cosim_coupling cosim_experiments cosim_meshing cosim_sweep cosim_report)
if(COSIM_HAVE_PETSC)
  target_link_libraries(cosim PRIVATE cosim_fem_petsc)
endif()
set_target_properties(cosim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS cosim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The Python module `cosim` (python/, pybind11 from Debian's python3-pybind11), for
# Python3_EXECUTABLE (default /usr/bin/python3: Debian's, with python3-numpy).
set(COSIM_WITH_PYTHON AUTO CACHE STRING "Build the Python module (AUTO, ON, OFF)")
set(COSIM_HAVE_PYTHON OFF)
if(NOT COSIM_WITH_PYTHON STREQUAL "OFF")
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the cosim module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(COSIM_HAVE_PYTHON ON)
  elseif(COSIM_WITH_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "COSIM_WITH_PYTHON=ON but Python 3 (development files) or pybind11 was not found")
  endif()
endif()
if(COSIM_HAVE_PYTHON)
  set(COSIM_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
      "Where `cmake --install` puts the cosim Python module (relative to the prefix)")
  add_subdirectory(python)
  message(STATUS "cosim: Python module ON (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "cosim: Python module OFF")
endif()

# Cross-module verification tests (tests/*_test.cc) and benchmarks.
if(COSIM_BUILD_TESTS)
  file(GLOB xtests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cc)
  if(xtests)
    add_executable(integration_tests ${xtests})
    target_compile_options(integration_tests PRIVATE ${COSIM_WARNINGS})
    target_link_libraries(integration_tests PRIVATE cosim_coupling cosim_experiments cosim_meshing cosim_report GTest::gtest GTest::gtest_main)
    target_compile_definitions(integration_tests PRIVATE
      COSIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      COSIM_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
      COSIM_EXE="$<TARGET_FILE:cosim>")
    add_dependencies(integration_tests cosim)
    gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60)
  endif()
endif()
# Distributed runs give the serial answer (mpirun with 2 and 4 processes).
if(COSIM_BUILD_TESTS AND COSIM_HAVE_PETSC)
  find_program(MPIRUN_EXE NAMES mpirun mpiexec)
  if(MPIRUN_EXE)
    foreach(np 2 4)
      add_test(NAME mpi.Np${np}EqualsSerial
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/mpi_equals_serial.sh
                $<TARGET_FILE:cosim> ${CMAKE_CURRENT_SOURCE_DIR} tmp ${np})
      set_tests_properties(mpi.Np${np}EqualsSerial PROPERTIES TIMEOUT 600 PROCESSORS ${np})
    endforeach()
  endif()
endif()
# cosim sweep end to end (sweep/tests/sweep_cli.sh): restart, Slurm array by hand + merge, bad
# input, and under mpirun with 2 and 4 processes, each against the serial sweep's summary.
if(COSIM_BUILD_TESTS)
  foreach(mode restart slurm errors)
    add_test(NAME sweep.cli_${mode}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/tests/sweep_cli.sh $<TARGET_FILE:cosim> ${CMAKE_CURRENT_SOURCE_DIR} ${mode})
    set_tests_properties(sweep.cli_${mode} PROPERTIES TIMEOUT 600)
  endforeach()
  if(COSIM_HAVE_MPI)
    find_program(MPIRUN_EXE NAMES mpirun mpiexec)
    if(MPIRUN_EXE)
      foreach(np 2 4)
        add_test(NAME sweep.MpiNp${np}EqualsSerial
          COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/tests/sweep_cli.sh $<TARGET_FILE:cosim> ${CMAKE_CURRENT_SOURCE_DIR} mpi ${np})
        set_tests_properties(sweep.MpiNp${np}EqualsSerial PROPERTIES TIMEOUT 600 PROCESSORS 2)
      endforeach()
    endif()
  endif()
endif()
# The installed package works for an outside project (find_package(cosim)).
if(COSIM_BUILD_TESTS)
  add_test(NAME install.FindPackageConsumer
    COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer/run.cmake)
  set_tests_properties(install.FindPackageConsumer PROPERTIES TIMEOUT 600)
  # examples/embedding against the installed package: supplied poses and activation.
  add_test(NAME install.EmbeddingExample
    COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
            -DPROJ=${CMAKE_CURRENT_SOURCE_DIR}/examples/embedding -DEXE=embed
            "-DARGS=${CMAKE_CURRENT_SOURCE_DIR}/examples/embedding/block.xml;@WORK@/embed-out"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer/run.cmake)
  set_tests_properties(install.EmbeddingExample PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
if(COSIM_BUILD_BENCH)
  find_package(benchmark QUIET)
  find_package(BLAS REQUIRED)  # dgemm reference rate in fem_cylinder_bench
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  foreach(b ${bench_srcs})
    get_filename_component(bn ${b} NAME_WE)
    add_executable(${bn} ${b} ${CMAKE_CURRENT_SOURCE_DIR}/cli/solver_flags.cc)
    target_include_directories(${bn} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${bn} PRIVATE cosim_coupling cosim_experiments BLAS::BLAS)
    if(benchmark_FOUND)
      target_link_libraries(${bn} PRIVATE benchmark::benchmark)
    endif()
    set_target_properties(${bn} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endforeach()
endif()

if(COSIM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Installed package: find_package(cosim) then link cosim::fem etc.
include(CMakePackageConfigHelpers)
install(EXPORT cosimTargets NAMESPACE cosim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cosim)
configure_package_config_file(cmake/cosimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cosimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cosim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cosimConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cosimConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/cosimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cosim)
