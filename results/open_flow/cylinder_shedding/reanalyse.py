"""Re-derive every 2D-2 record's analysed fields (Strouhal number, periods, peak coefficients,
mean drag) from the force history it stores, with the case's current analysis
(`cylinder_shedding.analyse_forces`), and rewrite validate_cylinder_shedding.jsonl in place.
Records without a history (a run that blew up) are kept as they are.

    python results/open_flow/cylinder_shedding/reanalyse.py    # from the repository root
"""

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

from sphstudy.cases import cylinder_shedding as cs

SHEDDING_ONLY = ("strouhal", "strouhal_error", "shedding_frequency_hz", "drag_coefficient_max",
                 "lift_coefficient_max", "drag_noise_rms")

records = Path(__file__).parent.parent / "validate_cylinder_shedding.jsonl"
out = []
for line in records.read_text().splitlines():
    r = json.loads(line)
    if "force_history" in r:
        h = r["force_history"]
        error, fields = cs.analyse_forces(np.asarray(h["t_s"]), np.asarray(h["c_d"]), np.asarray(h["c_l"]),
                                          r["t_end_s"])
        for key in SHEDDING_ONLY:
            r.pop(key, None)
        r.pop("note", None)
        r.update(fields)
        # JSON has no infinity: a lift that does not shed has no error, and says why.
        r["error"] = None if math.isinf(error) else error
        if not fields["shedding"]:
            r["note"] = "no periodic shedding: the lift's periods scatter by more than MAX_PERIOD_SPREAD or are too few"
        r["force_history"] = r.pop("force_history")  # the long history after the fields a reader looks for
    out.append(json.dumps(r))
fd, tmp = tempfile.mkstemp(dir=records.parent, suffix=".tmp")
with os.fdopen(fd, "w") as f:
    f.write("\n".join(out) + "\n")
os.replace(tmp, records)
for r in map(json.loads, out):
    print(r["n"], r.get("numerics", "default"), r["p_back_pa"], "blew up" if "blew_up" in r else
          (f"St {r['strouhal']:.4f} +- {r['strouhal_error']:.4f}, C_L max {r['lift_coefficient_max']:.2f}, "
           f"C_D max {r['drag_coefficient_max']:.2f}" if r["shedding"] else "no shedding"),
          "periods", r.get("periods"), "spread", r.get("period_spread"), "mean C_D", r.get("drag_coefficient_mean"))
