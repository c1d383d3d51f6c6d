#!/bin/bash
# The merge step of verify_array.sbatch: checks that shards/*/ are the N
# shards of one campaign (same config hash, seed, samples, N; each i once)
# and writes verify_out/ as one `usvtune verify --out verify_out` would.
# A missing or foreign shard: exit 2 naming it, nothing written; rerun
# that array index (sbatch --array=<i> tools/slurm/verify_array.sbatch).
#SBATCH --job-name=usvtune-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
set -euo pipefail
USVTUNE=${USVTUNE:-build/apps/usvtune}
# Run from the directory the shards ran in: the shards name the config and
# gains files as verify was given them.
"$USVTUNE" merge shards/*/ --out verify_out
# slurm-<jobid>.out: the verify summary (P(stable), its Wilson interval,
# the percentile table) and "wrote verify_out/: verify.json, runs.csv, …".
