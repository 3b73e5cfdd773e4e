# One test executable per sub-folder of tests/ (test_core, test_contact, test_closure, ...), all
# sharing one doctest main; every sub-folder's *.cpp files are picked up automatically.
find_package(doctest REQUIRED)
add_library(rheodem_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(rheodem_doctest_main PUBLIC doctest::doctest rheodem::rheodem rheodem_warnings)

file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  get_filename_component(name ${dir} NAME)
  # tests/consumer is a separate downstream project (built by scripts/test.sh against the install)
  # tests/mpi runs under mpirun, with its own main (below)
  if(IS_DIRECTORY ${dir} AND NOT name STREQUAL "consumer" AND NOT name STREQUAL "mpi")
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_executable(test_${name} ${sources})
      target_link_libraries(test_${name} PRIVATE rheodem_doctest_main doctest::doctest rheodem::rheodem rheodem_warnings)
      target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      add_test(NAME ${name} COMMAND test_${name})
      # One OpenMP thread per test process: ctest runs the suites in parallel, and oversubscribed
      # OpenMP teams spin-wait (50-80x slowdowns measured on 2 cores). Tests of thread-count
      # independence set their thread counts explicitly.
      set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
    endif()
  endif()
endforeach()

# The MPI tests (RHEODEM_MPI): one executable, run by mpirun on 1 to 8 ranks (8 oversubscribed on
# two cores, small boxes). CI runs as root, which Open MPI refuses unless told it is meant.
if(RHEODEM_MPI)
  find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec REQUIRED)
  add_executable(test_mpi mpi/slab_domain_test.cpp)
  target_link_libraries(test_mpi PRIVATE doctest::doctest rheodem::mpi rheodem_warnings)
  target_include_directories(test_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(np 1 2 3 4 8)
    add_test(NAME mpi_np${np} COMMAND ${MPIEXEC_PROGRAM} --oversubscribe -np ${np} $<TARGET_FILE:test_mpi>)
    set_tests_properties(mpi_np${np} PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT
      "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
  # the example's checkpoint written on 2 ranks, resumed on 3 and on 1
  if(RHEODEM_BUILD_EXAMPLES)
    add_test(NAME mpi_cli_checkpoint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/cli_checkpoint.sh ${MPIEXEC_PROGRAM}
                                             $<TARGET_FILE:homogeneous_shear>)
    set_tests_properties(mpi_cli_checkpoint PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT
      "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    # the examples with nothing to decompose: one report under mpirun, the plain run's
    add_test(NAME mpi_cli_single COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/cli_single.sh ${MPIEXEC_PROGRAM}
                                         ${CMAKE_BINARY_DIR}/examples ${PROJECT_SOURCE_DIR})
    set_tests_properties(mpi_cli_single PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT
      "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    # the Couette example over ranks: its report, and its checkpoint written on 2, resumed on 3 and 1
    add_test(NAME mpi_cli_couette COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/cli_couette.sh ${MPIEXEC_PROGRAM}
                                          $<TARGET_FILE:couette_slice>)
    set_tests_properties(mpi_cli_couette PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT
      "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    # the per-particle files over ranks (gathered on rank 0) against one process's, read by VTK
    add_test(NAME mpi_cli_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/cli_files.sh ${MPIEXEC_PROGRAM}
                                        $<TARGET_FILE:homogeneous_shear> $<TARGET_FILE:couette_slice>)
    set_tests_properties(mpi_cli_files PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT
      "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
endif()

# The CLI tests (test_reliability, test_cli) run the example programs: a missing binary fails
# them. Without the examples, test_cli is not registered and test_reliability leaves its CLI cases
# out (RHEODEM_NO_EXAMPLES), so nothing passes by skipping silently.
foreach(t test_reliability test_cli)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE RHEODEM_EXAMPLES_DIR="${CMAKE_BINARY_DIR}/examples")
    if(RHEODEM_BUILD_EXAMPLES)
      add_dependencies(${t} binary_collision homogeneous_shear couette_slice closure_table)
    else()
      target_compile_definitions(${t} PRIVATE RHEODEM_NO_EXAMPLES)
    endif()
  endif()
endforeach()
if(NOT RHEODEM_BUILD_EXAMPLES AND TEST cli)
  set_tests_properties(cli PROPERTIES DISABLED TRUE)
endif()
# The thread-count test needs OpenMP: it fails where RHEODEM_USE_OPENMP is ON but the compiler
# has none, and says it did not run where OpenMP was switched off on purpose.
if(TARGET test_reliability AND NOT RHEODEM_USE_OPENMP)
  target_compile_definitions(test_reliability PRIVATE RHEODEM_OPENMP_OFF)
endif()

# The reproduction's quick preset (issue 6): runs the example programs on small boxes and asserts
# only robust trends (OP rises with ν and μ_p; ROP-KT within 15 % of DEM at ν = 0.45;
# continuous-mode Couette stress rising with the shear rate). ~2 minutes.
find_package(Python3 COMPONENTS Interpreter)
if(RHEODEM_BUILD_EXAMPLES AND Python3_Interpreter_FOUND)
  add_test(NAME reproduce_quick
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/reproduce.py --preset quick --check --fresh
                   --jobs 2 --build ${CMAKE_BINARY_DIR} --out ${CMAKE_BINARY_DIR}/validation-quick)
  set_tests_properties(reproduce_quick PROPERTIES TIMEOUT 1800 ENVIRONMENT "OMP_NUM_THREADS=1")
endif()

# The .vtp/.pvd files read by VTK itself (issue 19): test_io's case "vtp: files for the VTK reader
# test" writes them into io_vtk_reader/ (with the values to expect), then tests/io/read_vtp.py reads
# them with VTK's XML readers under the system Python (Debian: python3-vtk9, python3-numpy). A
# missing VTK fails the test with a message; it never skips.
if(TARGET test_io)
  set(RHEODEM_VTK_READER_DIR ${CMAKE_CURRENT_BINARY_DIR}/io_vtk_reader)
  set(RHEODEM_VTK_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with VTK's bindings (python3-vtk9) for io_vtk_reader")
  target_compile_definitions(test_io PRIVATE RHEODEM_VTK_READER_DIR="${RHEODEM_VTK_READER_DIR}")
  add_test(NAME io_vtk_reader_files COMMAND test_io "--test-case=vtp: files for the VTK reader test")
  set_tests_properties(io_vtk_reader_files PROPERTIES FIXTURES_SETUP vtk_reader_files ENVIRONMENT "OMP_NUM_THREADS=1")
  add_test(NAME io_vtk_reader COMMAND ${RHEODEM_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/io/read_vtp.py
                                      ${RHEODEM_VTK_READER_DIR}/expected.json)
  set_tests_properties(io_vtk_reader PROPERTIES FIXTURES_REQUIRED vtk_reader_files TIMEOUT 60)
  # test io runs the writing case too (into the same folder): never beside the reader
  set_tests_properties(io io_vtk_reader_files io_vtk_reader PROPERTIES RESOURCE_LOCK rheodem_vtk_reader_dir)
endif()

# The LAMMPS data file and dump read by LAMMPS itself (issue 19): scripts/lammps_roundtrip.sh writes
# both from a sheared scene and runs read_data and read_dump, then compares LAMMPS' velocities with
# the dump's. LAMMPS is never a dependency: where no lmp is installed (CI) the test is reported as
# skipped, with the reason in its output.
find_program(BASH_PROGRAM bash)
if(BASH_PROGRAM)
  add_test(NAME lammps_roundtrip COMMAND ${BASH_PROGRAM} ${PROJECT_SOURCE_DIR}/scripts/lammps_roundtrip.sh)
  set_tests_properties(lammps_roundtrip PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                       ENVIRONMENT "LAMMPS_MISSING_EXIT=77;CXX=${CMAKE_CXX_COMPILER}")
endif()
