"""Validation against exact solutions, at resolutions CI can afford on 2 cores.

Tolerances are the measured error at that resolution with a margin of about 1.5x, tight
enough that a wrong wall condition, a lost factor in a force or a broken time integrator
(each of which moves these errors by far more than 2x) fails the test.
"""

import numpy as np
import pytest

from sphstudy.cases import channel, couette, hydrostatic, poiseuille, run_validation, taylor_green
from sphstudy.config import Numerics
from sphstudy.simulation import Simulation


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
    # With shifting, N = 40: L1 6.5 % at t = 0.5; without shifting the same run ends 60-70 %
    # off, so the bound separates a working scheme from the unshifted one. The maximum speed's
    # error at t = 0.5 (1.9 %) is not asserted: it is one particle's, and over the run it swings
    # to tens of per cent (README, "Taylor-Green").
    assert r.extra["l1_velocity"] < 0.1
    assert r.extra["max_speed_error_worst"] >= r.error


def test_viscous_operators_on_the_vortex():
    """The decay rate each viscous operator gives the vortex at t = 0, on the lattice
    (taylor_green.initial_decay_rate), against b = -8 pi^2 / Re.

    Morris et al.'s form converges: 1.45 % and 0.31 % at N = 25 and 50 (0.03 % at 100). The
    paper's Eq. 7 with K = 8 is 16.0 % and 16.7 % too fast (16.9 % at 100): its error belongs to
    the support of 3 dx, not to N (5.4 % at 4 dx, 1.9 % at 5 dx, a NumPy evaluation)."""
    err = {}
    for visc in ("macia2011", "morris1997"):
        for n in (25, 50):
            sim = Simulation(taylor_green.build_scene(n, Numerics(viscosity=visc)), threads=1)
            err[visc, n] = (taylor_green.initial_decay_rate(sim) - taylor_green.DECAY) / abs(taylor_green.DECAY)
    assert abs(err["morris1997", 50]) < 0.005
    assert abs(err["morris1997", 50]) < 0.5 * abs(err["morris1997", 25])
    assert 0.14 < -err["macia2011", 50] < 0.19
    assert abs(err["macia2011", 50] - err["macia2011", 25]) < 0.02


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
