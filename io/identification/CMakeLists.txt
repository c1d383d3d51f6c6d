# Identification logs, ident.json and hull.json.
usvtune_library(usvtune_io_identification EXPORT io_identification
  SOURCES hull_file.cc ident_config_reader.cc identification_log_reader.cc identification_run.cc
  HEADERS hull_file.h ident_config_reader.h identification_log_reader.h identification_run.h
  LINKS usvtune_io usvtune_identification)
