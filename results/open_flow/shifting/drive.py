"""Run CASE at PRESET to T_END with the quiet scheme plus overrides; print gas quality.

    python drive.py CASE PRESET T_END TAG [OPTIONS_JSON [OUT_ROOT]]

OPTIONS_JSON: scheme fields, and Numerics fields prefixed num_ (e.g. {"num_riemann_dissipation": 0.0}).
"""
import dataclasses, json, sys, time
from pathlib import Path
from sphstudy.atomizer.presets import preset
from sphstudy.atomizer.run import AtomizerRun
from sphstudy.atomizer.schemes import scheme
from sphstudy.atomizer.gas_quality import gas_quality
case, pre, t_end, tag = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
opts = json.loads(sys.argv[5]) if len(sys.argv) > 5 else {}
sch = scheme("quiet")
num_opts = {k[4:]: v for k, v in opts.items() if k.startswith("num_")}
sch_opts = {k: v for k, v in opts.items() if not k.startswith("num_")}
sch = dataclasses.replace(sch, numerics=dataclasses.replace(sch.numerics, **num_opts), **sch_opts)
out = Path(sys.argv[6] if len(sys.argv) > 6 else "runs") / f"{case}_{tag}"  # the run folder: OUT_ROOT/CASE_TAG
p = preset(pre).replace(t_end=t_end, snapshot_rate=4000, threads=1)
t0 = time.time()
try:
    rec = AtomizerRun(case, p, out, progress=False, scheme=sch).run()
    q = gas_quality(out, case, t_from=min(1e-3, 0.5 * t_end))
    print(json.dumps({"case": case, "tag": tag, "opts": opts, "ok": True, "wall_s": time.time() - t0,
                      **{k: v for k, v in q.items() if not isinstance(v, list)}}))
except Exception as e:
    print(json.dumps({"case": case, "tag": tag, "opts": opts, "ok": False, "wall_s": time.time() - t0, "error": str(e)[:600]}))
