"""Time-mean speed, pressure and total pressure along the upper jet's centre line, from 1 ms on.

    python -P results/open_flow/inclined_walls/jet_centre_line.py RUN_DIR [RUN_DIR ...]

RUN_DIR: an AG6 run folder with its particle snapshots AG6_particles.nc (drive.py's runs, not
committed). The line leaves the upper slot's mouth centre, (0, 2.3) mm, at the nozzle's 30
degrees towards the axis; particles within 0.25 mm of it, binned by 0.3 mm along it. Where
p + rho |u|^2 / 2 holds while |u| rises, the gas is accelerated by a pressure drop (Bernoulli),
not by anything the kernel sum adds. Output: jet_centre_line.txt beside this script.
"""
import sys, numpy as np, xarray as xr
for run in sys.argv[1:]:
    d = xr.open_dataset(f"{run}/AG6_particles.nc")
    t = d.snapshot_time.values; cnt = d["count"].values; start = np.concatenate([[0], np.cumsum(cnt)])
    th = np.radians(30.0); dirn = np.array([np.cos(th), -np.sin(th)]); nrm = np.array([np.sin(th), np.cos(th)])
    o = np.array([0.0, 2.3e-3])
    bins = np.arange(-1.5e-3, 3.01e-3, 0.3e-3)
    acc = {k: np.zeros(len(bins) - 1) for k in ("n", "sp", "p", "pt", "u")}
    for k in range(len(t)):
        if t[k] < 1e-3 - 1e-9: continue
        sl = slice(start[k], start[k + 1])
        x, y, u, v, p, rho, kind = (d[n].values[sl] for n in ("x", "y", "u", "v", "p", "rho", "kind"))
        fl = kind == 0
        rel = np.stack([x - o[0], y - o[1]], 1)
        s, n = rel @ dirn, rel @ nrm
        m = fl & (np.abs(n) < 0.25e-3)
        idx = np.digitize(s[m], bins) - 1
        sp = np.hypot(u[m], v[m])
        for i in range(len(bins) - 1):
            w = idx == i
            if not w.any(): continue
            acc["n"][i] += w.sum(); acc["sp"][i] += sp[w].sum(); acc["p"][i] += p[m][w].sum()
            acc["pt"][i] += (p[m][w] + 0.5 * rho[m][w] * sp[w] ** 2).sum(); acc["u"][i] += u[m][w].sum()
    print(run, "(s along the 30-degree centre line from the mouth's centre; bins of 0.3 mm; |n| < 0.25 mm)")
    print("  s [mm]   n   |u| [m/s]   p [Pa]   p + rho|u|^2/2 [Pa]")
    for i in range(len(bins) - 1):
        if acc["n"][i] == 0: continue
        c = acc["n"][i]
        print(f"  {1e3*(bins[i]+bins[i+1])/2:+.2f}  {int(c):5d}  {acc['sp'][i]/c:7.1f}  {acc['p'][i]/c:9.0f}  {acc['pt'][i]/c:9.0f}")
