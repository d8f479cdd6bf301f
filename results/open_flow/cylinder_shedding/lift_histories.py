"""The lift histories of the 2D-2 runs (validate_cylinder_shedding.jsonl), low-passed as the
case's analysis does, one panel per run, with the benchmark's amplitude: lift_histories.png.

    python results/open_flow/cylinder_shedding/lift_histories.py    # from the repository root
"""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from sphstudy.cases import cylinder_shedding as cs

here = Path(__file__).parent


def scheme(numerics: dict, history: dict) -> str:
    if numerics["transport_velocity"]:
        # Records from before stop 27 lack the stress term's wall pairs in their force.
        part = "with" if "c_d_transport" in history else "no"
        return f"transport velocity F = {numerics['transport_velocity']:g} ({part} transport part)"
    return f"shifting A = {numerics['shifting']:g}"


runs = [json.loads(line) for line in (here.parent / "validate_cylinder_shedding.jsonl").read_text().splitlines()]
runs = [r for r in runs if "force_history" in r]
fig, axes = plt.subplots(len(runs), 1, figsize=(10, 2.1 * len(runs)), sharex=True, squeeze=False)
for ax, r in zip(axes[:, 0], runs):
    t, cl = np.asarray(r["force_history"]["t_s"]), np.asarray(r["force_history"]["c_l"])
    shed = cs.shedding_frequency(t, cl, 0.5 * r["t_end_s"])
    ax.plot(t, cl, lw=0.3, color="0.75")
    ax.plot(t, shed["smooth"], lw=1.2)
    for s in (-1, 1):
        ax.axhline(s * cs.CL_MAX_REFERENCE, ls="--", color="k", lw=0.8)
    st = "no periodic shedding" if shed["frequency_hz"] is None else \
        f"St = {shed['frequency_hz'] * cs.cylinder.D / cs.U_MEAN:.3f}"
    ax.set(ylim=(-2.5, 2.5), ylabel="C_L",
           title=f"N = {r['n']}, {scheme(r['numerics'], r['force_history'])}, "
                 f"p_back = {r['p_back_pa'] / (cs.cylinder.RHO0 * cs.U_MAX**2):g} rho U_m^2: {st} "
                 f"(periods in the second half {shed['periods']}, spread {shed['period_spread']:.2f})")
    ax.title.set_fontsize(8)
axes[-1, 0].set_xlabel("t [s]")
fig.suptitle(f"Schaefer & Turek 2D-2 (Re = 100): lift, each sample (grey) and low-passed at {cs.LOWPASS_HZ:g} Hz; "
             "dashed: the benchmark's C_L max", fontsize=10)
fig.tight_layout()
fig.savefig(here / "lift_histories.png", dpi=100)
