# Many runs: the robust cost over a scenario set and the observer bench
# with its metrics, run on a thread pool.
usvtune_library(usvtune_analysis EXPORT analysis
  SOURCES observer_bench.cc robust_cost.cc
  HEADERS observer_bench.h robust_cost.h
  PRIVATE_HEADERS observer_metrics.h
  LINKS usvtune_sim Threads::Threads)
