"""One run of the confined cylinder (`sphstudy.cases.cylinder`) with another regularisation or
duration, printed as one JSON line for cylinder_variants.jsonl (the drag history left out).

    python results/open_flow/cylinder_variants.py N VARIANT [T_END [P_BACK]]    # e.g. 15 tvf1 6 1.0

P_BACK is the background pressure over rho U_m^2 (default 0.25, the case's until stop 30, which its
records without a P_BACK ran at; the case's own is now 0). A VARIANT `tvfF`
not listed below is the transport velocity with the factor F (e.g. tvf0.1: p_b = 0.1 rho0 c^2).
"""

import dataclasses
import json
import sys

from sphstudy.cases import cylinder
from sphstudy.cli import _json_default
from sphstudy.config import Numerics

VARIANTS = {
    "default": cylinder.SHIFTING_NUMERICS,  # the case's default until stop 28, as the records name it
    # p_b - p_a: the background pressure leaves the momentum (the force on the walls is then the
    # reaction of pair forces that no longer balance, see the record's note)
    "diff_shift2": Numerics(viscosity="morris1997", shifting=2.0, pressure_gradient="difference"),
    "diff_tvf1": Numerics(viscosity="morris1997", transport_velocity=1.0, pressure_gradient="difference"),
    # Adami et al. 2013's transport velocity with their F = 1 in place of shifting
    "tvf1": Numerics(viscosity="morris1997", transport_velocity=1.0),
}

n, name = int(sys.argv[1]), sys.argv[2]
if name not in VARIANTS and name.startswith("tvf"):
    VARIANTS[name] = Numerics(viscosity="morris1997", transport_velocity=float(name[3:]))
t_end = float(sys.argv[3]) if len(sys.argv) > 3 else cylinder.T_END
p_back = (float(sys.argv[4]) * cylinder.RHO0 * cylinder.U_MAX**2 if len(sys.argv) > 4 else cylinder.P_BACK_BEFORE)
command = f"python results/open_flow/cylinder_variants.py {' '.join(sys.argv[1:])}"
try:
    result = cylinder.run(n=n, threads=1, numerics=VARIANTS[name], t_end=t_end,
                          p_back=p_back).to_dict()
    result.pop("drag_history", None)
except Exception as exc:  # a blow-up is a result too
    result = {"name": "cylinder", "n": n, "blew_up": str(exc), "t_end_s": t_end, "p_back_pa": p_back}
result.update(command=command, variant=name, numerics=dataclasses.asdict(VARIANTS[name]))
print(json.dumps(result, default=_json_default))
