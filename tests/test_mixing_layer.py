"""The temporal mixing layer (issue 12): the linear-stability reference, then the SPH mode's growth."""

from __future__ import annotations

import numpy as np
import pytest

from sphstudy.cases import mixing_layer, shear_stability


def test_rayleigh_solver_reproduces_michalke():
    # Michalke 1964, Table 1: the incompressible tanh layer's most unstable mode, alpha = 0.4446,
    # grows at 0.1897 U0 / delta (4 digits published; the shooting's own tolerance is 1e-10).
    assert shear_stability.growth_rate(0.4446, 0.0) == pytest.approx(0.1897, abs=6e-5)
    # ... and it is the most unstable one: the rate falls on either side.
    rates = [shear_stability.growth_rate(a, 0.0) for a in (0.40, 0.4446, 0.50)]
    assert rates[1] > rates[0] and rates[1] > rates[2]


def test_compressibility_lowers_the_growth_rate_by_the_square_of_the_mach_number():
    # The compressible correction is even in M (the equation holds M^2 only), so the rate's
    # deficit grows as M^2: the ratio of the deficits at M = 0.3 and 0.15 is 4 to within the
    # next order's (1 + O(M^2)) share, measured 3.93.
    r0 = shear_stability.growth_rate(0.4446, 0.0)
    d1 = r0 - shear_stability.growth_rate(0.4446, 0.15)
    d2 = r0 - shear_stability.growth_rate(0.4446, 0.30)
    assert d1 > 0
    assert d2 / d1 == pytest.approx(4.0, rel=0.05)


def test_eigenmode_is_divergence_free_without_compressibility():
    y = np.linspace(-10, 10, 4001)
    u, v, _ = shear_stability.eigenmode(0.4446, 0.0, y)
    divergence = 1j * 0.4446 * u + np.gradient(v, y)
    # The finite difference's own error, O(dy^2 v''') = 1e-4, against |u| up to 1.7.
    assert np.max(np.abs(divergence)) < 3e-4


def test_seeded_mode_grows_at_the_linear_rate_and_the_unseeded_layer_stays_quiet():
    # n = 5 particles across delta; the fit runs until the mode reaches 3 % of U0 (see the
    # module). Measured 0.1787 against the theory's 0.1852 at M = 0.147: 3.5 % low, and the same
    # at n = 7 and 10 (records in results/open_flow/validate_mixing_layer.jsonl): the particle
    # approximation's error at a fixed support of 3 dx, not a resolution one. The bound is twice
    # the measurement; the issue asks for 10 % of Michalke's incompressible rate.
    r = mixing_layer.run(n=5, threads=2)
    theory = r.extra["growth_rate_theory"]
    assert r.error < 0.07, (r.extra["growth_rate"], theory)
    assert abs(r.extra["growth_rate"] - shear_stability.MICHALKE_GROWTH) / shear_stability.MICHALKE_GROWTH < 0.10
    # The mode grew over the window by what the fit says (an e-folding count, computed from the
    # recorded amplitudes rather than the fit): at least 2.5 e-foldings, measured 3.4.
    history = np.array(r.extra["history_tau_lower_upper"])
    t0, t1 = r.extra["fit_window_delta_over_u0"][0]
    inside = (history[:, 0] >= t0) & (history[:, 0] <= t1)
    assert np.log(history[inside, 1][-1] / history[inside, 1][0]) > 2.5
    # Unseeded: measured 8.7e-4 U0 at n = 5, against the 1 %.
    assert r.extra["unseeded_v_rms_max_over_u0"] < 2e-3


def test_mixing_layer_refuses_a_nonlinear_seed():
    with pytest.raises(ValueError, match="seed"):
        mixing_layer.run(n=5, seed=0.2)
