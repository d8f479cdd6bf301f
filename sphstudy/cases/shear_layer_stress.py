"""`shear_layer_stress`: a stability stress test. A liquid layer (L1) at rest in gas moving at
100 m/s (Table 1 properties, the gas at its real speed of sound), periodic in x and y, run for
20,000 steps. It checks what a user needs before trusting an atomizer run: no NaN, no gas
particle trapped inside the liquid bulk, total mass exactly conserved, kinetic energy bounded
(the flow is periodic and unforced, so kinetic energy can only be dissipated).

`stability_map` (``sphstudy stress``) runs it, surface tension on, for time-step factors from the
defaults up to 40 times them (each factor then at most 10, the range Numerics allows; none is
clamped), with the Hu & Adams density-weighted interface pressure and the paper's plain sum, and
finds for each density ratio the edge between the last stable and the first failing multiplier.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from scipy.spatial import cKDTree

from ..config import KIND_CODES, Numerics, Scene
from ..geometry import lattice, particle_block, stack_blocks
from ..simulation import NumericalBlowUp, Simulation
from . import fluids
from .validation_result import ValidationResult

REFERENCE = "conservation and boundedness (no exact solution): mass exact, kinetic energy non-increasing"
U_GAS = 100.0  # gas speed relative to the liquid [m/s]
DX = 5e-6  # particle spacing [m]
STEPS = 20_000


def build_scene(n: int = 16, numerics: Numerics | None = None, density_ratio: float | None = None) -> Scene:
    """n particles across the liquid layer, a box 4 n wide and 4 n high; `density_ratio` replaces
    the gas density by rho_l / ratio (for the stability map)."""
    numerics = numerics or Numerics()
    lx, ly = 4 * n * DX, 4 * n * DX
    xy = lattice(0, lx, 0, ly, DX)
    liquid = np.abs(xy[:, 1] - 0.5 * ly) < 0.5 * n * DX
    liq = fluids.liquid_phase()
    gas = fluids.gas_phase()
    if density_ratio is not None:
        gas = dataclasses.replace(gas, rho0=liq.rho0 / density_ratio)
    blocks = [particle_block(xy[liquid], KIND_CODES["fluid"], liq.rho0, phase=0),
              particle_block(xy[~liquid], KIND_CODES["fluid"], gas.rho0, phase=1, velocity=(U_GAS, 0.0))]
    parts = stack_blocks(blocks)
    # p_back: a tenth of the gas's dynamic pressure keeps p > 0 where the gas accelerates.
    p_back = 0.1 * 0.5 * gas.rho0 * U_GAS**2 + liq.sigma / (n * DX)
    return Scene(name="shear_layer_stress", dx=DX, domain_lo=(0.0, 0.0), domain_hi=(lx, ly), periodic=(True, True),
                 phases=(liq, gas), positions=parts["positions"], velocities=parts["velocities"],
                 phase=parts["phase"], kind=parts["kind"], density=parts["density"], p_back=p_back,
                 numerics=numerics)


def trapped_gas(sim, lengths) -> int:
    """Gas particles whose kernel neighbourhood is more than 90 % liquid: bubbles of one."""
    pos = np.mod(sim.positions, lengths)
    tree = cKDTree(pos, boxsize=lengths)
    gas = np.nonzero(sim.phase == 1)[0]
    liquid = sim.phase == 0
    count = 0
    for i, nb in zip(gas, tree.query_ball_point(pos[gas], sim._solver.support)):
        nb = [j for j in nb if j != i]
        if nb and np.mean(liquid[nb]) > 0.9:
            count += 1
    return count


def stress(n: int = 16, steps: int = STEPS, threads=None, numerics: Numerics | None = None,
           density_ratio: float | None = None, samples: int = 20) -> dict:
    """Runs the shear layer; returns the figures it checks, or the blow-up that stopped it."""
    scene = build_scene(n, numerics, density_ratio)
    lengths = np.array(scene.domain_hi) - np.array(scene.domain_lo)
    sim = Simulation(scene, threads=threads)

    def mass_in_id_order():
        # Summed in a fixed order, so reordering the particles cannot change the last bit.
        return float(np.sum(sim.mass[np.argsort(sim.ids)]))

    mass0, energy0 = mass_in_id_order(), sim.kinetic_energy()
    energy_max = energy0
    record = {"n": n, "particles": sim.n_particles, "density_ratio": scene.phases[0].rho0 / scene.phases[1].rho0,
              "cfl_acoustic": scene.numerics.cfl_acoustic, "threads": sim.threads, "stable": True, "reason": ""}
    t0 = time.perf_counter()
    try:
        done = 0
        for k in range(samples):
            chunk = (steps - done) // (samples - k)
            sim.step(chunk)
            done += chunk
            energy_max = max(energy_max, sim.kinetic_energy())
    except NumericalBlowUp as exc:
        record.update(stable=False, reason=str(exc))
    record.update(steps=sim.steps, wall_s=time.perf_counter() - t0, time_s=sim.time,
                  mass_change=abs(mass_in_id_order() - mass0) / mass0,
                  energy_max_over_initial=energy_max / energy0,
                  energy_final_over_initial=sim.kinetic_energy() / energy0,
                  dt_binding=sim.dt_limits["binding"])
    if record["stable"]:
        record["trapped_gas_particles"] = trapped_gas(sim, lengths)
        if record["energy_max_over_initial"] > 1.0 + 1e-3:
            record.update(stable=False, reason=f"kinetic energy grew to {record['energy_max_over_initial']:.4f} x "
                                               "its initial value in an unforced periodic flow")
    return record


def run(n: int = 16, threads: int | None = None, numerics: Numerics | None = None,
        steps: int = STEPS) -> ValidationResult:
    r = stress(n, steps, threads, numerics)
    return ValidationResult(
        name="shear_layer_stress", n=n, particles=r["particles"], steps=r["steps"], wall_s=r["wall_s"],
        metric="relative change of total mass (the run must also stay finite, keep kinetic energy <= its "
               "initial value and trap no gas particle in the liquid)",
        error=r["mass_change"], reference=REFERENCE, threads=r["threads"], extra=r)


#: Largest factor Numerics accepts (config.py); a multiplier taking a factor beyond it is refused.
MAX_FACTOR = 10.0
INTERFACE_PRESSURES = ("density_weighted", "sum")


def scaled_numerics(multiplier: float, interface_pressure: str = "density_weighted") -> Numerics:
    """The default numerics with every time-step factor times ``multiplier`` (none clamped)."""
    base = Numerics()
    factors = {k: getattr(base, k) * multiplier for k in ("cfl_acoustic", "cfl_viscous", "cfl_force", "cfl_capillary")}
    too_big = {k: v for k, v in factors.items() if v > MAX_FACTOR}
    if too_big or not multiplier > 0:
        allowed = MAX_FACTOR / max(getattr(base, k) for k in factors)
        raise ValueError(f"multiplier = {multiplier:g} is out of range: allowed (0, {allowed:g}] (every time-step "
                         f"factor x multiplier <= {MAX_FACTOR:g})")
    return dataclasses.replace(base, interface_pressure=interface_pressure, **factors)


def stability_map(multipliers=(0.5, 1.0, 2.0, 4.0, 8.0), ratios=(1.0, 10.0, 100.0, 1000.0), n: int = 8,
                  steps: int = 3000, threads=None, progress=None,
                  interface_pressures=("density_weighted",), stop_after_failure: bool = True) -> list[dict]:
    """The shear layer (surface tension on) for each time-step safety multiplier (applied to every
    default factor), gas density ratio rho_l / rho_g and interface pressure; one record per run,
    stable or with the reason. With ``stop_after_failure``, the multipliers above the first that
    fails (in increasing order) are not run for that ratio and interface pressure: they are
    recorded as ``"not run"`` (the edge has been found)."""
    for ip in interface_pressures:
        if ip not in INTERFACE_PRESSURES:
            raise ValueError(f"interface pressure {ip!r} is unknown: allowed {', '.join(INTERFACE_PRESSURES)}")
    numerics = {(m, ip): scaled_numerics(m, ip) for m in multipliers for ip in interface_pressures}  # check first
    out = []
    for ip in interface_pressures:
        for ratio in ratios:
            failed = False
            for m in sorted(multipliers):
                if failed and stop_after_failure:
                    r = {"multiplier": m, "density_ratio": ratio, "interface_pressure": ip, "stable": None,
                         "reason": "not run: a smaller multiplier failed", "steps": 0, "dt_binding": ""}
                else:
                    r = stress(n, steps, threads, numerics[(m, ip)], density_ratio=ratio)
                    # The ratio asked for (rho_l / (rho_l / ratio) may differ from it in the last bit).
                    r.update(multiplier=m, interface_pressure=ip, density_ratio=ratio,
                             density_ratio_built=r["density_ratio"])
                    failed = failed or not r["stable"]
                out.append(r)
                if progress:
                    progress(r)
    return out


def edges(rows: list[dict]) -> list[dict]:
    """Per interface pressure and density ratio: the largest stable multiplier below the first
    failure, and that first failing multiplier (None: none failed up to the largest tried)."""
    out = []
    for ip in dict.fromkeys(r["interface_pressure"] for r in rows):
        for ratio in dict.fromkeys(r["density_ratio"] for r in rows):
            runs = sorted((r for r in rows if r["interface_pressure"] == ip and r["density_ratio"] == ratio
                           and r["stable"] is not None), key=lambda r: r["multiplier"])
            first_fail = next((r["multiplier"] for r in runs if not r["stable"]), None)
            stable = [r["multiplier"] for r in runs if r["stable"] and (first_fail is None or r["multiplier"] < first_fail)]
            out.append({"interface_pressure": ip, "density_ratio": ratio, "last_stable": max(stable, default=None),
                        "first_unstable": first_fail, "largest_tried": max(r["multiplier"] for r in runs)})
    return out


def plot_map(rows: list[dict], path) -> None:
    """The map as a PNG: multiplier (log) against density ratio (log), one panel per interface
    pressure; stable runs green dots, failed runs red crosses, the edge a dashed line between the
    last stable and the first failing multiplier, the defaults (multiplier 1) a grey line."""
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ips = list(dict.fromkeys(r["interface_pressure"] for r in rows))
    fig, axes = plt.subplots(1, len(ips), figsize=(5.2 * len(ips), 4.2), sharey=True, squeeze=False)
    e = edges(rows)
    for ax, ip in zip(axes[0], ips):
        sel = [r for r in rows if r["interface_pressure"] == ip and r["stable"] is not None]
        ok = [r for r in sel if r["stable"]]
        bad = [r for r in sel if not r["stable"]]
        ax.scatter([r["density_ratio"] for r in ok], [r["multiplier"] for r in ok], c="tab:green", s=30, label="stable")
        ax.scatter([r["density_ratio"] for r in bad], [r["multiplier"] for r in bad], c="tab:red", marker="x", s=40,
                   label="failed")
        edge = [x for x in e if x["interface_pressure"] == ip]
        xs = [x["density_ratio"] for x in edge]
        ys = [((x["last_stable"] or x["first_unstable"] / 2) * x["first_unstable"]) ** 0.5
              if x["first_unstable"] else x["largest_tried"] * 1.15 for x in edge]
        ax.plot(xs, ys, "k--", drawstyle="steps-mid", label="edge (geometric mean of last stable, first failed)")
        ax.axhline(1.0, color="0.5", lw=1, label="defaults (multiplier 1)")
        ax.set_xscale("log")
        ax.set_yscale("log", base=2)
        ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.set_xlim(min(xs) / 3, max(xs) * 3)
        ax.set_xlabel("density ratio rho_l / rho_g")
        ax.set_title(f"interface pressure: {ip}")
    axes[0][0].set_ylabel("time-step factors / defaults")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=4, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":  # python -m sphstudy.cases.shear_layer_stress RECORD.json OUT.png: the map again
    import json
    import sys

    plot_map(json.loads(open(sys.argv[1]).read())["runs"], sys.argv[2])
