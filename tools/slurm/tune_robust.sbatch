#!/bin/bash
# A multi-node robust tune (docs/scale_out.md "Slurm: a multi-node robust
# tune"): one rank per node, its cores as threads; every evaluation's
# scenarios are shared among the ranks, and tuned.json is the same file one
# machine would write. Submit from the repository (or set USVTUNE):
#   sbatch tools/slurm/tune_robust.sbatch
# The config and the files it names must be readable at the same path on
# every node (a shared file system); only rank 0 writes.
#SBATCH --job-name=usvtune-robust
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --signal=INT@300          # SIGINT 5 min before the limit: keep the best point
set -euo pipefail
USVTUNE=${USVTUNE:-build/apps/usvtune}   # built with -DUSVTUNE_WITH_MPI=ON
CONFIG=${CONFIG:-configs/tune_robust.json}
# --max-time below the limit as well: the search ends on its own, rank 0's
# clock decides for every rank.
srun "$USVTUNE" tune -c "$CONFIG" --set tune.threads="$SLURM_CPUS_PER_TASK" \
  --max-time 6600 --out tuned.json
# slurm-<jobid>.out: the table, the margins, "best: …", "wrote tuned.json"
# and one stderr line "usvtune tune: mpi: 4 ranks, E exchanges, B bytes and
# T us per exchange". Exit 130 after --signal=INT: status "interrupted",
# the best point so far written.
