"""Validation against exact solutions, at resolutions CI can afford on 2 cores.

Tolerances are the measured error at that resolution with a margin of about 1.5x, tight
enough that a wrong wall condition, a lost factor in a force or a broken time integrator
(each of which moves these errors by far more than 2x) fails the test.
"""

import numpy as np
import pytest

from sphstudy.cases import channel, couette, hydrostatic, poiseuille, run_validation, taylor_green
from sphstudy.config import Numerics


@pytest.fixture(scope="module")
def poiseuille_runs():
    return {(visc, n): poiseuille.run(n, numerics=Numerics(viscosity=visc))
            for visc in ("macia2011", "morris1997") for n in (10, 20)}


def test_exact_series_start_at_rest_and_reach_steady_state():
    y = np.linspace(0, channel.L, 11)
    assert np.max(np.abs(channel.poiseuille_exact(y, 0.0))) < 1e-3 * 2.5e-5
    # The Couette series starts from a step at the moving wall: it converges slowly there (Gibbs).
    assert np.max(np.abs(channel.couette_exact(y[1:-2], 0.0))) < 1e-2 * channel.U_WALL
    steady = channel.F_BODY * y * (channel.L - y) / (2 * channel.NU)
    np.testing.assert_allclose(channel.poiseuille_exact(y, 10.0), steady, atol=1e-12)


def test_poiseuille_paper_operator(poiseuille_runs):
    # Eq. 7 (K = 8): 1.6 % at N = 20 (the hexagonal lattice sliding in the shear lowers its
    # effective viscosity slightly; see the README), 2.0 % at N = 10.
    r = poiseuille_runs[("macia2011", 20)]
    assert r.error < 0.025
    assert r.extra["transient_errors"]["0.1"] < 0.005


def test_poiseuille_morris_operator_meets_one_percent(poiseuille_runs):
    # The target: under 1 % at N = 20. Measured 0.50 % (N = 20), 1.7 % (N = 10).
    assert poiseuille_runs[("morris1997", 20)].error < 0.01


@pytest.mark.parametrize("visc", ["macia2011", "morris1997"])
def test_poiseuille_converges(poiseuille_runs, visc):
    assert poiseuille_runs[(visc, 20)].error < poiseuille_runs[(visc, 10)].error


def test_couette():
    r = couette.run(16)
    # Measured 1.03e-3 at the end and 2.57e-3 at worst during the start-up (N = 16): bounds of
    # about twice that.
    assert r.error < 2e-3
    assert r.extra["max_transient_error"] < 5e-3


@pytest.fixture(scope="module")
def taylor_green_runs():
    return {n: taylor_green.run(n) for n in (20, 40)}


def test_taylor_green_decays_at_the_viscous_rate(taylor_green_runs):
    r = taylor_green_runs[40]
    # With shifting, N = 40: max-speed error 1.9 %, L1 6.5 %; without shifting the same run
    # ends 60 % off, so these bounds separate a working scheme from the unshifted one.
    assert r.error < 0.04
    assert r.extra["l1_velocity"] < 0.1


def test_taylor_green_converges(taylor_green_runs):
    assert taylor_green_runs[40].extra["l1_velocity"] < taylor_green_runs[20].extra["l1_velocity"]


def test_hydrostatic_column_holds():
    r = hydrostatic.run(10)
    # Measured 1.49e-4 rho0 g H; without the g . r term in the wall pressure the column sags and
    # the error is of order (support / H) = 30 %.  Bounds about twice the measured values (the
    # largest speed: 3.1e-7 sqrt(g H)).
    assert r.error < 3e-4
    assert r.extra["particles_outside_tank"] == 0
    assert r.extra["max_speed_over_sqrt_gH"] < 6e-7


def test_registry_rejects_unknown_case_and_bad_resolution():
    with pytest.raises(ValueError, match="unknown validation case 'nope'"):
        run_validation("nope")
    with pytest.raises(ValueError, match=r"n = 2 is out of range for poiseuille: allowed \[4, 4000\]"):
        run_validation("poiseuille", n=2)
