# The multiple-shooting output-error fit in Ceres (equations.md §13).
usvtune_library(usvtune_identification_solver EXPORT identification_solver
  SOURCES hull_identifier.cc
  HEADERS hull_identifier.h
  PRIVATE_HEADERS input_gain_manifold.h shooting_cost.h
  LINKS usvtune_identification usvtune_text Ceres::ceres)
