#!/usr/bin/env python3
"""Overhead of a Python usvtune.simulate call over the same C++ work, on configs/paper.json
(100 s at Ts = 0.01: 10001 rows), both measured in this one run, alternating.

    PYTHONPATH=build/python python3 benchmarks/python_simulate_overhead.py \
        build/benchmarks/simulate_log_benchmark [ROUNDS]

The C++ side is simulate_log_benchmark (config read, run with metrics and in-memory log,
summary JSON); the Python side the call usvtune.simulate(paper.json); each side the mean over >= 0.5 s of calls,
then the median over the rounds. Prints the medians
and their ratio (benchmarks/RESULTS.md)."""
import json
import os
import statistics
import subprocess
import sys
import time

import usvtune

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "configs", "paper.json")


def cxx_ms(binary):
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_min_time=0.5"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["benchmarks"][0]["real_time"]


def python_ms(min_time=0.5):
    """Mean of as many calls as fit in min_time seconds: what --benchmark_min_time measures."""
    calls, t0 = 0, time.perf_counter()
    while True:
        usvtune.simulate(CONFIG)
        calls += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= min_time:
            return elapsed / calls * 1e3


def main():
    binary = sys.argv[1]
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    cxx, py = [], []
    for _ in range(rounds):
        cxx.append(cxx_ms(binary))
        py.append(python_ms())
    c, p = statistics.median(cxx), statistics.median(py)
    print(f"load average: {os.getloadavg()}")
    print(f"C++ (simulate_log_benchmark): median {c:.2f} ms over {rounds} rounds {cxx}")
    print(f"Python usvtune.simulate:      median {p:.2f} ms over {rounds} rounds {py}")
    print(f"overhead: {100 * (p / c - 1):+.1f} % (ratio python/C++ {p / c:.3f})")


if __name__ == "__main__":
    main()
