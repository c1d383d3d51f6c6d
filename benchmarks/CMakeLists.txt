# The Google Benchmark programs (Release); figures go to benchmarks/RESULTS.md.
find_package(benchmark REQUIRED CONFIG)
# usvtune_benchmark(<name> <targets it links>…)
function(usvtune_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark Threads::Threads)
  usvtune_warnings(${name})
endfunction()

usvtune_benchmark(step_benchmark usvtune_sim)
usvtune_benchmark(tune_benchmark usvtune_sim usvtune_analysis)
usvtune_benchmark(bench_benchmark usvtune_analysis usvtune_io_bench)
target_compile_definitions(bench_benchmark PRIVATE USVTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
usvtune_benchmark(identify_benchmark usvtune_identification_solver usvtune_testing)
