#!/usr/bin/python3
"""Draws the figures of a `usvtune analyze --out DIR` directory.

    tools/plot_analyze.py [--quiet] DIR

Reads DIR/frequency_response.csv (variant,channel,omega_rad_s,mag_L,
phase_L_deg,mag_S,mag_T) and DIR/analysis.json (the margins), and writes

    figures/bode_<variant>.png     |L|, |S|, |T| in dB and the phase of L
                                   against omega, one colour per channel,
                                   the gain and phase crossovers marked
    figures/nyquist_<variant>.png  L(e^{j omega Ts}) per channel near -1,
                                   with the unit circle

The figures are drawn into a hidden directory that replaces DIR/figures once
all are written. Exit status (as apps/exit_codes.h): 0 ok, 1 a figure could
not be written, 2 a missing or malformed input (the message names the file
and the line or key). Only the standard library and matplotlib (Agg).
"""

import argparse
import csv
import json
import math
import os
import shutil
import sys

COLUMNS = ["variant", "channel", "omega_rad_s", "mag_L", "phase_L_deg", "mag_S", "mag_T"]
CHANNELS = ("x", "y", "psi")


def fail(code, message):
    print("plot_analyze.py: error: " + message, file=sys.stderr)
    sys.exit(code)


def read_response(path):
    """{variant: {channel: {column: [values]}}}, in file order."""
    out = {}
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = csv.reader(f)
            header = next(rows, None)
            if header != COLUMNS:
                fail(2, "%s: line 1: expected the header %s" % (path, ",".join(COLUMNS)))
            for n, row in enumerate(rows, start=2):
                if len(row) != len(COLUMNS) or row[1] not in CHANNELS:
                    fail(2, "%s: line %d: expected %d fields with a channel in %s"
                         % (path, n, len(COLUMNS), "/".join(CHANNELS)))
                try:
                    values = [float(v) for v in row[2:]]
                except ValueError:
                    fail(2, "%s: line %d: expected numbers after the channel" % (path, n))
                series = out.setdefault(row[0], {}).setdefault(
                    row[1], {c: [] for c in COLUMNS[2:]})
                for c, v in zip(COLUMNS[2:], values):
                    series[c].append(v)
    except OSError as e:
        fail(2, "%s: %s" % (path, e))
    if not out:
        fail(2, "%s: no rows" % path)
    return out


def read_margins(path):
    """{variant: {channel: margins}}."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        return {v["observer"]: v["channels"] for v in doc["variants"]}
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(2, "%s: expected {\"variants\": [{\"observer\", \"channels\"}, ...]}: %s" % (path, e))


def db(values):
    return [20.0 * math.log10(max(v, 1e-300)) for v in values]


def bode(plt, name, channels, margins, path):
    fig, (ax_mag, ax_ph) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for i, (ch, s) in enumerate(channels.items()):
        colour = "C%d" % i
        ax_mag.semilogx(s["omega_rad_s"], db(s["mag_L"]), color=colour, label="|L| " + ch)
        ax_mag.semilogx(s["omega_rad_s"], db(s["mag_S"]), color=colour, ls="--", lw=0.8,
                        label="|S| " + ch)
        ax_mag.semilogx(s["omega_rad_s"], db(s["mag_T"]), color=colour, ls=":", lw=0.8,
                        label="|T| " + ch)
        ax_ph.semilogx(s["omega_rad_s"], s["phase_L_deg"], color=colour, label=ch)
        m = margins.get(ch, {})
        if m.get("gain_crossover_rad_s"):
            ax_mag.axvline(m["gain_crossover_rad_s"], color=colour, lw=0.5, alpha=0.6)
            ax_ph.axvline(m["gain_crossover_rad_s"], color=colour, lw=0.5, alpha=0.6)
    ax_mag.axhline(0.0, color="k", lw=0.5)
    ax_mag.set_ylabel("dB")
    ax_mag.set_title("%s: loop L = C P, S = 1/(1+L), T = L/(1+L)" % name)
    ax_mag.legend(fontsize=7, ncol=3)
    ax_mag.grid(True, which="both", alpha=0.3)
    ax_ph.axhline(-180.0, color="k", lw=0.5)
    ax_ph.set_ylabel("phase of L [deg]")
    ax_ph.set_xlabel("omega [rad/s]")
    ax_ph.legend(fontsize=7)
    ax_ph.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def nyquist(plt, name, channels, path):
    fig, ax = plt.subplots(figsize=(6, 6))
    t = [2 * math.pi * k / 200 for k in range(201)]
    ax.plot([math.cos(a) for a in t], [math.sin(a) for a in t], color="0.6", lw=0.6)
    for i, (ch, s) in enumerate(channels.items()):
        re = [m * math.cos(math.radians(p)) for m, p in zip(s["mag_L"], s["phase_L_deg"])]
        im = [m * math.sin(math.radians(p)) for m, p in zip(s["mag_L"], s["phase_L_deg"])]
        ax.plot(re, im, color="C%d" % i, ls=("-", "--", ":")[i % 3], label=ch)
    ax.plot([-1], [0], "k+", ms=12)
    ax.set_xlim(-3, 1.5)
    ax.set_ylim(-2.5, 2.5)
    ax.set_aspect("equal")
    ax.set_xlabel("Re L")
    ax.set_ylabel("Im L")
    ax.set_title("%s: Nyquist, 0 < omega < pi/Ts" % name)
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quiet", action="store_true", help="do not list the figures")
    parser.add_argument("dir")
    args = parser.parse_args()
    response = read_response(os.path.join(args.dir, "frequency_response.csv"))
    margins = read_margins(os.path.join(args.dir, "analysis.json"))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail(1, "matplotlib is not installed (Debian: python3-matplotlib); no figure drawn")
    final = os.path.join(args.dir, "figures")
    hidden = os.path.join(args.dir, ".figures.tmp-%d" % os.getpid())
    written = []
    try:
        shutil.rmtree(hidden, ignore_errors=True)
        os.makedirs(hidden)
        for name, channels in response.items():
            for kind in ("bode", "nyquist"):
                path = os.path.join(hidden, "%s_%s.png" % (kind, name))
                if kind == "bode":
                    bode(plt, name, channels, margins.get(name, {}), path)
                else:
                    nyquist(plt, name, channels, path)
                written.append(os.path.basename(path))
        shutil.rmtree(final, ignore_errors=True)
        os.replace(hidden, final)
    except OSError as e:
        shutil.rmtree(hidden, ignore_errors=True)
        fail(1, "%s: %s" % (final, e))
    if not args.quiet:
        for w in written:
            print("wrote " + os.path.join(final, w))


if __name__ == "__main__":
    main()
