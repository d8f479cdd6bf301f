"""The paper's Tables 1-3 as data, and the non-dimensional numbers of its Eq. 1 computed from
them (issue 6 builds the atomizer scenes on these).

Scales that reproduce Table 2 (checked case by case in tests/test_table.py):
* Re_g = rho_g U_g D_h / mu_g with D_h = 2 H_g (the gas slot's hydraulic diameter, 3.2 mm);
* We = rho_g (2 H_g) (U_g - U_l)^2 / sigma: the length is 2 H_g, not D_l, and the velocity the
  gas-liquid relative velocity;
* M = rho_g U_g^2 / (rho_l U_l^2); GLR = mdot_g / mdot_l; Oh = mu_l / sqrt(D_l rho_l sigma).
With rho_g = 1.204 kg/m^3 (air at 20 C, which Table 1 rounds to 1.2) and mu_g = 1.72e-5 Pa s
(Table 1: 1.73e-5, which puts Re_g 0.1k low) every L1 and gas-only case matches to the table's
rounding; the L2 cases stay 0.3 % off in M and We (AL2M5: We 275 against 274), unexplained.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# Table 1. Mass flow [kg/h] and bulk velocity [m/s] of the liquids; the gas's follow the case.
FLUIDS = {
    "L1": {"rho": 1233.0, "mu": 0.2, "sigma": 0.0646, "mdot_kg_h": 10.0, "U": 0.717},
    "L2": {"rho": 1236.0, "mu": 0.3, "sigma": 0.0643, "mdot_kg_h": 10.0, "U": 0.713},
    "Gas": {"rho": 1.2, "mu": 1.73e-5},
}
# The gas properties that reproduce Table 2's numbers (see the module docstring).
GAS_RHO_TABLE2 = 1.204
GAS_MU_TABLE2 = 1.72e-5

# Section "Experiment": nozzle dimensions [m] and the gas stream's angle to the axis [degrees].
NOZZLES = {
    "PAR": {"D_l": 2.0e-3, "H_g": 1.6e-3, "e_s": 0.1e-3, "D_g": 5.4e-3, "angle_deg": 0.0},
    "ANG": {"D_l": 2.0e-3, "H_g": 1.6e-3, "e_s": 0.5e-3, "D_g": 6.2e-3, "angle_deg": 30.0},
}


@dataclass(frozen=True)
class Case:
    """A row of Table 2 (inputs) with the numbers the paper printed (for comparison only)."""

    name: str
    nozzle: str  # "PAR" or "ANG"
    liquid: str | None  # "L1", "L2" or None for a gas-only case
    mdot_gas_kg_h: float
    U_gas: float  # [m/s]
    printed: dict  # Table 2's GLR, Re_g (x 1000), We, M
    mode_experiment: str | None = None  # Table 3
    mode_paper_simulation: str | None = None  # Table 3


def _case(name, nozzle, liquid, mdot, U, glr, re, we, m, exp=None, sim=None):
    return Case(name, nozzle, liquid, mdot, U, {"GLR": glr, "Re_g_k": re, "We": we, "M": m}, exp, sim)


CASES = {c.name: c for c in (
    _case("PG6", "PAR", None, 6, 81.9, None, 18.3, None, None),
    _case("PG8", "PAR", None, 8, 107.8, None, 24.1, None, None),
    _case("PL4", "PAR", "L1", 4, 54.9, 0.4, 12.3, 175, 5.72, "Puls.", "Puls."),
    _case("PL6", "PAR", "L1", 6, 81.9, 0.6, 18.3, 393, 12.7, "Puls.", "Puls./Flap."),
    _case("PL8", "PAR", "L1", 8, 107.8, 0.8, 24.1, 684, 22.1, "Puls.", "Flap."),
    _case("AG4", "ANG", None, 4, 54.9, None, 12.3, None, None),
    _case("AG6", "ANG", None, 6, 81.9, None, 18.3, None, None),
    _case("AL1M4", "ANG", "L1", 4, 54.9, 0.4, 12.3, 175, 5.72, "Puls.", "Flap."),
    _case("AL1M5", "ANG", "L1", 5, 68.5, 0.5, 15.3, 274, 8.91, "Puls.", "Flap."),
    _case("AL1M6", "ANG", "L1", 6, 81.9, 0.6, 18.3, 393, 12.74, "Puls.", "Flap."),
    _case("AL2M4", "ANG", "L2", 4, 54.9, 0.4, 12.3, 176, 5.76, "Flap.", "Puls./Flap."),
    _case("AL2M5", "ANG", "L2", 5, 68.5, 0.5, 15.3, 274, 8.96, "Flap.", "Flap."),
    _case("AL2M6", "ANG", "L2", 6, 81.9, 0.6, 18.3, 395, 12.81, "Puls./Flap.", "Flap."),
)}


def case(name: str) -> Case:
    if name not in CASES:
        raise ValueError(f"unknown case {name!r}: allowed {', '.join(CASES)}")
    return CASES[name]


def dimensionless(c: Case, rho_g: float = GAS_RHO_TABLE2, mu_g: float = GAS_MU_TABLE2) -> dict:
    """Re_g, We, Oh, GLR and M of a case (Eq. 1), from its inputs and Tables 1 and the nozzle."""
    nz = NOZZLES[c.nozzle]
    d_h = 2 * nz["H_g"]
    out = {"Re_g": rho_g * c.U_gas * d_h / mu_g, "We": None, "Oh": None, "GLR": None, "M": None}
    if c.liquid is not None:
        liq = FLUIDS[c.liquid]
        out["We"] = rho_g * d_h * (c.U_gas - liq["U"]) ** 2 / liq["sigma"]
        out["Oh"] = liq["mu"] / math.sqrt(nz["D_l"] * liq["rho"] * liq["sigma"])
        out["GLR"] = c.mdot_gas_kg_h / liq["mdot_kg_h"]
        out["M"] = rho_g * c.U_gas**2 / (liq["rho"] * liq["U"] ** 2)
    return out


def rows() -> list[dict]:
    """One record per case: inputs, computed numbers, the paper's printed ones and Table 3."""
    out = []
    for c in CASES.values():
        d = dimensionless(c)
        out.append({"case": c.name, "nozzle": c.nozzle, "liquid": c.liquid or "gas only",
                    "mdot_gas_kg_h": c.mdot_gas_kg_h, "U_gas_m_s": c.U_gas,
                    "GLR": d["GLR"], "Re_g": d["Re_g"], "We": d["We"], "Oh": d["Oh"], "M": d["M"],
                    "printed": c.printed, "mode_experiment": c.mode_experiment,
                    "mode_paper_simulation": c.mode_paper_simulation})
    return out
