"""Analysis toolkit: compare SPH atomizer simulations with experiment through probes.

Data follow the probe schema (see :mod:`sphstudy.analysis.schema` and
docs/analysis.md).  Function names differ from their module names on purpose
(``velocity_profiles`` in ``profiles.py``, ``snapshot_pod`` in ``pod.py``, ...)
so that re-exporting them here does not shadow the submodules.
"""

from .edge_probes import image_edge_probes
from .liquid_speed import dimotakis_speed, mean_liquid_speed
from .modes import JetMode, jet_mode
from .pairing import line_stations, nearest_pair, top_bottom_pairs
from .plots import write_plots
from .pod import snapshot_pod
from .profiles import velocity_profiles
from .schema import ProbeSchemaError, load_probes, validate_probes
from .spectra import cross_spectrum
from .summary import analyze
from .support import default_start_up_s, discard_start_up
from .symmetry import PairSymmetry, pair_symmetry
from .waves import WaveSpeed, wave_speed

__all__ = [
    "JetMode",
    "PairSymmetry",
    "ProbeSchemaError",
    "WaveSpeed",
    "analyze",
    "cross_spectrum",
    "default_start_up_s",
    "dimotakis_speed",
    "discard_start_up",
    "image_edge_probes",
    "jet_mode",
    "line_stations",
    "load_probes",
    "mean_liquid_speed",
    "nearest_pair",
    "pair_symmetry",
    "snapshot_pod",
    "top_bottom_pairs",
    "validate_probes",
    "velocity_profiles",
    "wave_speed",
    "write_plots",
]
