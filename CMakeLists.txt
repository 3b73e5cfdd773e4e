cmake_minimum_required(VERSION 3.20)
project(rheodem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only, policy-templated DEM of dense granular flow and its constitutive closures")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RHEODEM_BUILD_TESTS "Build the doctest test suite" ${PROJECT_IS_TOP_LEVEL})
option(RHEODEM_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(RHEODEM_BUILD_BENCH "Build the Google Benchmark microbenchmarks" OFF)
option(RHEODEM_USE_OPENMP "Parallelise the force loop, neighbour build and integration with OpenMP" ON)
option(RHEODEM_SANITIZE "Build tests with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RHEODEM_BUILD_FUZZ "Build the libFuzzer targets (clang++ only)" OFF)
option(RHEODEM_BUILD_PYTHON "Build the Python module rheodem (pybind11) into <build>/python (docs/python.md)" OFF)
option(RHEODEM_MPI "MPI domain decomposition (parallel/grid_domain.hpp): the rheodem::mpi target and the MPI tests; a build without it needs no MPI" OFF)
option(RHEODEM_NATIVE "Compile the project's own targets for this machine's CPU (-march=native: wider SIMD lanes in the batched force loop; binaries are not portable)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

include(GNUInstallDirs)
add_library(rheodem INTERFACE)
add_library(rheodem::rheodem ALIAS rheodem)
target_include_directories(rheodem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rheodem INTERFACE cxx_std_20)
target_link_libraries(rheodem INTERFACE Eigen3::Eigen)
# GCC and Clang note that a 32-byte vector "changes the ABI" without AVX. The AVX2 copy of the
# batched force loop (contact/force_loop.hpp) passes such vectors only between always-inlined
# helpers, never across a call, so the note does not apply (reported where a template is
# instantiated, so a pragma in the header cannot silence it).
target_compile_options(rheodem INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>)
if(RHEODEM_USE_OPENMP)
  find_package(OpenMP)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(rheodem INTERFACE OpenMP::OpenMP_CXX)
  endif()
endif()

# The MPI component: rheodem::mpi = rheodem::rheodem + MPI (find_package(rheodem COMPONENTS mpi)).
if(RHEODEM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(rheodem_mpi INTERFACE)
  add_library(rheodem::mpi ALIAS rheodem_mpi)
  set_target_properties(rheodem_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(rheodem_mpi INTERFACE rheodem MPI::MPI_CXX)
  # MPI's C interface only: its deprecated C++ bindings warn under -Wextra in users' builds
  target_compile_definitions(rheodem_mpi INTERFACE RHEODEM_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

# Warnings for the project's own targets (not imposed on consumers).
add_library(rheodem_warnings INTERFACE)
target_compile_options(rheodem_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(NOT TARGET OpenMP::OpenMP_CXX)
  # built without OpenMP, the `#pragma omp` lines are ignored by design, not by mistake
  target_compile_options(rheodem_warnings INTERFACE -Wno-unknown-pragmas)
endif()
if(RHEODEM_NATIVE)
  # Consumers choose their own target flags; this only affects the tests, examples and benchmarks.
  target_compile_options(rheodem_warnings INTERFACE -march=native)
endif()
if(RHEODEM_SANITIZE)
  target_compile_options(rheodem_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(rheodem_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(RHEODEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RHEODEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RHEODEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RHEODEM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(RHEODEM_BUILD_PYTHON)
  enable_testing()  # ctest -R python (tests/python, pytest), also without RHEODEM_BUILD_TESTS
  add_subdirectory(python)
endif()

# ---- install + package config: find_package(rheodem) / rheodem::rheodem ----
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS rheodem EXPORT rheodemTargets)
if(RHEODEM_MPI)
  install(TARGETS rheodem_mpi EXPORT rheodemTargets)
endif()
install(EXPORT rheodemTargets NAMESPACE rheodem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rheodem)
configure_package_config_file(cmake/rheodemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rheodemConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rheodem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rheodemConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rheodemConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/rheodemConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rheodem)
