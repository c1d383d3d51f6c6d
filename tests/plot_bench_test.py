#!/usr/bin/python3
"""Tests tools/plot_bench.py on a synthetic `usvtune bench` directory.

    plot_bench_test.py [PLOT_SCRIPT]            run the tests
    plot_bench_test.py --make-fixture DIR [--full] [--rows N]
                                                only write a fixture DIR

The fixture follows the bench directory layout (docs/cli_reference.md,
"Bench figures") with plausible signals for the paper scenario: the
reference of docs/equations.md §5 (x_d = 0.5 t, y_d = 10 cos 0.01 t), the 10 m
initial sway offset decaying at omega_c = 2, small periodic steady errors
at the levels of benchmarks/RESULTS.md, noisy estimates around the
eq. (36) disturbance, one run that goes unstable, and both study tables.
--full writes the bench's size (5 scenarios x 6 variants x 10,001 rows) to
time the script.
"""

import csv
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "tools", "plot_bench.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

LOG_COLUMNS = ("t,x,y,psi,u,v,r,xd,yd,psid,tau_x,tau_y,tau_n,tauw_x,tauw_y,"
               "tauw_n,fhat_x,fhat_y,fhat_n,f_x,f_y,f_n").split(",")
# The observer's position and velocity estimates, after f: the bench writes
# them; a log without them (an older bench) still plots, without states_.
STATE_COLUMNS = "phat_x,phat_y,phat_n,vhat_x,vhat_y,vhat_n".split(",")
CHANNELS = ("x", "y", "psi")
FIGURES = ("xy", "positions", "errors", "inputs", "estimates", "table3")
# Scenarios of the fixtures whose logs lack STATE_COLUMNS.
WITHOUT_STATES = {"paper_noise"}

# Max |e| over the steady window per variant [x m, y m, psi rad], the
# levels of benchmarks/RESULTS.md (paper scenario, started on the reference).
STEADY = {"LESO": (1.16e-2, 2.33e-2, 9.97e-2), "GESO": (1.80e-4, 3.13e-4, 1.81e-3),
          "HESO": (1.28e-4, 2.24e-4, 1.30e-3), "NLESO": (1.94e-2, 3.96e-2, 1.48e-1),
          "NGESO": (5.28e-4, 9.03e-4, 5.26e-3), "NHESO": (1.29e-4, 2.25e-4, 1.31e-3),
          "HESO[1,2]": (3.1e-5, 6.0e-5, 2.9e-4)}
# Steady std of f-hat under noise per channel: N-variants filter it.
FHAT_NOISE = {False: (0.35, 0.35, 0.5), True: (0.07, 0.07, 0.1)}
M_PLANT = (21.8 * 1.2, 13.8 * 1.2, 0.78 * 1.2)  # paper preset, masses x1.2
M_NOMINAL = (21.8, 13.8, 0.78)


def write_log(path, cols, states=True):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    names = LOG_COLUMNS + (STATE_COLUMNS if states else [])
    data = np.column_stack([cols[c] for c in names])
    np.savetxt(path, data, delimiter=",", fmt="%.17g", header=",".join(names), comments="")


def synth_run(variant, t, noisy, unstable, rng, k):
    """One closed-loop run's log columns: eta = r - e, plausible e, tau, f, f-hat."""
    wc, w0 = 2.0, 10.0
    xd, yd = 0.5 * t, 10 * np.cos(0.01 * t)
    psid = np.full_like(t, 10 * math.sin(0.01))
    refs = (xd, yd, psid)
    amp = STEADY[variant]
    n_form = variant.startswith("N")
    # Transient of each channel: the 10 m sway offset, the heading offset, a
    # surge transient from the coupling, with a variant-specific ripple.
    decay = (1 + wc * t) * np.exp(-wc * t)
    ripple = (1 + 0.15 * k) * np.sin(6 * t) * np.exp(-2.5 * t)
    trans = (0.8 * t * np.exp(-t) + 0.05 * ripple,
             10 * decay + 0.3 * ripple,
             0.0998 * decay + 0.35 * t * np.exp(-1.4 * t) * (1 + 0.1 * k) + 0.02 * ripple)
    e = []
    for c in range(3):
        steady = amp[c] * (0.85 * np.sin(t + 0.4 * k + c) + 0.15 * np.sin(2 * t + 0.3 * c))
        ec = trans[c] + steady * (1 - np.exp(-0.3 * t))
        if noisy:
            smooth = np.convolve(rng.standard_normal(len(t)), np.ones(5) / 5, mode="same")
            ec = ec + 0.2 * amp[c] * smooth
        e.append(ec)
    # The true total disturbance: eq. (36) over the plant masses, a 2-omega
    # harmonic from the damping, a start transient (the Munk moment in yaw).
    f = (3 * np.sin(t) / M_PLANT[0] + 0.02 * np.sin(2 * t + 0.4) + 1.5 * t * np.exp(-t),
         3 * np.sin(t - math.pi / 3) / M_PLANT[1] + 0.015 * np.sin(2 * t) - 2 * t * np.exp(-t),
         (np.sin(t) + 3) / M_PLANT[2] + 0.2 * np.sin(2 * t) + 25 * t * np.exp(-1.5 * t))
    peak = 40.0 * (1 + k) * (0.3 if n_form else 1.0)
    fhat = []
    for c in range(3):
        fh = f[c] - peak * (w0 * t) ** 2 * np.exp(-w0 * t) * (0.2 if c < 2 else 1.0)
        fh = fh + 6 * amp[c] * np.sin(t + 0.7)
        if noisy:
            fh = fh + FHAT_NOISE[n_form][c] * rng.standard_normal(len(t))
        fhat.append(fh)
    if unstable:
        # The heading spins away (the Munk-moment failure of RESULTS.md).
        e[2] = e[2] + 0.05 * (np.exp(3.5 * t) - 1)
        fhat[2] = fhat[2] + 30 * (np.exp(3.5 * t) - 1)
    eta = [refs[c] - e[c] for c in range(3)]
    tau = []
    for c in range(3):
        edot = np.gradient(e[c], t)
        rdd = np.gradient(np.gradient(refs[c], t), t)
        u = rdd + wc ** 2 * e[c] + 2 * wc * edot - fhat[c]
        tau.append(M_NOMINAL[c] * u)
    n = len(t)
    if unstable:
        n = int(np.argmax(np.abs(e[2]) > math.pi)) + 1
    u, v, r = np.gradient(eta[0], t), np.gradient(eta[1], t), np.gradient(eta[2], t)
    vel = (np.cos(eta[2]) * u - np.sin(eta[2]) * v, np.sin(eta[2]) * u + np.cos(eta[2]) * v, r)
    # Estimation errors: a start transient, a periodic part at the steady
    # error's level, noise under noise.
    phat, vhat = [], []
    for c in range(3):
        pe = 0.3 * amp[c] * np.sin(t + 0.2 * k) + 0.5 * np.exp(-w0 * t) * (1 + k)
        ve = 1.5 * amp[c] * np.cos(t + 0.2 * k) + 4.0 * w0 * t * np.exp(-w0 * t)
        if noisy:
            pe = pe + 0.3 * 0.01 * rng.standard_normal(len(t))
            ve = ve + 0.05 * rng.standard_normal(len(t))
        phat.append(eta[c] + pe)
        vhat.append(vel[c] + ve)
    cols = {"t": t, "x": eta[0], "y": eta[1], "psi": eta[2],
            "u": u, "v": v, "r": r, "xd": xd, "yd": yd, "psid": psid,
            "phat_x": phat[0], "phat_y": phat[1], "phat_n": phat[2],
            "vhat_x": vhat[0], "vhat_y": vhat[1], "vhat_n": vhat[2],
            "tau_x": tau[0], "tau_y": tau[1], "tau_n": tau[2],
            "tauw_x": 3 * np.sin(t), "tauw_y": 3 * np.sin(t - math.pi / 3),
            "tauw_n": np.sin(t) + 3, "fhat_x": fhat[0], "fhat_y": fhat[1], "fhat_n": fhat[2],
            "f_x": f[0], "f_y": f[1], "f_n": f[2]}
    return {c: v[:n] for c, v in cols.items()}


def run_metrics(cols, steady_start, Ts, noisy, stable):
    """The results.csv metrics of one run, per channel (roughly the bench's)."""
    out = {}
    t = cols["t"]
    w = t >= steady_start
    for ch, pos, ref, tau, fh, f in zip(CHANNELS, ("x", "y", "psi"), ("xd", "yd", "psid"),
                                        ("tau_x", "tau_y", "tau_n"),
                                        ("fhat_x", "fhat_y", "fhat_n"), ("f_x", "f_y", "f_n")):
        e = cols[ref] - cols[pos]
        # An unstable run has no steady window; report its whole-run max so
        # that the plot must not draw it (it is marked instead).
        mse = np.max(np.abs(e[w])) if w.any() else np.max(np.abs(e))
        out[ch] = {"max_steady_error": mse, "rms_error": np.sqrt(np.mean(e ** 2)),
                   "iae": Ts * np.sum(np.abs(e[:-1])),
                   "fhat_error_rms": np.sqrt(np.mean((cols[fh] - cols[f]) ** 2)),
                   "effort": Ts * np.sum(cols[tau][:-1] ** 2),
                   "rate_rms": np.sqrt(np.mean((np.diff(cols[tau]) / Ts) ** 2)),
                   "noise_gain": np.std(cols[fh][w] - cols[f][w]) / 0.01 if noisy and w.any()
                   else math.nan,
                   "peak_tau_1s": np.max(np.abs(cols[tau][t <= 1.0])),
                   "stable": 1.0 if stable else 0.0}
    return out


def make_fixture(d, scenarios, rows=401, T=100.0, studies=True, seed=1):
    """Writes a bench directory. scenarios: (name, variants, noisy, unstable set)."""
    rng = np.random.default_rng(seed)
    os.makedirs(d, exist_ok=True)
    Ts = T / (rows - 1)
    t = np.arange(rows) * Ts
    steady_start = T / 2
    manifest = {"scenarios": [], "studies": {"omega0_sweep": {"scenario": "paper"}},
                "generator": "plot_bench_test.py", "seed": seed}
    result_rows = []
    for name, variants, noisy, unstable in scenarios:
        manifest["scenarios"].append({
            "name": name, "variants": list(variants), "steady_start": steady_start,
            "Ts": Ts, "T": T, "noise_std": [0.01, 0.01, 0.001] if noisy else [0, 0, 0],
            "observer_form": "current", "vessel": "paper", "future_key": {"a": 1}})
        for k, v in enumerate(variants):
            cols = synth_run(v, t, noisy, v in unstable, rng, k)
            write_log(os.path.join(d, "logs", name, v + ".csv"), cols,
                      states=name not in WITHOUT_STATES)
            m = run_metrics(cols, steady_start, Ts, noisy, v not in unstable)
            for ch in CHANNELS:
                for metric, value in m[ch].items():
                    result_rows.append((name, v, ch, metric, f"{value:.17g}"))
    with open(os.path.join(d, "results.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(("scenario", "variant", "channel", "metric", "value"))
        w.writerows(result_rows)
    with open(os.path.join(d, "bench.json"), "w") as f:
        json.dump(manifest, f, indent=2)
    with open(os.path.join(d, "report.md"), "w") as f:
        f.write("# synthetic bench (plot_bench_test.py)\n")
    if not studies:
        return
    # omega0 sweep: HESO's error falls fastest with omega0; NGESO unstable at
    # the lowest omega0 (nan).
    slope = {"LESO": 1.0, "GESO": 2.0, "HESO": 3.0, "NLESO": 1.0, "NGESO": 2.0, "NHESO": 3.0}
    with open(os.path.join(d, "omega0_sweep.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(("variant", "omega0", "channel", "max_steady_error"))
        for v in ("LESO", "GESO", "HESO", "NLESO", "NGESO", "NHESO"):
            for w0 in (2.0, 5.0, 10.0, 20.0, 40.0):
                for c, ch in enumerate(CHANNELS):
                    val = STEADY[v][c] * (10.0 / w0) ** slope[v]
                    if v == "NGESO" and w0 == 2.0:
                        val = math.nan
                    w.writerow((v, f"{w0:.17g}", ch, f"{val:.17g}"))
    with open(os.path.join(d, "discretization.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(("form", "Ts", "variant", "channel", "max_steady_error"))
        for form, growth in (("current", 40.0), ("predictive", 8.0)):
            for Tsd in (0.001, 0.005, 0.01, 0.02, 0.05):
                for v in ("LESO", "GESO", "HESO"):
                    for c, ch in enumerate(CHANNELS):
                        val = STEADY[v][c] * (0.8 + growth * Tsd) * (1 + growth * Tsd) ** 2
                        w.writerow((form, f"{Tsd:.17g}", v, ch, f"{val:.17g}"))


SMALL = (("paper", ("LESO", "HESO", "NHESO"), False, {"NHESO"}),
         ("paper_noise", ("LESO", "HESO", "NHESO", "HESO[1,2]"), True, set()))
FULL_VARIANTS = ("LESO", "GESO", "HESO", "NLESO", "NGESO", "NHESO")
FULL = (("paper", FULL_VARIANTS, False, {"GESO", "NGESO"}),
        ("paper_noise", FULL_VARIANTS, True, set()),
        ("waves", FULL_VARIANTS, False, set()),
        ("wind_waves", FULL_VARIANTS, True, set()),
        ("saturated", FULL_VARIANTS, False, {"NHESO"}))


def png_size(path):
    """(width, height) of a PNG, after checking its chunk structure and CRCs."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise AssertionError(f"{path}: no PNG signature")
    pos, chunks, size = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) != crc:
            raise AssertionError(f"{path}: bad CRC in chunk {kind!r}")
        if kind == b"IHDR":
            size = struct.unpack(">II", body[:8])
        chunks.append(kind)
        pos += 12 + length
    if not chunks or chunks[0] != b"IHDR" or chunks[-1] != b"IEND" or b"IDAT" not in chunks:
        raise AssertionError(f"{path}: chunks {chunks[:3]}...{chunks[-1:]} (expected IHDR..IEND)")
    return size


class PlotBenchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.root = tempfile.mkdtemp(prefix="plot_bench_test_")
        cls.good = os.path.join(cls.root, "good")
        make_fixture(cls.good, SMALL)
        cls.good_run = cls.run_script(cls.good, "--jobs", "2")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.root, ignore_errors=True)

    @staticmethod
    def run_script(d, *flags):
        return subprocess.run([PYTHON, SCRIPT, *flags, d], capture_output=True, text=True,
                              timeout=120)

    def expected(self):
        names = [f"{fig}_{s[0]}.png" for s in SMALL for fig in FIGURES]
        names += [f"states_{s[0]}.png" for s in SMALL if s[0] not in WITHOUT_STATES]
        return names + ["omega0_sweep.png", "discretization.png"]

    def test_every_figure_is_a_nonblank_png(self):
        import matplotlib.image as mpimg
        self.assertEqual(self.good_run.returncode, 0, self.good_run.stderr)
        fig_dir = os.path.join(self.good, "figures")
        self.assertEqual(sorted(os.listdir(fig_dir)), sorted(self.expected()))
        for name in self.expected():
            path = os.path.join(fig_dir, name)
            w, h = png_size(path)
            # ~150 dpi on figures of at least 6.5 x 5 inches.
            self.assertGreaterEqual(w, 900, name)
            self.assertGreaterEqual(h, 750, name)
            rgb = (mpimg.imread(path)[::2, ::2, :3] * 255).astype(np.uint32)
            ink = np.mean(np.any(rgb < 217, axis=2))
            colours = len(np.unique((rgb[:, :, 0] << 16) | (rgb[:, :, 1] << 8) | rgb[:, :, 2]))
            # Text and axes alone ink ~1 %; curves and bars add more, and the
            # variant colours and anti-aliasing give hundreds of colours.
            self.assertGreater(ink, 0.01, f"{name}: almost blank ({ink:.3%} inked)")
            self.assertGreater(colours, 50, f"{name}: only {colours} colours")

    def test_arrays_beside_the_logs_give_the_same_figures(self):
        # usvtune bench hands the script each log's numbers as a .npy of
        # shape (columns, rows) in DIR/.figure_data/ (the CSV's doubles,
        # io/bench/bench_report_writer.h): the figures must be the CSV's
        # pixel for pixel, and the script must read the arrays (a malformed
        # one is an input error naming it).
        import matplotlib.image as mpimg
        self.assertEqual(self.good_run.returncode, 0, self.good_run.stderr)
        d = os.path.join(self.root, "arrays")
        shutil.copytree(self.good, d, ignore=shutil.ignore_patterns("figures"))
        arrays = []
        for scenario in os.listdir(os.path.join(d, "logs")):
            for name in os.listdir(os.path.join(d, "logs", scenario)):
                data = np.loadtxt(os.path.join(d, "logs", scenario, name), delimiter=",",
                                  skiprows=1, ndmin=2)
                path = os.path.join(d, ".figure_data", scenario, name[:-4] + ".npy")
                os.makedirs(os.path.dirname(path), exist_ok=True)
                np.save(path, np.ascontiguousarray(data.T))
                arrays.append(path)
        run = self.run_script(d, "--quiet")
        self.assertEqual(run.returncode, 0, run.stderr)
        for name in self.expected():
            want = mpimg.imread(os.path.join(self.good, "figures", name))
            got = mpimg.imread(os.path.join(d, "figures", name))
            np.testing.assert_array_equal(got, want, err_msg=name)
        np.save(arrays[0], np.zeros((3, 5)))
        run = self.run_script(d, "--quiet")
        self.assertEqual(run.returncode, 2, run.stderr)
        self.assertIn(arrays[0], run.stderr)
        self.assertIn("shape", run.stderr)

    def test_wait_for_go_draws_only_when_told(self):
        # How usvtune bench starts the script (apps/plot_script.h): it
        # imports, then reads one line; end of file or any other line than
        # "go" leaves DIR untouched (exit 0), "go" draws the same figures.
        import matplotlib.image as mpimg
        self.assertEqual(self.good_run.returncode, 0, self.good_run.stderr)
        d = os.path.join(self.root, "waiting")
        shutil.copytree(self.good, d, ignore=shutil.ignore_patterns("figures"))
        for line in ("", "stop\n"):
            run = subprocess.run([PYTHON, SCRIPT, "--wait-for-go", "--quiet", d], input=line,
                                 capture_output=True, text=True, timeout=120)
            self.assertEqual((run.returncode, run.stdout, run.stderr), (0, "", ""), repr(line))
            self.assertEqual(sorted(os.listdir(d)),
                             sorted(n for n in os.listdir(self.good) if n != "figures"))
        run = subprocess.run([PYTHON, SCRIPT, "--wait-for-go", "--quiet", d], input="go\n",
                             capture_output=True, text=True, timeout=120)
        self.assertEqual(run.returncode, 0, run.stderr)
        for name in self.expected():
            np.testing.assert_array_equal(mpimg.imread(os.path.join(d, "figures", name)),
                                          mpimg.imread(os.path.join(self.good, "figures", name)),
                                          err_msg=name)
        # The marker by which usvtune bench knows the script takes the flag.
        with open(SCRIPT) as f:
            self.assertIn("usvtune-plot-protocol: --wait-for-go", f.read(8192))

    def test_stdout_lists_each_written_figure(self):
        lines = self.good_run.stdout.split()
        self.assertEqual(sorted(os.path.basename(p) for p in lines), sorted(self.expected()))
        for p in lines:
            self.assertTrue(os.path.isfile(p), p)
        self.assertEqual(self.good_run.stderr, "")

    def test_quiet_prints_nothing_and_replaces_figures(self):
        d = os.path.join(self.root, "quiet")
        make_fixture(d, (("paper", ("LESO", "HESO"), False, set()),), rows=101, studies=False)
        os.makedirs(os.path.join(d, "figures"))
        stale = os.path.join(d, "figures", "stale.png")
        open(stale, "w").close()
        r = self.run_script(d, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "")
        # Without the study tables, only the per-scenario figures; the old
        # figures directory is replaced as a whole, leaving no temporaries.
        self.assertEqual(sorted(os.listdir(os.path.join(d, "figures"))),
                         sorted([f"{fig}_paper.png" for fig in FIGURES] + ["states_paper.png"]))
        self.assertEqual([n for n in os.listdir(d) if n.startswith(".")], [])
        # Made through a private temporary, the directory still gets the
        # permissions of any directory the user creates.
        umask = os.umask(0)
        os.umask(umask)
        self.assertEqual(os.stat(os.path.join(d, "figures")).st_mode & 0o777, 0o777 & ~umask)

    def malformed(self, name, edit):
        d = os.path.join(self.root, name)
        make_fixture(d, SMALL, rows=101)
        edit(d)
        os.makedirs(os.path.join(d, "figures"))
        old = os.path.join(d, "figures", "old.png")
        open(old, "w").close()
        r = self.run_script(d)
        self.assertNotEqual(r.returncode, 0)
        self.assertEqual(r.stdout, "")
        # No partial output: the previous figures stay as they were.
        self.assertEqual(os.listdir(os.path.join(d, "figures")), ["old.png"])
        self.assertEqual([n for n in os.listdir(d) if n.startswith(".")], [])
        return d, r

    def test_missing_results_csv(self):
        d, r = self.malformed("no_results", lambda d: os.remove(os.path.join(d, "results.csv")))
        self.assertEqual(r.returncode, 2)
        self.assertIn(os.path.join(d, "results.csv") + ": missing file", r.stderr)

    def test_results_missing_a_column(self):
        def drop_value(d):
            p = os.path.join(d, "results.csv")
            with open(p) as f:
                lines = [ln.rsplit(",", 1)[0] for ln in f.read().splitlines()]
            with open(p, "w") as f:
                f.write("\n".join(lines) + "\n")
        d, r = self.malformed("no_value", drop_value)
        self.assertEqual(r.returncode, 2)
        self.assertIn(os.path.join(d, "results.csv") + ': missing column "value"', r.stderr)

    def test_log_missing_a_column(self):
        def drop_f_y(d):
            p = os.path.join(d, "logs", "paper_noise", "HESO.csv")
            with open(p) as f:
                rows = [ln.split(",") for ln in f.read().splitlines()]
            k = rows[0].index("f_y")
            with open(p, "w") as f:
                f.write("\n".join(",".join(r[:k] + r[k + 1:]) for r in rows) + "\n")
        d, r = self.malformed("no_f_y", drop_f_y)
        self.assertEqual(r.returncode, 2)
        self.assertIn(os.path.join(d, "logs", "paper_noise", "HESO.csv") +
                      ': missing column "f_y"', r.stderr)

    def test_bad_number_names_line_and_column(self):
        def corrupt(d):
            p = os.path.join(d, "logs", "paper", "LESO.csv")
            with open(p) as f:
                rows = f.read().splitlines()
            cells = rows[5].split(",")
            cells[LOG_COLUMNS.index("tau_y")] = "abc"
            rows[5] = ",".join(cells)
            with open(p, "w") as f:
                f.write("\n".join(rows) + "\n")
        d, r = self.malformed("bad_cell", corrupt)
        self.assertIn(os.path.join(d, "logs", "paper", "LESO.csv") +
                      ': line 6: column "tau_y": "abc" is not a number', r.stderr)

    def test_missing_log_and_missing_stable_metric(self):
        d, r = self.malformed("no_log", lambda d: os.remove(
            os.path.join(d, "logs", "paper_noise", "HESO[1,2].csv")))
        self.assertIn(os.path.join(d, "logs", "paper_noise", "HESO[1,2].csv") +
                      ": missing run log", r.stderr)

        def drop_stable(d):
            p = os.path.join(d, "results.csv")
            with open(p) as f:
                lines = [ln for ln in f.read().splitlines()
                         if not ln.startswith("paper,LESO,y,stable,")]
            with open(p, "w") as f:
                f.write("\n".join(lines) + "\n")
        d, r = self.malformed("no_stable", drop_stable)
        self.assertIn('results.csv: scenario "paper", variant "LESO", channel y: '
                      'missing metric "stable"', r.stderr)

    def test_manifest_errors(self):
        def no_steady(d):
            p = os.path.join(d, "bench.json")
            with open(p) as f:
                doc = json.load(f)
            del doc["scenarios"][1]["steady_start"]
            with open(p, "w") as f:
                json.dump(doc, f)
        d, r = self.malformed("no_steady", no_steady)
        self.assertIn(os.path.join(d, "bench.json") + ": scenarios[1].steady_start: "
                      "expected a number of seconds, got null", r.stderr)

        def bad_channel(d):
            with open(os.path.join(d, "omega0_sweep.csv"), "a") as f:
                f.write("HESO,10,z,0.001\n")
        d, r = self.malformed("bad_channel", bad_channel)
        self.assertRegex(r.stderr, r'omega0_sweep\.csv: line \d+: channel "z" '
                                   r'\(expected x, y or psi\)')

    def test_downsampling_keeps_peaks_and_the_last_sample(self):
        sys.path.insert(0, os.path.dirname(os.path.abspath(SCRIPT)))
        import plot_bench
        rng = np.random.default_rng(3)
        t = np.linspace(0, 100, 10001)
        v = np.sin(t) + 0.1 * rng.standard_normal(len(t))
        v[4321] = 7.0   # an isolated spike (observer peaking)
        v[777] = -5.0
        ts, vs = plot_bench.minmax_downsample(t, v, buckets=500)
        self.assertLessEqual(len(vs), 2 * 500 + 1)
        self.assertEqual(vs.max(), 7.0)
        self.assertEqual(vs.min(), -5.0)
        self.assertEqual(ts[-1], t[-1])
        self.assertTrue(np.all(np.diff(ts) > 0))
        # Each kept sample is a sample of the signal at its own time.
        idx = np.searchsorted(t, ts)
        np.testing.assert_array_equal(v[idx], vs)

    def test_unstable_run_gets_no_table3_bar(self):
        sys.path.insert(0, os.path.dirname(os.path.abspath(SCRIPT)))
        import plot_bench
        scenarios, _, _ = plot_bench.read_bench(self.good)
        paper = scenarios[0]
        # The fixture's unstable NHESO reports its whole-run max |e| (metres):
        # a finite value that must not become a bar.
        self.assertGreater(paper["runs"]["NHESO"]["metrics"][("y", "max_steady_error")], 1.0)
        for ch in CHANNELS:
            bars = plot_bench.table3_bars(paper, ch)
            self.assertEqual([b[1] for b in bars], ["", "", "unstable"])
            self.assertIsNone(bars[2][0])
            for (height, _), v in zip(bars[:2], ("LESO", "HESO")):
                self.assertEqual(height, paper["runs"][v]["metrics"][(ch, "max_steady_error")])

    def test_estimate_columns_pair_each_observer_with_its_n_form(self):
        sys.path.insert(0, os.path.dirname(os.path.abspath(SCRIPT)))
        import plot_bench
        self.assertEqual(plot_bench.observer_pairs(
            ["LESO", "GESO", "HESO", "NLESO", "NGESO", "NHESO"]),
            [("LESO", "NLESO"), ("GESO", "NGESO"), ("HESO", "NHESO")])
        self.assertEqual(plot_bench.observer_pairs(["NHESO", "LESO", "HESO[1,2]", "HESO"]),
                         [("LESO",), ("HESO[1,2]",), ("HESO", "NHESO")])


class DecimationTest(unittest.TestCase):
    def test_png_holds_the_pixels_savefig_writes(self):
        # write_png stands in for savefig: the same pixels, and the alpha
        # channel dropped only when every pixel is opaque.
        sys.path.insert(0, os.path.dirname(os.path.abspath(SCRIPT)))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        import matplotlib.pyplot as plt
        import plot_bench
        d = tempfile.mkdtemp(prefix="plot_bench_png_")
        self.addCleanup(shutil.rmtree, d, True)
        t = np.linspace(0, 10, 2001)
        for transparent in (False, True):
            fig = plt.figure(figsize=(4, 3), dpi=plot_bench.DPI)
            ax = fig.add_subplot()
            ax.plot(t, np.sin(t) + 0.1 * np.random.default_rng(1).standard_normal(len(t)))
            ax.set_title(r"$\hat f_{\psi}$ against t")
            if transparent:
                fig.patch.set_alpha(0.0)
            a, b = os.path.join(d, "savefig.png"), os.path.join(d, "write_png.png")
            fig.savefig(a, dpi=plot_bench.DPI)
            plot_bench.write_png(fig, b)
            plt.close(fig)
            want, got = mpimg.imread(a), mpimg.imread(b)
            self.assertEqual(got.shape, want.shape[:2] + ((4,) if transparent else (3,)))
            if not transparent:
                np.testing.assert_array_equal(want[..., 3], 1.0)
            np.testing.assert_array_equal(got, want[..., :got.shape[2]])

    def test_decimated_curve_is_within_one_pixel_of_the_full_one(self):
        # Both curves drawn without antialiasing into the same panel at the
        # script's DPI: every pixel one of them sets must lie within one
        # pixel (8-neighbourhood) of a pixel the other sets.
        sys.path.insert(0, os.path.dirname(os.path.abspath(SCRIPT)))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import plot_bench
        rng = np.random.default_rng(5)
        t = np.linspace(0, 100, 10001)
        cases = {
            "noise band": np.sin(0.3 * t) + 0.2 * rng.standard_normal(len(t)),
            "spikes": np.where(np.arange(len(t)) % 997 == 0, 3.0, 0.01 * np.sin(40 * t)),
            "chirp": np.sin(0.02 * t * t),
        }

        def draw(ax_rect, width_in, series):
            fig = plt.figure(figsize=(width_in, 3), dpi=plot_bench.DPI)
            ax = fig.add_axes(ax_rect)
            ax.set_axis_off()
            ax.set_xlim(t[0], t[-1])
            ax.set_ylim(-4, 4)
            buckets = plot_bench.panel_buckets(ax)
            ax.plot(*series(ax, buckets), color="black", linewidth=1.0, antialiased=False)
            fig.canvas.draw()
            img = np.asarray(fig.canvas.buffer_rgba())[:, :, 0] < 128
            plt.close(fig)
            return img, buckets

        def near(a, b):
            grown = b.copy()
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    grown |= np.roll(np.roll(b, dy, axis=0), dx, axis=1)
            return np.all(grown[a])

        for width_in, rect in ((16, [0.05, 0.1, 0.9, 0.8]), (5, [0.1, 0.1, 0.3, 0.8])):
            for name, v in cases.items():
                full, _ = draw(rect, width_in, lambda ax, b: (t, v))
                dec, buckets = draw(rect, width_in,
                                    lambda ax, b: plot_bench.minmax_downsample(t, v, b))
                self.assertLess(buckets, len(t), name)  # it does decimate
                self.assertTrue(near(full, dec), f"{name}, {width_in} in: full not covered")
                self.assertTrue(near(dec, full), f"{name}, {width_in} in: extra pixels")


class FigureContentTest(unittest.TestCase):
    """What the figures draw, checked on the matplotlib objects."""

    @classmethod
    def setUpClass(cls):
        sys.path.insert(0, os.path.dirname(os.path.abspath(SCRIPT)))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import plot_bench
        cls.pb, cls.plt = plot_bench, plt
        cls.root = tempfile.mkdtemp(prefix="plot_bench_content_")
        make_fixture(cls.root, SMALL, rows=201)
        cls.scenarios, cls.sweep, cls.disc = plot_bench.read_bench(cls.root)
        names = [v for s in cls.scenarios for v in s["variants"]]
        cls.styles = plot_bench.Styles(list(dict.fromkeys(names)))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.root, ignore_errors=True)

    def on_reference(self, s):
        """s with every run moved onto its reference but for a 1 mm ripple,
        as the bench's paper scenario (started on the reference)."""
        import copy
        s = copy.deepcopy(s)
        for run in s["runs"].values():
            log = run["log"]
            log["x"] = log["xd"] - 1e-3 * np.sin(log["t"])
            log["y"] = log["yd"] - 1e-3 * np.cos(log["t"])
        return s

    def test_overlapping_paths_get_the_distance_panel(self):
        paper = self.scenarios[0]
        self.assertFalse(self.pb.paths_overlap(paper))  # the 10 m offset start
        self.assertFalse(self.pb.channel_overlaps(paper, "y"))
        fig = self.pb.figure_xy(self.plt, paper, self.styles)
        self.assertEqual(len(fig.axes), 1)
        self.plt.close(fig)
        onref = self.on_reference(paper)
        self.assertTrue(self.pb.paths_overlap(onref))
        fig = self.pb.figure_xy(self.plt, onref, self.styles)
        self.assertEqual(len(fig.axes), 2)
        # One distance trace per run, on a log axis, each run's own values.
        dist = fig.axes[1]
        self.assertEqual(dist.get_yscale(), "log")
        self.assertEqual(len(dist.get_lines()) - 1, len(onref["runs"]))  # + the unstable x
        self.plt.close(fig)

    def test_overlapping_channels_are_drawn_as_differences(self):
        onref = self.on_reference(self.scenarios[0])
        fig = self.pb.figure_positions(self.plt, onref, self.styles)
        ax_x, ax_y, _ = fig.axes
        self.assertIn("x_d", ax_x.get_ylabel())
        self.assertIn("y_d", ax_y.get_ylabel())
        # The stable runs' curves are the 1 mm ripple, not x itself.
        for line in ax_x.get_lines()[:2]:
            self.assertLess(np.max(np.abs(line.get_ydata())), 2e-3)
        self.plt.close(fig)
        fig = self.pb.figure_positions(self.plt, self.scenarios[0], self.styles)
        self.assertNotIn("y_d", fig.axes[1].get_ylabel())  # 10 m off: y as it is
        self.plt.close(fig)

    def test_states_figure_draws_the_estimation_errors(self):
        paper = self.scenarios[0]
        self.assertTrue(self.pb.has_state_estimates(paper))
        self.assertFalse(self.pb.has_state_estimates(self.scenarios[1]))
        fig = self.pb.figure_states(self.plt, paper, self.styles)
        self.assertEqual(len(fig.axes), 6)
        leso = paper["runs"]["LESO"]["log"]

        def drawn(ax):
            lines = [ln for ln in ax.get_lines() if ln.get_color() == self.styles.color["LESO"]]
            self.assertEqual(len(lines), 1)
            self.assertEqual(ax.get_yscale(), "log")
            return lines[0]
        # Row x, left: |p-hat - p| of every run, as the fixture made it.
        _, env = self.pb.bucket_max(leso["t"], leso["phat_x"] - leso["x"], 400)
        np.testing.assert_allclose(drawn(fig.axes[0]).get_ydata(), env)
        # Row psi, right: |v-hat - r|; row y, right: against the earth-frame
        # velocity sin(psi) u + cos(psi) v.
        _, env = self.pb.bucket_max(leso["t"], leso["vhat_n"] - leso["r"], 400)
        np.testing.assert_allclose(drawn(fig.axes[5]).get_ydata(), env)
        vy = np.sin(leso["psi"]) * leso["u"] + np.cos(leso["psi"]) * leso["v"]
        _, env = self.pb.bucket_max(leso["t"], leso["vhat_y"] - vy, 400)
        np.testing.assert_allclose(drawn(fig.axes[3]).get_ydata(), env)
        self.plt.close(fig)

    def test_discretization_form_is_a_marker_and_dashes_mean_n_variants(self):
        disc = [dict(r) for r in self.disc]
        disc += [dict(r, variant="NHESO") for r in self.disc if r["variant"] == "HESO"]
        fig = self.pb.figure_discretization(self.plt, disc, self.styles)
        for ax in fig.axes[:3]:
            for line in ax.get_lines():
                if line.get_linestyle() == "None":
                    continue  # the x of an undefined value
                dashed = line.get_linestyle() == "--"
                n_variant = line.get_color() == self.styles.color["NHESO"]
                self.assertEqual(dashed, n_variant)
            markers = {ln.get_marker() for ln in ax.get_lines() if ln.get_linestyle() != "None"}
            self.assertEqual(markers, {"o", "^"})  # current, predictive
        self.plt.close(fig)

    def test_true_f_is_drawn_over_noisy_estimates(self):
        for s in self.scenarios:
            fig = self.pb.figure_estimates(self.plt, s, self.styles)
            ax = fig.axes[0]
            true_f = [ln for ln in ax.get_lines() if ln.get_color() == "black"]
            est = [ln for ln in ax.get_lines() if ln.get_color() != "black"]
            self.assertEqual(len(true_f), 1)
            top = max(ln.get_zorder() for ln in est)
            if s["noisy"]:
                self.assertGreater(true_f[0].get_zorder(), top, s["name"])
            else:
                self.assertLess(true_f[0].get_zorder(), top, s["name"])
            self.plt.close(fig)


def main(argv):
    global SCRIPT
    if len(argv) >= 2 and argv[0] == "--make-fixture":
        rows = int(argv[argv.index("--rows") + 1]) if "--rows" in argv else (
            10001 if "--full" in argv else 401)
        make_fixture(argv[1], FULL if "--full" in argv else SMALL, rows=rows)
        return 0
    if argv and not argv[0].startswith("-"):
        SCRIPT = os.path.abspath(argv.pop(0))
    prog = unittest.main(argv=[sys.argv[0]] + argv, exit=False)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
