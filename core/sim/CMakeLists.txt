# One closed-loop run (equations.md §11–§12): the scenario, the simulator,
# its metrics and the cost of a run.
usvtune_library(usvtune_sim EXPORT sim
  SOURCES batch_simulator.cc cost.cc disturbance_table_cache.cc noise_draws.cc paper_scenario.cc
    runtime_params.cc scenario.cc simulator.cc
  HEADERS batch_cost.h batch_simulator.h controller_variant.h cost.h disturbance_table_cache.h gains.h
    heading_rotation.h lanes.h noise_draws.h paper_scenario.h plant_stepper.h run_metrics.h
    runtime_params.h scenario.h simulator.h
  LINKS usvtune_model usvtune_estimation usvtune_control usvtune_runtime)
