import json, sys, dataclasses
from sphstudy.cases.registry import run_validation, default_numerics
from sphstudy.cases import laplace, droplet
passes = int(sys.argv[1]); out = sys.argv[2]
num = dataclasses.replace(default_numerics("laplace"), normal_smoothing_passes=passes)
r = laplace.run_one(40, droplet.RADIUS, threads=1, numerics=num)
r["passes"] = passes; r["case"] = "laplace_R"
open(out, "a").write(json.dumps(r, default=float) + "\n"); print("laplace R n=40", r["pressure_jump_pa"]/r["laplace_pa"]-1, flush=True)
for name, n in (("oscillating_droplet", 20),):
    num = dataclasses.replace(default_numerics(name), normal_smoothing_passes=passes)
    res = run_validation(name, n, threads=1, numerics=num)
    d = dataclasses.asdict(res); d["passes"] = passes
    open(out, "a").write(json.dumps(d, default=float) + "\n"); print(name, n, d["error"], d["wall_s"], flush=True)
