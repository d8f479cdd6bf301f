"""`couette`: start-up of plane Couette flow, top wall moving (Morris et al. 1997)."""

from __future__ import annotations

from . import channel
from .poiseuille import run_channel
from .validation_result import ValidationResult

REFERENCE = "Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214, Eq. 22 (transient series)"


def build_scene(n: int = 20, numerics=None, p_back: float = 0.0):
    return channel.channel_scene("couette", n, 0.0, channel.U_WALL, numerics, p_back)


def run(n: int = 20, threads: int | None = None, numerics=None, p_back: float = 0.0) -> ValidationResult:
    return run_channel(build_scene(n, numerics, p_back), n, channel.couette_exact, channel.U_WALL, "U_wall",
                       REFERENCE, threads)
