cmake_minimum_required(VERSION 3.22)
project(usvtune VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(USVTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(USVTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(USVTUNE_BUILD_APPS "Build the usvtune command-line tool" ON)
option(USVTUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(USVTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and
  # allocates with its own offset scheme, while Debian's prebuilt Ceres (no
  # ASan) uses plain malloc. Both define the same inline Eigen templates, the
  # linker keeps one copy, and a matrix allocated one way is freed the other
  # (an ASan bad-free inside ceres::Covariance). glibc's and ASan's malloc
  # both return 16-byte-aligned blocks on x86-64, so tell our code what
  # Ceres's already assumes.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(NLopt REQUIRED CONFIG)
find_package(Ceres REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)

function(usvtune_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

include(GNUInstallDirs)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(optimizers)
# Always: it holds the observer-bench engine (usvtune_bench) that io and
# `usvtune bench` use; the Google Benchmark programs in it follow
# USVTUNE_BUILD_BENCHMARKS.
add_subdirectory(benchmarks)
if(USVTUNE_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(USVTUNE_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  enable_testing()
  add_subdirectory(tests)
endif()

include(CMakePackageConfigHelpers)
install(EXPORT usvtuneTargets NAMESPACE usvtune:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usvtune)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
# Every package the exported targets link, so that a downstream
# find_package(usvtune) resolves them (tests/package_consumer).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfig.cmake [=[
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 CONFIG)
find_dependency(nlohmann_json 3 CONFIG)
find_dependency(NLopt CONFIG)
find_dependency(Ceres CONFIG)
find_dependency(Threads)
include(${CMAKE_CURRENT_LIST_DIR}/usvtuneTargets.cmake)
]=])
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usvtune)
