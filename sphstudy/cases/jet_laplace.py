"""`jet_laplace`: see :mod:`sphstudy.cases.jet_slice`."""

from .jet_slice import run_jet as run

__all__ = ["run"]
