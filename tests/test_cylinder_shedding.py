"""The Strouhal number of Schaefer & Turek's case 2D-2 (`cylinder_shedding`): its analysis on
signals of known frequency, and its arguments."""

import numpy as np
import pytest

from sphstudy.cases import cylinder_shedding


def growing_lift(f_hz: float, t: np.ndarray, noise: float, seed: int = 1) -> np.ndarray:
    """A lift that grows from nothing to amplitude 1 by t = 2 s, oscillating at f_hz about a mean
    of 0.1 (the cylinder sits off the channel's middle), with white noise of RMS ``noise``."""
    envelope = np.minimum(1.0, np.exp(3.0 * (t - 2.0)))
    rng = np.random.default_rng(seed)
    return 0.1 + envelope * np.sin(2 * np.pi * f_hz * t + 0.7) + noise * rng.standard_normal(t.size)


@pytest.mark.parametrize("f_hz", [2.2, 3.7])
def test_the_frequency_is_read_off_a_noisy_growing_lift(f_hz):
    # Noise of the amplitude's size at every sample: the 9 Hz low-pass leaves sqrt(9 / 100) = 0.3
    # of it, which moves a crossing by 0.3 / (2 pi f) = 0.013-0.022 s; fitted over 8-14 periods
    # that is 0.25-0.55 % of the frequency (measured over four seeds: errors 0.01-0.6 %), so 2 %
    # is four standard errors at 2.2 Hz.
    t = np.arange(1, 1601) * cylinder_shedding.SAMPLE_DT
    shed = cylinder_shedding.shedding_frequency(t, growing_lift(f_hz, t, noise=1.0), t_from=4.0)
    assert shed["periods"] >= 8
    assert shed["frequency_hz"] == pytest.approx(f_hz, rel=0.02)
    assert abs(shed["frequency_hz"] - f_hz) < 4 * shed["frequency_error_hz"]
    # The per-period maximum of the filtered lift is its amplitude above the mean, 1.1 here;
    # the filter's residue of the noise, 0.3 RMS, lifts each period's maximum by at most that.
    peak = cylinder_shedding.period_maxima(t, shed["smooth"], shed["crossings_s"])
    assert 1.0 < peak < 1.1 + 0.3


def test_an_outlier_at_the_end_adds_no_crossing():
    # A clean 3 Hz lift that ends falling through negative values, its last sample an outlier of
    # +3 (the raw lift's acoustic noise reaches that at single samples). Filtered with padding
    # the end takes the outlier over and crosses zero upwards in the last samples: a spurious
    # short period (measured without the edge cut: 12 periods, spread 0.14). The lift crosses
    # upwards at k / 3 - 5 / 24 s, 12 times in [4, 8] s: 11 true periods of 1/3 s.
    t = np.arange(1, 1601) * cylinder_shedding.SAMPLE_DT
    lift = np.sin(2 * np.pi * 3.0 * t + 1.25 * np.pi)
    assert lift[-1] < -0.5 and lift[-2] > lift[-1]
    lift[-1] += 3.0
    shed = cylinder_shedding.shedding_frequency(t, lift, t_from=4.0)
    assert shed["periods"] == 11
    assert shed["period_spread"] < 0.01
    assert shed["frequency_hz"] == pytest.approx(3.0, rel=1e-3)


def test_a_steady_lift_reports_no_frequency():
    t = np.arange(1, 1601) * cylinder_shedding.SAMPLE_DT
    # Noise alone, low-passed at 9 Hz, still crosses its mean, at irregular intervals: a steady
    # wake (Re = 20) must not be given a Strouhal number (noise alone: spread 0.30-0.49 over four
    # seeds; a shedding lift with the noise of the test above: 0.05-0.06).
    noise = 0.3 * np.random.default_rng(2).standard_normal(t.size)
    shed = cylinder_shedding.shedding_frequency(t, 0.01 + noise, t_from=4.0)
    assert shed["periods"] >= cylinder_shedding.MIN_PERIODS  # it does cross, often
    assert shed["period_spread"] > cylinder_shedding.MAX_PERIOD_SPREAD
    assert shed["frequency_hz"] is None


def test_the_run_time_is_checked_before_anything_runs():
    with pytest.raises(ValueError, match="t_end"):
        cylinder_shedding.run(n=8, t_end=1.0)


def test_a_coarse_run_records_its_forces_and_draws_its_wake(tmp_path):
    # N = 4 over 2 s (a few seconds of CPU): far too coarse to shed (the README's table: not
    # even N = 10 does), but the flow must push the cylinder downstream with a drag of the
    # benchmark's size (mean C_D 2.6-3.4 at N = 10-20 against the benchmark's peak 3.23; this
    # run, with the case's default transport velocity, measured 3.05).
    png = tmp_path / "wake.png"
    r = cylinder_shedding.run(n=4, threads=1, t_end=2.0, plot=png)
    history = r.extra["force_history"]
    assert len(history["t_s"]) == round(2.0 / cylinder_shedding.SAMPLE_DT)
    assert 1.5 < r.extra["drag_coefficient_mean"] < 5.0
    assert r.extra["shedding"] == np.isfinite(r.error)
    assert png.stat().st_size > 10_000
