#!/usr/bin/env bash
# verify's output directory is the same bytes for 1, 2 and 3 ranks and for
# the binary run alone: each rank runs its block of the draws, rank 0
# gathers them in draw order and writes (docs/equations.md "Scale-out").
source "$(dirname "$0")/mpi_common.sh"
ARGS=(verify -c "$SOURCE_DIR/configs/verify_paper.json" --samples 7 --no-plots -q)
"$USVTUNE" "${ARGS[@]}" --out alone > /dev/null
for n in 1 2 3; do
  mpi -np $n "$USVTUNE" "${ARGS[@]}" --out np$n > /dev/null
  diff -r alone np$n > /dev/null || { diff -r alone np$n | head -20 >&2; fail "$n ranks differ"; }
done
[ -s alone/runs.csv ] || fail "no runs.csv"
echo "verify_ranks: 1, 2, 3 ranks = alone"
