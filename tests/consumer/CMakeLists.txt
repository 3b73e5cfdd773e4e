# A downstream project: finds the installed rheodem and builds against it, with its own contact
# law (sticky_linear.hpp). Compiled with the usual warnings as errors: the installed headers must
# not warn in a user's build (they carry no project flags).
cmake_minimum_required(VERSION 3.20)
project(rheodem_consumer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(rheodem REQUIRED OPTIONAL_COMPONENTS mpi)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rheodem::rheodem)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
endif()
# Where the package was built with RHEODEM_MPI: the same law over MPI ranks (mpi_main.cpp).
if(rheodem_mpi_FOUND)
  add_executable(consumer_mpi mpi_main.cpp)
  target_link_libraries(consumer_mpi PRIVATE rheodem::mpi)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(consumer_mpi PRIVATE -Wall -Wextra -Werror)
  endif()
endif()
