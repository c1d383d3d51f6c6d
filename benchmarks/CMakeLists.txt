# The observer-bench engine behind `usvtune bench` (a library, always built),
# then the Google Benchmark programs (Release). Figures go to
# benchmarks/RESULTS.md.
include(GNUInstallDirs)
add_library(usvtune_bench observer_bench.cc)
add_library(usvtune::bench ALIAS usvtune_bench)
target_include_directories(usvtune_bench PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  # Installed headers include each other as "core/x.h"; downstream code
  # writes <usvtune/core/x.h>.
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/usvtune>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(usvtune_bench PUBLIC usvtune::core Threads::Threads)
target_compile_features(usvtune_bench PUBLIC cxx_std_20)
usvtune_warnings(usvtune_bench)
set_target_properties(usvtune_bench PROPERTIES EXPORT_NAME bench)  # usvtune::bench downstream
install(TARGETS usvtune_bench EXPORT usvtuneTargets)
install(FILES observer_bench.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/usvtune/benchmarks)

if(USVTUNE_BUILD_BENCHMARKS)
find_package(benchmark REQUIRED CONFIG)
function(usvtune_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE usvtune::core benchmark::benchmark Threads::Threads)
  if(TARGET usvtune_optimizers)
    target_link_libraries(${name} PRIVATE usvtune::optimizers)
  endif()
  usvtune_warnings(${name})
endfunction()

usvtune_benchmark(step_benchmark)
usvtune_benchmark(tune_benchmark)
usvtune_benchmark(bench_benchmark)
target_link_libraries(bench_benchmark PRIVATE usvtune_io)
target_compile_definitions(bench_benchmark PRIVATE USVTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
usvtune_benchmark(identify_benchmark)
target_link_libraries(identify_benchmark PRIVATE usvtune::identification)
endif()
