"""Property tests of the kernels: normalisation, gradient consistency, compact support."""

import numpy as np
import pytest

from sphstudy import _core

KERNELS = [_core.KernelKind.QUINTIC, _core.KernelKind.WENDLAND_C2]
# Support radius / dx at which each kernel meets the 1e-3 lattice criteria: the quintic at the
# paper's 3 dx; Wendland C2 (h = support / 2) needs h = 2.5 dx: at 3 dx its lattice sum is
# 1.005, a known property of the kernel (Dehnen & Aly 2012), not of the code.
LATTICE_SUPPORT = {_core.KernelKind.QUINTIC: 3.0, _core.KernelKind.WENDLAND_C2: 5.0}


def lattice_offsets(dx, support, hexagonal=False):
    k = int(np.ceil(support / dx)) + 2
    i, j = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1))
    if hexagonal:
        a = dx * (2 / np.sqrt(3)) ** 0.5
        x, y = (i + 0.5 * (j % 2)) * a, j * a * np.sqrt(3) / 2
    else:
        x, y = i * dx, j * dx
    return x.ravel(), y.ravel()


def values(kind, support, r, gradient=False):
    return _core.kernel_values(kind, support, np.ascontiguousarray(r, dtype=np.float64), gradient)


@pytest.mark.parametrize("kind", KERNELS)
def test_integral_is_one(kind):
    # Radial quadrature of 2 pi r W(r): the continuous normalisation, independent of any lattice.
    support = 0.3
    r = np.linspace(0, support, 20001)
    w = values(kind, support, r)
    assert np.trapezoid(2 * np.pi * r * w, r) == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("kind", KERNELS)
@pytest.mark.parametrize("hexagonal", [False, True])
def test_lattice_sum_is_one(kind, hexagonal):
    # The criterion: sum_b V_b W_ab = 1 on a regular lattice to 1e-3.
    dx = 0.01
    support = LATTICE_SUPPORT[kind] * dx
    x, y = lattice_offsets(dx, support, hexagonal)
    r = np.hypot(x, y)
    assert np.sum(dx * dx * values(kind, support, r)) == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("kind", KERNELS)
def test_compact_support(kind):
    support = 1.0
    r = np.array([support, 1.0001 * support, 2 * support])
    assert np.all(values(kind, support, r) == 0.0)
    assert np.all(values(kind, support, r, gradient=True) == 0.0)
    assert values(kind, support, np.array([0.999 * support]))[0] > 0.0


@pytest.mark.parametrize("kind", KERNELS)
def test_gradient_matches_finite_difference(kind):
    support = 1.0
    r = np.linspace(0.05, 0.95, 37)
    eps = 1e-6
    fd = (values(kind, support, r + eps) - values(kind, support, r - eps)) / (2 * eps)
    np.testing.assert_allclose(values(kind, support, r, gradient=True) * r, fd, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("kind", KERNELS)
@pytest.mark.parametrize("hexagonal", [False, True])
def test_gradient_of_linear_field_is_exact(kind, hexagonal):
    # The gradient of Eq. 4, sum_b V_b (f_b + f_a) grad W_ab, of f = 3 x - 2 y + 5 at an interior
    # particle: the issue asks for 1e-3.
    dx = 0.01
    support = LATTICE_SUPPORT[kind] * dx
    x, y = lattice_offsets(dx, support, hexagonal)
    r = np.hypot(x, y)
    keep = (r > 0) & (r < support)
    xb, yb, rb = x[keep], y[keep], r[keep]
    v = dx * dx
    f_a, f_b = 5.0, 3 * xb - 2 * yb + 5.0
    dwr = values(kind, support, rb, gradient=True)
    # grad_a W_ab = (r_a - r_b) dW/dr / r with r_a = 0.
    gx = np.sum(v * (f_b + f_a) * (-xb) * dwr)
    gy = np.sum(v * (f_b + f_a) * (-yb) * dwr)
    assert gx == pytest.approx(3.0, rel=1e-3)
    assert gy == pytest.approx(-2.0, rel=1e-3)
