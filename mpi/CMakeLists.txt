# Scale-out over MPI processes (SPMD, docs/equations.md "Scale-out"): the job
# itself, the exchange of an evaluation's per-scenario costs and the stop
# decision every rank agrees on. Built only with USVTUNE_WITH_MPI; the only
# part (with apps/) that includes mpi.h.
usvtune_library(usvtune_mpi EXPORT mpi
  SOURCES cost_breakdown_codec.cc mpi_job.cc mpi_scenario_partition.cc stop_agreement.cc
  # Not installed: the part serves the usvtune executable, and its headers
  # need mpi.h, which a consumer of the installed package may lack.
  PRIVATE_HEADERS cost_breakdown_codec.h mpi_job.h mpi_scenario_partition.h stop_agreement.h
  LINKS usvtune_analysis usvtune_tuning MPI::MPI_CXX)
