"""The ducts' widths on the particle lattice (sphstudy.atomizer.duct_widths), against a count of
lattice rows made here from the nozzle's dimensions alone, and the study preset's spacing."""

import math

import numpy as np
import pytest

from sphstudy.atomizer.duct_widths import duct_widths, width_warning
from sphstudy.atomizer.presets import preset
from sphstudy.atomizer.scene import build_atomizer_scene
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
