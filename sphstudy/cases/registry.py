"""The validation cases by name, as `sphstudy validate NAME` knows them."""

from __future__ import annotations

from importlib import import_module

from .validation_result import ValidationResult

# name -> (module, default resolution, what n counts)
VALIDATION_CASES = {
    "poiseuille": ("poiseuille", 20, "particles across the channel width"),
    "couette": ("couette", 20, "particles across the channel width"),
    "taylor_green": ("taylor_green", 50, "particles along the periodic box side"),
    "hydrostatic": ("hydrostatic", 20, "particles over the column height"),
    "laplace": ("laplace", 10, "particles across the droplet radius"),
    "layered_couette": ("layered_couette", 20, "particle rows across the channel"),
    "shear_layer_stress": ("shear_layer_stress", 16, "particles across the liquid layer"),
    "square_droplet": ("square_droplet", 10, "particles across the radius of the circle of equal area"),
    "oscillating_droplet": ("oscillating_droplet", 10, "particles across the droplet radius"),
    "hagen_poiseuille": ("hagen_poiseuille", 40, "particle rows across the pipe diameter"),
    "jet_laplace": ("jet_laplace", 10, "particles across the column radius"),
    "axis_droplet": ("axis_droplet", 10, "particles across the droplet radius"),
    "rayleigh_plateau": ("rayleigh_plateau", 8, "particles across the column radius"),
    "outlet_reflection": ("outlet_reflection", 10, "particles across the pulse width"),
    "open_channel": ("open_channel", 20, "particles across the channel height"),
    "mixing_layer": ("mixing_layer", 10, "particles across the layer's thickness delta"),
    "sound_wave": ("sound_wave", 40, "particles per wavelength"),
    "cylinder": ("cylinder", 10, "particles across the cylinder's diameter"),
    # 15: the coarsest resolution at which the default scheme sheds (README "Confined cylinder, 2D-2").
    "cylinder_shedding": ("cylinder_shedding", 15, "particles across the cylinder's diameter"),
}


def default_numerics(name: str):
    """The numerics a case runs with unless told otherwise (its DEFAULT_NUMERICS, or the paper's)."""
    from ..config import Numerics

    if name not in VALIDATION_CASES:
        raise ValueError(f"unknown validation case {name!r}: allowed {', '.join(VALIDATION_CASES)}")
    mod = import_module(f".{VALIDATION_CASES[name][0]}", __package__)
    return getattr(mod, "DEFAULT_NUMERICS", Numerics())


def run_validation(name: str, n: int | None = None, threads: int | None = None, **options) -> ValidationResult:
    """Runs validation case `name` at resolution `n` (its default if None)."""
    if name not in VALIDATION_CASES:
        raise ValueError(f"unknown validation case {name!r}: allowed {', '.join(VALIDATION_CASES)}")
    module, default_n, _ = VALIDATION_CASES[name]
    n = default_n if n is None else int(n)
    if n < 4 or n > 4000:
        raise ValueError(f"n = {n} is out of range for {name}: allowed [4, 4000]")
    mod = import_module(f".{module}", __package__)
    return mod.run(n=n, threads=threads, **options)
