"""The liquid's mean speed along the jet, from the images and mass conservation alone.

In a statistically steady jet the time-mean liquid flux through every cross-section is the
inflow's, ``Q = U_l D_l`` per unit depth in a 2D slice.  With ``A(x)`` the integral across the
image of the time-mean liquid fraction (the mean liquid cross-section, drops included), the
liquid's presence-weighted mean speed is

    u_l(x) = Q / A(x).

It needs no velocity record, only images of liquid fraction and the inflow, so it reads an
experiment's images as well as a run's.  It holds where the mean is steady and no liquid
leaves the image's sides; near the exit, where liquid bulges beyond the nozzle, ``A`` may
exceed ``D_l`` and ``u_l`` fall below ``U_l``.

The waves on an air-blast jet are expected to travel at about Dimotakis' convection speed of a
mixing layer between streams of unequal density (AIAA J. 24:1791, 1986; the primary waves of
Marmottant & Villermaux, J. Fluid Mech. 498:73, 2004):

    u_D = (sqrt(rho_l) U_l + sqrt(rho_g) U_g) / (sqrt(rho_l) + sqrt(rho_g)),

an estimate for inviscid streams, not an exact answer; :func:`dimotakis_speed` gives it to put
beside the measured ``u_c`` (:mod:`sphstudy.analysis.waves`) and ``u_l(x)``.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .core_length import camera_image, liquid_fraction_frames, pixel_centres


def mean_liquid_speed(dataset: xr.Dataset, liquid_flux_m2_s: float) -> xr.Dataset:
    """``A(x)`` and ``u_l(x) = Q / A(x)`` from the time mean of ``dataset``'s images.

    ``dataset`` holds ``image(frame, row, col)`` of liquid fraction (0-1); pass the record after
    the start-up.  ``liquid_flux_m2_s`` is ``Q``, the inflow's liquid volume flux per unit depth
    (``U_l D_l``, m^2/s).  Returns ``cross_section(x)`` (m) and ``speed(x)`` (m/s, NaN where
    the mean holds no liquid), with ``x`` the pixel columns' centres (m).
    """
    if not (math.isfinite(liquid_flux_m2_s) and liquid_flux_m2_s > 0):
        raise ValueError(f"liquid_flux_m2_s must be a positive flux per unit depth, m^2/s, got {liquid_flux_m2_s!r}")
    image = camera_image(dataset)
    values = liquid_fraction_frames(image, "the mean liquid speed and cross-section")
    x_m, _, _ = pixel_centres(image)
    area_m = values.mean(axis=0).sum(axis=0) * float(image.attrs["pixel_size_y_m"])
    with np.errstate(divide="ignore"):
        speed = np.where(area_m > 0, liquid_flux_m2_s / area_m, np.nan)
    return xr.Dataset(
        {
            "cross_section": ("x", area_m, {"units": "m", "long_name": "mean liquid cross-section per unit depth"}),
            "speed": ("x", speed, {"units": "m/s", "long_name": "mean liquid speed, flux / cross-section"}),
        },
        coords={"x": ("x", x_m, {"units": "m", "long_name": "downstream of the nozzle exit"})},
        attrs={"liquid_flux_m2_s": float(liquid_flux_m2_s), "n_frames": int(values.shape[0])},
    )


def dimotakis_speed(rho_liquid: float, u_liquid: float, rho_gas: float, u_gas: float) -> float:
    """Dimotakis' convection speed (m/s) of the layer between the liquid and the gas streams."""
    for name, value in (("rho_liquid", rho_liquid), ("rho_gas", rho_gas)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive density in kg/m^3, got {value!r}")
    root_l, root_g = math.sqrt(rho_liquid), math.sqrt(rho_gas)
    return (root_l * u_liquid + root_g * u_gas) / (root_l + root_g)
