#!/usr/bin/env bash
# SIGINT to the ranks of a 2-rank tune (as `scancel --signal=INT` or Ctrl-C
# in a terminal deliver it): every rank stops at the same evaluation, rank 0
# writes the best point once, the job exits 130, no temporary is left.
source "$(dirname "$0")/mpi_common.sh"
# mpirun itself, not the mpi function: $! must be its PID.
mpirun --oversubscribe --allow-run-as-root -np 2 "$USVTUNE" tune -c "$ROBUST" --quiet --variants LESO,NLESO --set sim.T=2 \
  --set tune.global.evaluations=100000 --set tune.threads=1 --out t.json > out.txt 2> err.txt &
job=$!
# Wait until both ranks run (their children of mpirun), then a moment more.
for _ in $(seq 100); do
  ranks=$(pgrep -P "$job" -x usvtune || true)
  [ "$(echo "$ranks" | grep -c .)" = 2 ] && break
  sleep 0.1
done
[ "$(echo "$ranks" | grep -c .)" = 2 ] || fail "the 2 ranks did not start"
sleep 1
kill -INT $ranks
status=0
wait "$job" || status=$?
[ "$status" = 130 ] || { cat err.txt >&2; fail "exit status $status, expected 130"; }
grep -q '"status": "interrupted"' t.json || fail "t.json holds no interrupted search"
[ "$(grep -c '^wrote t.json' out.txt)" = 1 ] || fail "t.json not written exactly once"
grep -q "interrupted by SIGINT" err.txt || fail "no interruption message"
[ -z "$(ls -A | grep -v -e out.txt -e err.txt -e t.json)" ] || fail "files left: $(ls -A)"
echo "tune_sigint: 130, best point written once"
