# A downstream project: finds the installed usvtune package and links the
# simulation library, as a user's own code would (the package_consumer
# test in tests/CMakeLists.txt configures, builds and runs it).
cmake_minimum_required(VERSION 3.22)
project(usvtune_consumer LANGUAGES CXX)
find_package(usvtune REQUIRED CONFIG)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE usvtune::sim)
