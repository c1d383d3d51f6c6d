#!/usr/bin/env bash
# Fails (exit 1) when a tracked C++ file differs from the repo's .clang-format,
# naming the files; run by .ci/run before the build.
set -euo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
mapfile -t files < <(git ls-files '*.cc' '*.h' '*.c')
if ! clang-format --dry-run --Werror "${files[@]}" 2> "$log"; then
  grep -o '^[^:]*:[0-9]*:[0-9]*' "$log" | cut -d: -f1 | sort -u |
    sed 's/^/check_format: not formatted: /' >&2
  rm -f "$log"
  echo "check_format: run: git ls-files '*.cc' '*.h' '*.c' | xargs clang-format -i" >&2
  exit 1
fi
rm -f "$log"
echo "check_format: ${#files[@]} files formatted"
