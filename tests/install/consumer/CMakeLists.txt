# A stand-alone project that uses an installed polydem the way a user would.
cmake_minimum_required(VERSION 3.22)
project(polydem_consumer LANGUAGES CXX)
find_package(polydem 0.1 REQUIRED OPTIONAL_COMPONENTS parallel)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE polydem::polydem)
# One system over MPI ranks, when the installed polydem has it.
if(polydem_parallel_FOUND)
  add_executable(consumer_parallel parallel.cpp)
  target_link_libraries(consumer_parallel PRIVATE polydem::parallel)
endif()
