#!/usr/bin/env bash
# --max-time under MPI is rank 0's clock, agreed by every rank at each
# evaluation (mpi/stop_agreement.h): a 2-rank tune with a huge budget ends
# on the time limit, exit 0, results written, well inside the ctest timeout.
source "$(dirname "$0")/mpi_common.sh"
mpi -np 2 "$USVTUNE" tune -c "$ROBUST" --quiet --variants LESO,NLESO --set sim.T=2 \
  --set tune.global.evaluations=100000 --max-time 2 --out t.json > out.txt
[ "$(grep -c '"status": "time_limit"' t.json)" = 2 ] || fail "not both variants on the time limit"
[ "$(grep -c '^wrote ' out.txt)" = 2 ] || fail "not one wrote line per file"
echo "tune_max_time: both variants stopped on rank 0's clock"
