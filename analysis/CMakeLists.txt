# Many runs: the robust cost over a scenario set, the observer bench with
# its metrics, run on a thread pool, and the Monte Carlo building blocks
# (hull draws, campaign statistics), and the loop margins.
usvtune_library(usvtune_analysis EXPORT analysis
  SOURCES hull_draws.cc loop_analysis.cc monte_carlo.cc monte_carlo_statistics.cc observer_bench.cc
          robust_cost.cc scenario_partition.cc uncertainty.cc
  HEADERS hull_draws.h loop_analysis.h monte_carlo.h monte_carlo_statistics.h observer_bench.h
          robust_cost.h scenario_partition.h uncertainty.h
  PRIVATE_HEADERS observer_metrics.h
  LINKS usvtune_sim usvtune_text Threads::Threads)
