# The cosim Python module (pybind11): build/python/cosim.<abi>.so, importable with
# PYTHONPATH=build/python; installed into COSIM_PYTHON_INSTALL_DIR. Built for
# Python3_EXECUTABLE (default /usr/bin/python3, Debian's, which has python3-numpy).
pybind11_add_module(cosim_python MODULE
  module.cc py_mocap.cc py_multibody.cc py_emg.cc py_fem.cc py_experiments.cc py_coupling.cc py_sweep.cc)
set_target_properties(cosim_python PROPERTIES OUTPUT_NAME cosim
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(cosim_python PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(cosim_python PRIVATE ${COSIM_WARNINGS})
target_link_libraries(cosim_python PRIVATE cosim_coupling cosim_experiments cosim_sweep)
install(TARGETS cosim_python LIBRARY DESTINATION ${COSIM_PYTHON_INSTALL_DIR})

if(COSIM_BUILD_TESTS)
  # pytest: every Python result against the cosim CLI on the same case (python/tests/).
  # Scratch files only in pytest's temporary folders; no cache, no bytecode in the tree.
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -B -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 1200
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;COSIM_EXE=$<TARGET_FILE:cosim>;COSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1;MPLBACKEND=Agg")
endif()
