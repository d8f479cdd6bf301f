"""Surface-tension cases at one interface threshold: before/after table for the delta fix."""
import json, sys, dataclasses, time
from sphstudy.cases.registry import run_validation, default_numerics
thr = float(sys.argv[1]); out = sys.argv[2]; passes = int(sys.argv[4]) if len(sys.argv) > 4 else 1
jobs = [("laplace", 10, {}), ("laplace", 20, {}), ("laplace", 10, {"start": "gas"}), ("laplace", 20, {"start": "gas"}),
        ("square_droplet", 10, {}), ("axis_droplet", 10, {}),
        ("jet_laplace", 10, {}), ("jet_laplace", 20, {}), ("jet_laplace", 10, {"start": "gas"}), ("jet_laplace", 20, {"start": "gas"}),
        ("oscillating_droplet", 10, {}), ("rayleigh_plateau", 8, {})]
if len(sys.argv) > 3 and sys.argv[3] != "all": jobs = [j for j in jobs if j[0] in sys.argv[3].split(",")]
for name, n, opt in jobs:
    num = dataclasses.replace(default_numerics(name), interface_threshold=thr, normal_smoothing_passes=passes)
    r = run_validation(name, n, threads=1, numerics=num, **opt)
    d = dataclasses.asdict(r) if dataclasses.is_dataclass(r) else r.to_dict()
    d["interface_threshold"] = thr; d["passes"] = passes; d["options"] = opt
    with open(out, "a") as f: f.write(json.dumps(d, default=float) + "\n")
    print(name, n, opt, d["error"], d["wall_s"], flush=True)
