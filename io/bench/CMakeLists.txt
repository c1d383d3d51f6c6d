# The bench config and the bench report.
usvtune_library(usvtune_io_bench EXPORT io_bench
  SOURCES bench_config_reader.cc bench_report_writer.cc bench_run.cc
  HEADERS bench_config_reader.h bench_report_writer.h bench_run.h
  LINKS usvtune_io usvtune_analysis)
