"""`open_channel`'s developed pressure gradient at another Mach number, one JSON line.

    python -P results/open_flow/open_channel_mach.py N MACH default|tvf1 >> results/open_flow/open_channel_mach.jsonl

A test of one lead: with the transport velocity the gradient sat 2.0-2.6 % below the compressible
law at Mach 0.15 (n = 20, 40), about the law's own compressible share 1.2 M^2 = 2.7 %, as if the
gas's acceleration along the channel were missing. At Mach 0.3 that share is 10.8 %, so the lead
predicts about -8 %. The case has no Mach parameter for its developed flow (its constants are
the module's), so this overrides them: Re = 40 kept (mu scales with U), t_end follows mu, p_back
a quarter of the dynamic pressure as in the case. One thread.
"""
import functools, json, sys
from sphstudy.cases import open_channel as oc
from sphstudy.config import Numerics
n, mach, scheme = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
U = mach * oc.C
oc.MACH, oc.U_B = mach, U
oc.MU = oc.RHO0 * U * oc.H / oc.REYNOLDS
oc.T_END = 0.75 * oc.H**2 / (oc.MU / oc.RHO0)
oc.P_BACK = 0.25 * oc.RHO0 * U**2
orig = oc.build_scene
oc.build_scene = functools.partial(orig, inlet_speed=U)
numerics = Numerics(transport_velocity=1.0) if scheme == "tvf1" else None
r = oc.run(n=n, threads=1, numerics=numerics, p_back=oc.P_BACK)
g, ge = r.extra["pressure_gradient_pa_per_m"], r.extra["pressure_gradient_exact_pa_per_m"]
print(json.dumps({"n": n, "mach": mach, "scheme": scheme, "vs_compressible": g / ge - 1,
                  "vs_incompressible": g / (ge * (1 - 1.2 * mach**2)) - 1,
                  "se": r.extra["pressure_gradient_standard_error"], "profile": r.error, "wall_s": r.wall_s}))
