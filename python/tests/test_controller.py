"""usvtune.Controller: the runtime controller reproduces what simulate ran (SPEC §14)."""
import numpy as np
import pytest
import usvtune
from conftest import run_cli

VARIANTS = ["LESO", "GESO", "HESO", "NLESO", "NGESO", "NHESO"]


@pytest.mark.parametrize("variant", VARIANTS)
def test_steps_reproduce_the_simulated_tau(variant, source_dir):
    config = str(source_dir / "configs" / "paper.json")
    sets = {"controller.observer": variant, "sim.T": 10}
    run = usvtune.simulate(config, set=sets)
    controller = usvtune.Controller(config, set=sets)
    assert controller.Ts == run.summary["Ts"]
    tau = np.array([controller.step_at(t, [x, y, psi]) for t, x, y, psi in
                    zip(run.t, run.x_meas, run.y_meas, run.psi_meas)])
    logged = np.column_stack([run.tau_x, run.tau_y, run.tau_n])
    # The same runtime code on the same doubles: equal up to the last bits
    # (1e-12 relative to the largest command).
    scale = max(1.0, np.abs(logged).max())
    np.testing.assert_allclose(tau, logged, rtol=0, atol=1e-12 * scale)


def test_step_with_explicit_reference_and_reset(source_dir):
    config = str(source_dir / "configs" / "paper.json")
    c = usvtune.Controller(config)
    y = [0.5, -0.2, 0.1]
    first = c.step(y, [0, 0, 0], [0, 0, 0], [0, 0, 0])
    assert first.shape == (3,)
    c.step(y, [1, 1, 0], [0, 0, 0], [0, 0, 0])
    assert c.disturbance.shape == (3,)
    c.reset()
    np.testing.assert_array_equal(c.step(y, [0, 0, 0], [0, 0, 0], [0, 0, 0]), first)


def test_open_loop_config_is_refused(source_dir):
    with pytest.raises(usvtune.ConfigError, match="ADRC"):
        usvtune.Controller(str(source_dir / "configs" / "paper.json"),
                           set={"controller": {"type": "open_loop",
                                               "excitation": {"type": "chirp"}}})


def test_exported_controller_file_steps_as_the_config(source_dir, tmp_path):
    config = str(source_dir / "configs" / "paper.json")
    exported = tmp_path / "controller.json"
    run_cli("export", "-q", "--config", config, "--format", "json", "--out", str(exported))
    a, b = usvtune.Controller(config), usvtune.Controller.from_file(str(exported))
    for k in range(50):
        y = [0.01 * k, -0.02 * k, 0.001 * k]
        r, rd, rdd = [0.1 * k, 0.0, 0.05], [0.1, 0.0, 0.0], [0.0, 0.0, 0.0]
        # The export writes each parameter as its shortest round-trip decimal.
        np.testing.assert_array_equal(a.step(y, r, rd, rdd), b.step(y, r, rd, rdd))
