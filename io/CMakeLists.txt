# Config, CSV and summary I/O: the only code that touches nlohmann-json or
# CSV (STYLE.md "The dependency arrows point one way").
include(GNUInstallDirs)
add_library(usvtune_io
  atomic_file.cc
  bench_config_reader.cc
  bench_report_writer.cc
  closest_match.cc
  config_overrides.cc
  config_reader.cc
  hull_file.cc
  ident_config_reader.cc
  identification_log_reader.cc
  csv_table.cc
  json_path.cc
  json_reader.cc
  output_paths.cc
  run_log_writer.cc
  summary_writer.cc
  tune_config_reader.cc
  tuned_gains_reader.cc)
add_library(usvtune::io ALIAS usvtune_io)
target_include_directories(usvtune_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  # Installed headers include each other as "core/x.h"; downstream code
  # writes <usvtune/core/x.h>.
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/usvtune>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(usvtune_io PUBLIC usvtune::core nlohmann_json::nlohmann_json)
# tune_config_reader fills the optimizers' option structs.
target_link_libraries(usvtune_io PUBLIC usvtune::optimizers)
# bench_config_reader fills the bench engine's run list.
target_link_libraries(usvtune_io PUBLIC usvtune_bench)
target_compile_features(usvtune_io PUBLIC cxx_std_20)
usvtune_warnings(usvtune_io)
set_target_properties(usvtune_io PROPERTIES EXPORT_NAME io)  # usvtune::io downstream
install(TARGETS usvtune_io EXPORT usvtuneTargets)
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/usvtune/io FILES_MATCHING PATTERN "*.h")
# The identification log, ident.json and hull.json readers and writer.
target_link_libraries(usvtune_io PUBLIC usvtune::identification)
