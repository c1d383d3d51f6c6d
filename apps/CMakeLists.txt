# The `usvtune` executable: one file per subcommand, wired in usvtune.cc.
include(GNUInstallDirs)
add_executable(usvtune
  usvtune.cc
  simulate_command.cc
  tune_command.cc
  identify_command.cc
  bench_command.cc
  stop_signals.cc)
target_link_libraries(usvtune PRIVATE usvtune::io CLI11::CLI11)
target_compile_definitions(usvtune PRIVATE USVTUNE_VERSION="${PROJECT_VERSION}")
target_compile_definitions(usvtune PRIVATE USVTUNE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_bench.py")
usvtune_warnings(usvtune)
install(TARGETS usvtune EXPORT usvtuneTargets)
