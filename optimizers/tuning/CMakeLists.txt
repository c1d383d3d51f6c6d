# Global-then-local NLopt search over the gains (equations.md §12).
# nlopt.hpp is header-only over the C library, so NLopt::nlopt suffices.
usvtune_library(usvtune_tuning EXPORT tuning
  SOURCES bound_flags.cc gain_space.cc nlopt_algorithms.cc tune_variants.cc tuner.cc
  HEADERS bound_flags.h gain_space.h nlopt_algorithms.h tune_variants.h tuner.h
  LINKS usvtune_sim usvtune_analysis NLopt::nlopt Threads::Threads)
