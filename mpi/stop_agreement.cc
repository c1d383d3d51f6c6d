#include "mpi/stop_agreement.h"

namespace usvtune {

int AgreeStop(const MpiJob& job, int local_signal, StopDecision& d) {
  int mine[2] = {local_signal, job.rank() == 0 && d.timed_out ? 1 : 0};
  int agreed[2] = {0, 0};
  MPI_Allreduce(mine, agreed, 2, MPI_INT, MPI_MAX, job.comm());
  d.interrupted = agreed[0] != 0;
  d.timed_out = agreed[1] != 0;
  return agreed[0];
}

}  // namespace usvtune
