#!/usr/bin/python3
"""Draws the convergence of a `usvtune tune --out` results file.

    tools/plot_tune.py [--quiet] RESULTS.json OUTDIR

Reads each variant's "history" ([[evaluation, best cost so far], ...] at
each improvement) and writes OUTDIR/convergence.png: the best cost against
the evaluation count, log y, one step line per variant, each carried on to
its last evaluation. Exit status (as apps/exit_codes.h): 0 ok, 1 the figure
could not be written, 2 a missing or malformed input (the message names the
file and the JSON path).

Only the standard library and matplotlib (Agg backend: no display needed).
"""

import argparse
import json
import os
import sys


def fail(code, message):
    print("plot_tune.py: error: " + message, file=sys.stderr)
    sys.exit(code)


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def read_histories(path):
    """[(observer, [(eval, best), ...], evaluations)], checked."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        fail(2, "%s: %s" % (path, e))
    variants = doc.get("variants") if isinstance(doc, dict) else None
    if not isinstance(variants, list) or not variants:
        fail(2, "%s: variants: expected a non-empty array (the file `usvtune tune --out` "
             "writes)" % path)
    out = []
    for i, v in enumerate(variants):
        where = "%s: variants[%d]" % (path, i)
        if not isinstance(v, dict) or not isinstance(v.get("observer"), str):
            fail(2, where + ".observer: expected a string")
        h = v.get("history")
        if not isinstance(h, list) or not h:
            fail(2, where + ".history: expected a non-empty array of [evaluation, cost] "
                 "(a results file from a tune before the history was recorded?)")
        points = []
        for k, p in enumerate(h):
            if not (isinstance(p, list) and len(p) == 2 and is_number(p[0]) and is_number(p[1])
                    and p[1] > 0):
                fail(2, "%s.history[%d]: expected [evaluation, cost > 0], got %s"
                     % (where, k, json.dumps(p)))
            points.append((p[0], p[1]))
        evaluations = v.get("evaluations")
        last = evaluations if is_number(evaluations) else points[-1][0]
        out.append((v["observer"], points, max(last, points[-1][0])))
    return out


def draw(histories, outdir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail(1, "matplotlib is not installed (Debian: python3-matplotlib); no figure drawn")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, points, last in histories:
        xs = [p[0] for p in points] + [last]
        ys = [p[1] for p in points] + [points[-1][1]]
        ax.step(xs, ys, where="post", label=name)
    ax.set_yscale("log")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("best cost so far")
    ax.set_title("tune convergence")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = os.path.join(outdir, "convergence.png")
    tmp = os.path.join(outdir, ".convergence.png.tmp-%d" % os.getpid())
    try:
        fig.savefig(tmp, format="png", dpi=120)
        os.replace(tmp, path)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        fail(1, "%s: %s" % (path, e))
    plt.close(fig)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quiet", action="store_true", help="do not list the figure")
    parser.add_argument("results")
    parser.add_argument("outdir")
    args = parser.parse_args()
    histories = read_histories(args.results)
    try:
        os.makedirs(args.outdir, exist_ok=True)
    except OSError as e:
        fail(1, "%s: %s" % (args.outdir, e))
    path = draw(histories, args.outdir)
    if not args.quiet:
        print("wrote " + path)


if __name__ == "__main__":
    main()
