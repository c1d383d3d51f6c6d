#!/usr/bin/env bash
# Same numbers from a native and a generic build (issue 12 point 4,
# CMakeLists.txt's USVTUNE_NATIVE): runs the shipped commands with the
# usvtune of each build tree and compares every file they write, byte for
# byte: simulate (HESO, NHESO in both forms), tune (paper; robust, four
# variants), bench --no-plots, verify, analyze, export, replay and identify.
# Only the clock readings (tune's "wall_time_s", identify's "time_s", bench's
# "matrix_s"/"total_s" and report.md's sentence with them) are left out.
# Every other file must be identical byte for byte: the native build shows
# Eigen SSE only (CMakeLists.txt, USVTUNE_NATIVE), so Eigen's LU, eigenvalue
# and QR kernels sum in the generic build's order, and the loop margins and
# identify's estimate give the generic bits too (benchmarks/RESULTS.md,
# "h1b-nativesse"; the bounds that tolerated last-digit differences when
# Eigen used AVX are gone).
#
#   tools/compare_native.sh GENERIC_BUILD NATIVE_BUILD [WORK_DIR]
#
# e.g. cmake -S . -B build-generic -DUSVTUNE_NATIVE=OFF && cmake --build build-generic
#      tools/compare_native.sh build-generic build
# Exit 0 when every output is identical, 1 when one differs (named), 2 on bad usage.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  echo "usage: tools/compare_native.sh GENERIC_BUILD NATIVE_BUILD [WORK_DIR]" >&2
  exit 2
fi
work=${3:-$(mktemp -d)}
for b in "$1" "$2"; do
  if [ ! -x "$b/apps/usvtune" ]; then
    echo "compare_native: $b/apps/usvtune: not built" >&2
    exit 2
  fi
done

run() {  # run NAME BUILD: every command's outputs under $work/NAME
  # Both runs write under the same path ($work/run), which some outputs
  # record (export's "source", analyze's "gains").
  local out="$work/run" cli="$2/apps/usvtune"
  rm -rf "$out" "$work/$1" && mkdir -p "$out"
  "$cli" simulate --config configs/paper.json --out "$out/paper.csv" \
    --summary "$out/paper_summary.json" --quiet
  # NHESO (6 observer states, the design that differed) in both forms.
  for form in current predictive; do
    "$cli" simulate --config configs/paper.json --set controller.observer=NHESO \
      --set controller.observer_form=$form --out "$out/nheso_$form.csv" \
      --summary "$out/nheso_${form}_summary.json" --quiet
  done
  "$cli" tune --config configs/tune_paper.json --out "$out/tune_paper.json" --quiet > /dev/null
  # The robust cost, in SIMD lanes: 2 per batch in a generic build, 4 with AVX2.
  "$cli" tune --config configs/tune_robust.json --variants LESO,HESO,NGESO,NHESO \
    --out "$out/tune_robust.json" --quiet > /dev/null
  "$cli" bench --config configs/bench_paper.json --out "$out/bench" --no-plots > /dev/null
  "$cli" verify --config configs/verify_paper.json --out "$out/verify" --no-plots --quiet
  "$cli" analyze --config configs/tune_paper.json --gains "$out/tune_paper.json" \
    --out "$out/analyze" --quiet
  # Its PNGs are matplotlib's drawing of frequency_response.csv, compared itself.
  rm -rf "$out/analyze/figures"
  "$cli" export --gains "$out/tune_paper.json" --variant NHESO --format json \
    --out "$out/nheso_controller.json" --quiet
  "$cli" replay --gains "$out/tune_paper.json" --variant NHESO --log "$out/nheso_current.csv" \
    --out "$out/nheso_replay.csv" --quiet
  "$cli" identify --log configs/logs/twin_thruster_10hz.csv \
    --config configs/identify_twin_thruster.json --out "$out/hull.json" --quiet
  # The clock readings.
  sed -i '/"wall_time_s"/d' "$out/tune_paper.json" "$out/tune_robust.json"
  sed -i -e '/"solver_time_s"/d' -e '/"time_s"/d' "$out/hull.json"
  sed -i -e '/"matrix_s"/d' -e '/"total_s"/d' "$out/bench/bench.json"
  sed -i -E 's/the main matrix in [0-9.]+ s, everything in [0-9.]+ s/(times)/' "$out/bench/report.md"
  mv "$out" "$work/$1"
}

run generic "$1"
run native "$2"

status=0 same=0
# The same files first.
if ! diff <(cd "$work/generic" && find . -type f | sort) <(cd "$work/native" && find . -type f | sort); then
  echo "compare_native: the two runs wrote different files" >&2
  status=1
fi
while IFS= read -r f; do
  rel=${f#"$work/generic/"}
  if cmp -s "$f" "$work/native/$rel"; then
    same=$((same + 1))
    continue
  fi
  echo "compare_native: $rel differs" >&2
  status=1
done < <(find "$work/generic" -type f | sort)
if [ $status = 0 ]; then
  echo "compare_native: $same files identical (in $work)"
else
  echo "compare_native: the outputs above differ (in $work)" >&2
fi
exit $status
