// The stop decision of an SPMD search (optimizers/tuning/tuner.h,
// TunerOptions::agree_stop): every rank stops at the same evaluation, or
// they would wait for each other in different collectives forever. A signal
// received by any rank stops all of them; the time limit is rank 0's clock
// alone (the ranks' clocks and start times differ).
#pragma once

#include "mpi/mpi_job.h"
#include "optimizers/tuning/tuner.h"

namespace usvtune {

// A collective (MPI_Allreduce of two ints). `local_signal`: the signal
// this rank received, 0 if none. Replaces `d` by the agreed decision and
// returns the agreed signal (the largest number any rank received; 0 if
// none).
int AgreeStop(const MpiJob& job, int local_signal, StopDecision& d);

}  // namespace usvtune
