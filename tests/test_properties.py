"""Property-based tests (hypothesis) of bad input: every value outside its range gives the named
error and, from the command line, exit status 2 with a one-line message, never a traceback, a
silent clamp or a run.  Only out-of-range values are drawn, so nothing is ever simulated."""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphstudy.atomizer.presets import PRESETS, Preset
from sphstudy.cli import main

#: Each Preset field: (lowest, highest, lowest allowed itself?) -- the ranges Preset.validate states.
RANGES = {
    "dx": (0.0, 1e-3, False),
    "t_end": (0.0, 10.0, False),
    "sample_rate": (0.0, 1e8, False),
    "frame_rate": (0.0, 1e8, False),
    "snapshot_rate": (0.0, 1e8, True),
    "checkpoint_interval": (0.0, 1e6, False),
    "threads": (1, 4096, True),
    "inflow_turbulence": (0.0, 0.5, True),
}
#: The `sphstudy run` option that overrides each field.
OPTIONS = {
    "dx": "--dx", "t_end": "--t-end", "sample_rate": "--sample-rate", "frame_rate": "--frame-rate",
    "snapshot_rate": "--snapshot-rate", "checkpoint_interval": "--checkpoint-every", "threads": "--threads",
    "inflow_turbulence": "--inflow-turbulence",
}
SETTINGS = settings(max_examples=60, deadline=None)


def out_of_range(field: str) -> st.SearchStrategy:
    """Values outside the field's range: below, above, NaN and infinities (and for threads,
    whole numbers outside it or numbers that are not whole)."""
    lo, hi, lo_allowed = RANGES[field]
    if field == "threads":
        return st.one_of(st.integers(max_value=lo - 1), st.integers(min_value=hi + 1),
                         st.floats(min_value=lo, max_value=hi).filter(lambda v: not v.is_integer()))
    return st.one_of(
        st.floats(max_value=lo, exclude_max=lo_allowed, allow_nan=False),
        st.floats(min_value=hi, exclude_min=True, allow_nan=False),
        st.just(math.nan),
    )


fields_and_values = st.sampled_from(sorted(RANGES)).flatmap(lambda f: st.tuples(st.just(f), out_of_range(f)))


@SETTINGS
@given(preset_name=st.sampled_from(sorted(PRESETS)), field_value=fields_and_values)
def test_preset_refuses_every_out_of_range_value_naming_the_field(preset_name, field_value):
    field, value = field_value
    with pytest.raises(ValueError, match=rf"preset {preset_name}: {field} = .* is out of range: allowed"):
        PRESETS[preset_name].replace(**{field: value})


@SETTINGS
@given(field_value=fields_and_values)
def test_preset_built_directly_is_validated_too(field_value):
    field, value = field_value
    preset = dataclasses.replace(PRESETS["smoke"], **{field: value})  # the dataclass itself does not check
    with pytest.raises(ValueError, match=rf"{field} = "):
        preset.validate()


def test_every_preset_is_valid_and_every_field_has_a_range():
    for preset in PRESETS.values():
        preset.validate()
    fields = {f.name for f in dataclasses.fields(Preset)} - {"name"}
    assert fields == set(RANGES) == set(OPTIONS)


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def as_text(value) -> str:
    return str(int(value)) if isinstance(value, int) else repr(float(value))


@SETTINGS
@given(field_value=fields_and_values, case=st.sampled_from(["PL4", "AG6"]))
def test_run_rejects_out_of_range_overrides_with_status_2(field_value, case):
    field, value = field_value
    option = OPTIONS[field]
    with tempfile.TemporaryDirectory() as out:
        code, stdout, stderr = run_cli(["run", case, "--out", out, f"{option}={as_text(value)}"])
        assert not any(Path(out).iterdir()), "nothing may be written for a refused run"
    assert code == 2, stderr
    assert stdout == "" and "Traceback" not in stderr
    message = stderr.strip().splitlines()[-1]
    assert message.startswith(("sphstudy run: error:", "usage:", "sphstudy run: error")), stderr
    assert option in message or f"{field} = " in message, message


@SETTINGS
@given(n=st.one_of(st.integers(max_value=3), st.integers(min_value=4001, max_value=10**12)),
       name=st.sampled_from(["poiseuille", "couette", "laplace", "rayleigh_plateau"]))
def test_validate_rejects_a_resolution_out_of_range_with_status_2(n, name):
    code, stdout, stderr = run_cli(["validate", name, f"--n={n}"])
    assert code == 2 and stdout == "" and "Traceback" not in stderr
    message = stderr.strip().splitlines()[-1]
    assert "--n" in message or f"n = {n} is out of range" in message, message


@SETTINGS
@given(threads=st.integers(max_value=0), name=st.sampled_from(["poiseuille", "couette"]))
def test_validate_rejects_threads_below_one_with_status_2(threads, name):
    code, stdout, stderr = run_cli(["validate", name, f"--threads={threads}"])
    assert code == 2 and stdout == "" and "Traceback" not in stderr
    assert "--threads" in stderr.strip().splitlines()[-1]
