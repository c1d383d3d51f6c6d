#!/usr/bin/env bash
# More ranks than scenarios (a rank with an empty block) and a single
# scenario: the same results as alone, no hang.
source "$(dirname "$0")/mpi_common.sh"
BASE=(tune -c "$ROBUST" --quiet --variants LESO --set sim.T=2
      --set tune.global.evaluations=6 --set tune.local.evaluations=4)
TWO='tune.scenarios=[{"name": "a", "set": []}, {"name": "b", "set": ["vessel.plant_scale=1.2", "noise.seed=5"]}]'
ONE='tune.scenarios=[{"name": "only", "set": ["vessel.plant_scale=0.9"]}]'
"$USVTUNE" "${BASE[@]}" --set "$TWO" --out two_alone.json > /dev/null
mpi -np 3 "$USVTUNE" "${BASE[@]}" --set "$TWO" --out two_np3.json > /dev/null
same_results two_alone.json two_np3.json
"$USVTUNE" "${BASE[@]}" --set "$ONE" --out one_alone.json > /dev/null
mpi -np 2 "$USVTUNE" "${BASE[@]}" --set "$ONE" --out one_np2.json > /dev/null
same_results one_alone.json one_np2.json
echo "tune_edge_sets: 3 ranks for 2 scenarios, 2 ranks for 1 = alone"
