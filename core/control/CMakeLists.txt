# The control law, the input mapping, open-loop inputs and the linearized
# loop (equations.md §9–§10).
usvtune_library(usvtune_control EXPORT control
  SOURCES open_loop_input.cc
  HEADERS control_law.h input_mapping.h linear_analysis.h open_loop_input.h pid_law.h
  LINKS usvtune_model usvtune_estimation usvtune_runtime)
