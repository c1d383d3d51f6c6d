"""Shared fixtures of the usvtune module tests (run by ctest, python/CMakeLists.txt):
the built module is on PYTHONPATH, the CLI at $USVTUNE_CLI, the source tree at
$USVTUNE_SOURCE_DIR."""
import json
import os
import pathlib
import subprocess

import pytest
import usvtune

SOURCE_DIR = pathlib.Path(os.environ.get("USVTUNE_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("USVTUNE_CLI")


@pytest.fixture
def source_dir():
    return SOURCE_DIR


def run_cli(*args, cwd=None):
    """Runs the usvtune CLI; skips when the build has none (USVTUNE_BUILD_APPS=OFF)."""
    if not CLI:
        pytest.skip("USVTUNE_CLI not set: no command-line tool to compare with")
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True, cwd=cwd)


def read_csv(path):
    """{column: [float, ...]} of a CSV written by the CLI, each number read with float()
    (the CLI writes the shortest decimal that reads back to the same double)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(v) for v in line.split(",")] for line in f if line.strip()]
    return {name: [row[i] for row in rows] for i, name in enumerate(header)}


@pytest.fixture(scope="session")
def tuned_file(tmp_path_factory):
    """A `usvtune tune --out` results file of LESO and GESO from a few evaluations of a short
    run (the module's own tune, which equals the CLI's: test_tune.py)."""
    results = usvtune.tune(str(SOURCE_DIR / "configs" / "tune_paper.json"), "LESO,GESO",
                           set=["sim.T=5", "tune.global.evaluations=8",
                                "tune.local.evaluations=4"])
    path = tmp_path_factory.mktemp("tuned") / "tuned.json"
    path.write_text(json.dumps(results, indent=2))
    return str(path)
