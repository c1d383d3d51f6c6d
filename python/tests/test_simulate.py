"""usvtune.simulate against `usvtune simulate --out --summary` (issue 14)."""
import json

import numpy as np
import pytest
import usvtune
from conftest import read_csv, run_cli

VARIANTS = ["LESO", "GESO", "HESO", "NLESO", "NGESO", "NHESO"]


@pytest.mark.parametrize("variant", VARIANTS)
def test_same_doubles_as_the_cli_csv(variant, source_dir, tmp_path):
    config = str(source_dir / "configs" / "paper.json")
    out, summary = tmp_path / "log.csv", tmp_path / "summary.json"
    run_cli("simulate", "-q", "-c", config, "--set", f"controller.observer={variant}",
            "--out", str(out), "--summary", str(summary))
    run = usvtune.simulate(config, set=[f"controller.observer={variant}"])
    cli = read_csv(out)
    assert list(cli) == list(run.columns)
    assert len(run) == len(cli["t"])
    for name in run.columns:
        # Exact: the CSV holds the shortest round-trip decimal of each double.
        assert getattr(run, name).tolist() == cli[name], name
    assert run.summary == json.loads(summary.read_text())


def test_dict_and_json_string_configs_equal_the_file(source_dir):
    path = source_dir / "configs" / "paper.json"
    text = path.read_text()
    overrides = {"sim.T": 2}
    from_file = usvtune.simulate(str(path), set=overrides)
    for config in (text, json.loads(text), path):
        run = usvtune.simulate(config, set=overrides)
        assert run.x.tolist() == from_file.x.tolist()
        assert run.summary["channels"] == from_file.summary["channels"]


def test_columns_are_read_only_views_that_outlive_the_call(source_dir):
    x = usvtune.simulate(str(source_dir / "configs" / "paper.json"), set="sim.T=1").x
    assert not x.flags.writeable
    assert x.base is not None  # a view of the Run's buffer, not a copy
    assert x.shape == (101,)  # T / Ts + 1 rows
    assert np.all(np.isfinite(x))


def test_bad_config_raises_config_error_naming_the_path(source_dir):
    config = str(source_dir / "configs" / "paper.json")
    with pytest.raises(usvtune.ConfigError, match=r"paper\.json: controller\.omega0") as e:
        usvtune.simulate(config, set={"controller.omega0": -3})
    assert isinstance(e.value, ValueError)
    document = json.loads((source_dir / "configs" / "paper.json").read_text())
    document["controller"]["observr"] = "GESO"
    with pytest.raises(usvtune.ConfigError,
                       match=r'<dict>: unknown key "observr" in controller; did you mean "observer"'):
        usvtune.simulate(document)
    with pytest.raises(usvtune.ConfigError, match=r"no_such\.json"):
        usvtune.simulate(source_dir / "no_such.json")
    with pytest.raises(TypeError):
        usvtune.simulate(42)
