# Physics and numerics, no JSON, no CSV, no CLI: the vessel and its
# environment, the observers, the control law, and one closed-loop run.
add_subdirectory(text)
add_subdirectory(model)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(sim)
