# Global-then-local NLopt search over the gains (equations.md §12).
# nlopt.hpp is header-only over the C library, so NLopt::nlopt suffices.
usvtune_library(usvtune_tuning EXPORT tuning
  SOURCES bound_flags.cc gain_space.cc margin_constraint.cc nlopt_algorithms.cc scenario_margins.cc tune_variants.cc
          tuner.cc
  HEADERS bound_flags.h gain_space.h margin_constraint.h nlopt_algorithms.h scenario_margins.h tune_variants.h
          tuner.h
  LINKS usvtune_sim usvtune_analysis NLopt::nlopt Threads::Threads)
