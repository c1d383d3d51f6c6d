# Google Benchmark programs (Release). Figures go to benchmarks/RESULTS.md.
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
usvtune_benchmark(identify_benchmark)
target_link_libraries(identify_benchmark PRIVATE usvtune::identification)
