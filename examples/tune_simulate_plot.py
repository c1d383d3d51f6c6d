#!/usr/bin/env python3
"""Tune one observer on a short paper scenario, simulate the tuned config and plot the
track and the commands (matplotlib, Agg backend: a PNG file, no display).

    PYTHONPATH=build/python python3 examples/tune_simulate_plot.py [OUT_DIR]

Writes OUT_DIR/tuned_track.png (default: a new temporary directory) and prints the tuned
gains and the run's rms errors. Run by ctest (python_example_tune_simulate_plot)."""
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import usvtune  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "configs", "tune_paper.json")


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="usvtune_")
    # A tiny search (a few dozen simulations of 20 s), for the example to be quick.
    small = {"sim.T": 20, "tune.global.evaluations": 20, "tune.local.evaluations": 10}
    results = usvtune.tune(CONFIG, ["HESO"], set=small)
    heso = results["variants"][0]
    print("tuned HESO: omega0 =", heso["gains"]["omega0"], "omegac =", heso["gains"]["omegac"],
          "cost =", heso["cost"])

    run = usvtune.simulate(results["best_config"])
    for name, channel in run.summary["channels"].items():
        print(f"rms error {name}: {channel['rms_error']:.4g}")

    fig, (track, tau) = plt.subplots(1, 2, figsize=(10, 4))
    track.plot(run.yd, run.xd, "k--", label="reference")
    track.plot(run.y, run.x, label="tuned HESO")
    track.set_xlabel("y [m]")
    track.set_ylabel("x [m]")
    track.legend()
    for name, unit in (("tau_x", "N"), ("tau_y", "N"), ("tau_n", "N m")):
        tau.plot(run.t, getattr(run, name), label=f"{name} [{unit}]")
    tau.set_xlabel("t [s]")
    tau.legend()
    path = os.path.join(out_dir, "tuned_track.png")
    fig.tight_layout()
    fig.savefig(path)
    print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
