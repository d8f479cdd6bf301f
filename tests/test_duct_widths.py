"""The ducts' widths on the particle lattice (sphstudy.atomizer.duct_widths), against a count of
lattice rows made here from the nozzle's dimensions alone, and the study preset's spacing."""

import dataclasses
import math

import numpy as np
import pytest

from sphstudy.atomizer.duct_widths import duct_widths, width_warning
from sphstudy.atomizer.presets import preset
from sphstudy.atomizer.scene import build_atomizer_scene
from sphstudy.atomizer.schemes import DEFAULT_SCHEME, scheme
from sphstudy.config import KIND_CODES
from sphstudy.cases.table import NOZZLES


def rows_strictly_inside(lo: float, hi: float, dx: float) -> int:
    """Rows y = (j + 1/2) dx with lo < y < hi (a row on a wall line belongs to the wall)."""
    j = np.arange(math.floor(lo / dx) - 2, math.ceil(hi / dx) + 2)
    y = (j + 0.5) * dx
    return int(((y > lo + 1e-9 * dx) & (y < hi - 1e-9 * dx)).sum())


def expected_rows(nozzle: str, dx: float) -> dict:
    """Rows across the liquid duct and the upper gas duct's straight section, from Table 1's
    dimensions: the liquid |y| < D_l / 2; the gas slot from D_l / 2 + e_s to D_g / 2, lifted in the
    angle nozzle by its inclined section's rise, 2 H_g sin(30 deg)."""
    nz = NOZZLES[nozzle]
    r_i = nz["D_l"] / 2 + nz["e_s"]
    lift = 2 * nz["H_g"] * math.sin(math.radians(nz["angle_deg"]))
    gas = "gas_top" if nz["angle_deg"] == 0 else "gas_top (straight section)"
    return {"liquid": rows_strictly_inside(-nz["D_l"] / 2, nz["D_l"] / 2, dx),
            gas: rows_strictly_inside(r_i + lift, nz["D_g"] / 2 + lift, dx)}


@pytest.mark.parametrize("case", ["PL6", "AL2M5"])
@pytest.mark.parametrize("dx_mm", [0.3, 0.25, 0.2, 0.2025, 0.15])
def test_rows_in_the_scene_are_the_lattice_rows_inside_the_nozzle(case, dx_mm):
    dx = dx_mm * 1e-3
    built = build_atomizer_scene(case, dx)
    found = {w.duct: w.rows for w in duct_widths(built)}
    expected = expected_rows(built.case.nozzle, dx)
    for duct, rows in expected.items():
        assert found[duct] == rows, (duct, found)
    # The two gas ducts are mirror images.
    assert found["gas_bottom" if "gas_top" in found else "gas_bottom (straight section)"] == found[
        "gas_top" if "gas_top" in found else "gas_top (straight section)"]


def test_at_0_2_mm_the_parallel_gas_slot_loses_a_row_and_the_run_says_so():
    # 1.1 and 2.7 mm are odd multiples of 0.1 mm: both walls fall on rows, 7 rows of 0.2 mm
    # remain of the 1.6 mm slot (8 would fill it).
    built = build_atomizer_scene("PL6", 2e-4)
    widths = {w.duct: w for w in duct_widths(built)}
    assert widths["gas_top"].rows == 7
    assert widths["gas_top"].ratio == pytest.approx(0.875)
    message = width_warning(list(widths.values()), 2e-4)
    assert "gas_top 7 rows, 1.400 mm of 1.600 mm: its gas 14 % faster" in message
    assert "liquid" not in message  # 10 rows, exactly its 2 mm


def test_the_study_preset_realises_every_duct_of_both_nozzles():
    dx = preset("study").dx
    for case in ("PL6", "AL2M5"):
        widths = duct_widths(build_atomizer_scene(case, dx))
        # 1.3 %: the nearest a spacing about 0.2 mm gets for 2.0, 1.6 and 0.1 mm at once
        # (0.2025 mm: 10 and 8 rows).
        assert all(abs(w.ratio - 1) < 0.013 for w in widths), widths
        assert width_warning(widths, dx) is None


def _inflow_rows(built, duct_name: str):
    """(row n, mean prescribed u) of a duct's inflow buffer, row by row across it."""
    sc = built.scene
    group = next(g for g, d in built.duct_of_group.items() if d.name == duct_name)
    duct = next(d for d in built.geometry.ducts if d.name == duct_name)
    buffer = (np.asarray(sc.kind) == KIND_CODES["inflow"]) & (np.asarray(sc.group) == group)
    _, n = duct.local(sc.positions[buffer])
    rows = np.round((n - n.min()) / sc.dx).astype(int)
    u_buffer = sc.wall_velocity[buffer, 0]
    u = np.array([u_buffer[rows == k].mean() for k in range(rows.max() + 1)])
    return n.min() + sc.dx * np.arange(rows.max() + 1), u


@pytest.mark.parametrize("case", ["PG6", "AG6"])
def test_the_inflow_profile_on_the_lattice_is_symmetric_about_its_rows(case):
    """At 0.2025 mm the parallel slot's 8 rows sit 0.0875 mm off the nozzle's walls: the nozzle's
    1/7-power profile, evaluated on those rows, is lopsided (its inner row at 0.56 of the peak, its
    outer at 0.80; AG6's straight section alike). Evaluated between the lattice's walls, half a
    spacing beyond the outer rows, the rows mirror each other; both carry the slot's flow rate (the centre value is scaled to it).
    Both are built and compared here; the option is not the default (Scheme.inflow_profile_on_lattice)."""
    dx = 2.025e-4
    sch = scheme(DEFAULT_SCHEME)
    nominal = build_atomizer_scene(case, dx, scheme=sch)
    on_lattice = build_atomizer_scene(case, dx, scheme=dataclasses.replace(sch, inflow_profile_on_lattice=True))
    n0, u0 = _inflow_rows(nominal, "gas_top")
    n1, u1 = _inflow_rows(on_lattice, "gas_top")
    assert np.array_equal(n0, n1)
    # Mirror rows agree to rounding with the option, and differ by over a tenth of the peak without it.
    assert np.max(np.abs(u1 - u1[::-1])) < 1e-9 * u1.max()
    assert abs(u0[0] - u0[-1]) > 0.1 * u0.max()  # 0.24 (PG6) and 0.13 (AG6) of it, measured
    # The same flow rate per unit depth through the buffer, sum u dx; the nozzle's U_g H_g to
    # within what the inlet's length in whole spacings allows (the scene scales the centre value
    # over its inlet section, dx / length = 0.9 %; 0.34 % and 0.07 % measured).
    duct = next(d for d in nominal.geometry.ducts if d.name == "gas_top")
    assert u1.sum() == pytest.approx(u0.sum(), rel=1e-9)
    assert u0.sum() * dx == pytest.approx(duct.bulk_velocity * duct.width, rel=dx / duct.length)
    # The outer rows sit half a spacing inside the lattice's walls, the middle two half a spacing
    # off its centre line: for R rows (even) their ratio on the 1/7 law is (1 / (R - 1))^(1/7).
    assert len(u1) % 2 == 0
    assert u1[0] / u1.max() == pytest.approx((1.0 / (len(u1) - 1)) ** (1 / 7), rel=1e-9)
