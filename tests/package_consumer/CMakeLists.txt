# A downstream project: finds the installed usvtune package and links the
# simulation library, as a user's own code would (the package_consumer
# test in tests/CMakeLists.txt configures, builds and runs it).
cmake_minimum_required(VERSION 3.22)
project(usvtune_consumer LANGUAGES CXX)
find_package(usvtune REQUIRED CONFIG)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE usvtune::sim)

# ALL_HEADERS (from the test): a file that includes every installed
# header, compiled against every exported part.
if(ALL_HEADERS)
  add_library(installed_headers OBJECT ${ALL_HEADERS})
  target_link_libraries(installed_headers PRIVATE usvtune::io_tuning usvtune::io_identification
                                                  usvtune::io_bench usvtune::identification_solver)
endif()
