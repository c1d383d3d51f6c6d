"""usvtune.design_eso: every pole of the error dynamics at exp(-omega0 Ts) (equations.md §8)."""
import math

import numpy as np
import pytest
import usvtune

CASES = [("LESO", {}, 3), ("GESO", {"m": 3}, 5), ("GESO", {"m": 1}, 3),
         ("HESO", {"omegad": 1.0}, 5), ("HESO", {"omegad": [1.0, 2.5]}, 7),
         ("NLESO", {}, 4), ("NGESO", {"m": 2}, 5), ("NHESO", {"omegad": [0.7]}, 6)]


@pytest.mark.parametrize("form", ["current", "predictive"])
@pytest.mark.parametrize("variant,kwargs,n", CASES)
def test_poles_at_exp_minus_omega0_ts(variant, kwargs, n, form):
    omega0, Ts = 10.0, 0.01
    Ad, Bd, L = usvtune.design_eso(variant, omega0, Ts, form=form, **kwargs)
    assert Ad.shape == (n, n) and Bd.shape == (n,) and L.shape == (n,)
    C = np.zeros((1, n))
    C[0, 0] = 1.0
    E = Ad - np.outer(L, C @ Ad) if form == "current" else Ad - np.outer(L, C)
    beta = math.exp(-omega0 * Ts)
    # A pole of multiplicity n moves by ~eps^(1/n) under rounding, the
    # characteristic polynomial's coefficients only by ~eps times their size.
    np.testing.assert_allclose(np.poly(E), np.poly([beta] * n), rtol=0, atol=1e-9)


def test_leso_model_is_the_sampled_double_integrator():
    Ts, b0 = 0.05, 2.0
    Ad, Bd, _ = usvtune.design_eso("LESO", 4.0, Ts, b0=b0)
    np.testing.assert_allclose(Ad, [[1, Ts, Ts**2 / 2], [0, 1, Ts], [0, 0, 1]], rtol=1e-14,
                               atol=1e-16)
    np.testing.assert_allclose(Bd, [b0 * Ts**2 / 2, b0 * Ts, 0], rtol=1e-14, atol=1e-16)


def test_predictive_gain_is_ad_times_current_gain():
    # L_p = A_d L_c (eso_design.h): both put the same poles.
    Ad, _, Lc = usvtune.design_eso("HESO", 8.0, 0.02, form="current", omegad=1.5)
    _, _, Lp = usvtune.design_eso("HESO", 8.0, 0.02, form="predictive", omegad=1.5)
    np.testing.assert_allclose(Lp, Ad @ Lc, rtol=1e-12)


@pytest.mark.parametrize("args,kwargs,match", [
    (("XESO", 10.0, 0.01), {}, "not one of LESO"),
    (("LESO", -1.0, 0.01), {}, "omega0"),
    (("LESO", 10.0, 0.0), {}, "Ts"),
    (("LESO", 10.0, 0.01), {"form": "future"}, "form"),
    (("HESO", 10.0, 0.01), {"omegad": [1.0, 1.0]}, "listed twice"),
    (("GESO", 10.0, 0.01), {"m": 0}, "geso_order"),
])
def test_bad_arguments_raise_config_error(args, kwargs, match):
    with pytest.raises(usvtune.ConfigError, match=match):
        usvtune.design_eso(*args, **kwargs)
