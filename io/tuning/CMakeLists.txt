# The tune config and the tune results file (written and read back for
# bench --gains), the loop-analysis outputs of analyze, and the controller
# that export and replay take from a results file or a config. The only io
# target that links NLopt.
usvtune_library(usvtune_io_tuning EXPORT io_tuning
  SOURCES analyzed_controllers.cc controller_source.cc loop_analysis_writer.cc
          loop_margins_json.cc tune_config_reader.cc tune_results_writer.cc tuned_gains_reader.cc
  HEADERS analyzed_controllers.h controller_source.h loop_analysis_writer.h
          loop_margins_json.h tune_config_reader.h tune_results_writer.h tuned_gains_reader.h
  LINKS usvtune_io usvtune_io_export usvtune_io_verification usvtune_tuning)
