#!/usr/bin/env bash
# The job-array alternative under MPI: shards run by 2 ranks each, merged
# by the plain binary, are the same bytes as one verify on 3 ranks and as
# the binary alone (the blocks of a shard split again among the ranks).
source "$(dirname "$0")/mpi_common.sh"
ARGS=(verify -c "$SOURCE_DIR/configs/verify_paper.json" --samples 7 --no-plots -q)
"$USVTUNE" "${ARGS[@]}" --out alone
mpi -np 3 "$USVTUNE" "${ARGS[@]}" --out np3
for i in 0 1 2; do mpi -np 2 "$USVTUNE" "${ARGS[@]}" --shard $i/3 --out shard$i; done
"$USVTUNE" merge shard2 shard0 shard1 --no-plots -q --out merged
for d in np3 merged; do
  diff -r alone $d > /dev/null || { diff -r alone $d | head -20 >&2; fail "$d differs"; }
done
echo "verify_shard_ranks: 3 shards on 2 ranks each, merged = 3 ranks = alone"
