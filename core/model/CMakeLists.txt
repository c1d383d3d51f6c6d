# The plant and its environment (equations.md §2–§5): the Fossen 3-DOF
# vessel, RK4, disturbances, waves, wind, references.
usvtune_library(usvtune_model EXPORT model
  SOURCES cubic_spline.cc disturbance.cc disturbance_table.cc vessel_model.cc waves.cc
  HEADERS cubic_spline.h disturbance.h disturbance_table.h random.h reference.h rk4.h vessel_model.h vessel_rk4.h waves.h wind.h
  LINKS Eigen3::Eigen)
