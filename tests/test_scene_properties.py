"""Property-based tests (hypothesis) of the scene-building API: every value of a `Scene`,
`Phase`, `Numerics`, `SliceTerms` or open-boundary field outside its declared range raises
ValueError naming the field (and the range, or what is allowed), when the object is built:
never another exception, a silent clamp or truncation, or a scene the solver then chokes on.
From the command line (`sphstudy validate --shifting/--p-back`), exit status 2 and one line.

Before these tests: an infinite domain, a 1- or 3-element `periodic` or `body_force`, a
fractional phase index or group (silently truncated by the solver), a fractional
`reorder_interval`, a dx making ~1e600 cells, strings for `phases` or `slice_terms`, and
booleans for lengths were all accepted or raised IndexError/AttributeError.
"""

from __future__ import annotations

import contextlib
import io
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphstudy.config import (InflowSpec, Numerics, OpenBoundaries, OutletSpec, Phase, Scene, SliceTerms)
from sphstudy.cli import main

SETTINGS = settings(max_examples=60, deadline=None)
NAN = st.just(math.nan)
INF = st.sampled_from([math.inf, -math.inf])


def below(lo, inclusive_allowed=True):
    """Numbers below lo (lo itself too when lo is not allowed; never -0.0 for an allowed 0)."""
    values = st.floats(max_value=lo, allow_nan=False, allow_infinity=True)
    return values.filter(lambda v: v < lo) if inclusive_allowed else values


def above(hi):
    return st.floats(min_value=hi, exclude_min=True, allow_nan=False, allow_infinity=True)


def not_a_number():
    return st.one_of(NAN, st.sampled_from([True, False, "1.0", None, (1.0,)]))


def bad_float(lo=None, hi=None, lo_open=False):
    parts = [NAN, st.sampled_from([True, "1.0", None])]
    parts.append(below(lo, inclusive_allowed=not lo_open) if lo is not None else st.just(-math.inf))
    parts.append(above(hi) if hi is not None else st.just(math.inf))
    return st.one_of(*parts)


def bad_pair():
    good = st.floats(min_value=-1.0, max_value=1.0)
    return st.one_of(
        st.tuples(st.one_of(NAN, INF), good), st.tuples(good, st.one_of(NAN, INF)),
        st.lists(good, min_size=0, max_size=1).map(tuple), st.lists(good, min_size=3, max_size=4).map(tuple),
        st.just("xy"))


# --- Phase, Numerics, SliceTerms: each field with the out-of-range values of its declared range --------
PHASE = {"rho0": bad_float(0.0, lo_open=True), "c": bad_float(0.0, lo_open=True), "mu": bad_float(0.0),
         "gamma": bad_float(1.0, 20.0), "sigma": bad_float(0.0),
         "name": st.sampled_from(["", 3, None, b"water"])}
NUMERICS = {"support_over_dx": bad_float(1.5, 6.0), "eta_over_h": bad_float(0.0, 1.0),
            "viscous_K": bad_float(0.0, lo_open=True), "shifting": bad_float(0.0, 100.0),
            "neighbor_skin": bad_float(0.0, 3.0), "max_speed": bad_float(0.0),
            "reorder_interval": st.one_of(st.integers(max_value=-1), st.integers(min_value=10_001),
                                          st.floats(0.0, 10_000.0).filter(lambda v: not v.is_integer()),
                                          st.just(True), NAN),
            "kernel": st.text(max_size=12).filter(lambda t: t not in ("quintic", "wendland_c2")),
            "viscosity": st.text(max_size=12).filter(lambda t: t not in ("macia2011", "morris1997")),
            "viscosity_mean": st.text(max_size=12).filter(lambda t: t not in ("density_weighted", "harmonic")),
            "interface_pressure": st.text(max_size=12).filter(lambda t: t not in ("density_weighted", "sum")),
            **{f"cfl_{k}": bad_float(0.0, 10.0, lo_open=True) for k in ("acoustic", "viscous", "force", "capillary")}}
SLICE = {"axis_damping_over_dx": bad_float(0.0, 10.0, lo_open=True), "axis_y": bad_float(),
         "x_origin": bad_float(), "hoop_length": bad_float(0.0),
         "hoop": st.text(max_size=12).filter(lambda t: t not in ("off", "paper", "consistent")),
         "cylindrical_viscosity": st.sampled_from(["no", 1, 0.0, None])}
INFLOW = {"group": st.one_of(st.integers(max_value=-1), st.floats(0, 5).filter(lambda v: not v.is_integer()),
                             st.just(True)),
          "origin": bad_pair(), "length": bad_float(0.0, lo_open=True),
          "direction": st.one_of(bad_pair(), st.tuples(st.floats(-3, 3), st.floats(-3, 3)).filter(
              lambda d: abs(math.hypot(*d) - 1) > 1e-3))}
OUTLET = {"origin": bad_pair(), "length": bad_float(0.0, lo_open=True), "min_speed": bad_float(0.0),
          "direction": INFLOW["direction"], "characteristic": st.sampled_from(["yes", 1, None])}
MOUTHS = {"mouths": st.one_of(
              st.sampled_from([[(1, 0.0, 1e-3)], "mouth", None]),
              st.tuples(st.one_of(st.integers(max_value=0), st.floats(0.1, 5).filter(lambda v: not v.is_integer()),
                                  st.just(True)), st.just(0.0), st.just(1e-3)).map(lambda m: (m,)),
              st.tuples(st.just(1), st.one_of(NAN, INF, st.floats(1e-3, 1.0)), st.just(1e-3)).map(lambda m: (m,)),
              st.sampled_from([((1, 0.0),), ((1, 0.0, 1e-3, 2e-3),), ((1, "0", 1e-3),)])),
          "return_depth": bad_float(0.0)}

GOOD = {
    Phase: dict(name="water", rho0=1000.0, c=10.0, mu=1e-3),
    Numerics: {},
    SliceTerms: {},
    InflowSpec: dict(group=1, origin=(0.0, 0.0), direction=(1.0, 0.0), length=1e-3),
    OutletSpec: dict(origin=(0.0, 0.0), direction=(1.0, 0.0), length=1e-3),
    OpenBoundaries: dict(release_x=0.0, mouths=((1, 0.0, 1e-3),), return_depth=1e-4),
}
FIELDS = {Phase: PHASE, Numerics: NUMERICS, SliceTerms: SLICE, InflowSpec: INFLOW, OutletSpec: OUTLET,
          OpenBoundaries: MOUTHS}


def _field_cases():
    return st.sampled_from([(cls, f) for cls, fields in FIELDS.items() for f in sorted(fields)]).flatmap(
        lambda cf: st.tuples(st.just(cf[0]), st.just(cf[1]), FIELDS[cf[0]][cf[1]]))


def test_the_good_values_are_accepted():
    # Control: the base values build, so every refusal below is the drawn field's.
    for cls, kw in GOOD.items():
        cls(**kw)
    _scene()


@SETTINGS
@given(case=_field_cases())
def test_every_out_of_range_field_is_refused_by_name(case):
    cls, field, value = case
    with pytest.raises(ValueError) as err:
        cls(**{**GOOD[cls], field: value})
    message = str(err.value)
    assert f"{cls.__name__}" in message and (f".{field}" in message or f"{field} " in message), message
    assert any(w in message for w in ("allowed", "must")), message


# --- Scene ------------------------------------------------------------------------------------
N_SIDE, DX = 10, 0.1


def _scene(**changes):
    xy = np.stack(np.meshgrid((np.arange(N_SIDE) + 0.5) * DX, (np.arange(N_SIDE) + 0.5) * DX), -1).reshape(-1, 2)
    n = len(xy)
    kw = dict(name="box", dx=DX, domain_lo=(0.0, 0.0), domain_hi=(1.0, 1.0),
              phases=(Phase("water", 1000.0, 10.0, 1e-3),), positions=xy, velocities=np.zeros((n, 2)),
              phase=np.zeros(n, dtype=np.int32), kind=np.zeros(n, dtype=np.int32))
    kw.update(changes)
    return Scene(**kw)


N = N_SIDE**2


def _array(shape, bad, fill=0.0):
    """An array of the right shape, otherwise valid (``fill``), with one bad entry at a drawn index."""
    return st.tuples(st.integers(0, N - 1), bad).map(lambda ib: _with(np.full(shape, fill), ib[0], ib[1]))


def _with(a, i, v):
    a = a.astype(float)
    a[i] = v
    return a


def _wrong_shape(width=None):
    shapes = [(N - 1,), (N + 1,), (N, 3), (N, 1), ()] if width else [(N - 1,), (N, 2), ()]
    return st.sampled_from(shapes).map(np.zeros) | st.just([0.0] * N)


SCENE = {
    "dx": st.one_of(bad_float(0.0, lo_open=True), st.floats(1e-300, 1e-8)),  # the last: too many cells
    "domain_lo": bad_pair(), "domain_hi": bad_pair(), "body_force": bad_pair(),
    "p_back": bad_float(0.0),
    "periodic": st.sampled_from([(True,), (False, False, False), ("no", "no"), (1, 0), True]),
    "lattice": st.text(max_size=8).filter(lambda t: t not in ("square", "hex")),
    "name": st.sampled_from(["", None, 3]),
    "phases": st.sampled_from([(), ("water",), "water", (None,)]),
    "numerics": st.sampled_from([None, "default", {}]),
    "slice_terms": st.sampled_from([None, "paper"]),
    "open_boundaries": st.sampled_from([None, ()]),
    "positions": st.one_of(_wrong_shape(2), _array((N, 2), st.one_of(NAN, INF)),
                           _array((N, 2), st.floats(1.0, 1e6, exclude_min=True))),  # outside the domain
    "velocities": st.one_of(_wrong_shape(2), _array((N, 2), st.one_of(NAN, INF))),
    "phase": st.one_of(_wrong_shape(), _array((N,), st.integers(min_value=1) | st.integers(max_value=-1)),
                       _array((N,), st.floats(0.01, 0.99))),
    "kind": st.one_of(_wrong_shape(), _array((N,), st.sampled_from([-1, 5, 7, 0.5, 2.5]))),
    "density": st.one_of(_wrong_shape(), _array((N,), st.one_of(NAN, INF, below(0.0, inclusive_allowed=False)), fill=1000.0)),
    "wall_velocity": st.one_of(_wrong_shape(2), _array((N, 2), st.one_of(NAN, INF))),
    "group": st.one_of(_wrong_shape(), _array((N,), st.integers(max_value=-1)), _array((N,), st.floats(0.01, 0.99))),
}


def _scene_cases():
    return st.sampled_from(sorted(SCENE)).flatmap(lambda f: st.tuples(st.just(f), SCENE[f]))


@SETTINGS
@given(case=_scene_cases())
def test_every_out_of_range_scene_field_is_refused_by_name(case):
    field, value = case
    if field in ("positions",) and isinstance(value, np.ndarray) and value.shape == (N, 2):
        value = value + _scene().positions  # a bad entry among the good positions
    with pytest.raises(ValueError) as err:
        _scene(**{field: value})
    message = str(err.value)
    assert f".{field}" in message or f"{field}[" in message or f"{field} =" in message, message
    assert any(w in message for w in ("allowed", "must", "outside", "is unknown", "not finite")), message


def test_hoop_term_without_surface_tension_and_an_inflow_without_its_spec_are_refused():
    with pytest.raises(ValueError, match=r"slice_terms.hoop = 'paper' needs surface tension"):
        _scene(slice_terms=SliceTerms(hoop="paper"))
    kind = np.zeros(N, dtype=np.int32)
    kind[:5] = 3
    with pytest.raises(ValueError, match=r"inflow particles in group\(s\) \[0\] have no InflowSpec"):
        _scene(kind=kind)
    with pytest.raises(ValueError, match=r"inflows\[0\].length = 0.01 m is out of range"):
        _scene(kind=kind, open_boundaries=OpenBoundaries(inflows=(InflowSpec(0, (0.0, 0.0), (1.0, 0.0), 0.01),)))


@SETTINGS
@given(value=bad_float(0.0, 100.0).filter(lambda v: isinstance(v, float)))
def test_validate_rejects_an_out_of_range_shifting_with_status_2(value):
    code, out, err = _cli(["validate", "couette", "--n", "8", "--threads", "1", f"--shifting={value!r}"])
    assert code == 2 and out == "" and "Traceback" not in err
    line = err.strip().splitlines()[-1]
    assert "Numerics.shifting" in line and "allowed [0, 100]" in line, line


@SETTINGS
@given(value=st.one_of(below(0.0, inclusive_allowed=True), NAN, INF))
def test_validate_rejects_an_out_of_range_background_pressure_with_status_2(value):
    code, out, err = _cli(["validate", "couette", "--n", "8", "--threads", "1", f"--p-back={value!r}"])
    assert code == 2 and out == "" and "Traceback" not in err
    line = err.strip().splitlines()[-1]
    assert "p_back" in line and "allowed [0, inf)" in line, line


def _cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()
