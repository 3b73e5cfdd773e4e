# The rheodem Python package (RHEODEM_BUILD_PYTHON): the extension rheodem._core (pybind11) and the
# pure-Python package around it, laid out in ${CMAKE_CURRENT_BINARY_DIR} (= <build>/python) so that
#   PYTHONPATH=<build>/python python3 -c 'import rheodem'
# works from the build tree, and installed by `cmake --install` into RHEODEM_PYTHON_INSTALL_DIR.
#
# The interpreter: pass -DPython_EXECUTABLE=/usr/bin/python3 (Debian's, which has pybind11, numpy and
# pytest; another python3 earlier on PATH would otherwise be found first).
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
message(STATUS "rheodem Python module: ${Python_EXECUTABLE} (Python ${Python_VERSION}), pybind11 ${pybind11_VERSION}")

# No link-time optimisation for the module: it would redo the whole compile at link time.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)

pybind11_add_module(rheodem_python MODULE
  src/module.cpp src/closures.cpp src/scenes.cpp src/simulation.cpp src/fits.cpp)
target_link_libraries(rheodem_python PRIVATE rheodem::rheodem)
if(NOT RHEODEM_SANITIZE)  # a sanitized extension cannot be loaded by an unsanitized interpreter
  target_link_libraries(rheodem_python PRIVATE rheodem_warnings)
endif()
set_target_properties(rheodem_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/rheodem)

# The pure-Python part, copied next to the extension at build time.
set(rheodem_python_sources ${CMAKE_CURRENT_SOURCE_DIR}/rheodem/__init__.py ${CMAKE_CURRENT_SOURCE_DIR}/rheodem/fits.py)
add_custom_command(TARGET rheodem_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${rheodem_python_sources} ${CMAKE_CURRENT_BINARY_DIR}/rheodem/
  COMMENT "rheodem Python package in ${CMAKE_CURRENT_BINARY_DIR}/rheodem")

# Install: <prefix>/lib/python3.X/site-packages/rheodem (override with -DRHEODEM_PYTHON_INSTALL_DIR=...).
set(RHEODEM_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the rheodem Python package, relative to the prefix")
install(TARGETS rheodem_python LIBRARY DESTINATION ${RHEODEM_PYTHON_INSTALL_DIR}/rheodem)
install(FILES ${rheodem_python_sources} DESTINATION ${RHEODEM_PYTHON_INSTALL_DIR}/rheodem)

# ctest -R python: the pytest suite of tests/python against the build tree. The comparison with the
# example programs needs them built (RHEODEM_BUILD_EXAMPLES); the suite fails, not skips, when the
# directory is given and a program is missing.
set(rheodem_pytest_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};OMP_NUM_THREADS=1")
if(RHEODEM_BUILD_EXAMPLES)
  list(APPEND rheodem_pytest_env "RHEODEM_EXAMPLES_DIR=${CMAKE_BINARY_DIR}/examples")
  # an MPI build: the schema test also runs homogeneous_shear on 2 ranks (its "mpi" key)
  if(RHEODEM_MPI)
    list(APPEND rheodem_pytest_env "RHEODEM_MPIRUN=${MPIEXEC_EXECUTABLE}" "OMPI_ALLOW_RUN_AS_ROOT=1"
         "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
endif()
add_test(NAME python
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python PROPERTIES ENVIRONMENT "${rheodem_pytest_env}" TIMEOUT 300)
