"""`axis_droplet`: see :mod:`sphstudy.cases.jet_slice`."""

from .jet_slice import run_droplet as run

__all__ = ["run"]
