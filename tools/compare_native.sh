#!/usr/bin/env bash
# Same numbers from a native and a generic build (issue 12 point 4,
# CMakeLists.txt's USVTUNE_NATIVE): runs the shipped commands with the
# usvtune of each build tree and compares every file they write, byte for
# byte: simulate (HESO, NHESO in both forms), tune (paper; robust, four
# variants), bench --no-plots, verify, analyze, export, replay and identify.
# Only the clock readings (tune's "wall_time_s", identify's "time_s", bench's
# "matrix_s"/"total_s" and report.md's sentence with them) are left out.
# The loop-margin outputs (tune's JSON, analyze's analysis.json and
# frequency_response.csv) and identify's hull.json may differ in their last
# digits: Eigen's complex LU and EigenSolver (analysis/loop_analysis.cc,
# core/control/linear_analysis.cc) and the identification's start estimate
# follow the packet width. In those files the text must be the same and each
# number within the bound below of the generic one; every other file byte
# for byte.
#
#   tools/compare_native.sh GENERIC_BUILD NATIVE_BUILD [WORK_DIR]
#
# e.g. cmake -S . -B build-generic -DUSVTUNE_NATIVE=OFF && cmake --build build-generic
#      tools/compare_native.sh build-generic build
# Exit 0 when every output is identical (the margins' files: within the bound),
# 1 when one differs (named), 2 on bad usage.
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

# The margins' bound. Both builds solve (zI − A) x = B backward-stably (LU
# with partial pivoting), so each is within about n u κ(zI − A) of the exact
# x (n ≤ 11 controller states, u = 1.1e-16) and the two within twice that;
# κ grows as 1/|z − 1|² near the controller's double pole at z = 1 (the
# N-variants' trapezoid integral and the ESO's integrator), which the grid
# approaches to ω Ts = 1e-4 π (equations.md §16), so κ ≤ ~1e7 and the
# difference ≤ ~1e-8 relative. The crossover frequencies are bisection
# results of those values, the spectral radius an eigenvalue of a matrix
# with equal bits (backward-stable as well, κ of the eigenvalue problem
# ≤ 1/sep ~ 1e3 at the design's pole clusters): both inside the same bound.
# A number printed with few digits (%g) may also flip its last digit.
#
# identify: Ceres stops when a step is below parameter_tolerance = 1e-10
# relative (optimizers/identification/hull_identification.h), so runs whose
# start differs in the last bits may stop on iterates ~1e-10 apart, and the
# std and ci95 taken there follow; 1e-9 relative. Its per-state
# "discretization" noise figures (~1e-9 m, m/s, rad) are differences of
# nearly equal numbers: 1e-15 absolute, far below any sensor's resolution.
# Each entry: FILE:RELATIVE:ABSOLUTE.
tolerant=(tune_paper.json:1e-8:0 tune_robust.json:1e-8:0 analyze/analysis.json:1e-8:0
  analyze/frequency_response.csv:1e-8:0 hull.json:1e-9:1e-15)

status=0 same=0 close=0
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
  bound=""
  for t in "${tolerant[@]}"; do [ "$rel" = "${t%%:*}" ] && bound=${t#*:}; done
  if [ -n "$bound" ] && python3 - "$f" "$work/native/$rel" "${bound%:*}" "${bound#*:}" <<'EOF'; then
import re, sys
# Text equal, numbers within rel relative, abs absolute or one unit of the last
# printed digit.
num = re.compile(r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)")
a, b = (num.split(open(p).read()) for p in sys.argv[1:3])
tol, atol = float(sys.argv[3]), float(sys.argv[4])
def unit(t):  # one unit of the last printed digit of token t
    m = re.fullmatch(r"[-+]?(\d*)\.?(\d*)(?:[eE]([-+]?\d+))?", t)
    return 10.0 ** (int(m.group(3) or 0) - len(m.group(2)))
if len(a) != len(b) or any(x != y for x, y in zip(a[0::2], b[0::2])):
    sys.exit(f"{sys.argv[2]}: the text differs, not only numbers")
worst = 0.0
for x, y in zip(a[1::2], b[1::2]):
    if x == y:
        continue
    fx, fy = float(x), float(y)
    d = abs(fx - fy)
    if d > max(tol * max(abs(fx), abs(fy)), atol, unit(x), unit(y)):
        sys.exit(f"{sys.argv[2]}: {x} against {y}, beyond {tol:g} relative, {atol:g} absolute")
    if d > atol:
        worst = max(worst, d / max(abs(fx), abs(fy)))
print(f"compare_native: {sys.argv[2]}: numbers within {worst:.2g} relative (bound {tol:g})")
EOF
    close=$((close + 1))
  else
    echo "compare_native: $rel differs" >&2
    status=1
  fi
done < <(find "$work/generic" -type f | sort)
if [ $status = 0 ]; then
  echo "compare_native: $same files identical, $close within their bound (in $work)"
else
  echo "compare_native: the outputs above differ (in $work)" >&2
fi
exit $status
