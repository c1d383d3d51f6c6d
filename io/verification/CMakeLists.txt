# The verify config (a scenario with an "uncertainty" section), the hull
# distribution of a hull.json, and the verify report.
usvtune_library(usvtune_io_verification EXPORT io_verification
  SOURCES hull_distribution_reader.cc verify_config_reader.cc verify_report_writer.cc verify_shard.cc
  HEADERS hull_distribution_reader.h verify_config_reader.h verify_report_writer.h verify_shard.h
  LINKS usvtune_io usvtune_analysis)
