#!/usr/bin/env bash
# A config that one rank reads as invalid (as if its file system held
# another file) ends the whole job with status 2 and a message naming the
# rank and the field, writes nothing, and does not hang (the ctest timeout).
source "$(dirname "$0")/mpi_common.sh"
ARGS=(tune -c "$ROBUST" --quiet --variants LESO --set sim.T=2 --set tune.global.evaluations=4
      --set tune.local.evaluations=0 --out t.json)
status=0
mpi -np 1 "$USVTUNE" "${ARGS[@]}" : -np 1 "$USVTUNE" "${ARGS[@]}" --set sim.T=-1 \
  > out.txt 2> err.txt || status=$?
[ "$status" = 2 ] || { cat err.txt >&2; fail "exit status $status, expected 2"; }
grep -q "rank 1 of 2" err.txt || { cat err.txt >&2; fail "the message names no rank"; }
grep -q "sim.T" err.txt || { cat err.txt >&2; fail "the message names no field"; }
[ -z "$(ls -A | grep -v -e out.txt -e err.txt)" ] || fail "files left: $(ls -A)"
# On every rank: rank 0 alone says why, exit 2.
status=0
mpi -np 2 "$USVTUNE" "${ARGS[@]}" --set sim.T=-1 > out.txt 2> err.txt || status=$?
[ "$status" = 2 ] || fail "all ranks invalid: exit status $status, expected 2"
[ "$(grep -c 'sim.T' err.txt)" = 1 ] || { cat err.txt >&2; fail "not one message"; }
echo "tune_rank_fails: one rank's bad config ends the job with status 2"
