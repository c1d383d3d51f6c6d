# The `usvtune` executable: one file per subcommand, wired in usvtune.cc.
include(GNUInstallDirs)
add_executable(usvtune
  usvtune.cc
  simulate_command.cc
  tune_command.cc
  identify_command.cc
  bench_command.cc
  verify_command.cc
  merge_command.cc
  analyze_command.cc
  controller_source.cc
  export_command.cc
  plot_script.cc
  replay_command.cc
  stop_signals.cc)
target_link_libraries(usvtune PRIVATE usvtune_io usvtune_io_tuning usvtune_io_identification usvtune_io_bench usvtune_io_verification usvtune_io_export
                                      usvtune_identification_solver CLI11::CLI11)
# The processes a command runs on (process_group.h): the MPI job's ranks, or
# this process alone.
if(USVTUNE_WITH_MPI)
  target_sources(usvtune PRIVATE process_group_mpi.cc)
  target_link_libraries(usvtune PRIVATE usvtune_mpi)
else()
  target_sources(usvtune PRIVATE process_group_single.cc)
endif()
target_compile_definitions(usvtune PRIVATE USVTUNE_VERSION="${PROJECT_VERSION}")
# tools/plot_bench.py is installed beside the binary's tree, in
# share/usvtune/, and found relative to the running executable, so an
# installed usvtune needs no source tree. The build tree gets the same
# layout (build/share/usvtune/plot_bench.py for build/apps/usvtune).
file(RELATIVE_PATH USVTUNE_PLOT_SCRIPT_RELATIVE /${CMAKE_INSTALL_BINDIR}
     /${CMAKE_INSTALL_DATADIR}/usvtune/plot_bench.py)
cmake_path(ABSOLUTE_PATH USVTUNE_PLOT_SCRIPT_RELATIVE BASE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
           NORMALIZE OUTPUT_VARIABLE usvtune_plot_copy)
add_custom_command(OUTPUT ${usvtune_plot_copy}
  COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/tools/plot_bench.py ${usvtune_plot_copy}
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/plot_bench.py)
# tools/plot_verify.py and tools/plot_analyze.py go beside it (verify and
# analyze find them there).
cmake_path(GET usvtune_plot_copy PARENT_PATH usvtune_plot_dir)
set(usvtune_extra_plots)
foreach(script plot_verify.py plot_analyze.py)
  add_custom_command(OUTPUT ${usvtune_plot_dir}/${script}
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/tools/${script} ${usvtune_plot_dir}/${script}
    DEPENDS ${PROJECT_SOURCE_DIR}/tools/${script})
  list(APPEND usvtune_extra_plots ${usvtune_plot_dir}/${script})
endforeach()
add_custom_target(usvtune_plot_script ALL DEPENDS ${usvtune_plot_copy} ${usvtune_extra_plots})
add_dependencies(usvtune usvtune_plot_script)
target_compile_definitions(usvtune PRIVATE
  USVTUNE_PLOT_SCRIPT_RELATIVE="${USVTUNE_PLOT_SCRIPT_RELATIVE}")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_bench.py ${PROJECT_SOURCE_DIR}/tools/plot_verify.py
                 ${PROJECT_SOURCE_DIR}/tools/plot_analyze.py DESTINATION ${CMAKE_INSTALL_DATADIR}/usvtune)
usvtune_warnings(usvtune)
install(TARGETS usvtune EXPORT usvtuneTargets)
