# The hull identification problem (equations.md §13): logs, options,
# results, the equation-error start. Eigen only; the Ceres solver is the
# solver/ target, so that the file formats of this part need no Ceres.
usvtune_library(usvtune_identification EXPORT identification
  SOURCES actuator_mapping.cc equation_error.cc hull_identification.cc input_gain.cc
    savitzky_golay.cc
  HEADERS actuator_mapping.h equation_error.h hull_identification.h identification_data.h input_gain.h
    shooting_residual.h
    shooting_sensitivity.h
  PRIVATE_HEADERS savitzky_golay.h
  LINKS usvtune_model usvtune_text Eigen3::Eigen)
add_subdirectory(solver)
