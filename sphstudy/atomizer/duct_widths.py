"""The widths the particle lattice gives an atomizer scene's ducts, against the nozzle's.

Every region of a scene sits on one global lattice ((i + 1/2) dx, (j + 1/2) dx), so that ducts,
slits and cavity meet without a seam (scene.py, `_global_lattice`). A duct therefore holds a
whole number of particle rows across its straight section, and its no-slip walls act half a
spacing beyond its outermost fluid rows: its width on the lattice is rows x dx, which can differ
from the nozzle's by up to one spacing. The gas inflow (1/7-power profile) is scaled to carry
the case's flow rate U width exactly, so a gas slot narrower on the lattice carries its gas
faster, by width / (rows dx). The liquid's inflow is the centre plane of a pipe's parabola,
not scaled: a liquid duct narrower on the lattice gives a jet as much thinner at the same speeds.

At 0.2 mm the parallel nozzle's gas slots (walls 1.1 and 2.7 mm from the axis, which fall on
lattice rows there) hold 7 rows, 1.4 mm of their 1.6 mm: the gas leaves 14 % faster than U_g.
The mean u 1 mm inside the slot then peaks at 1.07 of the slot profile's 8/7 U_g, where a
slot of 5 rows (1.5 mm at 0.3 mm) gives 0.99 and one of 7 rows at 0.25 mm (1.75 mm) 0.86: the
same 0.925-0.94 of the width-corrected peak at all three (results/open_flow/exit_peak/).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..config import KIND_CODES

#: A duct's width on the lattice may differ from the nozzle's by this fraction before a run
#: says so: 2 % of the speed is within the noise of a 20 ms record's mean profile.
WARN_ABOVE = 0.02
#: Rows are counted in a column this far upstream of the face, or of an inclined exit
#: section's bend (its straight section: an inclined section crosses the lattice obliquely,
#: and its width on the lattice is right on average along it).
COLUMN_UPSTREAM = 1e-3  # [m]


@dataclass(frozen=True)
class DuctWidth:
    duct: str
    rows: int
    lattice_width_m: float
    nozzle_width_m: float
    keeps_flow_rate: bool  # the inflow scaled to the case's flow rate (gas), or not (liquid)

    @property
    def ratio(self) -> float:
        """Lattice width / nozzle width."""
        return self.lattice_width_m / self.nozzle_width_m

    def as_dict(self) -> dict:
        return asdict(self) | {"ratio": self.ratio}


def duct_widths(built) -> list[DuctWidth]:
    """The straight sections' widths on the lattice of an AtomizerScene (scene.py), one per duct
    with fluid (the entrainment slits, inlets of zero length, have none). The ducts run along x."""
    scene, dx = built.scene, built.dx
    fluid = scene.kind == KIND_CODES["fluid"]
    out = []
    for group, duct in sorted(built.duct_of_group.items()):
        if duct.length <= 0:
            continue
        x = min(0.0, duct.x_stop) - COLUMN_UPSTREAM
        x_row = (np.round(x / dx - 0.5) + 0.5) * dx
        column = np.abs(scene.positions[:, 0] - x_row) < 1e-6 * dx
        rows = int((fluid & column & (scene.group == group)).sum())
        name = duct.name if duct.exit_section is None else f"{duct.name} (straight section)"
        out.append(DuctWidth(name, rows, rows * dx, duct.width, duct.profile != "parabolic"))
    return out


def width_warning(widths: list[DuctWidth], dx: float) -> str | None:
    """One line naming the ducts whose lattice width is off by more than WARN_ABOVE, or None."""
    off = [w for w in widths if abs(w.ratio - 1.0) > WARN_ABOVE]
    if not off:
        return None
    parts = []
    for w in off:
        if w.keeps_flow_rate:
            change = 1 / w.ratio - 1
            effect = f"its gas {100 * abs(change):.0f} % {'faster' if change > 0 else 'slower'} (the flow rate kept)"
        else:
            change = w.ratio - 1
            effect = f"a jet {100 * abs(change):.0f} % {'wider' if change > 0 else 'thinner'} at the profile's speeds"
        parts.append(f"{w.duct} {w.rows} rows, {w.lattice_width_m * 1e3:.3f} mm of {w.nozzle_width_m * 1e3:.3f} mm: "
                     f"{effect}")
    return (f"at dx = {dx * 1e3:.4g} mm the lattice gives {'; '.join(parts)}. The study preset's 0.2025 mm "
            "and 0.1 mm give every duct within 1.3 % of its width.")
