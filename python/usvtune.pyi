# Type stubs of the usvtune extension module (python/*.cc); docs/python.md.
# Units are SI: m, s, rad, N, N m.
import os
from typing import Any, Callable, Mapping, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

Config = Union[str, os.PathLike[str], Mapping[str, Any]]
"""A path to a JSON config, a JSON string, or a dict (docs/config_reference.md)."""
Sets = Union[None, str, Sequence[str], Mapping[str, Any]]
"""--set overrides: 'PATH=VALUE', a list of them, or {PATH: value}."""
Array = npt.NDArray[np.float64]

class ConfigError(ValueError):
    """A bad config or input file; the message names the file and JSON path."""

class Run:
    """One simulation: the log columns of `usvtune simulate --out` and the summary."""
    columns: tuple[str, ...]
    summary: dict[str, Any]
    t: Array  # [s]
    x: Array  # [m], earth frame
    y: Array  # [m]
    psi: Array  # [rad]
    u: Array  # [m/s], body frame
    v: Array  # [m/s]
    r: Array  # [rad/s]
    xd: Array  # reference [m]
    yd: Array  # [m]
    psid: Array  # [rad]
    tau_x: Array  # command [N], body frame
    tau_y: Array  # [N]
    tau_n: Array  # [N m]
    tauw_x: Array  # disturbance [N], body frame
    tauw_y: Array  # [N]
    tauw_n: Array  # [N m]
    fhat_x: Array  # estimate [m/s^2], earth frame
    fhat_y: Array  # [m/s^2]
    fhat_n: Array  # [rad/s^2]
    x_meas: Array  # measured pose [m]
    y_meas: Array  # [m]
    psi_meas: Array  # [rad]
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any:
        """The log as a pandas.DataFrame (needs pandas)."""

def simulate(config: Config, set: Sets = None) -> Run:
    """Run one simulation of a scenario config (`usvtune simulate`)."""

def design_eso(variant: str, omega0: float, Ts: float, form: str = "current",
               omegad: Union[None, float, Sequence[float]] = None, m: int = 3,
               b0: float = 1.0) -> tuple[Array, Array, Array]:
    """(Ad, Bd, L) of the discrete ESO, every error pole at exp(-omega0 Ts);
    omega0 [rad/s], Ts [s], omegad [rad/s]."""

class TuneInterrupted(KeyboardInterrupt):
    """Ctrl-C during tune(); .result is the results dict so far ("interrupted": True)."""
    result: dict[str, Any]

def tune(config: Config, variants: Union[None, str, Sequence[str]] = None, *, set: Sets = None,
         max_time: Union[None, float] = None,
         progress: Union[None, Callable[[dict[str, Any]], Any]] = None) -> dict[str, Any]:
    """The `usvtune tune --out` JSON as a dict; max_time [s]. Releases the GIL; Ctrl-C raises
    TuneInterrupted with the best point so far."""

def verify(config: Config, gains: Union[None, str, os.PathLike[str]] = None,
           variant: Union[None, str] = None, samples: Union[None, int] = None, *,
           threads: int = 0) -> dict[str, Any]:
    """The verify.json of `usvtune verify --out DIR` as a dict (Monte Carlo over the config's
    "uncertainty"; errors [m, rad], forces [N, N m]). Releases the GIL; same for any threads."""

def analyze(config: Config, gains: Union[None, str, os.PathLike[str]] = None,
            variant: Union[None, str] = None) -> dict[str, Any]:
    """The analysis.json of `usvtune analyze --out DIR` as a dict: loop margins per channel
    (GM [dB], PM [deg], DM [s], Ms, Mt, noise gains, spectral radius)."""

def export(gains_or_config: Union[str, os.PathLike[str]], format: str = "json",
           variant: Union[None, str] = None, *,
           config: Union[None, str, os.PathLike[str]] = None, set: Sets = None,
           node_name: str = "usvtune_controller") -> str:
    """The text `usvtune export --format FORMAT --out FILE` writes ('json', 'c-header',
    'ros2-yaml', 'matlab') for a tune results file's variant or a config's ADRC."""

class Controller:
    """The deployable runtime ADRC (double), stepped once per period Ts."""
    Ts: float  # [s]
    def __init__(self, config: Config, set: Sets = None) -> None: ...
    @staticmethod
    def from_file(path: str) -> "Controller":
        """A controller file of `usvtune export --format json`."""
    def step(self, y_meas: Sequence[float], r: Sequence[float], rd: Sequence[float],
             rdd: Sequence[float]) -> Array:
        """tau [N, N, N m] (body frame) from y_meas [m, m, rad] and the reference, its first
        and second derivatives."""
    def step_at(self, t: float, y_meas: Sequence[float]) -> Array:
        """step() on the config's own reference at t [s]."""
    @property
    def disturbance(self) -> Array:
        """f_hat after the last step [m/s^2, m/s^2, rad/s^2]."""
    def reset(self) -> None: ...

class IdentificationFailed(RuntimeError):
    """identify() found no usable θ (the CLI's exit 3); .table is the CLI's table of the fit."""
    table: str

def identify(logs: Union[str, os.PathLike[str], Sequence[Union[str, os.PathLike[str]]]],
             config: Union[None, Config] = None, *, set: Sets = None) -> dict[str, Any]:
    """The `usvtune identify --out` hull.json as a dict: params [SI, as vessel.params], std,
    ci95, correlation, noise_std, nrmse, solver (time_s [s]), warnings. Releases the GIL."""

def bench(config: Config, *, set: Sets = None, gains: Union[None, Config] = None,
          threads: Union[None, int] = None) -> dict[str, Any]:
    """The `usvtune bench` bench.json as a dict plus "results": {scenario: {variant: {channel:
    {metric: value or None, "stable": bool}}}} (results.csv). Writes nothing; releases the GIL."""
