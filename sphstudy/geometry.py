"""Particle lattices and wall blocks for building scenes."""

from __future__ import annotations

import math

import numpy as np


def lattice(x0: float, x1: float, y0: float, y1: float, dx: float) -> np.ndarray:
    """Cell-centred square lattice filling [x0, x1] x [y0, y1] with spacing dx, shape (n, 2) [m]."""
    nx = int(round((x1 - x0) / dx))
    ny = int(round((y1 - y0) / dx))
    xs = x0 + (np.arange(nx) + 0.5) * dx
    ys = y0 + (np.arange(ny) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys, indexing="xy")
    return np.column_stack([X.ravel(), Y.ravel()])


def wall_layers(support_over_dx: float) -> int:
    """Rows of wall particles needed for a complete kernel support at the wall surface."""
    return int(math.ceil(support_over_dx - 1e-9))


def particle_block(positions: np.ndarray, kind: int, density: float | np.ndarray, phase: int = 0,
                   velocity=(0.0, 0.0), wall_velocity=(0.0, 0.0)) -> dict:
    """A group of particles as arrays, ready for :func:`stack_blocks`."""
    n = len(positions)
    return {
        "positions": np.asarray(positions, dtype=np.float64),
        "velocities": np.tile(np.asarray(velocity, dtype=np.float64), (n, 1)),
        "wall_velocity": np.tile(np.asarray(wall_velocity, dtype=np.float64), (n, 1)),
        "phase": np.full(n, phase, dtype=np.int32),
        "kind": np.full(n, kind, dtype=np.int32),
        "density": np.broadcast_to(np.asarray(density, dtype=np.float64), (n,)).copy(),
    }


def stack_blocks(blocks: list[dict]) -> dict:
    """Concatenates particle groups field by field."""
    return {k: np.concatenate([b[k] for b in blocks]) for k in blocks[0]}


def hex_spacing(row_spacing: float) -> float:
    """In-row spacing a of a hexagonal lattice whose rows are `row_spacing` apart (a = 2 s / sqrt 3)."""
    return 2.0 * row_spacing / math.sqrt(3.0)


def hex_lattice(x0: float, x1: float, y0: float, y1: float, row_spacing: float) -> np.ndarray:
    """Hexagonal lattice filling [x0, x1] x [y0, y1] with rows `row_spacing` apart, shape (n, 2) [m].

    Rows sit at y0 + (j + 1/2) s; odd rows (counted from y = 0 in units of s, so that blocks
    stacked on each other continue one lattice) are shifted by half a spacing. Each particle
    holds the area a s = 2 s^2 / sqrt 3. Why hexagonal: the viscous operator of Eq. 7 sums
    fourth moments of the neighbour positions, which a square lattice does not make isotropic
    (at a 3 dx support it gives 0.83 mu for a shear along the lattice); the hexagonal lattice
    does, to 1e-3.
    """
    s = row_spacing
    a = hex_spacing(s)
    nx = int(round((x1 - x0) / a))
    j0 = int(round(y0 / s))
    ny = int(round((y1 - y0) / s))
    rows = []
    for j in range(j0, j0 + ny):
        shift = 0.5 * a if (j % 2) else 0.0
        xs = x0 + (np.arange(nx) + 0.25) * a + shift
        rows.append(np.column_stack([xs, np.full(nx, (j + 0.5) * s)]))
    return np.concatenate(rows)


def hex_channel(height: float, rows: int, support_over_dx: float) -> dict:
    """Spacings of a periodic channel of `rows` hexagonal rows across `height` [m]:
    row spacing s, in-row spacing a, equivalent dx = sqrt(a s), the wall rows that reach one
    kernel support beyond each wall, and a periodic length of whole spacings holding 4 supports
    (3 are the minimum)."""
    s = height / rows
    a = hex_spacing(s)
    dx = float(math.sqrt(a * s))
    layers = int(math.ceil(support_over_dx * dx / s))
    nx = int(math.ceil(4 * support_over_dx * dx / a))
    return {"s": s, "a": a, "dx": dx, "wall_rows": layers, "length": nx * a}
