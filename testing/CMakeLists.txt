# Helpers shared by the tests and the benchmarks (headers only). The
# GoogleTest fixtures in them need the test binary's GTest.
add_library(usvtune_testing INTERFACE)
target_include_directories(usvtune_testing INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(usvtune_testing INTERFACE usvtune_sim usvtune_identification)
