"""The nozzle and cavity of the paper's Fig. 5 as geometry: ducts, slits and the cavity outline.

The paper gives the dimensions (section "Experiment", Table ``NOZZLES``) and the domain in
words (section "Geometry and Boundary Conditions"); its Fig. 5 is not in the text, so the
choices below fill the gaps and are documented in the README:

* the slice holds both sides of the axis (flapping is not symmetric);
* liquid duct: |y| < D_l / 2, 3 D_l long, ending at the nozzle face x = 0;
* gas ducts: the slot between r_i = D_l / 2 + e_s and r_o = D_g / 2 (= r_i + H_g) at the
  face, 7 hydraulic diameters (2 H_g) long in x; in the angle nozzle the last
  ``ANGLE_SECTION_LENGTH`` (along the flow) is inclined at 30 degrees towards the axis, its
  walls parallel (width across the flow H_g cos 30, the gas leaving at U_g), after a straight
  section at the same flow rate. (A duct inclined over its whole length, tried first, lets
  the gas shear across the particle lattice for 20 mm and grows noise to 4 U_g.)
* the nozzle's outer lip is ``LIP_THICKNESS`` thick; above it the entrainment slit of height
  H_e = 6.67 mm feeds the cavity at u_e = 0.15 U_g;
* the cavity is 40 mm long; its free-slip side walls start at the top of the slit and open
  at a 10 degree semi-angle; the outlet is the plane x = 40 mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..cases.table import NOZZLES

CAVITY_LENGTH = 40e-3  # [m]
SLIT_HEIGHT = 6.67e-3  # H_e [m]
ENTRAINMENT_RATIO = 0.15  # u_e / U_g
SIDE_WALL_ANGLE_DEG = 10.0
LIP_THICKNESS = 0.5e-3  # the nozzle's outer wall at the face [m] (not given by the paper)
LIQUID_DUCT_DIAMETERS = 3.0  # duct lengths, in diameters (paper)
GAS_DUCT_DIAMETERS = 7.0  # in hydraulic diameters 2 H_g
HOOP_LENGTH_DIAMETERS = 4.0  # L_c = 4 D_l of Eq. 10
LDA_LINE_X = {"PAR": 1.6e-3, "ANG": 1.4e-3}  # Fig. 6
ANGLE_SECTION_LENGTH = 2 * 1.6e-3  # inclined part of the angle nozzle's gas duct, 2 H_g [m]


def power7_shape(xi: np.ndarray) -> np.ndarray:
    """The turbulent 1/7-power profile across a duct over its centre value, at xi = n / width
    (0 at both walls, 0 outside 0 <= xi <= 1)."""
    return np.clip(1.0 - np.abs(2.0 * np.asarray(xi) - 1.0), 0.0, 1.0) ** (1.0 / 7.0)


@dataclass(frozen=True)
class Duct:
    """A straight duct: the band 0 <= n <= width in local coordinates P = origin + s d + n e,
    with d the flow direction and e = +-(-d_y, d_x) (``normal_sign``); it ends at the nozzle
    face x = 0 and starts ``length`` upstream (s = -length at its axis)."""

    name: str
    group: int
    origin: tuple[float, float]  # the point n = 0 on the face x = 0 [m]
    direction: tuple[float, float]  # unit flow direction
    width: float  # across the flow [m]
    length: float  # along the flow [m]
    profile: str  # "parabolic" (laminar pipe), "power7" (turbulent 1/7 law) or "uniform"
    bulk_velocity: float  # [m/s]
    phase: str  # "liquid" or "gas"
    normal_sign: float = 1.0  # -1 mirrors the duct's lattice (the lower duct of a pair)
    x_stop: float = 0.0  # downstream end in x [m] (the face, or the start of an exit section)
    exit_section: "Duct | None" = None  # an inclined last section (same group), from x_stop to 0
    # Where the velocity profile has its walls, in n: from profile_n0 over profile_width (0: the
    # duct's own 0 and width). A scene sets them to the walls its lattice realises
    # (Scheme.inflow_profile_on_lattice); the duct's band, and so its particles, stay the nozzle's.
    profile_n0: float = 0.0
    profile_width: float = 0.0

    @property
    def normal(self) -> np.ndarray:
        d = np.asarray(self.direction)
        return self.normal_sign * np.array([-d[1], d[0]])

    def local(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(s, n) of points (m, 2)."""
        rel = np.asarray(points) - np.asarray(self.origin)
        return rel @ np.asarray(self.direction), rel @ self.normal

    def to_global(self, s: np.ndarray, n: np.ndarray) -> np.ndarray:
        return np.asarray(self.origin) + np.outer(s, self.direction) + np.outer(n, self.normal)

    def in_band(self, points: np.ndarray, eps: float = 0.0) -> np.ndarray:
        """Strictly inside this section's band (eps < n < width - eps) and upstream of x_stop."""
        s, n = self.local(points)
        return (n > eps) & (n < self.width - eps) & (np.asarray(points)[:, 0] < self.x_stop)

    def contains(self, points: np.ndarray, eps: float = 0.0) -> np.ndarray:
        """In the duct's fluid: its band, or its exit section's band beyond x_stop."""
        inside = self.in_band(points, eps)
        if self.exit_section is not None:
            x = np.asarray(points)[:, 0]
            inside |= self.exit_section.in_band(points, eps) & (x >= self.x_stop)
        return inside

    def section_of(self, points: np.ndarray) -> list:
        """(section, mask) pairs: which section's coordinates apply where."""
        if self.exit_section is None:
            return [(self, np.ones(len(points), dtype=bool))]
        beyond = np.asarray(points)[:, 0] >= self.x_stop
        return [(self, ~beyond), (self.exit_section, beyond)]

    def velocity_shape(self, n: np.ndarray) -> np.ndarray:
        """Profile / its centre value at n (0 at the walls)."""
        width = self.profile_width if self.profile_width > 0 else self.width
        xi = np.clip((np.asarray(n) - self.profile_n0) / width, 0.0, 1.0)
        if self.profile == "uniform":
            return np.ones_like(xi)
        if self.profile == "parabolic":
            return 4.0 * xi * (1.0 - xi)
        return power7_shape(xi)


@dataclass(frozen=True)
class NozzleGeometry:
    nozzle: str
    ducts: tuple[Duct, ...]
    slits: tuple[Duct, ...]  # the entrainment slits, as inlets of zero length
    y_slit_top: float  # top of the slit = start of the side wall [m]
    cavity_length: float
    side_wall_slope: float  # tan of the semi-angle

    def cavity_half_height(self, x: np.ndarray) -> np.ndarray:
        return self.y_slit_top + np.maximum(np.asarray(x), 0.0) * self.side_wall_slope

    @property
    def lda_line_x(self) -> float:
        return LDA_LINE_X[self.nozzle]


def nozzle_geometry(nozzle: str, U_gas: float, U_liquid: float | None) -> NozzleGeometry:
    """The ducts of a Table 2 case; ``U_liquid`` None means a gas-only case (no liquid duct)."""
    if nozzle not in NOZZLES:
        raise ValueError(f"nozzle = {nozzle!r} is unknown: allowed {', '.join(NOZZLES)}")
    nz = NOZZLES[nozzle]
    r_l = nz["D_l"] / 2
    r_i = r_l + nz["e_s"]
    r_o = nz["D_g"] / 2
    theta = math.radians(nz["angle_deg"])
    ducts = []
    if U_liquid is not None:
        ducts.append(Duct("liquid", 1, (0.0, -r_l), (1.0, 0.0), 2 * r_l, LIQUID_DUCT_DIAMETERS * nz["D_l"],
                          "parabolic", U_liquid, "liquid"))
    gas_len = GAS_DUCT_DIAMETERS * 2 * nz["H_g"]
    for name, group, sign in (("gas_top", 2, 1.0), ("gas_bottom", 3, -1.0)):
        # n runs away from the axis in both ducts (normal_sign mirrors the lower one).
        if theta == 0.0:
            ducts.append(Duct(name, group, (0.0, sign * r_i), (1.0, 0.0), r_o - r_i, gas_len, "power7", U_gas,
                              "gas", normal_sign=sign))
            continue
        width = (r_o - r_i) * math.cos(theta)
        d = (math.cos(theta), -sign * math.sin(theta))
        exit_section = Duct(name + "_exit", group, (0.0, sign * r_i), d, width, ANGLE_SECTION_LENGTH, "power7",
                            U_gas, "gas", normal_sign=sign)
        x_bend = -ANGLE_SECTION_LENGTH * math.cos(theta)
        lift = ANGLE_SECTION_LENGTH * math.sin(theta)
        # The straight section carries the exit's flow rate U_g width over its height H_g.
        ducts.append(Duct(name, group, (0.0, sign * (r_i + lift)), (1.0, 0.0), r_o - r_i, gas_len + x_bend,
                          "power7", U_gas * width / (r_o - r_i), "gas", normal_sign=sign, x_stop=x_bend,
                          exit_section=exit_section))
    y_lip = r_o + LIP_THICKNESS
    y_top = y_lip + SLIT_HEIGHT
    u_e = ENTRAINMENT_RATIO * U_gas
    slits = (Duct("slit_top", 4, (0.0, y_lip), (1.0, 0.0), SLIT_HEIGHT, 0.0, "uniform", u_e, "gas"),
             Duct("slit_bottom", 5, (0.0, -y_top), (1.0, 0.0), SLIT_HEIGHT, 0.0, "uniform", u_e, "gas"))
    return NozzleGeometry(nozzle, tuple(ducts), slits, y_top, CAVITY_LENGTH,
                          math.tan(math.radians(SIDE_WALL_ANGLE_DEG)))
