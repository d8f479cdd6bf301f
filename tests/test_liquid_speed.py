"""The liquid's mean speed from mass conservation (sphstudy.analysis.liquid_speed).

The known answer: a sheet that speeds up downstream as u(x) = U_l (1 + x / L) and so thins as
2 w(x) = Q / u(x), its centre swinging across the axis, filmed by a camera of 143 um columns
and 100 um rows.  Area sampling keeps the sheet's cross-section exactly in every frame, whatever its
position, so Q / A(x) is u(x) to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from sphstudy.analysis.liquid_speed import dimotakis_speed, mean_liquid_speed

PIXEL_M = 143e-6
PIXEL_Y_M = 100e-6  # rows narrower than columns: the cross-section must take the rows' size
U_L, D_L, L_M = 0.7, 2e-3, 4e-3


def accelerating_sheet(n_frames: int = 60, scale: float = 1.0) -> xr.Dataset:
    t = np.arange(n_frames) / 10_000.0
    rows = (np.arange(100) + 0.5 - 50) * PIXEL_Y_M
    cols = (np.arange(100) + 0.5) * PIXEL_M
    half = U_L * D_L / (2 * U_L * (1 + cols / L_M))  # w(x) = Q / (2 u(x))
    centre = 0.5e-3 * np.sin(2 * np.pi * 300.0 * t[:, None] - cols[None, :] / 1.5e-3)  # (frame, col)
    low, high = (centre - half)[:, None, :], (centre + half)[:, None, :]
    y = rows[None, :, None]
    image = np.clip((np.minimum(high, y + PIXEL_Y_M / 2) - np.maximum(low, y - PIXEL_Y_M / 2)) / PIXEL_Y_M, 0, 1)
    return xr.Dataset({"image": (("frame", "row", "col"), scale * image,
                                 {"pixel_size_x_m": PIXEL_M, "pixel_size_y_m": PIXEL_Y_M})},
                      coords={"pixel_x": ("col", cols), "pixel_y": ("row", rows)})


def test_speed_of_an_accelerating_sheet_is_flux_over_cross_section():
    result = mean_liquid_speed(accelerating_sheet(), U_L * D_L)
    x = result["x"].values
    assert result["speed"].values == pytest.approx(U_L * (1 + x / L_M), rel=1e-9)
    assert result["cross_section"].values == pytest.approx(D_L / (1 + x / L_M), rel=1e-9)
    assert result["speed"].attrs["units"] == "m/s"


def test_a_wrong_flux_or_images_that_are_not_fractions_are_refused():
    with pytest.raises(ValueError, match="liquid_flux_m2_s must be a positive flux"):
        mean_liquid_speed(accelerating_sheet(), 0.0)
    with pytest.raises(ValueError, match=r"liquid fraction in \[0, 1\]"):
        mean_liquid_speed(accelerating_sheet(scale=255.0), U_L * D_L)


def test_dimotakis_speed_limits():
    # Equal densities: the arithmetic mean, the convection speed of a uniform-density layer.
    assert dimotakis_speed(1.2, 10.0, 1.2, 80.0) == pytest.approx(45.0)
    # A liquid 1000 times denser than the gas moves the layer at its own speed plus a share
    # r / (1 + r) = 0.030 of the difference, r = sqrt(rho_g / rho_l): PL6's 3.16 m/s.
    r = np.sqrt(1.2 / 1233.0)
    assert dimotakis_speed(1233.0, 0.7, 1.2, 81.9) == pytest.approx(0.7 + r / (1 + r) * (81.9 - 0.7), rel=1e-12)
    assert dimotakis_speed(1233.0, 0.7, 1.2, 81.9) == pytest.approx(3.157, abs=5e-4)
    with pytest.raises(ValueError, match="rho_gas must be a positive density"):
        dimotakis_speed(1233.0, 0.7, 0.0, 81.9)
