include(GoogleTest)
# usvtune_test(<name> [CLI] LINKS <targets>…): tests/<name>.cc is one
# GoogleTest binary, registered with CTest case by case (the Ceres
# `ceres_test(name)` pattern). Each test links only the parts it tests, so a
# core test links neither NLopt nor Ceres; CLI tests run the built
# `usvtune` and link only the shared helpers.
set(USVTUNE_REGISTERED_TESTS "")
function(usvtune_test name)
  cmake_parse_arguments(ARG "CLI" "" "LINKS" ${ARGN})
  set(USVTUNE_REGISTERED_TESTS ${USVTUNE_REGISTERED_TESTS} ${name} PARENT_SCOPE)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LINKS} GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    USVTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    USVTUNE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(ARG_CLI)
    if(NOT TARGET usvtune)
      return()  # USVTUNE_BUILD_APPS=OFF: nothing to run
    endif()
    target_compile_definitions(${name} PRIVATE USVTUNE_CLI="$<TARGET_FILE:usvtune>")
    add_dependencies(${name} usvtune)
  endif()
  usvtune_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# core/model, core/estimation, core/control
usvtune_test(cubic_spline_test LINKS usvtune_model)
usvtune_test(reference_test LINKS usvtune_model)
usvtune_test(disturbance_test LINKS usvtune_model usvtune_testing)
usvtune_test(disturbance_table_test LINKS usvtune_sim)
usvtune_test(noise_draws_test LINKS usvtune_sim)
usvtune_test(vessel_model_test LINKS usvtune_model usvtune_testing)
usvtune_test(eso_design_test LINKS usvtune_estimation usvtune_testing)
usvtune_test(fixed_order_expm_test LINKS usvtune_estimation)
usvtune_test(eso_noise_test LINKS usvtune_estimation usvtune_model usvtune_testing)
usvtune_test(eso_steady_state_test LINKS usvtune_estimation usvtune_testing)
usvtune_test(input_mapping_test LINKS usvtune_control usvtune_testing)
usvtune_test(pid_test LINKS usvtune_control)
# core/sim
usvtune_test(bench_true_disturbance_test LINKS usvtune_sim)
usvtune_test(conformance_test LINKS usvtune_sim)
usvtune_test(rk4_test LINKS usvtune_sim)
usvtune_test(run_metrics_test LINKS usvtune_sim)
usvtune_test(scenario_test LINKS usvtune_sim)
usvtune_test(pid_closed_loop_test LINKS usvtune_sim)
usvtune_test(runtime_test LINKS usvtune_sim usvtune_testing)
# Issue 12 point 2: the batched lockstep simulator against the scalar one.
usvtune_test(batch_simulator_test LINKS usvtune_analysis usvtune_testing)
# Its lane helpers and the runtime observer bank's lane path, bit for bit.
usvtune_test(lanes_test LINKS usvtune_sim)
# analysis, optimizers
usvtune_test(bench_metrics_test LINKS usvtune_analysis)
# Issue 12 point 2: the bench's runs in lanes against the scalar runs.
usvtune_test(observer_bench_batch_test LINKS usvtune_analysis usvtune_testing)
usvtune_test(cost_penalty_test LINKS usvtune_analysis)
usvtune_test(hull_draws_test LINKS usvtune_analysis)
usvtune_test(loop_analysis_test LINKS usvtune_analysis)
usvtune_test(pid_loop_analysis_test LINKS usvtune_analysis)
usvtune_test(monte_carlo_statistics_test LINKS usvtune_analysis)
usvtune_test(monte_carlo_test LINKS usvtune_analysis)
usvtune_test(uncertainty_test LINKS usvtune_analysis)
usvtune_test(tune_pipeline_test LINKS usvtune_tuning)
usvtune_test(tune_variants_test LINKS usvtune_tuning)
usvtune_test(tune_diagnostics_test LINKS usvtune_tuning)
usvtune_test(identification_test LINKS usvtune_identification_solver usvtune_testing)
usvtune_test(identification_foreign_log_test LINKS usvtune_identification_solver usvtune_testing)
usvtune_test(identification_input_gain_test LINKS usvtune_io_identification usvtune_identification_solver usvtune_testing)
usvtune_test(identification_sensitivity_test LINKS usvtune_identification_solver usvtune_testing)
usvtune_test(identification_start_rate_test LINKS usvtune_identification usvtune_testing)
usvtune_test(identification_start_window_test LINKS usvtune_identification usvtune_testing)
usvtune_test(identification_poor_start_test LINKS usvtune_identification_solver usvtune_testing)
usvtune_test(actuator_mapping_test LINKS usvtune_io_identification usvtune_identification_solver usvtune_testing)
# io
usvtune_test(config_reader_test LINKS usvtune_io usvtune_testing)
usvtune_test(no_allocation_test LINKS usvtune_io)
usvtune_test(output_paths_test LINKS usvtune_io usvtune_testing)
usvtune_test(paper_closed_loop_test LINKS usvtune_io)
usvtune_test(rate_limit_test LINKS usvtune_sim)
usvtune_test(run_log_writer_test LINKS usvtune_io)
usvtune_test(shortest_number_test LINKS usvtune_io)
usvtune_test(cli_checks_test LINKS usvtune_io)
usvtune_test(identification_log_reader_test LINKS usvtune_io_identification)
usvtune_test(bench_config_reader_test LINKS usvtune_io_bench usvtune_io_tuning usvtune_testing)
usvtune_test(bench_log_csv_test LINKS usvtune_io_bench)
usvtune_test(tune_results_writer_test LINKS usvtune_io_tuning usvtune_testing)
usvtune_test(pid_tuning_test LINKS usvtune_io_tuning usvtune_testing)
usvtune_test(input_limits_test
  LINKS usvtune_io_bench usvtune_io_identification usvtune_io_tuning usvtune_testing)
# runtime/: the header as firmware compiles it (C++17, -Werror,
# -fno-exceptions, no GoogleTest, no Eigen), run as a plain program.
add_executable(runtime_cxx17_check runtime_cxx17_check.cc)
target_link_libraries(runtime_cxx17_check PRIVATE usvtune_runtime)
set_target_properties(runtime_cxx17_check PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                                     CXX_EXTENSIONS OFF)
target_compile_options(runtime_cxx17_check PRIVATE -Wall -Wextra -Werror -fno-exceptions)
add_test(NAME runtime_cxx17_check COMMAND runtime_cxx17_check)
# The C API from a C99 program, which runtime_c_api_test runs on cases it
# writes from the C++ runtime.
add_executable(runtime_c_api_check runtime_c_api_check.c)
target_link_libraries(runtime_c_api_check PRIVATE usvtune_runtime_c m)
set_target_properties(runtime_c_api_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                     C_EXTENSIONS OFF)
target_compile_options(runtime_c_api_check PRIVATE -Wall -Wextra -Werror -pedantic)
usvtune_test(runtime_c_api_test LINKS usvtune_runtime_c usvtune_sim usvtune_testing)
target_compile_definitions(runtime_c_api_test PRIVATE
  USVTUNE_C_API_CHECK="$<TARGET_FILE:runtime_c_api_check>")
add_dependencies(runtime_c_api_test runtime_c_api_check)
# io/export: the deployment files (controller file, C header, ROS 2, MATLAB)
usvtune_test(controller_file_test LINKS usvtune_io_export usvtune_testing)
usvtune_test(export_formats_test LINKS usvtune_io_export)
# the command-line tool
usvtune_test(analyze_cli_test CLI LINKS usvtune_io usvtune_analysis usvtune_testing)
usvtune_test(bench_cli_test CLI LINKS usvtune_io usvtune_testing)
usvtune_test(verify_cli_test CLI LINKS usvtune_io usvtune_testing)
usvtune_test(verify_shard_cli_test CLI LINKS usvtune_io usvtune_testing)
usvtune_test(bench_output_dir_test CLI LINKS usvtune_testing)
usvtune_test(cli_simulate_test CLI LINKS usvtune_io usvtune_testing)
usvtune_test(identify_cli_test CLI LINKS usvtune_model usvtune_testing)
usvtune_test(identify_thruster_cli_test CLI LINKS usvtune_model usvtune_testing)
usvtune_test(identify_outputs_cli_test CLI LINKS usvtune_testing)
usvtune_test(input_defects_cli_test CLI LINKS usvtune_testing)
usvtune_test(tune_cli_test CLI LINKS usvtune_testing)
usvtune_test(export_cli_test CLI LINKS usvtune_io_export usvtune_testing)
# The C header as firmware takes it: generated at build time by the real
# `usvtune export`, compiled by a C99 program, compared with the JSON path.
usvtune_test(export_c_header_test CLI LINKS usvtune_io_export usvtune_testing)
if(TARGET usvtune)
  set(usvtune_generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(usvtune_paper_header ${usvtune_generated_dir}/usvtune_paper_controller.h)
  add_custom_command(OUTPUT ${usvtune_paper_header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${usvtune_generated_dir}
    COMMAND usvtune export --config ${PROJECT_SOURCE_DIR}/configs/paper.json --format c-header
            --out ${usvtune_paper_header} --quiet
    DEPENDS usvtune ${PROJECT_SOURCE_DIR}/configs/paper.json
    COMMENT "usvtune export --format c-header (configs/paper.json)"
    VERBATIM)
  add_executable(c_header_check c_header_check.c ${usvtune_paper_header})
  target_include_directories(c_header_check PRIVATE ${usvtune_generated_dir})
  target_link_libraries(c_header_check PRIVATE usvtune_runtime_c m)
  set_target_properties(c_header_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                  C_EXTENSIONS OFF)
  target_compile_options(c_header_check PRIVATE -Wall -Wextra -Werror -pedantic)
  target_compile_definitions(export_c_header_test PRIVATE
    USVTUNE_C_HEADER_CHECK="$<TARGET_FILE:c_header_check>")
  add_dependencies(export_c_header_test c_header_check)
endif()

# A test file that is not listed above is a configure error, not a test
# that silently never runs.
file(GLOB USVTUNE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${USVTUNE_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(NOT name IN_LIST USVTUNE_REGISTERED_TESTS)
    message(FATAL_ERROR "tests/${name}.cc is not registered: add usvtune_test(${name} LINKS …) to tests/CMakeLists.txt")
  endif()
endforeach()

# tools/plot_bench.py, the bench figures: tested with Debian's python3 and
# matplotlib (python3-matplotlib) when both are there at configure time.
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib, numpy"
                RESULT_VARIABLE USVTUNE_PLOT_PYTHON_STATUS OUTPUT_QUIET ERROR_QUIET)
if(USVTUNE_PLOT_PYTHON_STATUS EQUAL 0)
  add_test(NAME plot_bench_script
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_bench_test.py
                   ${PROJECT_SOURCE_DIR}/tools/plot_bench.py)
  set_tests_properties(plot_bench_script PROPERTIES TIMEOUT 300)
  add_test(NAME plot_tune_script
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_tune_test.py
                   ${PROJECT_SOURCE_DIR}/tools/plot_tune.py)
  set_tests_properties(plot_tune_script PROPERTIES TIMEOUT 120)
else()
  message(STATUS "usvtune: /usr/bin/python3 with matplotlib not found; plot_bench_script test skipped")
endif()

# The layering rules on the target graph (README "Layout").
add_test(NAME target_layers COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_layers.py
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(target_layers PROPERTIES TIMEOUT 120)

# find_package(usvtune) from an install prefix: a downstream project links
# the simulation library and runs a scenario. The sanitizer flags are not
# part of the exported targets, so a sanitized build hands them over.
set(USVTUNE_CONSUMER_FLAGS "")
if(USVTUNE_SANITIZE)
  # EIGEN_MALLOC_ALREADY_ALIGNED as in the top-level CMakeLists.txt.
  set(USVTUNE_CONSUMER_FLAGS
      "-fsanitize=address,undefined -fno-sanitize-recover=undefined -DEIGEN_MALLOC_ALREADY_ALIGNED=1")
endif()
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCXX_FLAGS=${USVTUNE_CONSUMER_FLAGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer_test.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# The Python module's pytest files (python/tests), one ctest per file, with
# Debian's python3-pytest; the CLI to compare with when it is built.
if(USVTUNE_BUILD_PYTHON)
  file(GLOB usvtune_python_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
  foreach(file ${usvtune_python_tests})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set(env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "USVTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
            "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
    if(TARGET usvtune)
      list(APPEND env "USVTUNE_CLI=$<TARGET_FILE:usvtune>")
    endif()
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
  endforeach()
endif()
if(USVTUNE_BUILD_PYTHON AND USVTUNE_PLOT_PYTHON_STATUS EQUAL 0)
  add_test(NAME python_example_tune_simulate_plot
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/tune_simulate_plot.py
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_example_tune_simulate_plot PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 120)
endif()
# The MPI scale-out, only in a build with it (tests/mpi/CMakeLists.txt).
if(USVTUNE_WITH_MPI)
  add_subdirectory(mpi)
endif()
