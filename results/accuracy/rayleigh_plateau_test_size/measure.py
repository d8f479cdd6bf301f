"""The size of tests/test_slice_terms.py::test_rayleigh_plateau_grows_only_with_the_hoop_term:
the growth rate at ka = 0.7 with the hoop term (10 samples, one thread) and the planar sheet's
control, over the full window (2.5 e-foldings) or over the jet's own window. Prints one JSON
record per run; steps x particles is the run's cost in particle-steps.

    python -P results/accuracy/rayleigh_plateau_test_size/measure.py N full|jet >> runs.jsonl
"""

import json
import sys
import time

from sphstudy.cases import rayleigh_plateau


def timed(**kwargs) -> dict:
    t0 = time.perf_counter()
    r = rayleigh_plateau.growth(ka=0.7, threads=1, samples=10, **kwargs)
    r["wall_s"] = time.perf_counter() - t0
    r["ratio_rayleigh"] = r["rate_1_s"] / r["rayleigh_1_s"]
    r["particle_steps"] = r["steps"] * r["particles"]
    return r


n, window = int(sys.argv[1]), sys.argv[2]
if window not in ("full", "jet"):
    sys.exit(f"measure.py: window = {window!r}: allowed full, jet")
jet = timed(n=n, hoop="paper")
sheet = timed(n=n, hoop="off", t_end=jet["t_end_s"] if window == "jet" else None)
command = f"python -P results/accuracy/rayleigh_plateau_test_size/measure.py {n} {window}"
for r in (jet, sheet):
    print(json.dumps({"n": n, "control_window": window, "command": command, **r}))
