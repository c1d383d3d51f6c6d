#!/usr/bin/python3
"""Draws the figures of a `usvtune bench` output directory.

    tools/plot_bench.py [--quiet] DIR

Reads DIR/bench.json, DIR/results.csv, DIR/logs/<scenario>/<variant>.csv and,
when present, DIR/omega0_sweep.csv and DIR/discretization.csv (the layout is
in docs/cli_reference.md, "Bench figures"). Writes DIR/figures/*.png:

    xy_<s>.png         XY trajectory against the reference (paper Fig. 3); when
                       the paths overlap at that scale, beside it each run's
                       distance from the reference against time
    positions_<s>.png  x, y, psi against time (Fig. 4); a channel whose runs
                       overlap at that scale shows eta - r instead
    errors_<s>.png     tracking errors per channel, every variant (Figs. 5-7)
    inputs_<s>.png     control inputs tau_x, tau_y, tau_n (Fig. 8)
    estimates_<s>.png  f-hat against the true f, each observer beside its
                       noise-reducing form (Fig. 11)
    states_<s>.png     the position and velocity estimates p-hat, v-hat as
                       errors against the true p, v (Figs. 9-10; when the
                       logs carry phat_*, vhat_*)
    table3_<s>.png     the Table 3 metric per variant and channel
    omega0_sweep.png   the omega0 sweep (when omega0_sweep.csv is present)
    discretization.png current vs predictive forms over Ts (when
                       discretization.csv is present)

Every input is read and checked before anything is drawn, and the figures
are drawn into a hidden directory that replaces DIR/figures only once all
are written: a bad directory leaves no partial output. Exit status (as
apps/exit_codes.h): 0 ok, 1 a figure could not be written, 2 a missing or
malformed input (the message names the file, the line or column, and what
was expected).

Only the standard library, numpy and matplotlib (Debian's
python3-matplotlib), with the Agg backend: no display is needed.

With --wait-for-go (how `usvtune bench` starts it, while it still
simulates: apps/plot_script.h) the script imports numpy and matplotlib,
then reads one line from its standard input and draws DIR only if that
line is "go"; end of file exits 0 without drawing. Without matplotlib it
then exits 3 at once, silently (bench looks for another Python).
usvtune-plot-protocol: --wait-for-go
"""

import argparse
import csv
import json
import math
import os
import shutil
import sys
import tempfile
import warnings

PROG = "plot_bench.py"
# The exit status of --wait-for-go without matplotlib (apps/plot_script.h,
# kPlotScriptNoMatplotlib).
NO_MATPLOTLIB = 3
CHANNELS = ("x", "y", "psi")
# Row labels, position units, force units and disturbance units per channel
# (docs/cli_reference.md, "Run log CSV").
CH_LABEL = {"x": "x", "y": "y", "psi": r"\psi"}
POS_UNIT = {"x": "m", "y": "m", "psi": "rad"}
TAU_COL = {"x": "tau_x", "y": "tau_y", "psi": "tau_n"}
TAU_LABEL = {"x": r"$\tau_x$ [N]", "y": r"$\tau_y$ [N]", "psi": r"$\tau_n$ [N m]"}
F_COL = {"x": "f_x", "y": "f_y", "psi": "f_n"}
FHAT_COL = {"x": "fhat_x", "y": "fhat_y", "psi": "fhat_n"}
F_UNIT = {"x": r"m/s$^2$", "y": r"m/s$^2$", "psi": r"rad/s$^2$"}
REF_COL = {"x": "xd", "y": "yd", "psi": "psid"}
PHAT_COL = {"x": "phat_x", "y": "phat_y", "psi": "phat_n"}
VHAT_COL = {"x": "vhat_x", "y": "vhat_y", "psi": "vhat_n"}
VEL_UNIT = {"x": "m/s", "y": "m/s", "psi": "rad/s"}
# Traces that stay within this fraction of their channel's range of the
# reference are one line at that scale: the figures then draw eta - r.
OVERLAP = 0.01

LOG_COLUMNS = ("t,x,y,psi,u,v,r,xd,yd,psid,tau_x,tau_y,tau_n,tauw_x,tauw_y,"
               "tauw_n,fhat_x,fhat_y,fhat_n,f_x,f_y,f_n").split(",")
# Where `usvtune bench` puts the logs' arrays while it runs this script
# (io/bench/bench_report_writer.h, BenchFigureDataDirectory).
FIGURE_DATA = ".figure_data"
RESULTS_COLUMNS = ("scenario", "variant", "channel", "metric", "value")
SWEEP_COLUMNS = ("variant", "omega0", "channel", "max_steady_error")
DISCRETIZATION_COLUMNS = ("form", "Ts", "variant", "channel", "max_steady_error")

# One colour per variant in every figure: six distinct hues for the paper's
# variants (tab10), the rest of tab10 for labelled custom variants in order
# of appearance. Line style says whether the noise-reducing state is there.
PAPER_COLORS = {"LESO": "#1f77b4", "GESO": "#ff7f0e", "HESO": "#2ca02c",
                "NLESO": "#9467bd", "NGESO": "#8c564b", "NHESO": "#d62728"}
CUSTOM_COLORS = ("#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#000080",
                 "#808000", "#800000", "#008080")
# The PID baseline (the "PID" variant, equations.md §15): dark grey
# dash-dot, apart from every observer's colour and from the black reference.
PID_NAME = "PID"
PID_STYLE = dict(color="#404040", linestyle="-.", linewidth=1.6, zorder=2)
REFERENCE_STYLE = dict(color="black", linestyle=":", linewidth=1.6)
TRUE_F_STYLE = dict(color="black", linestyle="-", linewidth=2.2, zorder=1)
# Under noise the estimates are bands that would hide a true f beneath
# them: it goes on top, thin.
TRUE_F_ON_TOP_STYLE = dict(color="black", linestyle="-", linewidth=1.1, zorder=6)
STEADY_SHADE = dict(color="0.90", zorder=0, linewidth=0)

DPI = 150
# Samples per plotted series when the panel is not known. A panel's series
# gets two min/max buckets per pixel column of the panel (panel_buckets):
# what a 150-dpi PNG can show of a 10,000-sample log, peaks and the width
# of a noise band included (tests/plot_bench_test.py draws both).
MAX_BUCKETS = 1500


class InputError(Exception):
    """A missing or malformed input; the message names the file and field."""


def fail_input(path, what):
    raise InputError(f"{path}: {what}")


# ---------------------------------------------------------------- reading

def read_csv_rows(path, required):
    """Returns (header, [(line number, cells as strings)]) of a small CSV table.

    Quoted fields are honoured (a custom variant label may hold a comma).
    Every row must have as many cells as the header.
    """
    if not os.path.isfile(path):
        fail_input(path, "missing file")
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            fail_input(path, "empty file (expected a header: " + ",".join(required) + ")")
        header = [h.strip() for h in header]
        for col in required:
            if col not in header:
                fail_input(path, f'missing column "{col}" (header is "{",".join(header)}", '
                                 f'expected "{",".join(required)}")')
        rows = []
        for row in reader:
            if not row:
                continue
            if len(row) != len(header):
                fail_input(path, f"line {reader.line_num}: {len(row)} fields, "
                                 f"expected {len(header)} as in the header")
            rows.append((reader.line_num, row))
    return header, rows


def parse_float(path, line, column, text):
    try:
        return float(text)
    except ValueError:
        fail_input(path, f'line {line}: column "{column}": "{text}" is not a number')


def read_log(path, arrays=None):
    """Reads one run log into {column: numpy array}, checking every column.

    `arrays`: the log's columns as a .npy of shape (columns, rows) that
    `usvtune bench` writes beside its logs while it runs this script
    (DIR/.figure_data/, removed afterwards): the same doubles, loaded in
    milliseconds instead of parsed (issue 12 point 5). The CSV then gives
    only its header. Without it (a bench directory plotted by hand), the
    CSV is parsed.
    """
    import numpy as np
    if not os.path.isfile(path):
        fail_input(path, "missing run log")
    with open(path) as f:
        first = f.readline()
        if not first:
            fail_input(path, "empty file (expected the run log header)")
        header = [h.strip() for h in first.strip().split(",")]
        for col in LOG_COLUMNS:
            if col not in header:
                fail_input(path, f'missing column "{col}" (expected the columns '
                                 f'{",".join(LOG_COLUMNS)})')
        if arrays is not None and os.path.isfile(arrays):
            try:
                data = np.load(arrays, allow_pickle=False)
            except (OSError, ValueError) as e:
                fail_input(arrays, f"unreadable arrays: {e}")
            if data.ndim != 2 or data.shape[0] != len(header) or data.dtype != np.float64:
                fail_input(arrays, f"expected float64 arrays of shape ({len(header)}, rows) "
                                   f"as {path}'s header, got {data.dtype} {data.shape}")
            if data.shape[1] == 0:
                fail_input(arrays, "no data rows (expected at least one sample)")
            return {name: data[i] for i, name in enumerate(header)}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "input contained no data": checked below
                data = np.loadtxt(f, delimiter=",", ndmin=2, dtype=float)
        except ValueError:
            data = None
    if data is None or (data.size and data.shape[1] != len(header)):
        # Slow path, only to name the offending line and cell.
        with open(path) as f:
            lines = f.read().splitlines()[1:]
        for i, text in enumerate(lines, start=2):
            cells = text.split(",")
            if len(cells) != len(header):
                fail_input(path, f"line {i}: {len(cells)} fields, expected {len(header)}")
            for name, cell in zip(header, cells):
                parse_float(path, i, name, cell)
        fail_input(path, "unreadable numbers")
    if data.shape[0] == 0:
        fail_input(path, "no data rows (expected at least one sample)")
    return {name: data[:, i] for i, name in enumerate(header)}


def read_manifest(path):
    """The scenarios of DIR/bench.json: name, steady_start, variants, noise.

    Unknown keys are ignored: the bench may add its own.
    """
    if not os.path.isfile(path):
        fail_input(path, "missing file")
    try:
        with open(path) as f:
            doc = json.load(f)
    except json.JSONDecodeError as e:
        fail_input(path, f"line {e.lineno}: invalid JSON: {e.msg}")
    if not isinstance(doc, dict) or not isinstance(doc.get("scenarios"), list):
        fail_input(path, 'scenarios: expected a list of scenario objects')
    scenarios = []
    for i, s in enumerate(doc["scenarios"]):
        where = f"scenarios[{i}]"
        if not isinstance(s, dict):
            fail_input(path, f"{where}: expected an object")
        name = s.get("name")
        if not isinstance(name, str) or not name or "/" in name or name in (".", ".."):
            fail_input(path, f"{where}.name: expected a non-empty scenario name usable as a "
                             f"file name, got {json.dumps(name)}")
        steady = s.get("steady_start")
        if not isinstance(steady, (int, float)) or isinstance(steady, bool):
            fail_input(path, f"{where}.steady_start: expected a number of seconds, "
                             f"got {json.dumps(steady)}")
        variants = s.get("variants")
        if variants is not None and not (isinstance(variants, list) and
                                         all(isinstance(v, str) and v for v in variants)):
            fail_input(path, f"{where}.variants: expected a list of variant names")
        noise = s.get("noise_std", [0, 0, 0])
        if not (isinstance(noise, list) and len(noise) == 3 and
                all(isinstance(v, (int, float)) for v in noise)):
            fail_input(path, f"{where}.noise_std: expected three numbers")
        if any(o["name"] == name for o in scenarios):
            fail_input(path, f'{where}.name: scenario "{name}" appears twice')
        scenarios.append({"name": name, "steady_start": float(steady),
                          "variants": variants, "noisy": any(v > 0 for v in noise)})
    if not scenarios:
        fail_input(path, "scenarios: empty list (expected at least one scenario)")
    return scenarios


def read_results(path, scenario_names):
    """DIR/results.csv as {(scenario, variant): {(channel, metric): value}}
    and the variants of each scenario in order of appearance."""
    header, rows = read_csv_rows(path, RESULTS_COLUMNS)
    col = {name: header.index(name) for name in RESULTS_COLUMNS}
    results, order = {}, {}
    for n, row in rows:
        scenario, variant = row[col["scenario"]], row[col["variant"]]
        channel, metric = row[col["channel"]], row[col["metric"]]
        if scenario not in scenario_names:
            fail_input(path, f'line {n}: scenario "{scenario}" is not in bench.json '
                             f'(expected one of {", ".join(scenario_names)})')
        if channel not in CHANNELS:
            fail_input(path, f'line {n}: channel "{channel}" (expected x, y or psi)')
        value = parse_float(path, n, "value", row[col["value"]])
        results.setdefault((scenario, variant), {})[(channel, metric)] = value
        order.setdefault(scenario, [])
        if variant not in order[scenario]:
            order[scenario].append(variant)
    if not results:
        fail_input(path, "no data rows")
    return results, order


def read_study(path, columns, numeric):
    """An optional study table, or None when the file is absent."""
    if not os.path.exists(path):
        return None
    header, rows = read_csv_rows(path, columns)
    col = {name: header.index(name) for name in columns}
    table = []
    for n, row in rows:
        rec = {}
        for name in columns:
            text = row[col[name]]
            rec[name] = parse_float(path, n, name, text) if name in numeric else text
        if rec["channel"] not in CHANNELS:
            fail_input(path, f'line {n}: channel "{rec["channel"]}" (expected x, y or psi)')
        table.append(rec)
    if not table:
        fail_input(path, "no data rows")
    return table


def read_bench(d):
    """Reads and checks every input of the bench directory d."""
    results_path = os.path.join(d, "results.csv")
    if not os.path.isfile(results_path):
        fail_input(results_path, "missing file")
    scenarios = read_manifest(os.path.join(d, "bench.json"))
    names = [s["name"] for s in scenarios]
    results, order = read_results(results_path, names)
    for s in scenarios:
        listed = s["variants"]
        found = order.get(s["name"], [])
        if listed is None:
            listed = found
        for v in found:
            if v not in listed:
                fail_input(results_path, f'scenario "{s["name"]}": variant "{v}" is not in '
                                         f'bench.json\'s variants of that scenario')
        if not listed:
            fail_input(results_path, f'scenario "{s["name"]}": no rows')
        for v in listed:
            metrics = results.get((s["name"], v), {})
            for ch in CHANNELS:
                for m in ("stable", "max_steady_error"):
                    if (ch, m) not in metrics:
                        fail_input(results_path, f'scenario "{s["name"]}", variant "{v}", '
                                                 f'channel {ch}: missing metric "{m}"')
        s["variants"] = list(listed)
        s["runs"] = {}
        for v in listed:
            log = read_log(os.path.join(d, "logs", s["name"], v + ".csv"),
                           os.path.join(d, FIGURE_DATA, s["name"], v + ".npy"))
            stable = results[(s["name"], v)][("x", "stable")] == 1.0
            s["runs"][v] = {"log": log, "stable": stable,
                            "metrics": results[(s["name"], v)]}
    sweep = read_study(os.path.join(d, "omega0_sweep.csv"), SWEEP_COLUMNS,
                       ("omega0", "max_steady_error"))
    disc = read_study(os.path.join(d, "discretization.csv"), DISCRETIZATION_COLUMNS,
                      ("Ts", "max_steady_error"))
    return scenarios, sweep, disc


# ---------------------------------------------------------------- styling

class Styles:
    """The colour and line style of each variant, the same in every figure."""

    def __init__(self, names):
        self.color = dict(PAPER_COLORS)
        self.color[PID_NAME] = PID_STYLE["color"]
        k = 0
        for v in names:
            if v not in self.color:
                self.color[v] = CUSTOM_COLORS[k % len(CUSTOM_COLORS)]
                k += 1

    def line(self, v):
        if is_pid(v):
            return dict(PID_STYLE)
        # N-variants (NLESO, NGESO, NHESO and custom ones built on them) dashed,
        # thinner and on top: an N-variant often tracks its base variant to a
        # few per cent, and the wider solid line then still shows beneath.
        if v.startswith("N"):
            return dict(color=self.color[v], linestyle="--", linewidth=1.2, zorder=3)
        return dict(color=self.color[v], linestyle="-", linewidth=1.7, zorder=2)


def variant_label(run_name, run):
    if run["stable"]:
        return run_name
    t = run["log"]["t"]
    return f"{run_name} (unstable at t = {t[-1]:.3g} s)"


# ---------------------------------------------------------------- numerics

def minmax_downsample(t, v, buckets=MAX_BUCKETS):
    """Keeps the min and the max of v in each of `buckets` equal slices, in
    time order, and always the last sample (an unstable run's failure)."""
    import numpy as np
    n = len(v)
    if n <= 2 * buckets:
        return t, v
    k = -(-n // buckets)
    nb = -(-n // k)
    pad = nb * k - n
    vv = np.concatenate([v, np.full(pad, v[-1])]) if pad else v
    blocks = vv.reshape(nb, k)
    base = np.arange(nb) * k
    i_min = base + np.argmin(blocks, axis=1)
    i_max = base + np.argmax(blocks, axis=1)
    idx = np.stack([np.minimum(i_min, i_max), np.maximum(i_min, i_max)], axis=1).ravel()
    idx = np.minimum(idx, n - 1)
    idx = np.unique(np.append(idx, n - 1))
    return t[idx], v[idx]


def panel_buckets(ax):
    """Two min/max buckets per pixel column of the panel `ax` at DPI: each
    bucket is then at most half a column, so every column holds the
    extremes of its own samples and the decimated line covers, to within
    one pixel, what the full one draws."""
    fig = ax.figure
    px = ax.get_position().width * fig.get_figwidth() * DPI
    return max(16, 2 * int(math.ceil(px)))


def path_points(east, north, n_max=3000):
    """Every k-th point of a path, and its end: the pose is the plant's own,
    smooth at the controller rate, so striding loses nothing visible (a
    min/max per slice would join unrelated points)."""
    import numpy as np
    n = len(east)
    if n <= n_max:
        return east, north
    idx = np.unique(np.append(np.arange(0, n, -(-n // n_max)), n - 1))
    return east[idx], north[idx]


def bucket_max(t, v, buckets):
    """Upper envelope of |v|: the max of |v| in each of `buckets` slices,
    placed at the slice's centre time."""
    import numpy as np
    n = len(v)
    a = np.abs(v)
    if n <= buckets:
        return t, a
    k = -(-n // buckets)
    nb = n // k
    blocks = a[:nb * k].reshape(nb, k)
    tc = t[:nb * k].reshape(nb, k).mean(axis=1)
    return tc, blocks.max(axis=1)


def robust_limits(series, lo_q=0.5, hi_q=99.5, margin=0.15):
    """y-limits covering the bulk of the given arrays, ignoring rare peaks."""
    import numpy as np
    parts = [s[np.isfinite(s)] for s in series]
    parts = [p for p in parts if len(p)]
    if not parts:
        return None
    vals = np.concatenate(parts)
    lo, hi = np.percentile(vals, [lo_q, hi_q])
    span = hi - lo
    if span <= 0:
        span = max(abs(hi), 1e-12)
    return lo - margin * span, hi + margin * span


# ---------------------------------------------------------------- figures

def new_figure(plt, w, h, title):
    fig = plt.figure(figsize=(w, h), dpi=DPI)
    fig.suptitle(title, fontsize=13)
    return fig


def bottom_legend(fig, handles, labels, ncol=None):
    if ncol is None:
        # As many columns as fit the width. matplotlib fills the columns one
        # after the other and sizes each to its longest label: about 12
        # characters per inch at 9 pt, plus 6 for the handle and the gap.
        capacity = 12 * fig.get_figwidth()
        n = len(labels)
        for ncol in range(n, 0, -1):
            rows = math.ceil(n / ncol)
            width = sum(max(len(x) for x in labels[c * rows:(c + 1) * rows]) + 6
                        for c in range(math.ceil(n / rows)))
            if width <= capacity:
                break
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=9, frameon=False)


def shade_steady(ax, s, t_end):
    if s["steady_start"] < t_end:
        return ax.axvspan(s["steady_start"], t_end, **STEADY_SHADE)
    return None


def log_axis(ax, which):
    """A log scale with minor ticks at 2 and 5 only: enough to read values
    between decades, and a quarter of matplotlib's default minor ticks,
    which dominate the drawing time."""
    from matplotlib.ticker import LogLocator, NullFormatter
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_minor_locator(LogLocator(base=10, subs=(2.0, 5.0)))
    axis.set_minor_formatter(NullFormatter())


def time_axis(ax, t_hi):
    # A run that failed at its first sample has t_hi = 0: keep a real span.
    ax.set_xlim(0, t_hi if t_hi > 0 else 1.0)


def longest_log(runs):
    """The log that runs longest: the reference (and, within an observer
    pair, the true f) is drawn from it, since an unstable run stops early."""
    return max((r["log"] for r in runs), key=lambda log: len(log["t"]))


def t_end_of(s):
    return max(float(r["log"]["t"][-1]) for r in s["runs"].values())


def mark_failure(ax, t, v, style, ylim=None):
    """An x at an unstable run's last sample, clipped into the axes."""
    import numpy as np
    y = v[-1] if np.isfinite(v[-1]) else (ylim[1] if ylim else 0.0)
    if ylim:
        y = min(max(y, ylim[0]), ylim[1])
    ax.plot([t[-1]], [y], marker="x", markersize=9, markeredgewidth=2,
            color=style["color"], linestyle="none", zorder=5)


def run_limits(s, series_of_run, t_max=None):
    """y-limits over the runs' samples with t <= t_max.

    Unstable runs are included unless their range is more than three times
    the stable runs' span: a diverged run must not flatten the others (its
    curve is then clipped, its failure still marked).
    """
    import numpy as np

    def extent(runs):
        lo, hi = math.inf, -math.inf
        for r in runs:
            v = series_of_run(r)
            if t_max is not None:
                v = v[r["log"]["t"] <= t_max]
            v = v[np.isfinite(v)]
            if len(v):
                lo, hi = min(lo, float(v.min())), max(hi, float(v.max()))
        return (lo, hi) if lo <= hi else None

    stable = extent([r for r in s["runs"].values() if r["stable"]])
    every = extent(s["runs"].values())
    if every is None:
        return None
    lo, hi = every
    if stable is not None:
        span = max(stable[1] - stable[0], 1e-12)
        if every[1] - every[0] > 3 * span:
            lo, hi = stable[0] - span, stable[1] + span
    span = hi - lo if hi > lo else max(abs(hi), 1e-12)
    return lo - 0.06 * span, hi + 0.06 * span


def start_window(s):
    """End of the "start" column: the first 10 s, or past the last failure,
    never beyond the steady window's start or the run."""
    fails = [float(r["log"]["t"][-1]) for r in s["runs"].values() if not r["stable"]]
    return min(max([10.0] + [1.25 * f for f in fails]), s["steady_start"], t_end_of(s))


def channel_overlaps(s, ch):
    """True when every stable run stays within OVERLAP of the channel's
    range from the reference: its trace and the reference are one line."""
    import numpy as np
    first = longest_log(s["runs"].values())
    stable = [r["log"] for r in s["runs"].values() if r["stable"]]
    if not stable:
        return False
    vals = [first[REF_COL[ch]]] + [log[ch] for log in stable]
    vals = [v[np.isfinite(v)] for v in vals]
    span = max(float(np.concatenate(vals).max() - np.concatenate(vals).min()), 1e-12)
    dev = max(float(np.nanmax(np.abs(log[ch] - log[REF_COL[ch]]))) for log in stable)
    return dev < OVERLAP * span


def planar_distance(log):
    import numpy as np
    return np.hypot(log["x"] - log["xd"], log["y"] - log["yd"])


def paths_overlap(s):
    """True when every stable path stays within OVERLAP of the path's extent
    from the reference: the XY figure alone would show one line."""
    import numpy as np
    first = longest_log(s["runs"].values())
    stable = [r["log"] for r in s["runs"].values() if r["stable"]]
    if not stable:
        return False
    extent = max(float(np.ptp(first["xd"])), float(np.ptp(first["yd"])), 1e-12)
    return max(float(np.nanmax(planar_distance(log))) for log in stable) < OVERLAP * extent


def figure_xy(plt, s, styles):
    """Paper Fig. 3: north x up, east y to the right, equal scale. When the
    paths overlap at that scale, a second panel shows each run's distance
    from the reference against time (log scale), which tells them apart."""
    import numpy as np
    first = longest_log(s["runs"].values())
    overlap = paths_overlap(s)
    # Extent of the reference and the stable runs: a diverged run is clipped.
    runs = [r["log"] for r in s["runs"].values() if r["stable"]] or [first]
    east = np.concatenate([first["yd"]] + [r["y"] for r in runs])
    north = np.concatenate([first["xd"]] + [r["x"] for r in runs])
    east, north = east[np.isfinite(east)], north[np.isfinite(north)]
    e_lo, e_hi, n_lo, n_hi = east.min(), east.max(), north.min(), north.max()
    pad = 0.05 * max(e_hi - e_lo, n_hi - n_lo, 1e-9)
    e_lo, e_hi, n_lo, n_hi = e_lo - pad, e_hi + pad, n_lo - pad, n_hi + pad
    # Size the axes to the path's aspect (north up), within readable bounds.
    ax_h = 6.0
    ax_w = min(max(ax_h * (e_hi - e_lo) / (n_hi - n_lo), 4.5), 11.0)
    fig_w, fig_h = ax_w + 1.6, ax_h + 1.7
    side_w = 5.5 if overlap else 0.0
    fig_w = max(fig_w, 7.0) + side_w
    fig = new_figure(plt, fig_w, fig_h, f'XY trajectory, scenario "{s["name"]}"')
    ax = fig.add_axes([1.1 / fig_w, 0.7 / fig_h, ax_w / fig_w, ax_h / fig_h])
    handles, labels = [], []
    (h,) = ax.plot(*path_points(first["yd"], first["xd"]), **REFERENCE_STYLE, zorder=4)
    handles.append(h)
    labels.append("reference")
    for v, run in s["runs"].items():
        log, st = run["log"], styles.line(v)
        (h,) = ax.plot(*path_points(log["y"], log["x"]), **st)
        ax.plot([log["y"][0]], [log["x"][0]], marker="o", color=st["color"], markersize=4)
        if not run["stable"]:
            mark_failure(ax, log["y"], log["x"], st)
        handles.append(h)
        labels.append(variant_label(v, run))
    ax.set_xlim(e_lo, e_hi)
    ax.set_ylim(n_lo, n_hi)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("y (east) [m]")
    ax.set_ylabel("x (north) [m]")
    ax.grid(True, alpha=0.3)
    ax.set_title("o: start, x: unstable run stops", fontsize=9)
    # Inside the axes: the equal scale leaves room beside a path, and a
    # narrow figure has no width for a legend row.
    ax.legend(handles, labels, loc="best", fontsize=8, framealpha=0.9)
    if overlap:
        az = fig.add_axes([(fig_w - side_w + 0.9) / fig_w, 0.7 / fig_h,
                           (side_w - 1.2) / fig_w, ax_h / fig_h])
        floor = math.inf
        for v, run in s["runs"].items():
            log, st = run["log"], styles.line(v)
            tt, env = bucket_max(log["t"], planar_distance(log), 400)
            az.plot(tt, env, **st)
            pos = env[(env > 0) & np.isfinite(env)]
            if run["stable"] and len(pos):
                floor = min(floor, float(np.median(pos)))
            if not run["stable"]:
                mark_failure(az, tt, env, st)
        log_axis(az, "y")
        if math.isfinite(floor):
            az.set_ylim(bottom=floor / 10)
        time_axis(az, t_end_of(s))
        az.set_xlabel("t [s]")
        az.set_ylabel(r"$\sqrt{(x - x_d)^2 + (y - y_d)^2}$ [m]")
        az.grid(True, which="both", alpha=0.3)
        az.set_title("the paths overlap at the left's scale:\n"
                     "distance from the reference (max per slice)", fontsize=9)
    return fig


def figure_positions(plt, s, styles):
    """Paper Fig. 4: x, y, psi against time, with the reference."""
    fig = new_figure(plt, 11, 8.5, f'Positions against time, scenario "{s["name"]}"')
    t_end = t_end_of(s)
    axes = fig.subplots(3, 1, sharex=True)
    fig.subplots_adjust(left=0.09, right=0.97, top=0.93, bottom=0.13, hspace=0.12)
    handles, labels = [], []
    for ax, ch in zip(axes, CHANNELS):
        shade = shade_steady(ax, s, t_end)
        first = longest_log(s["runs"].values())
        # Runs that sit on the reference at this scale are drawn as η − r,
        # the reference then the zero line.
        diff = channel_overlaps(s, ch)

        def value(log):
            return log[ch] - log[REF_COL[ch]] if diff else log[ch]
        lim = run_limits(s, lambda r: value(r["log"]))
        for v, run in s["runs"].items():
            log, st = run["log"], styles.line(v)
            (h,) = ax.plot(*minmax_downsample(log["t"], value(log), panel_buckets(ax)), **st)
            if not run["stable"]:
                mark_failure(ax, log["t"], value(log), st, lim)
            if ch == "x":
                handles.append(h)
                labels.append(variant_label(v, run))
        ref = 0 * first["t"] if diff else first[REF_COL[ch]]
        (h,) = ax.plot(*minmax_downsample(first["t"], ref, panel_buckets(ax)), **REFERENCE_STYLE,
                       zorder=4)
        if lim:
            ax.set_ylim(min(lim[0], float(ref.min())), max(lim[1], float(ref.max())))
        if ch == "x":
            handles.append(h)
            labels.append("reference")
            if shade is not None:
                handles.append(shade)
                labels.append(f"steady window (t ≥ {s['steady_start']:g} s)")
        name = CH_LABEL[ch]
        ax.set_ylabel(f"${name} - {name}_d$ [{POS_UNIT[ch]}]" if diff
                      else f"${name}$ [{POS_UNIT[ch]}]")
        if diff:
            ax.set_title(f"${name}$ overlaps its reference at full scale: "
                         f"${name} - {name}_d$ shown", fontsize=9)
        ax.grid(True, alpha=0.3)
        time_axis(ax, t_end)
    axes[-1].set_xlabel("t [s]")
    bottom_legend(fig, handles, labels)
    return fig


def draw_order(s, value_of):
    """The runs, widest steady spread first, so that under noise a narrow
    band is drawn over a wide one rather than hidden beneath it. Ties (a
    variant and its N-form often track alike) put the dashed N-form on top."""
    import numpy as np
    keyed = []
    for v, run in s["runs"].items():
        log = run["log"]
        w = log["t"] >= s["steady_start"]
        val = value_of(log)[w]
        val = val[np.isfinite(val)]
        spread = float(np.std(val)) if run["stable"] and len(val) > 1 else 0.0
        rounded = float(f"{spread:.2g}")
        keyed.append(((-rounded, v.startswith("N")), v, run))
    keyed.sort(key=lambda e: e[0])
    for _, v, run in keyed:
        yield v, run


def channel_columns_figure(plt, s, styles, title, value_of, ylabel_of, steady_log):
    """Three channel rows; columns: the whole run, its start, the steady window.

    The start column shows the transient and any observer peaking or
    failure at full scale. The steady column is |value| on a log axis (upper
    envelope per slice) when steady_log, so steady errors of 1e-4 stay
    visible beside 1e-2.
    """
    import numpy as np
    fig = new_figure(plt, 16, 9.5, title)
    axes = fig.subplots(3, 3, gridspec_kw={"width_ratios": [1.35, 0.8, 1]})
    fig.subplots_adjust(left=0.06, right=0.985, top=0.92, bottom=0.12, hspace=0.28,
                        wspace=0.24)
    t_end = t_end_of(s)
    t0 = s["steady_start"]
    t_start = start_window(s)
    handles, labels = [], []
    for row, ch in enumerate(CHANNELS):
        ax, a0, az = axes[row]
        shade = shade_steady(ax, s, t_end)
        lim = run_limits(s, lambda r: value_of(r["log"], ch))
        lim0 = run_limits(s, lambda r: value_of(r["log"], ch), t_start)
        any_steady = False
        floor = math.inf
        for v, run in draw_order(s, lambda log: value_of(log, ch)):
            log, st = run["log"], styles.line(v)
            val = value_of(log, ch)
            st = dict(st, zorder=2)  # one zorder: the drawing order decides
            (h,) = ax.plot(*minmax_downsample(log["t"], val, panel_buckets(ax)), **st)
            w0 = log["t"] <= t_start
            a0.plot(*minmax_downsample(log["t"][w0], val[w0], panel_buckets(a0)), **st)
            if not run["stable"]:
                mark_failure(ax, log["t"], val, st, lim)
                mark_failure(a0, log["t"], val, st, lim0)
            if row == 0:
                handles.append((s["variants"].index(v), h, variant_label(v, run)))
            w = log["t"] >= t0
            if run["stable"] and np.count_nonzero(w) > 1:
                any_steady = True
                if steady_log:
                    tt, env = bucket_max(log["t"][w], val[w], 400)
                    az.plot(tt, env, **st)
                    pos = env[(env > 0) & np.isfinite(env)]
                    if len(pos):
                        floor = min(floor, float(np.max(pos)))
                else:
                    az.plot(*minmax_downsample(log["t"][w], val[w], panel_buckets(az)), **st)
        if lim:
            ax.set_ylim(*lim)
        if lim0:
            a0.set_ylim(*lim0)
        if row == 0:
            handles.sort(key=lambda e: e[0])  # the legend in the variants' order
            labels = [e[2] for e in handles]
            handles = [e[1] for e in handles]
            if shade is not None:
                handles.append(shade)
                labels.append(f"steady window (t ≥ {t0:g} s)")
        time_axis(ax, t_end)
        time_axis(a0, t_start)
        ax.set_ylabel(ylabel_of(ch, False))
        for a in (ax, a0):
            a.grid(True, alpha=0.3)
        az.set_ylabel(ylabel_of(ch, steady_log))
        az.grid(True, alpha=0.3, which="both" if steady_log else "major")
        if any_steady:
            az.set_xlim(t0, t_end)
            if steady_log:
                log_axis(az, "y")
                # Floor a decade below the smallest variant's peak: the dips at
                # zero crossings would otherwise stretch the axis by decades.
                if math.isfinite(floor):
                    az.set_ylim(bottom=floor / 10)
        else:
            az.text(0.5, 0.5, "no stable run reaches\nthe steady window",
                    ha="center", va="center", transform=az.transAxes)
        if row == 0:
            ax.set_title("whole run", fontsize=10)
            a0.set_title(f"start (t ≤ {t_start:.3g} s)", fontsize=10)
            az.set_title("steady window" + (": |·| (max per slice), log scale"
                                            if steady_log else ""), fontsize=10)
        if row == 2:
            for a in (ax, a0, az):
                a.set_xlabel("t [s]")
    bottom_legend(fig, handles, labels)
    return fig


def figure_errors(plt, s, styles):
    """Paper Figs. 5-7: e = r - eta per channel, every variant overlaid."""
    def value(log, ch):
        return log[REF_COL[ch]] - log[ch]

    def ylabel(ch, absolute):
        e = f"e_{{{CH_LABEL[ch]}}}"
        return f"$|{e}|$ [{POS_UNIT[ch]}]" if absolute else f"${e}$ [{POS_UNIT[ch]}]"
    return channel_columns_figure(plt, s, styles,
                             f'Tracking errors e = r − η, scenario "{s["name"]}"',
                             value, ylabel, steady_log=True)


def figure_inputs(plt, s, styles):
    """Paper Fig. 8: the applied forces, body frame."""
    return channel_columns_figure(plt, s, styles,
                             f'Control inputs (applied, body frame), scenario "{s["name"]}"',
                             lambda log, ch: log[TAU_COL[ch]],
                             lambda ch, _: TAU_LABEL[ch], steady_log=False)


def is_pid(v):
    """The PID baseline's label: it has no observer, hence no f-hat."""
    return v == PID_NAME


def observer_pairs(variants):
    """Columns of the estimates figure: each observer beside its N-form."""
    cols, used = [], set()
    for v in variants:
        if v in used or is_pid(v):
            continue
        partner = "N" + v
        if not v.startswith("N") and partner in variants:
            cols.append((v, partner))
            used.update((v, partner))
        elif v.startswith("N") and v[1:] in variants:
            continue  # drawn with its base variant
        else:
            cols.append((v,))
            used.add(v)
    return cols


def figure_estimates(plt, s, styles):
    """Paper Fig. 11: f-hat against the true total disturbance f.

    Without noise the true f is drawn first and wide, each estimate over
    it. Under noise each estimate is a band, the N-form's narrower band on
    top of its base variant's, and the true f goes on top of both, thin, so
    that the bands do not hide it.
    """
    import numpy as np
    cols = observer_pairs(s["variants"])
    t_end = t_end_of(s)
    t0 = s["steady_start"]
    fig = new_figure(plt, max(6.5, 4.6 * len(cols)), 9.5,
                     f'Disturbance estimates $\\hat f$ against the true f, '
                     f'scenario "{s["name"]}"' + (" (measurement noise)" if s["noisy"] else ""))
    axes = fig.subplots(3, len(cols), squeeze=False)
    fig.subplots_adjust(left=0.08 if len(cols) > 1 else 0.13, right=0.98, top=0.90,
                        bottom=0.13, hspace=0.2, wspace=0.25)
    handles, labels = {}, {}
    for j, group in enumerate(cols):
        runs = [s["runs"][v] for v in group]
        all_failed = not any(r["stable"] for r in runs)
        # A column of failed runs only: its time axis ends past the failure.
        t_hi = (min(t_end, 1.25 * max(float(r["log"]["t"][-1]) for r in runs))
                if all_failed else t_end)
        for i, ch in enumerate(CHANNELS):
            ax = axes[i, j]
            if not all_failed:
                shade_steady(ax, s, t_end)
            ref_log = longest_log(runs)
            f_true = minmax_downsample(ref_log["t"], ref_log[F_COL[ch]], panel_buckets(ax))
            (h,) = ax.plot(*f_true,
                           **(TRUE_F_ON_TOP_STYLE if s["noisy"] else TRUE_F_STYLE))
            handles["f"], labels["f"] = h, "true f"
            fitted = []
            for v, run in zip(group, runs):
                log, st = run["log"], styles.line(v)
                (h,) = ax.plot(*minmax_downsample(log["t"], log[FHAT_COL[ch]], panel_buckets(ax)),
                               color=st["color"], linestyle=st["linestyle"], linewidth=1.0,
                               alpha=0.85, zorder=st["zorder"])
                if not run["stable"]:
                    mark_failure(ax, log["t"], log[FHAT_COL[ch]], st)
                handles[v], labels[v] = h, r"$\hat f$ " + variant_label(v, run)
                w = log["t"] >= t0
                if run["stable"] and np.count_nonzero(w) > 1:
                    fitted += [log[FHAT_COL[ch]][w], log[F_COL[ch]][w]]
            lim = robust_limits(fitted)
            if lim:
                ax.set_ylim(*lim)
            time_axis(ax, t_hi)
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_ylabel(f"$f_{{{CH_LABEL[ch]}}}$ [{F_UNIT[ch]}]")
            if i == 0:
                ax.set_title(" vs ".join(group) + (" (unstable: start only)" if all_failed
                                                   else ""), fontsize=11)
            if i == 2:
                ax.set_xlabel("t [s]")
    fig.text(0.5, 0.935, f"y-axes fitted to the steady window (t ≥ {t0:g} s, shaded); "
                         "the start transient may be clipped", ha="center", fontsize=9)
    order = [v for group in cols for v in group] + ["f"]
    bottom_legend(fig, [handles[k] for k in order], [labels[k] for k in order])
    return fig


def has_state_estimates(s):
    return all(all(c in r["log"] for c in list(PHAT_COL.values()) + list(VHAT_COL.values()))
               for r in s["runs"].values())


def true_velocity(log, ch):
    """The earth-frame velocity of channel ch, what v-hat estimates:
    (x, y)' = R(psi) (u, v), psi' = r."""
    import numpy as np
    if ch == "psi":
        return log["r"]
    c, sn = np.cos(log["psi"]), np.sin(log["psi"])
    return c * log["u"] - sn * log["v"] if ch == "x" else sn * log["u"] + c * log["v"]


def figure_states(plt, s, styles):
    """Paper Figs. 9-10: the position and velocity estimates p-hat, v-hat.

    Drawn as the size of their errors, |p-hat - p| and |v-hat - v| (max per
    slice, log scale): an estimate and its true value are one line at their
    own scale, while the errors of the variants differ by decades. An
    envelope, not the signal: under noise the signal is a band whose
    drawing costs many times more and hides the variants beneath it.
    """
    import numpy as np
    fig = new_figure(plt, 13, 9.0, "Observer state estimates against the true states, "
                                   f'scenario "{s["name"]}"' +
                     (" (measurement noise)" if s["noisy"] else ""))
    axes = fig.subplots(3, 2, sharex=True)
    fig.subplots_adjust(left=0.08, right=0.98, top=0.90, bottom=0.13, hspace=0.15,
                        wspace=0.22)
    t_end = t_end_of(s)
    handles = []
    for i, ch in enumerate(CHANNELS):
        for j, (col, truth, unit, what) in enumerate((
                (PHAT_COL[ch], lambda log: log[ch], POS_UNIT[ch], "p"),
                (VHAT_COL[ch], lambda log: true_velocity(log, ch), VEL_UNIT[ch], "v"))):
            ax = axes[i, j]
            shade_steady(ax, s, t_end)
            floor = math.inf
            for v, run in s["runs"].items():
                log, st = run["log"], styles.line(v)
                tt, env = bucket_max(log["t"], log[col] - truth(log), 400)
                (h,) = ax.plot(tt, env, **st)
                if not run["stable"]:
                    mark_failure(ax, tt, env, st)
                if i == 0 and j == 0:
                    handles.append((h, variant_label(v, run)))
                pos = env[(tt >= s["steady_start"]) & (env > 0) & np.isfinite(env)]
                if run["stable"] and len(pos):
                    floor = min(floor, float(np.median(pos)))
            log_axis(ax, "y")
            if math.isfinite(floor):
                ax.set_ylim(bottom=floor / 10)
            time_axis(ax, t_end)
            ax.grid(True, which="both", alpha=0.3)
            name = CH_LABEL[ch]
            ax.set_ylabel(f"$|\\hat {what}_{{{name}}} - {what}_{{{name}}}|$ [{unit}]")
            if i == 0:
                ax.set_title("position estimate error" if j == 0 else
                             "velocity estimate error (earth frame)", fontsize=10)
            if i == 2:
                ax.set_xlabel("t [s]")
    fig.text(0.5, 0.935, "max of the error's size per slice, log scale; steady window "
                         f"(t ≥ {s['steady_start']:g} s) shaded", ha="center", fontsize=9)
    bottom_legend(fig, [e[0] for e in handles], [e[1] for e in handles])
    return fig


def bar_value_text(x):
    return f"{x:.2e}" if math.isfinite(x) else "n/a"


def table3_bars(s, ch):
    """Per variant: (bar height or None, note). An unstable run gets no bar
    whatever its value (it may hold the diverged error), nor does a value a
    log axis cannot show (0, nan)."""
    bars = []
    for v in s["variants"]:
        run = s["runs"][v]
        val = run["metrics"][(ch, "max_steady_error")]
        if not run["stable"]:
            bars.append((None, "unstable"))
        elif val == 0:
            bars.append((None, "0"))
        elif not (math.isfinite(val) and val > 0):
            bars.append((None, "no value"))
        else:
            bars.append((val, ""))
    return bars


def figure_table3(plt, s, styles):
    """The paper's Table 3 metric, max |e| over the steady window."""
    import numpy as np
    variants = s["variants"]
    fig = new_figure(plt, max(10, 2.4 * len(variants) + 1.5), 6.0,
                     f'Table 3 metric: max |e| over the steady window (t ≥ {s["steady_start"]:g} s), '
                     f'scenario "{s["name"]}"')
    axes = fig.subplots(1, 3)
    fig.subplots_adjust(left=0.07, right=0.98, top=0.86, bottom=0.22, wspace=0.28)
    xs = np.arange(len(variants))
    for ax, ch in zip(axes, CHANNELS):
        bars = table3_bars(s, ch)
        vals = [b[0] for b in bars]
        good = [x for x in vals if x is not None]
        if good:
            lo = 10 ** math.floor(math.log10(min(good)) - 0.3)
            hi = 10 ** math.ceil(math.log10(max(good)) + 0.4)
        else:
            lo, hi = 1e-6, 1.0
        log_axis(ax, "y")
        ax.set_ylim(lo, hi)
        for k, v in enumerate(variants):
            st = styles.line(v)
            if vals[k] is not None:
                ax.bar(xs[k], vals[k] - lo, bottom=lo, color=st["color"], width=0.7,
                       hatch="//" if st["linestyle"] == "--" else None,
                       edgecolor="white" if st["linestyle"] == "--" else st["color"])
                ax.text(xs[k], vals[k] * 1.15, bar_value_text(vals[k]), ha="center",
                        va="bottom", fontsize=7, rotation=90)
            else:
                why = bars[k][1]
                ax.plot([xs[k]], [lo * 1.6], marker="x", color="red", markersize=12,
                        markeredgewidth=2.5)
                ax.text(xs[k], lo * 2.6, why, ha="center", va="bottom", color="red",
                        fontsize=8, rotation=90)
        ax.set_xticks(xs)
        ax.set_xticklabels(variants, rotation=45, ha="right", fontsize=9)
        ax.set_title(f"$e_{{{CH_LABEL[ch]}}}$", fontsize=11)
        ax.set_ylabel(f"max $|e_{{{CH_LABEL[ch]}}}|$ [{POS_UNIT[ch]}]")
        ax.grid(True, axis="y", which="both", alpha=0.3)
        ax.set_axisbelow(True)
    fig.text(0.5, 0.02, "hatched: noise-reducing (N) variants; red x: no bar (an unstable run, or a value "
             "a log axis cannot show)",
             ha="center", fontsize=9)
    return fig


def plain_log_ticks(ax, values):
    """Ticks at the swept values themselves, written out (10, 20, 0.005)."""
    from matplotlib.ticker import NullFormatter, NullLocator
    ticks = sorted(set(v for v in values if math.isfinite(v) and v > 0))
    if not ticks or len(ticks) > 12:
        return
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(ticks)
    ax.set_xticklabels([f"{v:g}" for v in ticks])


def figure_sweep(plt, sweep, styles):
    """max |e| against omega0 per variant, log-log, one panel per channel."""
    fig = new_figure(plt, 14, 5.4, r"$\omega_0$ sweep: max |e| over the steady window against $\omega_0$")
    axes = fig.subplots(1, 3)
    fig.subplots_adjust(left=0.06, right=0.98, top=0.87, bottom=0.24, wspace=0.25)
    variants = list(dict.fromkeys(r["variant"] for r in sweep))
    handles, labels = [], []
    for ax, ch in zip(axes, CHANNELS):
        rows = [r for r in sweep if r["channel"] == ch]
        good = [r["max_steady_error"] for r in rows
                if math.isfinite(r["max_steady_error"]) and r["max_steady_error"] > 0]
        lo = 10 ** math.floor(math.log10(min(good)) - 0.2) if good else 1e-6
        for v in variants:
            pts = sorted((r["omega0"], r["max_steady_error"]) for r in rows if r["variant"] == v)
            if not pts:
                continue
            st = styles.line(v)
            w = [p[0] for p in pts]
            e = [p[1] if math.isfinite(p[1]) and p[1] > 0 else math.nan for p in pts]
            (h,) = ax.plot(w, e, marker="s" if v.startswith("N") else "o",
                           markerfacecolor="white" if v.startswith("N") else st["color"],
                           markersize=5, **st)
            bad = [p[0] for p in pts if not (math.isfinite(p[1]) and p[1] > 0)]
            if bad:
                ax.plot(bad, [lo * 1.5] * len(bad), marker="x", linestyle="none",
                        color=st["color"], markersize=9, markeredgewidth=2)
            if ch == "x":
                handles.append(h)
                labels.append(v)
        log_axis(ax, "x")
        log_axis(ax, "y")
        if good:
            ax.set_ylim(bottom=lo)
        plain_log_ticks(ax, [r["omega0"] for r in rows])
        ax.set_xlabel(r"$\omega_0$ [rad/s]")
        ax.set_ylabel(f"max $|e_{{{CH_LABEL[ch]}}}|$ [{POS_UNIT[ch]}]")
        ax.set_title(f"$e_{{{CH_LABEL[ch]}}}$", fontsize=11)
        ax.grid(True, which="both", alpha=0.3)
    fig.text(0.5, 0.02, "x at the bottom: unstable or undefined (no value)", ha="center",
             fontsize=9)
    bottom_legend(fig, handles, labels)
    # bottom_legend sits at the very bottom; keep the note below it readable.
    fig.legends[-1].set_bbox_to_anchor((0.5, 0.05))
    return fig


def figure_discretization(plt, disc, styles):
    """The Table 3 metric against Ts, current vs predictive observer forms."""
    from matplotlib.lines import Line2D
    fig = new_figure(plt, 14, 5.6, "Discretization study: max |e| over the steady window against Ts")
    axes = fig.subplots(1, 3)
    fig.subplots_adjust(left=0.06, right=0.98, top=0.87, bottom=0.27, wspace=0.25)
    variants = list(dict.fromkeys(r["variant"] for r in disc))
    forms = list(dict.fromkeys(r["form"] for r in disc))
    # The form is the marker; the line style keeps its meaning of every
    # figure (dashed: an N-variant), the colour the variant.
    form_style = {}
    for k, form in enumerate(forms):
        form_style[form] = [dict(marker="o"), dict(marker="^", markersize=7),
                            dict(marker="D"), dict(marker="v", markersize=7)][k % 4]
    for ax, ch in zip(axes, CHANNELS):
        rows = [r for r in disc if r["channel"] == ch]
        good = [r["max_steady_error"] for r in rows
                if math.isfinite(r["max_steady_error"]) and r["max_steady_error"] > 0]
        lo = 10 ** math.floor(math.log10(min(good)) - 0.2) if good else 1e-6
        for v in variants:
            for form in forms:
                pts = sorted((r["Ts"], r["max_steady_error"]) for r in rows
                             if r["variant"] == v and r["form"] == form)
                if not pts:
                    continue
                e = [p[1] if math.isfinite(p[1]) and p[1] > 0 else math.nan for p in pts]
                st = styles.line(v)
                ax.plot([p[0] for p in pts], e, color=st["color"], linestyle=st["linestyle"],
                        linewidth=1.3, **dict(dict(markersize=5), **form_style[form]))
                bad = [p[0] for p in pts if not (math.isfinite(p[1]) and p[1] > 0)]
                if bad:
                    ax.plot(bad, [lo * 1.5] * len(bad), marker="x", linestyle="none",
                            color=styles.color[v], markersize=9, markeredgewidth=2)
        log_axis(ax, "x")
        log_axis(ax, "y")
        if good:
            ax.set_ylim(bottom=lo)
        plain_log_ticks(ax, [r["Ts"] for r in rows])
        ax.set_xlabel(r"$T_s$ [s]")
        ax.set_ylabel(f"max $|e_{{{CH_LABEL[ch]}}}|$ [{POS_UNIT[ch]}]")
        ax.set_title(f"$e_{{{CH_LABEL[ch]}}}$", fontsize=11)
        ax.grid(True, which="both", alpha=0.3)
    handles = [Line2D([], [], color=styles.color[v], linewidth=2.5,
                      linestyle=styles.line(v)["linestyle"]) for v in variants]
    handles += [Line2D([], [], color="0.3", linestyle="none", **form_style[f]) for f in forms]
    labels = variants + [f'form "{f}"' for f in forms]
    bottom_legend(fig, handles, labels)
    fig.legends[-1].set_bbox_to_anchor((0.5, 0.05))
    fig.text(0.5, 0.02, "colour: variant (dashed: N-variant, as in every figure); marker: "
                        "observer form; x at the bottom: unstable or undefined",
             ha="center", fontsize=9)
    return fig


# ---------------------------------------------------------------- driver

def draw_all(scenarios, sweep, disc, out_dir, processes):
    """Writes every figure into out_dir; returns the file names in order."""
    import matplotlib
    matplotlib.use("Agg")
    # Titles at the top of their panel, as matplotlib places them anyway when
    # nothing sits above the panel (no figure has top ticks or top labels):
    # its automatic placement measures every titled panel's y-axis first,
    # about a fifth of the drawing time.
    matplotlib.rcParams["axes.titley"] = 1.0
    import matplotlib.pyplot as plt
    widen_mathtext_cache()
    share_text_metrics()
    names = []
    for s in scenarios:
        names += s["variants"]
    for table in (sweep or [], disc or []):
        names += [r["variant"] for r in table]
    styles = Styles(list(dict.fromkeys(names)))
    jobs = []
    for s in scenarios:
        for stem, fn in (("xy", figure_xy), ("positions", figure_positions),
                         ("errors", figure_errors), ("inputs", figure_inputs),
                         ("estimates", figure_estimates), ("table3", figure_table3)):
            jobs.append((f"{stem}_{s['name']}.png", fn, s))
        if has_state_estimates(s):
            jobs.append((f"states_{s['name']}.png", figure_states, s))
    if sweep:
        jobs.append(("omega0_sweep.png", figure_sweep, sweep))
    if disc:
        jobs.append(("discretization.png", figure_discretization, disc))
    global _JOBS
    _JOBS = (plt, styles, out_dir, jobs)
    if processes > 1 and len(jobs) > 1:
        # Figures are independent: forked workers share the logs read above.
        # The heaviest first (longest processing time first), so that the
        # workers do not end with one of them drawing a 3 x 3 figure while
        # the others wait; the names are returned in the jobs' order.
        import multiprocessing
        order = sorted(range(len(jobs)), key=lambda k: -JOB_WEIGHT.get(jobs[k][1].__name__, 1))
        with multiprocessing.get_context("fork").Pool(min(processes, len(jobs))) as pool:
            drawn = pool.map(_draw_job, order, chunksize=1)
        names = [None] * len(jobs)
        for k, name in zip(order, drawn):
            names[k] = name
        return names
    return [_draw_job(k) for k in range(len(jobs))]


# Relative drawing cost of each figure (the panels and series it draws),
# for the order above; a figure not listed counts 1.
JOB_WEIGHT = {"figure_errors": 9, "figure_inputs": 9, "figure_estimates": 8,
              "figure_states": 6, "figure_positions": 4, "figure_xy": 3,
              "figure_table3": 2}


_JOBS = None


def share_text_metrics():
    """matplotlib caches a text's size (width, height, descent) per
    renderer, and every figure has its own renderer, so each figure measured
    its tick labels, titles and axis labels anew: about a tenth of the
    drawing. What an Agg renderer returns depends only on the text, the font
    properties and its DPI (RendererAgg.get_text_width_height_descent), so
    here the sizes are shared between figures, keyed by the renderer's type
    and DPI instead of its identity: the same numbers, hence the same
    pixels. Skipped if a matplotlib version lays it out otherwise."""
    try:
        import matplotlib.text as mtext
        if not callable(getattr(mtext, "_get_text_metrics_with_cache", None)):
            return
    except ImportError:
        return
    sizes = {}

    def metrics(renderer, text, fontprop, ismath, dpi):
        key = (type(renderer), getattr(renderer, "dpi", None), text, fontprop.copy(), ismath, dpi)
        got = sizes.get(key)
        if got is None:
            got = sizes[key] = renderer.get_text_width_height_descent(text, fontprop, ismath)
        return got
    mtext._get_text_metrics_with_cache = metrics


def widen_mathtext_cache():
    """matplotlib keeps its last 50 parsed math texts (an lru_cache on
    MathTextParser._parse_cached); one figure of this script holds more
    than that (labels, titles, log tick labels at several sizes), so the
    same texts were parsed again for every figure, pyparsing's work, about
    a tenth of the drawing. A larger cache returns the same parse objects:
    the pixels do not change. Skipped if a matplotlib version lays it out
    otherwise."""
    import functools
    try:
        from matplotlib.mathtext import MathTextParser
        cached = MathTextParser.__dict__["_parse_cached"]
        if hasattr(cached, "cache_info") and cached.cache_info().maxsize < 4096:
            MathTextParser._parse_cached = functools.lru_cache(4096)(cached.__wrapped__)
    except (ImportError, KeyError, AttributeError):
        pass


def _draw_job(k):
    plt, styles, out_dir, jobs = _JOBS
    name, fn, arg = jobs[k]
    fig = fn(plt, arg, styles)
    write_png(fig, os.path.join(out_dir, name))
    plt.close(fig)
    return name


def write_png(fig, path):
    """What fig.savefig(path, dpi=DPI) writes, at a fraction of the CPU:
    the same decoded pixels, PNG written here with zlib. Every figure is
    opaque, so its pixels go out as RGB, not RGBA (a quarter fewer bytes;
    a figure with any transparent pixel keeps RGBA); PIL drops the alpha
    bytes in C, where a strided numpy copy of the RGB channels cost eight
    times as much (issue 12 point 5). Each row is stored with PNG's "Up"
    filter (its difference from the row above, one numpy subtraction): a
    plot's rows mostly repeat the row above, so they become runs of zeros,
    which zlib's run-length strategy (Z_RLE, level 1) compresses faster
    and slightly smaller than its default matching; PIL's per-row adaptive
    filter choice costs about as much as the compression. The pHYs (DPI)
    and Software chunks are savefig's."""
    import zlib
    import struct
    import matplotlib
    import numpy as np
    from PIL import Image
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())
    h, w, _ = rgba.shape
    # Alpha is the top byte of each little-endian 32-bit RGBA pixel.
    opaque = bool((rgba.view("<u4") >= 0xFF000000).all())
    if opaque:
        pixels = np.asarray(Image.frombuffer("RGBA", (w, h), rgba, "raw", "RGBA", 0, 1)
                            .convert("RGB"))
    else:
        pixels = rgba
    channels = pixels.shape[2]
    flat = pixels.reshape(h, w * channels)
    rows = np.empty((h, w * channels + 1), dtype=np.uint8)
    rows[:, 0] = 2  # filter type Up; the row above the first is zero
    rows[0, 1:] = flat[0]
    np.subtract(flat[1:], flat[:-1], out=rows[1:, 1:])  # modulo 256, as PNG's filter
    deflate = zlib.compressobj(1, zlib.DEFLATED, zlib.MAX_WBITS, 8, zlib.Z_RLE)
    data = deflate.compress(rows) + deflate.flush()

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    ppm = int(DPI / 0.0254 + 0.5)  # pixels per metre, as PIL writes the DPI
    software = f"matplotlib version{matplotlib.__version__}, https://matplotlib.org/"
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2 if opaque else 6, 0, 0, 0)))
        f.write(chunk(b"tEXt", b"Software\0" + software.encode("latin-1")))
        f.write(chunk(b"pHYs", struct.pack(">IIB", ppm, ppm, 1)))
        f.write(chunk(b"IDAT", data))
        f.write(chunk(b"IEND", b""))


def replace_dir(tmp, final):
    """Puts tmp in place of final (the previous figures go only on success)."""
    old = None
    if os.path.exists(final):
        old = tempfile.mkdtemp(prefix=".figures.old.", dir=os.path.dirname(final))
        os.rmdir(old)
        os.rename(final, old)
    os.rename(tmp, final)
    if old:
        shutil.rmtree(old, ignore_errors=True)


def main(argv):
    parser = argparse.ArgumentParser(
        prog=PROG, description="Draws the figures of a `usvtune bench` directory "
                               "into DIR/figures/.")
    parser.add_argument("dir", metavar="DIR", help="the bench output directory")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="do not list the written figures on stdout")
    # One process per usable CPU by default: the figures are independent, and
    # although each forked worker repeats matplotlib's font and mathtext
    # caches (about 20 % more CPU in all), the wall time falls with the cores.
    parser.add_argument("-j", "--jobs", type=int, default=None, metavar="N",
                        help="draw with N processes (default: one per usable CPU)")
    parser.add_argument("--wait-for-go", action="store_true",
                        help='import, then wait for a line "go" on stdin before reading DIR '
                             "(end of file: exit 0 without drawing)")
    args = parser.parse_args(argv)
    if args.jobs is None:
        args.jobs = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
            os.cpu_count() or 1)
    if args.jobs < 1:
        parser.error("--jobs must be >= 1")
    try:
        import matplotlib  # noqa: F401  (checked here, used in draw_all)
        import numpy  # noqa: F401
        if args.wait_for_go:
            # The imports draw_all needs, done while usvtune bench simulates.
            matplotlib.use("Agg")
            import matplotlib.pyplot  # noqa: F401
    except ImportError as e:
        if args.wait_for_go:
            return NO_MATPLOTLIB
        print(f"{PROG}: error: {sys.executable} cannot import {e.name}: the figures need "
              "numpy and matplotlib (Debian: apt-get install python3-matplotlib; "
              "then run /usr/bin/python3)", file=sys.stderr)
        return 1
    if args.wait_for_go and sys.stdin.readline().strip() != "go":
        return 0
    d = args.dir
    try:
        if not os.path.isdir(d):
            fail_input(d, "not a directory (expected a usvtune bench output directory)")
        scenarios, sweep, disc = read_bench(d)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    final = os.path.join(d, "figures")
    try:
        tmp = tempfile.mkdtemp(prefix=".figures.", dir=d)
        # mkdtemp makes it private (0700); the figures directory is not.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)
    except OSError as e:
        print(f"{PROG}: error: {d}: cannot create the figures directory: {e}", file=sys.stderr)
        return 1
    try:
        written = draw_all(scenarios, sweep, disc, tmp, args.jobs)
        replace_dir(tmp, final)
    except Exception as e:  # a figure that cannot be written: no partial output
        shutil.rmtree(tmp, ignore_errors=True)
        print(f"{PROG}: error: {final}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    if not args.quiet:
        for name in written:
            print(os.path.join(final, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
