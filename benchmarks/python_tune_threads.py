#!/usr/bin/env python3
"""Throughput of usvtune.tune from one Python thread against two concurrent ones (the GIL is
released during the search), measured in this one run, alternating.

    PYTHONPATH=build/python python3 benchmarks/python_tune_threads.py [ROUNDS]

Each tune is LESO on configs/tune_paper.json with a fixed budget (sim.T = 20, 150 global +
50 local evaluations), so both cases do the same work per tune. Prints the medians of the
evaluations per second and their ratio (two threads / one; 2 on two idle cores)."""
import os
import statistics
import sys
import threading
import time

import usvtune

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "configs",
                      "tune_paper.json")
SETS = {"sim.T": 20, "tune.global.evaluations": 150, "tune.local.evaluations": 50}


def tune():
    return usvtune.tune(CONFIG, "LESO", set=SETS)["variants"][0]["evaluations"]


def rate(threads):
    evaluations = [0] * threads

    def work(i):
        evaluations[i] = tune()

    pool = [threading.Thread(target=work, args=(i,)) for i in range(threads)]
    t0 = time.perf_counter()
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    return sum(evaluations) / (time.perf_counter() - t0)


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    one, two = [], []
    for _ in range(rounds):
        one.append(rate(1))
        two.append(rate(2))
    a, b = statistics.median(one), statistics.median(two)
    print(f"load average: {os.getloadavg()}, cpus: {os.cpu_count()}")
    print(f"1 thread:  median {a:.0f} evaluations/s {[round(x) for x in one]}")
    print(f"2 threads: median {b:.0f} evaluations/s {[round(x) for x in two]}")
    print(f"ratio 2/1: {b / a:.2f}")


if __name__ == "__main__":
    main()
