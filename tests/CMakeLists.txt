include(GoogleTest)
# usvtune_test(name [LIBS ...]): builds tests/<name>_test.cc into one test
# binary and registers its cases with CTest.
function(usvtune_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name}_test ${name}_test.cc)
  target_link_libraries(${name}_test PRIVATE usvtune::core ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name}_test PRIVATE
    USVTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    USVTUNE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  usvtune_warnings(${name}_test)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60)
endfunction()

usvtune_test(conformance)
