"""`shear_layer_stress`: a stability stress test. A liquid layer (L1) at rest in gas moving at
100 m/s (Table 1 properties, the gas at its real speed of sound), periodic in x and y, run for
20,000 steps. It checks what a user needs before trusting an atomizer run: no NaN, no gas
particle trapped inside the liquid bulk, total mass exactly conserved, kinetic energy bounded
(the flow is periodic and unforced, so kinetic energy can only be dissipated).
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


def stability_map(multipliers=(0.5, 1.0, 2.0, 4.0, 8.0), ratios=(1.0, 10.0, 100.0, 1000.0), n: int = 8,
                  steps: int = 3000, threads=None, progress=None) -> list[dict]:
    """The shear layer for each time-step safety multiplier (applied to every default factor)
    and gas density ratio rho_l / rho_g; one record per run, stable or with the reason."""
    base = Numerics()
    out = []
    for m in multipliers:
        num = dataclasses.replace(base, cfl_acoustic=min(2.0, base.cfl_acoustic * m),
                                  cfl_viscous=min(2.0, base.cfl_viscous * m), cfl_force=min(2.0, base.cfl_force * m),
                                  cfl_capillary=min(2.0, base.cfl_capillary * m))
        for ratio in ratios:
            r = stress(n, steps, threads, num, density_ratio=ratio)
            r["multiplier"] = m
            out.append(r)
            if progress:
                progress(r)
    return out
