# One closed-loop run (equations.md §11–§12): the scenario, the simulator,
# its metrics and the cost of a run.
usvtune_library(usvtune_sim EXPORT sim
  SOURCES cost.cc disturbance_table_cache.cc paper_scenario.cc scenario.cc simulator.cc
  HEADERS cost.h disturbance_table_cache.h gains.h paper_scenario.h plant_stepper.h run_metrics.h scenario.h simulator.h
  LINKS usvtune_model usvtune_estimation usvtune_control)
