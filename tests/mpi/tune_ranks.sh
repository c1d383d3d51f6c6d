#!/usr/bin/env bash
# The robust tune's results are the same bytes (timing fields aside) for 1,
# 2 and 3 ranks and for the same binary run alone
# (docs/equations.md "Scale-out"): 9 scenarios, CVaR, two variants, a short
# search.
source "$(dirname "$0")/mpi_common.sh"
ARGS=(tune -c "$ROBUST" --quiet --variants LESO,NLESO --set sim.T=2
      --set tune.global.evaluations=10 --set tune.local.evaluations=6)
"$USVTUNE" "${ARGS[@]}" --out alone.json > /dev/null
for n in 1 2 3; do
  mpi -np $n "$USVTUNE" "${ARGS[@]}" --out np$n.json > np$n.txt
  same_results alone.json np$n.json
  cmp alone_config.json np${n}_config.json || fail "best config of $n ranks differs"
  # One rank prints: the table once, one "wrote" per file.
  [ "$(grep -c '^wrote ' np$n.txt)" = 2 ] || fail "$n ranks: not one wrote line per file"
done
grep -q '"status": "budget"' np3.json || fail "the 3-rank search did not end on its budget"
echo "tune_ranks: 1, 2, 3 ranks = alone"
