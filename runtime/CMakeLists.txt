# The embeddable controller (docs/runtime.md): plain C++17, header only,
# linking nothing, so that firmware can build it alone. It sits below every
# other part: core's simulator runs it.
usvtune_library(usvtune_runtime EXPORT runtime
  HEADERS actuator_map.h adrc_controller.h adrc_law.h adrc_params.h eso_channels.h
  STD 17)
