#!/bin/bash
# A Monte Carlo verification as a job array (docs/scale_out.md "Slurm: a
# job array for verify"): array task i runs draw block i of N and writes
# shards/i/verify_shard.json; verify_merge.sbatch then writes verify_out/,
# the same bytes one `usvtune verify` would. Submit both from the same
# directory, the merge after every shard succeeded:
#   jid=$(sbatch --parsable --array=0-15 tools/slurm/verify_array.sbatch)
#   sbatch --dependency=afterok:$jid tools/slurm/verify_merge.sbatch
# N is the array's size (SLURM_ARRAY_TASK_COUNT): --array=0-<N-1>.
#SBATCH --job-name=usvtune-verify
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=00:30:00
set -euo pipefail
USVTUNE=${USVTUNE:-build/apps/usvtune}   # any build; MPI not needed
CONFIG=${CONFIG:-configs/verify_paper.json}
GAINS=${GAINS:-tuned.json}
SAMPLES=${SAMPLES:-20000}
i=$SLURM_ARRAY_TASK_ID
n=$SLURM_ARRAY_TASK_COUNT
mkdir -p shards
"$USVTUNE" verify -c "$CONFIG" --gains "$GAINS" --samples "$SAMPLES" \
  --threads "$SLURM_CPUS_PER_TASK" --shard "$i/$n" --out "shards/$i"
# slurm-<jobid>_<i>.out: "shard i/N: draws a to b of SAMPLES; wrote
# shards/i/verify_shard.json".
