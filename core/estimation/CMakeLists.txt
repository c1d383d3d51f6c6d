# Extended state observers (equations.md §6–§8): continuous and discrete
# design and the running observer (over the runtime's). Eigen and the
# runtime only: nothing here knows the vessel.
usvtune_library(usvtune_estimation EXPORT estimation
  SOURCES eso_design.cc
  HEADERS eso.h eso_design.h fixed_order_expm.h
  LINKS Eigen3::Eigen usvtune_runtime)
