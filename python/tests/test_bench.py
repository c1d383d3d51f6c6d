"""usvtune.bench against `usvtune bench --out` (issue 14)."""
import json
import math

import pytest
import usvtune
from conftest import read_csv, run_cli


def tiny_bench(source_dir):
    """Two short scenarios, three variants, an omega0 sweep: well under a second."""
    return {
        "base": str(source_dir / "configs" / "paper.json"),
        "variants": ["LESO", "HESO", "PID"],
        "logs": "none",
        "scenarios": [{"name": "calm", "config": {"sim": {"T": 5}}},
                      {"name": "noisy", "config": {"sim": {"T": 5},
                                                   "noise": {"std": [0.01, 0.01, 0.001],
                                                             "seed": 3}}}],
        "studies": {"omega0_sweep": {"scenario": "calm", "omega0": [5, 10]}},
    }


def without_timing(manifest):
    del manifest["timing"]  # wall times
    return manifest


def test_same_bench_json_and_results_as_the_cli(source_dir, tmp_path):
    config = tmp_path / "bench.json"
    config.write_text(json.dumps(tiny_bench(source_dir)))
    run_cli("bench", "-q", "--no-plots", "-c", str(config), "--set", "scenarios.1.config.sim.T=4",
            "--out", str(tmp_path / "out"))
    bench = usvtune.bench(str(config), set=["scenarios.1.config.sim.T=4"], threads=2)
    results = bench.pop("results")
    assert bench["timing"]["threads"] == 2
    cli = json.loads((tmp_path / "out" / "bench.json").read_text())
    assert without_timing(bench) == without_timing(cli)
    assert bench["scenarios"][1]["T"] == 4.0

    # results.csv, number for number (the CLI writes the shortest decimal).
    with open(tmp_path / "out" / "results.csv") as f:
        next(f)
        rows = [line.strip().split(",") for line in f if line.strip()]
    assert len(rows) == 2 * 3 * 3 * (len(bench["metrics"]) + 1)
    for scenario, variant, channel, metric, value in rows:
        ours = results[scenario][variant][channel][metric]
        if metric == "stable":
            assert ours is (value == "1")
        elif value == "nan":
            assert ours is None
        else:
            assert ours == float(value)
    assert set(results) == {"calm", "noisy"}


def test_dict_config_and_thread_count_give_the_same_numbers(source_dir):
    one = usvtune.bench(tiny_bench(source_dir), threads=1)
    two = usvtune.bench(json.dumps(tiny_bench(source_dir)), threads=2)
    assert one["results"] == two["results"]
    assert one["config"] == "<dict>" and two["config"] == "<string>"
    leso = one["results"]["calm"]["LESO"]["x"]
    assert leso["stable"] is True and math.isfinite(leso["max_steady_error"])


def test_gains_from_a_tune_result(source_dir):
    config = tiny_bench(source_dir)
    config["variants"] = ["LESO"]
    del config["studies"]
    gains = {"variants": [{"observer": "LESO",
                           "gains": {"omega0": [8, 8, 8], "omegac": [1.5, 1.5, 1.5]}}]}
    shared = usvtune.bench(config)["results"]["calm"]["LESO"]["x"]["max_steady_error"]
    tuned = usvtune.bench(config, gains=gains)
    assert tuned["gains"] == "<dict>"  # where the gains came from, as the CLI's --gains path
    assert tuned["results"]["calm"]["LESO"]["x"]["max_steady_error"] != shared


def test_bad_config_raises_config_error_naming_the_path(source_dir, tmp_path):
    config = tiny_bench(source_dir)
    config["variants"] = ["XESO"]
    bad = tmp_path / "bad_bench.json"
    bad.write_text(json.dumps(config))
    with pytest.raises(usvtune.ConfigError,
                       match=r'bad_bench\.json: variants\[0\]: "XESO" is not one of .*did you mean "LESO"'):
        usvtune.bench(str(bad))
    with pytest.raises(usvtune.ConfigError, match="scenarios"):
        usvtune.bench(str(source_dir / "configs" / "bench_paper.json"), set="scenarios=[]")
