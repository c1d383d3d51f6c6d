"""usvtune.verify against `usvtune verify --out` (issue 14)."""
import json

import pytest
import usvtune
from conftest import run_cli


def test_same_json_as_the_cli(source_dir, tmp_path):
    config = str(source_dir / "configs" / "verify_paper.json")
    out = tmp_path / "verify"
    run_cli("verify", "-q", "-c", config, "--samples", "6", "--no-plots", "--out", str(out))
    result = usvtune.verify(config, samples=6)
    assert result == json.loads((out / "verify.json").read_text())
    assert len(result["runs"]) == 6
    # The thread count changes nothing.
    assert usvtune.verify(config, samples=6, threads=1) == result


def test_tuned_gains_and_variant_as_the_cli(source_dir, tuned_file, tmp_path):
    config = str(source_dir / "configs" / "verify_paper.json")
    out = tmp_path / "verify"
    run_cli("verify", "-q", "-c", config, "--gains", tuned_file, "--variant", "LESO",
            "--samples", "3", "--no-plots", "--out", str(out))
    result = usvtune.verify(config, tuned_file, "LESO", 3)
    assert result == json.loads((out / "verify.json").read_text())


def test_bad_config_raises_config_error_naming_the_path(source_dir):
    config = source_dir / "configs" / "verify_paper.json"
    document = json.loads(config.read_text())
    document["uncertainty"]["samples"] = 0
    with pytest.raises(usvtune.ConfigError, match=r"<dict>: uncertainty\.samples") as e:
        usvtune.verify(document)
    assert isinstance(e.value, ValueError)
    with pytest.raises(usvtune.ConfigError, match=r"--variant: \"XESO\" is not one of LESO"):
        usvtune.verify(str(config), variant="XESO", samples=2)
    with pytest.raises(usvtune.ConfigError, match=r"no_such\.json"):
        usvtune.verify(str(config), gains=str(source_dir / "no_such.json"), samples=2)
