"""usvtune.tune against `usvtune tune --out`, Ctrl-C and the GIL (issue 14)."""
import _thread
import json
import math
import threading
import time

import pytest
import usvtune
from conftest import run_cli

# A few evaluations of a short run: seconds, not minutes.
SMALL = ["sim.T=5", "tune.global.evaluations=12", "tune.local.evaluations=6"]
# A search that only a stop ends: a huge budget under a wall-clock limit.
LONG = ["sim.T=5", "tune.global.evaluations=1000000", "tune.local.evaluations=0"]


def without_timings(results):
    for v in results["variants"]:
        del v["wall_time_s"]
    return results


def test_same_json_as_the_cli(source_dir, tmp_path):
    config = str(source_dir / "configs" / "tune_paper.json")
    out = tmp_path / "tuned.json"
    args = [a for s in SMALL for a in ("--set", s)]
    run_cli("tune", "-q", "-c", config, "--variants", "LESO,PID", *args, "--out", str(out))
    results = usvtune.tune(config, ["LESO", "PID"], set=SMALL)
    assert without_timings(results) == without_timings(json.loads(out.read_text()))
    assert results["interrupted"] is False
    assert [v["observer"] for v in results["variants"]] == ["LESO", "PID"]
    # best_config runs as is.
    run = usvtune.simulate(results["best_config"])
    assert run.summary["stable"]


def test_keyboard_interrupt_keeps_the_best_point(source_dir):
    config = str(source_dir / "configs" / "tune_paper.json")
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(usvtune.TuneInterrupted) as e:
            usvtune.tune(config, "HESO,LESO", set=LONG, max_time=60)
    finally:
        timer.cancel()
    assert isinstance(e.value, KeyboardInterrupt)
    result = e.value.result
    assert result["interrupted"] is True
    # The list ends with the variant being tuned, at its best point so far.
    assert [v["observer"] for v in result["variants"]] == ["HESO"]
    heso = result["variants"][0]
    assert 1 <= heso["evaluations"] < 1000000
    assert math.isfinite(heso["cost"])
    assert result["best"]["observer"] == "HESO"


def test_another_thread_runs_during_the_search(source_dir):
    # The progress callback (list.append, C code: no GIL hand-over of its
    # own) records the search's polls; the other thread's entries can only
    # fall between two of them if the search ran without the GIL.
    config = str(source_dir / "configs" / "tune_paper.json")
    events, done = [], threading.Event()

    def other():
        while not done.is_set():
            events.append("other")
            time.sleep(0.0005)  # a bounded list; sleeping also hands the GIL over

    thread = threading.Thread(target=other)
    thread.start()
    try:
        usvtune.tune(config, "LESO", set=LONG, max_time=1.0, progress=events.append)
    finally:
        done.set()
        thread.join()
    polls = [i for i, e in enumerate(events) if isinstance(e, dict)]
    assert len(polls) >= 2
    assert "other" in events[polls[0]:polls[-1]]
    assert {e["variant"] for e in events if isinstance(e, dict)} == {"LESO"}


def test_progress_exception_stops_and_propagates(source_dir):
    def fail(_):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        usvtune.tune(str(source_dir / "configs" / "tune_paper.json"), "LESO", set=LONG,
                     max_time=30, progress=fail)


def test_bad_variant_raises_config_error(source_dir):
    with pytest.raises(usvtune.ConfigError, match="XESO"):
        usvtune.tune(str(source_dir / "configs" / "tune_paper.json"), "XESO", set=SMALL)
