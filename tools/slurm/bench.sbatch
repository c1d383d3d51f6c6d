#!/bin/bash
# The observer bench on several nodes (docs/scale_out.md "bench"): the runs
# are split among the ranks in contiguous blocks, their logs sent to rank
# 0, which writes bench_out/ (the same bytes as one process, wall times
# aside). Submit from the repository: sbatch tools/slurm/bench.sbatch
#SBATCH --job-name=usvtune-bench
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=00:30:00
set -euo pipefail
USVTUNE=${USVTUNE:-build/apps/usvtune}   # built with -DUSVTUNE_WITH_MPI=ON
srun "$USVTUNE" bench -c "${CONFIG:-configs/bench_paper.json}" \
  --threads "$SLURM_CPUS_PER_TASK" --out bench_out --no-plots
# Plots afterwards, on a node with matplotlib: python3 tools/plot_bench.py bench_out
