"""The widths the particle lattice gives the atomizer's ducts, against the nozzle's, at several
spacings (`sphstudy.atomizer.duct_widths`, which `sphstudy run` also records and warns with: see
its docstring for why they differ and what that does to the flow).

    python -P results/open_flow/exit_peak/slot_widths.py [DX_MM ...]   # default 0.4 0.3 0.25 0.2 0.2025 0.15 0.1 0.05

Prints a table; with the default spacings it also writes slot_widths.json beside it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from sphstudy.atomizer.duct_widths import duct_widths
from sphstudy.atomizer.scene import build_atomizer_scene

HERE = Path(__file__).resolve().parent
CASES = {"PAR": "PL6", "ANG": "AL2M5"}  # a liquid case of each nozzle: it has every duct
DEFAULT_DX_MM = (0.4, 0.3, 0.25, 0.2, 0.2025, 0.15, 0.1, 0.05)


def main(argv: list[str]) -> None:
    spacings = [float(a) for a in argv] or list(DEFAULT_DX_MM)
    table = []
    for case in CASES.values():
        for dx_mm in spacings:
            for w in duct_widths(build_atomizer_scene(case, dx_mm * 1e-3)):
                table.append({"case": case, "dx_mm": dx_mm, **w.as_dict()})
    print(f"{'case':6} {'duct':30} {'dx [mm]':>8} {'nozzle [mm]':>11} {'rows':>5} {'lattice [mm]':>12} {'ratio':>6}")
    for r in table:
        print(f"{r['case']:6} {r['duct']:30} {r['dx_mm']:8.4g} {r['nozzle_width_m'] * 1e3:11.3f} {r['rows']:5d} "
              f"{r['lattice_width_m'] * 1e3:12.3f} {r['ratio']:6.3f}")
    if not argv:
        (HERE / "slot_widths.json").write_text(json.dumps(table, indent=1) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
