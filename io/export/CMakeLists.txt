# `usvtune export`: the runtime's parameters (SPEC §14) as a controller
# file (JSON, read back by controller_file_reader), a C header, a ROS 2
# parameter file and a MATLAB script, one writer per format; and the CSV
# files of `usvtune replay`.
usvtune_library(usvtune_io_export EXPORT io_export
  SOURCES c_header_writer.cc controller_file_reader.cc controller_json_writer.cc
          export_format.cc matlab_writer.cc ros2_yaml_writer.cc replay_log.cc tuned_file_config.cc
  HEADERS c_header_writer.h controller_file_reader.h controller_json_writer.h
          export_format.h export_info.h export_text.h hull_coefficients.h matlab_writer.h ros2_yaml_writer.h
          replay_log.h tuned_file_config.h
  LINKS usvtune_io usvtune_runtime)
