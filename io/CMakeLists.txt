# Files: the only code that touches nlohmann-json or CSV. This target holds
# the generic readers and writers and the scenario config; each part's
# files are in a target of their own that links that part.
usvtune_library(usvtune_io EXPORT io
  SOURCES atomic_file.cc closest_match.cc config_overrides.cc config_reader.cc csv_table.cc hull_params_file.cc
          json_path.cc json_reader.cc output_directory.cc output_paths.cc run_log_writer.cc shortest_number.cc
          summary_writer.cc
  HEADERS atomic_file.h closest_match.h config_overrides.h config_reader.h csv_table.h hull_params_file.h
          integer_limits.h json_path.h json_reader.h output_directory.h output_paths.h run_log_writer.h
          run_recorder.h
          shortest_number.h summary_writer.h
  LINKS usvtune_sim usvtune_text nlohmann_json::nlohmann_json)
# fmt's headers only (shortest_number.cc inlines its Dragonbox): no library
# is linked, so the installed package does not depend on fmt.
target_include_directories(usvtune_io PRIVATE $<TARGET_PROPERTY:fmt::fmt-header-only,INTERFACE_INCLUDE_DIRECTORIES>)
add_subdirectory(tuning)
add_subdirectory(identification)
add_subdirectory(bench)
add_subdirectory(verification)
add_subdirectory(export)
