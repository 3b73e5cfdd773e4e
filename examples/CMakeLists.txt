# Every examples/*.cpp builds as an executable of the same name (their command lines: each program's --help).
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${example_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rheodem::rheodem rheodem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
# With RHEODEM_MPI the homogeneous-shear (slabs along z) and Couette-slice (slabs along x)
# examples run under mpirun; one rank gives the digits of the build without MPI.
if(RHEODEM_MPI)
  target_link_libraries(homogeneous_shear PRIVATE rheodem::mpi)
  target_link_libraries(couette_slice PRIVATE rheodem::mpi)
endif()
