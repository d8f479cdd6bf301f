"""Named sets of open-flow options for the atomizer: the paper's scheme and the quiet default.

A scheme is what the paper leaves to the code beyond its equations: how the outlet treats the
gas leaving the cavity and how the inflows start. ``paper`` is the paper as written (a
constant-pressure outlet at p_back, inflows at full speed from t = 0, no dissipation or
regularisation beyond Eq. 7); ``quiet`` replaces them with a non-reflecting, bidirectional
outlet, an inflow ramp over several acoustic crossings of the cavity (so that the start-up
pulse, about rho c U / 2 for an impulsive start, neither arises at full strength nor stays
trapped in the cavity), Monaghan's artificial viscosity in the gas, a background pressure
five times the paper-scheme's and the low-dissipation Riemann pair pressure between particles of
one phase. ``quiet_shifting`` is ``quiet`` with particle shifting (A = 2) in the open gas away
from the duct exits, the outlet and the liquid interface; ``quiet_no_riemann`` is ``quiet``
without the Riemann dissipation (the default until issue 12's dissipation was measured);
``quiet_aligned`` is ``quiet`` with the angle nozzle's inclined walls on layers parallel to them
and cavity gas that moves back behind the face retaking its duct's group (the parallel nozzle's
particles are the same; only the return acts there). ``sphstudy run --scheme NAME``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..config import Numerics

#: Speed of sound of the gas [m/s] (the paper's real value at the experiment's conditions).
GAS_SOUND_SPEED = 340.0
OUTLETS = ("pressure", "characteristic")


@dataclass(frozen=True)
class Scheme:
    name: str
    numerics: Numerics
    outlet: str  # "pressure" (paper: p = p_back, frozen outflow) or "characteristic"
    # Inflow ramp from rest, in acoustic crossings of the cavity (L_cavity / c_gas); 0: the
    # paper's impulsive start, every inflow at full speed from t = 0.
    ramp_crossings: float
    # Relaxation time of the characteristic outlet's mean outward speed, in crossings.
    outlet_relax_crossings: float = 2.0
    # Monaghan's artificial viscosity for the gas, alpha: the gas phase's viscosity becomes
    # mu_g + rho_g alpha c_g h_s / 8, the 2D equivalence nu = alpha c h / (2 (d + 2)) (Monaghan
    # 2005, Rep. Prog. Phys. 68:1703). It damps the particle-scale noise of a gas whose physical
    # viscosity is negligible at the particle scale (U dx / nu = 2,300 at dx = 0.4 mm) and
    # vanishes with h, so refining converges to the physical viscosity. 0: none (the paper).
    gas_artificial_viscosity: float = 0.0
    # Background pressure p_back / (rho_g U_g^2) (Eq. 8; the paper gives no value). 1: the
    # smallest that keeps the gas pressure positive where the jets' dynamic pressure lowers it.
    # Larger values hold the particles more regular (the -2 p_back sum V_b grad W_ab of Eq. 9):
    # measured on the mixing layer, whose growth rate rises towards the theory with p_back, and on
    # the atomizer below.
    p_back_over_dynamic: float = 1.0
    # The gas inflow's 1/7-power profile between the walls the lattice realises (half a spacing
    # beyond the duct's outermost rows of particles) instead of the nozzle's. A slot that does not
    # hold a whole number of rows sits off-centre on the lattice (at 0.2025 mm the parallel slot's
    # rows span 1.114-2.531 mm, the slot 1.1-2.7 mm), and the nozzle's profile then starts its
    # inner row at 0.56 of the peak and its outer one at 0.80, which the duct's flow evens out.
    # Off by default: on PG6 at 0.2025 mm it left the exit peak as it was (0.868 of 8/7 U_g on the
    # LDA line either way; the duct forgets its inflow's shape within 10 mm; README, duct widths).
    inflow_profile_on_lattice: bool = False
    # The wall layers of the angle nozzle's inclined gas sections on lines parallel to their walls
    # from the bend, instead of the global lattice's staircase (scene._aligned_wall_layers): to
    # one support before the face alone, to the face with return_to_ducts. Measured on AG6
    # (docs/open_flows.md, "The angle nozzle's inclined walls") it halves the inclined section's
    # agitation; alone, its seam with the lattice's walls kept at the face turns the jets at
    # 0.3 mm and leaves half the co-flow's gain at 0.2025 mm (4.40 -> 3.94 % of U_g over 1-3 ms).
    # Where the layers meet the lattice's walls the scene fills the gaps they leave with a wall
    # point each (scene._wall_hole_centres): the bend's let a gas particle into the nozzle's body.
    aligned_inclined_walls: bool = False
    # Cavity gas (group 0) that moves back behind the nozzle's face into a duct's mouth takes
    # the duct's group, and so its walls (OpenBoundaries.mouths); the aligned layers then reach
    # the face. Without it layers carried to the face let gas the start-up draws into a slot pass
    # behind the inner lip (0.40 % of AG6's inflow over 3 ms at 0.2025 mm); with it 0.027 %, the
    # staircase's 0.046 %, and the co-flow 3.41 % (``quiet_aligned``).
    return_to_ducts: bool = False

    def __post_init__(self) -> None:
        if self.outlet not in OUTLETS:
            raise ValueError(f"Scheme.outlet = {self.outlet!r} is unknown: allowed {', '.join(OUTLETS)}")
        if not (isinstance(self.p_back_over_dynamic, (int, float)) and math.isfinite(self.p_back_over_dynamic)
                and 0 < self.p_back_over_dynamic <= 100):
            raise ValueError(f"Scheme.p_back_over_dynamic = {self.p_back_over_dynamic!r} is out of range: "
                             "allowed (0, 100]")
        for name in ("ramp_crossings", "outlet_relax_crossings", "gas_artificial_viscosity"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 <= v <= 100):
                raise ValueError(f"Scheme.{name} = {v!r} is out of range: allowed [0, 100]")
        for name in ("inflow_profile_on_lattice", "aligned_inclined_walls", "return_to_ducts"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"Scheme.{name} = {getattr(self, name)!r}: allowed True or False")
        if self.outlet == "characteristic" and not self.outlet_relax_crossings > 0:
            raise ValueError("Scheme.outlet_relax_crossings must be > 0 with the characteristic outlet: "
                             f"allowed (0, 100], got {self.outlet_relax_crossings!r}")

    def crossing_time(self, cavity_length: float) -> float:
        """One acoustic crossing of the cavity [s]."""
        return cavity_length / GAS_SOUND_SPEED


#: The paper's numerics, with its plain pressure sum across the interface (Eq. 7): in this
#: scene the density-weighted (Hu & Adams) pair pressure, the default of the validation cases,
#: grows the gas beside the liquid at the nozzle lip from rest to 80 m/s in 0.1 ms (smoke
#: resolution, gas at rest: measured), while the plain sum keeps it below 1.2 m/s.
ATOMIZER_NUMERICS = Numerics(interface_pressure="sum")

# p_back = 5 rho_g U_g^2 in the quiet scheme (40 kPa for PG6, 0.29 rho_g c_g^2): at the demo
# spacing over 1-3 ms it kept every gas pressure positive (lowest 21-23 kPa absolute against
# -14 to -15 kPa at 1 rho_g U_g^2) and lowered the co-flow RMS of PL6 from 8.5 % to 7.6 % of U_g
# (measured; the README's open-flow table).
# No particle shifting in the quiet scheme. ``quiet_shifting`` adds it (A = 2). Shifting acts
# only on the open fluid away from the release plane, the outlet and the liquid interface
# (Solver::apply_shifting). Without those bands PL6 and AG6 blew up in their gas slots, and the
# liquid cases beside the outlet and at the interface. With them all four demo cases ran to
# 3 ms, the co-flow RMS 0.4-0.9 points of U_g lower than without shifting: too little to make
# it the default yet (results/open_flow/shifting/, the README's open-flow section).
# The Riemann pair-pressure dissipation of Zhang, Hu & Adams 2017 with their limiter's slope 3
# and Balsara's switch (Numerics.riemann_dissipation, riemann_switch) is what quietened the gas
# most: at the demo spacing over 1-3 ms it halved the co-flow RMS on the LDA line (PG6 6.0 ->
# 3.7 %, AG6 12.5 -> 6.1 %, PL6 7.4 -> 4.9 %, AL2M5 13.1 -> 6.9 %) and lifted every lowest gas
# pressure, for 1-7 % of the step; the switch keeps the mixing layer's growth rate as without the
# term (without it: 17 % low at 5 particles across), and a sound wave as long as the cavity
# loses 0.02-0.08 % more of its amplitude per period (`sound_wave`). ``quiet_no_riemann`` is the
# former default, which the first study run (PL6, 0.15 mm, 20 ms) used.
# ``quiet_aligned``: the angle nozzle's inclined walls aligned to the face, with cavity gas
# behind the face retaking its duct's group. On AG6 over 1-3 ms it takes the co-flow RMS from
# 4.40 to 3.41 % of U_g at 0.2025 mm (6.38 to 4.19 % at 0.3 mm) and the jets from 22-23 to
# 29-30 degrees towards the axis, the nozzle's 30; not the default until an angle case has
# run the study's 20 ms with it (the 13-case study runs on ``quiet``).
RIEMANN_SLOPE = 3.0
_QUIET = dict(outlet="characteristic", ramp_crossings=4.0, gas_artificial_viscosity=0.01, p_back_over_dynamic=5.0)
_QUIET_NUMERICS = dataclasses.replace(ATOMIZER_NUMERICS, riemann_dissipation=RIEMANN_SLOPE)
SCHEMES = {s.name: s for s in (
    Scheme("paper", ATOMIZER_NUMERICS, outlet="pressure", ramp_crossings=0.0),
    Scheme("quiet", _QUIET_NUMERICS, **_QUIET),
    Scheme("quiet_shifting", dataclasses.replace(_QUIET_NUMERICS, shifting=2.0), **_QUIET),
    Scheme("quiet_no_riemann", ATOMIZER_NUMERICS, **_QUIET),
    Scheme("quiet_aligned", _QUIET_NUMERICS, **_QUIET, aligned_inclined_walls=True, return_to_ducts=True),
)}
DEFAULT_SCHEME = "quiet"


def scheme(name: str) -> Scheme:
    if name not in SCHEMES:
        raise ValueError(f"unknown scheme {name!r}: allowed {', '.join(SCHEMES)}")
    return SCHEMES[name]


def ramp_factor(t: float, ramp_time: float) -> float:
    """Inflow speed / its final value at time t: 0 to 1 along half a cosine over ramp_time, whose
    zero slope at both ends adds no impulsive acceleration of its own."""
    if ramp_time <= 0 or t >= ramp_time:
        return 1.0
    if t <= 0:
        return 0.0
    return 0.5 * (1.0 - math.cos(math.pi * t / ramp_time))
