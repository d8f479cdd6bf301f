"""What a run records: probes of liquid presence, the LDA line, camera images and the mass
balance, sampled on one clock, and their netCDF form (probe schema of sphstudy.analysis).

Probe placement: pairs at y = +-D_l / 2 (the undisturbed jet edge, where the liquid presence
switches between 0 and 1 as the interface moves) at x = 1, 2, 3 and 4 D_l downstream of the
exit: the analysis takes symmetry and mode from the pair nearest 2 D_l, the wave speed from
consecutive stations, and 4 D_l is the end of the hoop term's range L_c.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

PROBE_STATIONS_DIAMETERS = (1.0, 2.0, 3.0, 4.0)
LINE_HALF_SPAN = 5e-3  # LDA line from -5 to 5 mm [m]
LINE_POINTS = 81
PIXEL = 143e-6  # camera pixel [m]
IMAGE_X = (0.0, 20e-3)  # [m]
IMAGE_Y = (-5e-3, 5e-3)  # [m]


def probe_points(d_l: float) -> np.ndarray:
    """(8, 2): (x, +D_l/2), (x, -D_l/2) for each station [m]."""
    return np.array([(s * d_l, sign * d_l / 2) for s in PROBE_STATIONS_DIAMETERS for sign in (1, -1)])


def line_points(x: float) -> np.ndarray:
    y = np.linspace(-LINE_HALF_SPAN, LINE_HALF_SPAN, LINE_POINTS)
    return np.column_stack([np.full_like(y, x), y])


def pixel_centres() -> tuple[np.ndarray, np.ndarray]:
    cols = int(round((IMAGE_X[1] - IMAGE_X[0]) / PIXEL))
    rows = int(round((IMAGE_Y[1] - IMAGE_Y[0]) / PIXEL))
    x = IMAGE_X[0] + (np.arange(cols) + 0.5) * PIXEL
    y = IMAGE_Y[0] + (np.arange(rows) + 0.5) * PIXEL
    return x, y


class Recorder:
    """Samples a Simulation on the run's clock; its arrays are what a checkpoint saves."""

    def __init__(self, d_l: float, lda_x: float, liquid_phase: int, n_phases: int, images: bool):
        self.probes = probe_points(d_l)
        self.line = line_points(lda_x)
        self.liquid_phase = liquid_phase
        self.images = images
        self.pix_x, self.pix_y = pixel_centres()
        X, Y = np.meshgrid(self.pix_x, self.pix_y)  # rows run in y, columns in x
        self.pixels = np.column_stack([X.ravel(), Y.ravel()])
        self.n_phases = n_phases
        self.data = {k: [] for k in ("time", "liquid", "u", "v", "line_weight", "frame_time", "image",
                                     "mass_inside", "mass_in", "mass_out", "mass_lost", "steps", "n_particles")}

    def sample(self, sim, frame: bool) -> None:
        d = self.data
        d["time"].append(sim.time)
        d["liquid"].append(np.clip(sim.sample(self.probes, self.liquid_phase)[:, 1], 0.0, 1.0))
        line = sim.sample(self.line, self.liquid_phase)
        d["u"].append(line[:, 2])
        d["v"].append(line[:, 3])
        d["line_weight"].append(line[:, 0])
        d["mass_inside"].append(sim.fluid_mass_by_phase())
        d["mass_in"].append(sim.mass_in)
        d["mass_out"].append(sim.mass_out)
        d["mass_lost"].append(sim.mass_lost)
        d["steps"].append(sim.steps)
        d["n_particles"].append(sim.n_particles)
        if frame and self.images:
            img = sim.sample(self.pixels, self.liquid_phase)[:, 1]
            d["frame_time"].append(sim.time)
            d["image"].append(np.clip(img, 0.0, 1.0).reshape(len(self.pix_y), len(self.pix_x)).astype(np.float32))

    # --- checkpoints ----------------------------------------------------------------------
    def arrays(self) -> dict:
        out = {}
        for k, v in self.data.items():
            out[f"rec_{k}"] = np.array(v) if v else np.zeros((0,))
        return out

    def load(self, arrays: dict) -> None:
        for k in self.data:
            a = arrays[f"rec_{k}"]
            self.data[k] = [x for x in a] if len(a) else []

    # --- output ---------------------------------------------------------------------------
    def mass_balance(self) -> dict:
        d = self.data
        m = np.array(d["mass_inside"])
        inflow, outflow, lost = np.array(d["mass_in"]), np.array(d["mass_out"]), np.array(d["mass_lost"])
        residual = m - m[0] - (inflow - inflow[0]) + (outflow - outflow[0]) + (lost - lost[0])
        scale = np.maximum(m[0], 1e-300)
        return {"relative_residual_max": float(np.max(np.abs(residual) / scale)),
                "mass_in_kg_per_m": (inflow[-1] - inflow[0]).tolist(),
                "mass_out_kg_per_m": (outflow[-1] - outflow[0]).tolist(),
                "mass_lost_kg_per_m": (lost[-1] - lost[0]).tolist(),
                "mass_lost_fraction_of_inflow": float((lost[-1] - lost[0]).sum() / max((inflow[-1] - inflow[0]).sum(), 1e-300)),
                "mass_inside_start_kg_per_m": m[0].tolist(), "mass_inside_end_kg_per_m": m[-1].tolist()}

    def dataset(self, attrs: dict, phase_names: list[str]) -> xr.Dataset:
        d = self.data
        ds = xr.Dataset(
            {
                "liquid": (("time", "probe"), np.array(d["liquid"]),
                           {"units": "1", "long_name": "liquid volume fraction at the probe (0 gas, 1 liquid)"}),
                "u": (("time", "line_point"), np.array(d["u"]),
                      {"units": "m/s", "long_name": "axial velocity on the LDA line"}),
                "v": (("time", "line_point"), np.array(d["v"]),
                      {"units": "m/s", "long_name": "radial (Cartesian y) velocity on the LDA line"}),
                "line_weight": (("time", "line_point"), np.array(d["line_weight"]),
                                {"units": "1", "long_name": "kernel weight sum_b V_b W of the fluid at the LDA "
                                                           "point (about 1 inside the fluid)"}),
                "mass_inside": (("time", "phase"), np.array(d["mass_inside"]),
                                {"units": "kg/m", "long_name": "fluid mass in the domain per unit depth"}),
                "mass_in": (("time", "phase"), np.array(d["mass_in"]),
                            {"units": "kg/m", "long_name": "mass that entered through the inlets since t = 0, "
                                                          "per unit depth"}),
                "mass_out": (("time", "phase"), np.array(d["mass_out"]),
                             {"units": "kg/m", "long_name": "mass that left through the outlet since t = 0, "
                                                           "per unit depth"}),
                "mass_lost": (("time", "phase"), np.array(d["mass_lost"]),
                              {"units": "kg/m", "long_name": "mass of fluid that broke through a wall and left the "
                                                            "domain since t = 0 (removed), per unit depth"}),
                "steps": (("time",), np.array(d["steps"], dtype=np.int64),
                          {"units": "1", "long_name": "time steps taken"}),
                "n_particles": (("time",), np.array(d["n_particles"], dtype=np.int64),
                                {"units": "1", "long_name": "particles in the domain (walls and buffers included)"}),
            },
            coords={
                "time": ("time", np.array(d["time"]), {"units": "s", "long_name": "simulated time"}),
                "probe_x": ("probe", self.probes[:, 0], {"units": "m", "long_name": "probe x downstream of the "
                                                                                   "nozzle exit"}),
                "probe_y": ("probe", self.probes[:, 1], {"units": "m", "long_name": "probe y from the axis"}),
                "line_y": ("line_point", self.line[:, 1], {"units": "m", "long_name": "LDA line y from the axis"}),
                "line_x": ((), float(self.line[0, 0]), {"units": "m", "long_name": "x of the LDA line"}),
                "phase": ("phase", np.array(phase_names), {"long_name": "fluid phase"}),
            },
            attrs=attrs,
        )
        if d["image"]:
            ds["image"] = (("frame", "row", "col"), np.array(d["image"]),
                           {"units": "1", "long_name": "liquid volume fraction at the pixel centre",
                            "pixel_size_x_m": PIXEL, "pixel_size_y_m": PIXEL})
            ds = ds.assign_coords(
                frame_time=("frame", np.array(d["frame_time"]), {"units": "s", "long_name": "image time"}),
                pixel_x=("col", self.pix_x, {"units": "m", "long_name": "pixel centre x"}),
                pixel_y=("row", self.pix_y, {"units": "m", "long_name": "pixel centre y"}))
        return ds
