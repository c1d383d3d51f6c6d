# Sourced by the tests/mpi/*.sh scripts: $USVTUNE (the binary), a scratch
# directory, mpirun as the CI runs it, and the comparison of results with
# their timing fields (wall_time_s: a clock, not a result) removed.
set -euo pipefail
USVTUNE=$1
SOURCE_DIR=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
ROBUST=$SOURCE_DIR/configs/tune_robust.json

mpi() { mpirun --oversubscribe --allow-run-as-root "$@"; }

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Same bytes once the timing lines are dropped (the writer puts one field
# per line).
same_results() {
  cmp <(grep -v '"wall_time_s"' "$1") <(grep -v '"wall_time_s"' "$2") > /dev/null ||
    { diff <(grep -v '"wall_time_s"' "$1") <(grep -v '"wall_time_s"' "$2") | head -20 >&2;
      fail "$1 and $2 differ"; }
}
