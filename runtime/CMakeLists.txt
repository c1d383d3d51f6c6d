# The embeddable controller (docs/runtime.md): plain C++17, header only,
# linking nothing, so that firmware can build it alone. It sits below every
# other part: core's simulator runs it.
usvtune_library(usvtune_runtime EXPORT runtime
  HEADERS actuator_map.h adrc_controller.h adrc_law.h adrc_params.h eso_channels.h real_ops.h
  STD 17)
# The C API over it (runtime/usvtune_runtime.h): an opaque handle, one
# allocation at create, error codes, no exception across the boundary.
usvtune_library(usvtune_runtime_c EXPORT runtime_c
  SOURCES usvtune_runtime.cc
  HEADERS usvtune_runtime.h
  LINKS usvtune_runtime
  STD 17)
