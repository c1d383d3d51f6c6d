# Tuning (NLopt) and identification (Ceres): they see only cost
# functions and the core model, never files (STYLE.md "The dependency
# arrows point one way").
include(GNUInstallDirs)
add_library(usvtune_optimizers
  cost.cc
  robust_cost.cc
  gain_space.cc
  nlopt_algorithms.cc
  tuner.cc)
add_library(usvtune::optimizers ALIAS usvtune_optimizers)
target_include_directories(usvtune_optimizers PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  # Installed headers include each other as "core/x.h"; downstream code
  # writes <usvtune/core/x.h>.
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/usvtune>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlopt.hpp is header-only over the C library, so NLopt::nlopt suffices.
target_link_libraries(usvtune_optimizers PUBLIC usvtune::core NLopt::nlopt Threads::Threads)
target_compile_features(usvtune_optimizers PUBLIC cxx_std_20)
usvtune_warnings(usvtune_optimizers)
set_target_properties(usvtune_optimizers PROPERTIES EXPORT_NAME optimizers)  # usvtune::optimizers downstream
install(TARGETS usvtune_optimizers EXPORT usvtuneTargets)
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/usvtune/optimizers FILES_MATCHING PATTERN "*.h")

# Hull identification (equations.md §13): multiple-shooting output error in Ceres,
# on the same templated vessel model the simulator integrates.
add_library(usvtune_identification
  equation_error.cc
  hull_identifier.cc
  savitzky_golay.cc)
add_library(usvtune::identification ALIAS usvtune_identification)
target_include_directories(usvtune_identification PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  # Installed headers include each other as "core/x.h"; downstream code
  # writes <usvtune/core/x.h>.
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/usvtune>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(usvtune_identification PUBLIC usvtune::core Ceres::ceres)
target_compile_features(usvtune_identification PUBLIC cxx_std_20)
usvtune_warnings(usvtune_identification)
set_target_properties(usvtune_identification PROPERTIES EXPORT_NAME identification)  # usvtune::identification downstream
install(TARGETS usvtune_identification EXPORT usvtuneTargets)
