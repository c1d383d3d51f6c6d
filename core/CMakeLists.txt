# Physics and numerics: no JSON, no CSV, no CLI.
add_library(usvtune_core
  cubic_spline.cc
  disturbance.cc
  eso_design.cc
  open_loop_input.cc
  paper_scenario.cc
  scenario.cc
  simulator.cc
  vessel_model.cc
  waves.cc)
add_library(usvtune::core ALIAS usvtune_core)
target_include_directories(usvtune_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  # Installed headers include each other as "core/x.h"; downstream code
  # writes <usvtune/core/x.h>.
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/usvtune>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(usvtune_core PUBLIC Eigen3::Eigen)
target_compile_features(usvtune_core PUBLIC cxx_std_20)
usvtune_warnings(usvtune_core)
set_target_properties(usvtune_core PROPERTIES EXPORT_NAME core)  # usvtune::core downstream
install(TARGETS usvtune_core EXPORT usvtuneTargets)
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/usvtune/core FILES_MATCHING PATTERN "*.h")
