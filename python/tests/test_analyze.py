"""usvtune.analyze against `usvtune analyze --out` (issue 14)."""
import json

import pytest
import usvtune
from conftest import run_cli


def cli_analysis(tmp_path, *args):
    out = tmp_path / "analysis"
    run_cli("analyze", "-q", *args, "--out", str(out))
    return json.loads((out / "analysis.json").read_text())


def test_same_json_as_the_cli(source_dir, tmp_path):
    for name in ("paper.json", "pid_paper.json"):
        config = str(source_dir / "configs" / name)
        result = usvtune.analyze(config)
        assert result == cli_analysis(tmp_path, "-c", config)
        assert result["gains"] is None
        assert len(result["variants"]) == 1


def test_tuned_gains_as_the_cli(source_dir, tuned_file, tmp_path):
    config = str(source_dir / "configs" / "tune_paper.json")
    every = usvtune.analyze(config, tuned_file)
    assert every == cli_analysis(tmp_path, "-c", config, "--gains", tuned_file)
    assert [v["observer"] for v in every["variants"]] == ["LESO", "GESO"]
    one = usvtune.analyze(config, tuned_file, "GESO")
    assert one == cli_analysis(tmp_path, "-c", config, "--gains", tuned_file, "--variant", "GESO")
    assert one["variants"] == every["variants"][1:]


def test_bad_config_raises_config_error_naming_the_path(source_dir, tuned_file):
    document = json.loads((source_dir / "configs" / "paper.json").read_text())
    document["controller"]["omega0"] = -3
    with pytest.raises(usvtune.ConfigError, match=r"<dict>: controller\.omega0"):
        usvtune.analyze(document)
    config = str(source_dir / "configs" / "paper.json")
    with pytest.raises(usvtune.ConfigError, match=r"tuned\.json: variants: holds no HESO"):
        usvtune.analyze(config, tuned_file, "HESO")
    with pytest.raises(usvtune.ConfigError, match=r"--variant LESO: selects a variant"):
        usvtune.analyze(config, variant="LESO")
