"""usvtune.export against `usvtune export --out` (issue 14)."""
import json

import pytest
import usvtune
from conftest import run_cli

FORMATS = ["json", "c-header", "ros2-yaml", "matlab"]


def cli_export(tmp_path, fmt, *args):
    out = tmp_path / ("controller." + fmt)
    run_cli("export", "-q", "--format", fmt, *args, "--out", str(out))
    return out.read_text()


def test_config_in_every_format_as_the_cli(source_dir, tmp_path):
    config = str(source_dir / "configs" / "paper.json")
    for fmt in FORMATS:
        assert usvtune.export(config, fmt) == cli_export(tmp_path, fmt, "-c", config)
    sets = ["controller.observer_form=predictive"]
    assert usvtune.export(config, set=sets) == cli_export(tmp_path, "json", "-c", config,
                                                          "--set", sets[0])
    assert json.loads(usvtune.export(config))["kind"] == "usvtune.controller"


def test_tuned_gains_as_the_cli(source_dir, tuned_file, tmp_path):
    assert usvtune.export(tuned_file) == cli_export(tmp_path, "json", "--gains", tuned_file)
    assert (usvtune.export(tuned_file, "matlab", "GESO") ==
            cli_export(tmp_path, "matlab", "--gains", tuned_file, "--variant", "GESO"))
    config = str(source_dir / "configs" / "paper.json")
    assert (usvtune.export(tuned_file, "ros2-yaml", "LESO", config=config, node_name="boat") ==
            cli_export(tmp_path, "ros2-yaml", "--gains", tuned_file, "--variant", "LESO",
                       "-c", config, "--node-name", "boat"))


def test_bad_input_raises_config_error_naming_it(source_dir, tuned_file):
    config = str(source_dir / "configs" / "paper.json")
    with pytest.raises(usvtune.ConfigError, match=r"--format xml: unknown format"):
        usvtune.export(config, "xml")
    with pytest.raises(usvtune.ConfigError, match=r"paper\.json: controller\.omega0"):
        usvtune.export(config, set={"controller.omega0": -3})
    with pytest.raises(usvtune.ConfigError, match=r"tuned\.json: variants: holds no HESO"):
        usvtune.export(tuned_file, variant="HESO")
    with pytest.raises(usvtune.ConfigError, match=r"no_such\.json"):
        usvtune.export(str(source_dir / "no_such.json"))
    with pytest.raises(TypeError):
        usvtune.export({"sim": {}})
