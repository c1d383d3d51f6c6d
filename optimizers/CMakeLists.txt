# Tuning (NLopt) and identification (Ceres): they see cost functions and
# the model, never files.
add_subdirectory(tuning)
add_subdirectory(identification)
