"""How much of the gas's pressure and velocity spread lies at the particle scale (README, "The
Riemann dissipation"): particle snapshots binned on square grids, the spread inside the bins
against the spread of the bin means.

    sphstudy run PG6 --preset demo --t-end 2e-3 --snapshot-rate 4000 --scheme quiet_no_riemann \
        --p-back-over-dynamic 5 --out OUT
    python results/open_flow/riemann/pressure_scales.py OUT/PG6_particles.nc

(The README's figures came from such a run of the open-flow scheme of that time, at 1.2 and
1.92 ms; output in pressure_scales.txt.)
"""

import sys

import numpy as np
import xarray as xr
from scipy.stats import binned_statistic_2d

ds = xr.open_dataset(sys.argv[1])
count = ds["count"].values
start = np.concatenate([[0], np.cumsum(count)])
x, y, v, p, kind = (ds[k].values for k in ("x", "y", "v", "p", "kind"))
for i in np.flatnonzero(ds["snapshot_time"].values >= 1e-3):
    s = slice(start[i], start[i + 1])
    fluid = (kind[s] == 0) & (x[s] > 0)  # the cavity's fluid
    X, Y = x[s][fluid], y[s][fluid]
    print(f"t = {ds['snapshot_time'].values[i] * 1e3:.2f} ms, {fluid.sum()} particles")
    for size in (0.6e-3, 1.2e-3, 2.4e-3):
        bx, by = np.arange(0, X.max() + size, size), np.arange(Y.min(), Y.max() + size, size)
        for name, field in (("p [Pa]", p[s][fluid]), ("v [m/s]", v[s][fluid])):
            mean, _, _, index = binned_statistic_2d(X, Y, field, "mean", bins=[bx, by], expand_binnumbers=True)
            local = mean[index[0] - 1, index[1] - 1]
            print(f"  bins {size * 1e3:.1f} mm, {name}: total sd {field.std():.1f}, inside the bins "
                  f"{np.std(field - local):.1f}, of the bin means {np.nanstd(local):.1f}")
