"""sphstudy: weakly-compressible SPH for twin-fluid atomizers of viscous liquids.

The public API is re-exported here. The compiled core is imported lazily, on first use of a
name that needs it, so that the analysis toolkit (pure Python) imports without it.
"""

__version__ = "0.1.0"

_LAZY = {
    "Simulation": "simulation",
    "NumericalBlowUp": "simulation",
    "Scene": "config",
    "Phase": "config",
    "Numerics": "config",
    "run_validation": "cases",
    "VALIDATION_CASES": "cases",
    "run_bench": "bench",
}

__all__ = sorted(_LAZY) + ["__version__"]


def __getattr__(name):
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'sphstudy' has no attribute {name!r}")
