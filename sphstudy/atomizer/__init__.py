"""The twin-fluid atomizer of the paper: nozzle geometry, particle scene, presets, runs.

``build_atomizer_scene(case, dx)`` gives the particles of a Table 2 case; ``AtomizerRun``
drives one with its probes, LDA line, images and checkpoints (``sphstudy run``).
"""

from .presets import PRESETS, Preset, preset
from .run import AtomizerRun, RunError
from .scene import AtomizerScene, build_atomizer_scene, max_dx

__all__ = ["PRESETS", "Preset", "preset", "AtomizerRun", "RunError", "AtomizerScene", "build_atomizer_scene",
           "max_dx"]
