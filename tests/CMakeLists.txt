include(GoogleTest)
# Every tests/<name>_test.cc is one GoogleTest binary, registered with CTest
# case by case (the Ceres `ceres_test(name)` pattern, with the list taken
# from the folder so that adding a test is adding a file).
file(GLOB USVTUNE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${USVTUNE_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE usvtune::core GTest::gtest_main Threads::Threads)
  foreach(lib usvtune_io usvtune_optimizers usvtune_identification)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  target_compile_definitions(${name} PRIVATE
    USVTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    USVTUNE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  if(TARGET usvtune)
    target_compile_definitions(${name} PRIVATE USVTUNE_CLI="$<TARGET_FILE:usvtune>")
    add_dependencies(${name} usvtune)
  endif()
  usvtune_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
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
else()
  message(STATUS "usvtune: /usr/bin/python3 with matplotlib not found; plot_bench_script test skipped")
endif()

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
