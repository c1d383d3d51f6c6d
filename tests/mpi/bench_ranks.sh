#!/usr/bin/env bash
# bench's output directory (bench.json, results.csv, report.md, the study
# CSVs, every main and study log) is the same bytes for 1, 2 and 3 ranks
# and for the binary run alone, timing aside: each rank runs its contiguous
# block of the runs, rank 0 gathers the results in run order and the other
# ranks' logs as bytes, and writes alone (docs/scale_out.md). With more
# ranks than runs, a rank has nothing to run. A rank that reads another
# config ends the job with status 2 and leaves nothing.
source "$(dirname "$0")/mpi_common.sh"
cat > scenario.json <<'JSON'
{"vessel": {"preset": "paper", "plant_scale": 1.2},
 "disturbance": [{"type": "sinusoid", "amplitude": [3, 3, 1], "omega": 1,
                  "phase": [0, -1.0471975511965976, 0]}],
 "noise": {"std": [0.01, 0.01, 0.001], "seed": 3},
 "reference": {"type": "paper"},
 "controller": {"type": "adrc", "observer": "HESO", "omega0": 10, "omegac": 2, "omegad": 1},
 "sim": {"T": 2, "Ts": 0.01, "steady_start": 1,
         "initial_state": [0, 10, 0.09999833334166665, 0.5, 0, 0]}}
JSON
# 3 variants × (2 scenarios + 2 ω0 + 1 Ts) = 15 runs: the blocks of 2
# and 3 ranks cut through the main matrix and the studies.
cat > bench.json <<'JSON'
{"base": "scenario.json", "variants": ["LESO", "GESO", "HESO"], "logs": "all",
 "scenarios": [{"name": "calm"}, {"name": "rough", "set": ["vessel.plant_scale=0.8"]}],
 "studies": {"omega0_sweep": {"scenario": "calm", "omega0": [5, 20]},
             "discretization": {"scenario": "calm", "Ts": [0.005], "forms": ["predictive"]}}}
JSON
# The same bytes but the timing: bench.json's "matrix_s"/"total_s" lines
# and report.md's line of wall times.
same_bench() {
  diff -r -x bench.json -x report.md "$1" "$2" > /dev/null ||
    { diff -r -x bench.json -x report.md "$1" "$2" | head -20 >&2; fail "$1 and $2 differ"; }
  cmp <(grep -v -e '"matrix_s"' -e '"total_s"' "$1/bench.json") \
      <(grep -v -e '"matrix_s"' -e '"total_s"' "$2/bench.json") > /dev/null ||
    fail "$1/bench.json and $2/bench.json differ"
  cmp <(grep -v 'the main matrix in' "$1/report.md") \
      <(grep -v 'the main matrix in' "$2/report.md") > /dev/null ||
    fail "$1/report.md and $2/report.md differ"
}
ARGS=(bench -c bench.json --no-plots -q --threads 1)
"$USVTUNE" "${ARGS[@]}" --out alone
[ "$(find alone -name '*.csv' -path '*logs*' | wc -l)" = 15 ] || fail "not 15 logs alone"
for n in 1 2 3; do
  mpi -np $n "$USVTUNE" "${ARGS[@]}" --out np$n
  same_bench alone np$n
done
# More ranks than runs: 2 runs on 3 ranks.
SMALL=(--set 'variants=["HESO"]' --set 'studies={}')
"$USVTUNE" "${ARGS[@]}" "${SMALL[@]}" --out small_alone
mpi -np 3 "$USVTUNE" "${ARGS[@]}" "${SMALL[@]}" --out small_np3
same_bench small_alone small_np3
[ -z "$(ls -A | grep -e '\.tmp-')" ] || fail "temporaries left: $(ls -A)"
# One rank reads another config: exit 2, the rank named, nothing written.
status=0
mpi -np 1 "$USVTUNE" "${ARGS[@]}" --out bad : -np 1 "$USVTUNE" "${ARGS[@]}" --out bad \
  --set base.sim.T=-1 > out.txt 2> err.txt || status=$?
[ "$status" = 2 ] || { cat err.txt >&2; fail "exit status $status, expected 2"; }
grep -q "rank 1 of 2" err.txt || { cat err.txt >&2; fail "the message names no rank"; }
[ ! -e bad ] && [ -z "$(ls -A | grep -e '^bad')" ] || fail "files left: $(ls -A)"
echo "bench_ranks: 1, 2, 3 ranks = alone; 3 ranks for 2 runs; a rank's bad config exits 2"
