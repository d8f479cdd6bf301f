"""The widths the particle lattice gives the atomizer's ducts, against the nozzle's, at several
spacings (`sphstudy.atomizer.duct_widths`, which `sphstudy run` also records and warns with: see
its docstring for why they differ and what that does to the flow).

    python -P results/open_flow/exit_peak/slot_widths.py [DX_MM ...]   # default 0.4 0.3 0.25 0.2 0.2025 0.15 0.1 0.05

Prints a table; with the default spacings it also writes slot_widths.json beside it. For the
angle nozzle's inclined exit sections, which cross the lattice obliquely, the width is the mean
one: the particles of its middle 60 % (away from the bend and the face) times dx^2, over that
part's length.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from sphstudy.atomizer.duct_widths import duct_widths
from sphstudy.atomizer.scene import build_atomizer_scene
from sphstudy.config import KIND_CODES

HERE = Path(__file__).resolve().parent
CASES = {"PAR": "PL6", "ANG": "AL2M5"}  # a liquid case of each nozzle: it has every duct
DEFAULT_DX_MM = (0.4, 0.3, 0.25, 0.2, 0.2025, 0.15, 0.1, 0.05)


def inclined_widths(built) -> list[dict]:
    """Mean width on the lattice / nozzle width of each inclined exit section."""
    s, dx = built.scene, built.dx
    out = []
    for group, duct in sorted(built.duct_of_group.items()):
        e = duct.exit_section
        if e is None:
            continue
        fluid = (s.kind == KIND_CODES["fluid"]) & (s.group == group)
        along, _ = e.local(s.positions[fluid])
        middle = (along > -0.8 * e.length) & (along < -0.2 * e.length)
        width = middle.sum() * dx * dx / (0.6 * e.length)
        out.append({"duct": f"{duct.name} (inclined section, mean)", "rows": None, "lattice_width_m": width,
                    "nozzle_width_m": e.width, "keeps_flow_rate": True, "ratio": width / e.width})
    return out


def main(argv: list[str]) -> None:
    spacings = [float(a) for a in argv] or list(DEFAULT_DX_MM)
    table = []
    for case in CASES.values():
        for dx_mm in spacings:
            built = build_atomizer_scene(case, dx_mm * 1e-3)
            for w in [w.as_dict() for w in duct_widths(built)] + inclined_widths(built):
                table.append({"case": case, "dx_mm": dx_mm, **w})
    print(f"{'case':6} {'duct':36} {'dx [mm]':>8} {'nozzle [mm]':>11} {'rows':>5} {'lattice [mm]':>12} {'ratio':>6}")
    for r in table:
        print(f"{r['case']:6} {r['duct']:36} {r['dx_mm']:8.4g} {r['nozzle_width_m'] * 1e3:11.3f} {r['rows'] if r['rows'] is not None else '-':>5} "
              f"{r['lattice_width_m'] * 1e3:12.3f} {r['ratio']:6.3f}")
    if not argv:
        (HERE / "slot_widths.json").write_text(json.dumps(table, indent=1) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
