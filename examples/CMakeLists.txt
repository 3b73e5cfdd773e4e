# Every examples/*.cpp builds as an executable of the same name (their command lines: each program's --help).
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${example_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rheodem::rheodem rheodem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
# With RHEODEM_MPI every example runs under mpirun: homogeneous_shear (slabs along z) and
# couette_slice (slabs along x) over the ranks, one rank giving the digits of the build without
# MPI; the others (two particles, the closures) on rank 0 alone (examples/mpi_support.hpp).
if(RHEODEM_MPI)
  foreach(src ${example_sources})
    get_filename_component(name ${src} NAME_WE)
    target_link_libraries(${name} PRIVATE rheodem::mpi)
  endforeach()
endif()
