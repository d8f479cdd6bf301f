"""Droplets that change shape under surface tension: a square relaxing to a circle and the
mode-2 capillary oscillation, at R = 10 dx (each run about 20-35 s on one thread).

Both runs pass threads=1: the 2 cores are shared, and an OpenMP team of 2 on a loaded machine
ran the square 3x slower than one thread. Tolerances are the measured value at R = 10 dx with
the margin stated at each bound.
"""

import numpy as np
import pytest

from sphstudy.cases import droplet, oscillating_droplet, square_droplet


def _liquid(scene):
    m = scene.phase == 0
    return scene.positions[m], scene.positions[m].mean(axis=0)


def test_circularity_tells_the_initial_square_from_a_circle():
    sq = square_droplet.build_scene(10)
    ci = droplet.droplet_scene("circle", 10)
    c_sq, mm_sq = square_droplet.circularity_of(*_liquid(sq), sq.dx)
    c_ci, mm_ci = square_droplet.circularity_of(*_liquid(ci), ci.dx)
    # Measured: square 0.877 (min/max 0.73), lattice circle 0.988 (0.97); a continuous square
    # gives 1 - 0.105 and a circle 1.
    assert c_sq < 0.9 and mm_sq < 0.8
    assert c_ci > 0.98 and mm_ci > 0.95
    assert c_ci - c_sq > 0.08
    # Why not the second moments: their principal ratio is 1 for the square as for the circle.
    for scene in (sq, ci):
        pos, centre = _liquid(scene)
        ev = np.linalg.eigvalsh(np.cov((pos - centre).T))
        assert ev[0] / ev[1] > 0.999
    # The boundary radius of the square: about its half side a in the bins next to the faces
    # (a / cos 15 deg at the bin edge), sqrt(2) a in those at the corners. Measured 1.030 a and
    # 0.999 sqrt(2) a (the lattice square's side is 18 dx = 1.016 x sqrt(pi) R).
    a = 0.5 * np.sqrt(np.pi) * droplet.RADIUS
    r = square_droplet.boundary_radii(*_liquid(sq), sq.dx)
    assert r.min() == pytest.approx(a / np.cos(np.pi / 12), rel=0.02)
    assert r.max() == pytest.approx(np.sqrt(2) * a, rel=0.02)


def test_square_droplet_relaxes_to_a_circle_at_the_laplace_pressure():
    r = square_droplet.run(10, threads=1)
    # Measured (R = 10 dx, 3 t_r = 3 mu_l R / sigma): circularity 0.877 -> 0.989 (min/max 0.73 ->
    # 0.971), changing by 1.1e-3 over the last t_r; dp 1.3 % above sigma / R_eq. Without surface
    # tension the square stays at 0.877 and dp = 0 (error 100 %); with sigma halved the jump is
    # 50 % off, so 3 % (3x the measured error, for the +-2 % acoustic ringing of dp) catches it.
    assert r.extra["circularity_initial"] < 0.9
    assert r.extra["circularity_final"] > 0.985
    assert r.extra["min_over_max_final"] > 0.96
    assert r.extra["circularity_change_last_relaxation_time"] < 0.002  # converged
    assert r.error < 0.03
    assert abs(r.extra["area_change"]) < 0.005  # the liquid neither lost nor gained area


def test_oscillating_droplet_period_against_2d_theory():
    r = oscillating_droplet.run(10, threads=1)
    # Measured (R = 10 dx, 2 periods): T 1.8 % above theory from the fit, 1.3 % from the zero
    # crossings (0.43 % and 0.45 % at R = 20 dx; 4.4 % at 10 dx while the delta lacked 7.4 % of
    # its integral, issue 14). Bound 4 %: sigma off by 10 % moves T by 5 %; without surface
    # tension nothing oscillates (no crossings, T infinite).
    assert r.extra["zero_crossings"] >= 3
    assert r.error < 0.04
    assert r.extra["error_zero_crossings"] < 0.04
    assert r.extra["amplitude_over_eps_r2"] == pytest.approx(1.0, abs=0.1)  # measured 1.034
    # Damping: measured 1.21 of the estimate 4 nu_l / R^2 here (R = 10 dx, 1 thread), 1.25 at
    # R = 20 dx. The estimate is the potential flow's dissipation alone; the gas and the
    # vortical layer at the interface add to it, so a rate somewhat above it is expected. The
    # bounds sit a third of the measurement either side of it.
    assert 0.8 < r.extra["damping_over_estimate"] < 1.6
