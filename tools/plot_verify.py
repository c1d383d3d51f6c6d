#!/usr/bin/python3
"""Draws the figures of a `usvtune verify --out` directory.

    tools/plot_verify.py [--quiet] DIR

Reads DIR/runs.csv (one row per run) and writes DIR/figures/:

    <metric>.png   per metric group (max_error, max_steady_error, rms_error,
                   peak_tau) and channel: the histogram over the stable runs
                   and their empirical CDF, the P95 marked
    saturated_fraction.png  the same for the time at the force limit

Unstable runs are left out of every figure (equations.md §17: they are
counted apart, never folded into a percentile); the title gives their count.
The figures are drawn into a hidden directory that replaces DIR/figures once
all are written. Exit status: 0 ok, 1 a figure could not be written, 2 a
missing or malformed runs.csv.
"""

import argparse
import csv
import os
import shutil
import sys
import tempfile

PROG = "plot_verify.py"
CHANNELS = ("x", "y", "psi")
GROUPS = {
    "max_error": "max |e| over the run",
    "max_steady_error": "max |e| over the steady window",
    "rms_error": "RMS error",
    "peak_tau": "peak |tau|",
}
UNITS = {"x": "m", "y": "m", "psi": "rad"}
TAU_UNITS = {"x": "N", "y": "N", "psi": "N m"}


def fail(message, status=2):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(status)


def read_runs(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: cannot read: {e.strerror}")
    if not rows or "stable" not in rows[0]:
        fail(f"{path}: expected a header with a 'stable' column and one row per run")
    columns = {}
    for name in rows[0]:
        if name in ("run", "stable", "failure", "t_fail"):
            continue
        values = []
        for line, row in enumerate(rows, start=2):
            if row["stable"] != "1" or row[name] == "":
                continue
            try:
                values.append(float(row[name]))
            except ValueError:
                fail(f"{path}:{line}: column '{name}': {row[name]!r} is not a number")
        columns[name] = values
    unstable = sum(1 for r in rows if r["stable"] != "1")
    return columns, unstable, len(rows)


def percentile(sorted_values, q):
    # Type 7, as analysis/monte_carlo_statistics.h.
    h = (len(sorted_values) - 1) * q
    lo = int(h)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (h - lo) * (sorted_values[hi] - sorted_values[lo])


def draw(plt, values, title, xlabel, path):
    fig, (ax_h, ax_c) = plt.subplots(1, 2, figsize=(9, 3.4))
    if values:
        v = sorted(values)
        p95 = percentile(v, 0.95)
        ax_h.hist(v, bins=min(40, max(5, len(v) // 5)), color="tab:blue", alpha=0.8)
        ax_c.step(v, [(i + 1) / len(v) for i in range(len(v))], where="post")
        for ax in (ax_h, ax_c):
            ax.axvline(p95, color="tab:red", ls="--", lw=1, label=f"P95 = {p95:.4g}")
        ax_c.legend(loc="lower right", fontsize=8)
    ax_h.set_xlabel(xlabel)
    ax_h.set_ylabel("runs")
    ax_c.set_xlabel(xlabel)
    ax_c.set_ylabel("ECDF")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--quiet", action="store_true", help="do not list the figures")
    parser.add_argument("dir", help="a `usvtune verify --out` directory")
    args = parser.parse_args()
    columns, unstable, n = read_runs(os.path.join(args.dir, "runs.csv"))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tmp = tempfile.mkdtemp(prefix=".figures-", dir=args.dir)
    written = []
    try:
        note = f"{n - unstable} stable runs of {n} ({unstable} unstable, not shown)"
        for group, label in GROUPS.items():
            for ch in CHANNELS:
                name = f"{group}_{ch}"
                if name not in columns:
                    continue
                unit = TAU_UNITS[ch] if group == "peak_tau" else UNITS[ch]
                draw(plt, columns[name], f"{label}, {ch}: {note}", f"{name} [{unit}]",
                     os.path.join(tmp, name + ".png"))
                written.append(name + ".png")
        if "saturated_fraction" in columns:
            draw(plt, columns["saturated_fraction"], f"time at the force limit: {note}",
                 "saturated fraction [-]", os.path.join(tmp, "saturated_fraction.png"))
            written.append("saturated_fraction.png")
        final = os.path.join(args.dir, "figures")
        shutil.rmtree(final, ignore_errors=True)
        os.rename(tmp, final)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        fail(f"cannot write the figures: {e}", 1)
    if not args.quiet:
        for w in written:
            print(os.path.join(args.dir, "figures", w))
    return 0


if __name__ == "__main__":
    sys.exit(main())
