"""Whether a record supports a verdict: the start-up is discarded, the rest must hold the peak.

A simulated atomizer starts from gas at rest and a liquid plug in its duct; until the gas has
crossed the cavity a few times the probes see the start, not the jet.  :func:`analyze` therefore
drops the first ``start_up_s`` seconds and gives a mode or a symmetry only when what is left

* has a *resolved* peak: more than ``MIN_PEAK_BINS`` resolution steps above 0 Hz.  The Hann
  window's main lobe is 2 bins wide on each side, so a peak within 2 bins of 0 Hz cannot be told
  from the leakage of the record's mean and drift: it measures the record length, not the jet;
* holds at least ``MIN_PERIODS`` periods of that peak.  The mode shares are variances over the
  record: over N periods and a fraction, the mean square of a sinusoid is off by up to
  1 / (4 pi N) of itself, 2 % at N = 4, small beside the 25 % share that decides a mode; and
  fewer than 4 periods cannot show that the motion repeats at all;
* is heard by its reference probes: a liquid-presence RMS of at least ``MIN_PRESENCE_RMS`` at
  each.  A jet thinner than the probes' offset (the angle nozzle squeezes L2 to under a
  millimetre) leaves them in gas; their spectrum is then round-off, flat to its last bin, whose
  "peak" is any bin.

Otherwise ``symmetry`` and ``mode`` are ``"undetermined"`` and ``undetermined_reason`` says why.

Default start-up (``default_start_up_s``): ``START_UP_CONVECTIVE_TIMES`` convective times of the
cavity, ``CAVITY_LENGTH_M / U_gas``, with ``U_gas`` the ``U_gas_m_s`` attribute every
``sphstudy run`` writes; a probe file without it (an experiment, a synthetic record) has no
start-up to discard unless one is given.
"""

from __future__ import annotations

import math

import xarray as xr

#: Length of the paper's cavity, metres (``sphstudy.atomizer.nozzle.CAVITY_LENGTH``; kept here so
#: the analysis imports without the compiled core, and checked equal by a test).
CAVITY_LENGTH_M = 40e-3
#: Start-up discarded by default, in convective times of the cavity.
START_UP_CONVECTIVE_TIMES = 3.0
#: A peak counts only beyond this many resolution steps above 0 Hz (strictly).
MIN_PEAK_BINS = 2
#: Periods of the peak the analysed record must hold.
MIN_PERIODS = 4.0
#: The least RMS of liquid presence (a volume fraction, 0-1) at which a probe sees liquid pass.
#: One sample of presence 0.2 (a drop at the kernel's edge) in a study record's 370 samples
#: alone gives an RMS of 0.2 / sqrt(370) = 0.010; a single full-liquid sample gives 0.05.
MIN_PRESENCE_RMS = 0.01
#: Fewer samples than this after the start-up: no spectrum is attempted (Welch's default
#: segment is a quarter of the record and needs at least 2 samples).
MIN_SAMPLES = 8


def default_start_up_s(attrs: dict) -> float:
    """``START_UP_CONVECTIVE_TIMES * CAVITY_LENGTH_M / U_gas_m_s``; 0 without that attribute."""
    u_gas = attrs.get("U_gas_m_s")
    try:
        u_gas = float(u_gas)
    except (TypeError, ValueError):
        return 0.0
    if not (math.isfinite(u_gas) and u_gas > 0):
        return 0.0
    return START_UP_CONVECTIVE_TIMES * CAVITY_LENGTH_M / u_gas


def discard_start_up(dataset: xr.Dataset, start_up_s: float) -> xr.Dataset:
    """The dataset without the samples (and camera frames) earlier than ``time[0] + start_up_s``."""
    if not (math.isfinite(start_up_s) and start_up_s >= 0):
        raise ValueError(f"start_up_s must be a finite number >= 0, got {start_up_s!r}")
    if start_up_s == 0:
        return dataset
    t0 = float(dataset["time"].values[0])
    out = dataset.isel(time=dataset["time"].values >= t0 + start_up_s)
    if "frame_time" in out.coords:
        out = out.isel(frame=out["frame_time"].values >= t0 + start_up_s)
    return out


def peak_is_resolved(f_peak_hz: float | None, f_resolution_hz: float | None,
                     min_peak_bins: int = MIN_PEAK_BINS) -> bool:
    """More than ``min_peak_bins`` resolution steps above 0 Hz."""
    return f_peak_hz is not None and f_resolution_hz is not None and f_peak_hz > min_peak_bins * f_resolution_hz


def unsupported_because(
    f_peak_hz: float | None, f_resolution_hz: float | None, analysed_length_s: float,
    *, min_periods: float = MIN_PERIODS, min_peak_bins: int = MIN_PEAK_BINS,
) -> str | None:
    """Why the record after the start-up supports no verdict, or None when it does."""
    if not peak_is_resolved(f_peak_hz, f_resolution_hz, min_peak_bins):
        return (f"no resolved peak: {_hz(f_peak_hz)} is not more than {min_peak_bins} resolution steps "
                f"({_hz(f_resolution_hz)} each) above 0 Hz")
    periods = f_peak_hz * analysed_length_s
    # With one FFT over the record the peak bin k is k periods exactly; round-off must not lose one.
    if periods < min_periods * (1 - 1e-9):
        return (f"the record after the start-up ({analysed_length_s:.4g} s) holds {periods:.3g} periods "
                f"of the peak {f_peak_hz:.4g} Hz, fewer than {min_periods:g}")
    return None


def _hz(value: float | None) -> str:
    return "none" if value is None else f"{value:.4g} Hz"


def silent_probes_because(dataset: xr.Dataset, probes: tuple[int, ...],
                          min_presence_rms: float = MIN_PRESENCE_RMS) -> str | None:
    """Why ``probes`` of ``dataset`` (its ``liquid`` presence) support no spectrum, or None.

    A probe whose presence RMS over the record is below ``min_presence_rms`` sees no liquid
    pass (see the module's note).
    """
    rms = dataset["liquid"].isel(probe=list(probes)).std("time").values
    quiet = [(int(k), float(r)) for k, r in zip(probes, rms) if not r >= min_presence_rms]
    if not quiet:
        return None
    where = ", ".join(
        f"{k} at (x, y) = ({float(dataset['probe_x'].values[k]) * 1e3:.3g}, "
        f"{float(dataset['probe_y'].values[k]) * 1e3:.3g}) mm" for k, _ in quiet
    )
    return (f"reference probe {where} {'sees' if len(quiet) == 1 else 'see'} no liquid pass: presence RMS "
            f"{', '.join(f'{r:.2g}' for _, r in quiet)}, below {min_presence_rms:g} (the jet does not reach {'it' if len(quiet) == 1 else 'them'})")
