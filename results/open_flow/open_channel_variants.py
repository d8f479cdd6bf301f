"""One variant of `open_channel`, printed as a JSON line (appended to open_channel_variants.jsonl).

    python -P results/open_flow/open_channel_variants.py N VARIANT [SAMPLES]

VARIANT is `default` (the case as `sphstudy validate open_channel` runs it), `p_back0` and
`p_back1` (no background pressure, one dynamic pressure rho U_b^2 instead of a quarter),
`no_shifting`, `tvf1` (the transport velocity, F = 1, instead of shifting), `tvf1_p_back0` (the
same with no background pressure in the momentum, as Adami et al. 2013), `morris` (Morris et
al.'s viscous operator with the case's shifting), `riemann` (the atomizer's `quiet` numerics:
the Riemann pair-pressure dissipation, no shifting), `riemann_shifting` (both) or `mach0.3` (only the first pulse, with the
inlet at Mach 0.3, where the mass-flux inlet and the impulsive piston differ by 24 %). SAMPLES
(default 200) is the number of snapshots over the second half: another number is another
realisation of the same run (its stops split other steps), which is how the spread of the
pressure gradient from one realisation to the next was measured. One thread.
"""

import json
import sys

from sphstudy.atomizer.schemes import RIEMANN_SLOPE
from sphstudy.cases import open_channel
from sphstudy.config import Numerics
from sphstudy.simulation import Simulation

VARIANTS = {
    "default": {},
    "p_back0": {"p_back_over_dynamic": 0.0},
    "p_back1": {"p_back_over_dynamic": 1.0},
    "no_shifting": {"numerics": Numerics()},
    "tvf1": {"numerics": Numerics(transport_velocity=1.0)},
    "tvf1_p_back0": {"numerics": Numerics(transport_velocity=1.0), "p_back_over_dynamic": 0.0},
    "morris": {"numerics": Numerics(shifting=2.0, viscosity="morris1997")},
    "riemann": {"numerics": Numerics(riemann_dissipation=RIEMANN_SLOPE)},
    "riemann_shifting": {"numerics": Numerics(shifting=2.0, riemann_dissipation=RIEMANN_SLOPE)},
}


def main():
    n, name = int(sys.argv[1]), sys.argv[2]
    samples = int(sys.argv[3]) if len(sys.argv) > 3 else open_channel.COUNT_SAMPLES
    command = f"python -P results/open_flow/open_channel_variants.py {' '.join(sys.argv[1:])}"
    if name == "mach0.3":
        U = 0.3 * open_channel.C
        sim = Simulation(open_channel.build_scene(n, inlet_speed=U), threads=1)
        pulse = open_channel.first_pulse(sim)
        print(json.dumps({"variant": name, "n": n, "inlet_speed_m_s": U, "first_pulse_pa": pulse,
                          "inlet_pulse_pa": open_channel.inlet_pressure(U),
                          "piston_pulse_pa": open_channel.piston_pressure(U),
                          "first_pulse_over_inlet": pulse / open_channel.inlet_pressure(U) - 1.0,
                          "first_pulse_over_piston": pulse / open_channel.piston_pressure(U) - 1.0,
                          "command": command}))
        return
    options = VARIANTS[name]
    p_back = (options["p_back_over_dynamic"] * open_channel.RHO0 * open_channel.U_B**2
              if "p_back_over_dynamic" in options else open_channel.P_BACK)
    r = open_channel.run(n=n, threads=1, numerics=options.get("numerics"), p_back=p_back, count_samples=samples)
    record = {"variant": name, "n": n, "count_samples": samples, "p_back_pa": p_back,
              "profile_error": r.error, "steps": r.steps, "particles": r.particles, "wall_s": r.wall_s,
              **r.extra, "command": command}
    record["pressure_gradient_over_exact"] = record["pressure_gradient_pa_per_m"] / record["pressure_gradient_exact_pa_per_m"] - 1.0
    print(json.dumps(record))


if __name__ == "__main__":
    main()
