"""usvtune.identify against `usvtune identify --out` (issue 14)."""
import json

import pytest
import usvtune
from conftest import run_cli


def without_time(hull):
    # Wall times, the only numbers that may differ.
    del hull["solver"]["time_s"], hull["solver"]["solver_time_s"]
    return hull


@pytest.fixture
def shipped(source_dir):
    return (str(source_dir / "configs" / "logs" / "twin_thruster_10hz.csv"),
            str(source_dir / "configs" / "identify_twin_thruster.json"))


def test_same_hull_json_as_the_cli(shipped, tmp_path):
    log, config = shipped
    out = tmp_path / "hull.json"
    run_cli("identify", "-q", "-l", log, "-c", config, "--out", str(out))
    hull = usvtune.identify(log, config)
    # Same doubles: the CLI's text read back, compared exactly.
    assert without_time(hull) == without_time(json.loads(out.read_text()))
    assert hull["logs"] == [log]
    assert set(hull["params"]) == {"m11", "m22", "m33", "Xu", "Yv", "Nr", "Xuu", "Yvv", "Nrr"}


def test_config_as_a_dict_and_sets_as_for_the_cli(shipped, tmp_path):
    log, config = shipped
    out = tmp_path / "hull.json"
    run_cli("identify", "-q", "-l", log, "-l", log, "-c", config, "--set", "holdout=0.3", "--out",
            str(out))
    with open(config) as f:
        as_dict = json.load(f)
    hull = usvtune.identify([log, log], as_dict, set={"holdout": 0.3})
    cli = json.loads(out.read_text())
    assert without_time(hull) == without_time(cli)
    assert hull["config"]["holdout"] == 0.3


def test_bad_config_raises_config_error_naming_the_path(shipped, tmp_path):
    log, _ = shipped
    bad = tmp_path / "bad.json"
    bad.write_text('{"holdout": 0.95}')
    with pytest.raises(usvtune.ConfigError, match=r"bad\.json: holdout: 0\.95 must be in \[0, 0\.9\]"):
        usvtune.identify(log, str(bad))
    with pytest.raises(usvtune.ConfigError, match="did you mean"):
        usvtune.identify(log, {"segment_lenght": 5})


def test_bad_log_raises_config_error_naming_file_and_line(shipped):
    log, config = shipped
    with pytest.raises(usvtune.ConfigError, match=r'twin_thruster_10hz\.csv:1: missing column "x_m"'):
        usvtune.identify(log, config, set="columns.x=x_m")


def test_undetermined_fit_raises_with_the_table(source_dir, tmp_path):
    # A vessel at rest, no force: nothing determines θ (the CLI exits 3).
    rest = tmp_path / "rest.csv"
    rest.write_text("t,x,y,psi,u,v,r,F_l,F_r\n" +
                    "".join(f"{i / 10},0,0,0,0,0,0,0,0\n" for i in range(200)))
    with pytest.raises(usvtune.IdentificationFailed, match="do not determine m11") as e:
        usvtune.identify(rest, str(source_dir / "configs" / "identify_twin_thruster.json"))
    assert isinstance(e.value, RuntimeError)
    assert "undetermined" in e.value.table
