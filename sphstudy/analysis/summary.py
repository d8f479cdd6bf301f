"""The full analysis of a probe file, as one JSON-ready dict."""

from __future__ import annotations

import math
from os import PathLike

import numpy as np
import xarray as xr

from .core_length import liquid_core_length
from .edge_probes import PROBE_SOURCE as IMAGE_EDGE
from .edge_probes import image_edge_probes, segment_in_frames
from .modes import MIN_SHARE, jet_mode
from .pairing import line_stations, top_bottom_pairs
from .pod import snapshot_pod
from .profiles import profile_statistics, velocity_profiles
from .schema import load_probes, sampling_interval_s
from .spectra import cross_spectrum, segment_for_share
from .support import (
    MIN_PERIODS,
    MIN_SAMPLES,
    default_start_up_s,
    discard_start_up,
    peak_is_resolved,
    silent_probes_because,
    unsupported_because,
)
from .symmetry import (
    DOWNSTREAM_DIAMETERS,
    LIQUID_DIAMETER_M,
    MAX_PHASE_DEVIATION_RAD,
    MIN_COHERENCE,
    pair_symmetry,
)
from .waves import wave_speed

#: Which probes the spectra, symmetry, mode and wave speed read (``probes`` of :func:`analyze`).
PROBE_CHOICES = ("auto", "record", IMAGE_EDGE)

#: Keys of the liquid-core length in the result of :func:`analyze`.
CORE_LENGTH_KEYS = ("core_length_median_m", "core_length_p10_m", "core_length_p90_m", "core_length_median_D_l")


def pod_segment(dataset: xr.Dataset, segments_per_record: int | None) -> int | None:
    """The segment, in frames, of the POD's spectra: the images' default unless a share is given.

    ``nperseg`` counts probe samples, not frames, so the image spectra keep their default unless
    the segment is given as a share of the record, which applies to the frames as well.
    """
    frames = dataset.sizes.get("frame", 0)
    return segment_for_share(frames, segments_per_record) if segments_per_record is not None and frames >= 2 else None


def analyze(
    source: str | PathLike | xr.Dataset,
    *,
    liquid_diameter_m: float = LIQUID_DIAMETER_M,
    downstream_diameters: float = DOWNSTREAM_DIAMETERS,
    nperseg: int | None = None,
    f_min_hz: float | None = None,
    f_max_hz: float | None = None,
    max_phase_deviation_rad: float = MAX_PHASE_DEVIATION_RAD,
    min_coherence: float = MIN_COHERENCE,
    min_share: float = MIN_SHARE,
    start_up_s: float | None = None,
    min_periods: float = MIN_PERIODS,
    segments_per_record: int | None = None,
    probes: str = "auto",
) -> dict:
    """Run every analysis the data allows and return plain Python values.

    ``source`` is a probe file path or Dataset (validated here).  The reference
    spectrum is the cross-spectrum of the top/bottom pair nearest
    ``downstream_diameters * liquid_diameter_m`` (metres) downstream; without
    any pair, of the first two probes on the wave-speed line; with a single
    probe, its auto-spectrum.  Its peak ``f_peak_hz`` is where the wave phases
    are read.  Quantities that the data cannot give are ``None``.

    The first ``start_up_s`` seconds are discarded before anything is computed (default:
    :func:`~sphstudy.analysis.support.default_start_up_s`, a few convective times of the cavity
    for a ``sphstudy run`` file, nothing otherwise).  ``symmetry`` and ``mode`` are
    ``"undetermined"``, with ``undetermined_reason``, when the rest has no resolved peak or
    holds fewer than ``min_periods`` periods of it (see :mod:`sphstudy.analysis.support`).

    ``probes`` says which probes the frequency, symmetry, mode and wave speed are read from:
    ``"record"``, the record's own; ``"image-edge"``, pixels of the images at the jet's measured
    mean edge (:mod:`sphstudy.analysis.edge_probes`), at the ``probe_x`` of the record's pairs;
    ``"auto"`` (default), the record's unless its reference probes see no liquid pass and the
    record has images, then the image edge probes, with a note saying so.  ``probe_source``
    says which were read and ``reference_probe_y_m`` where the reference pair sits.

    ``segments_per_record`` sets the Welch segment from the record left after the start-up
    instead of ``nperseg``: 1 is the paper's one FFT over it (resolution 1 / analysed length, no
    coherence: the phase alone decides the symmetry), 4 the default quarter-record segment
    (coherence from 7 overlapped averages, 4 times coarser bins).

    Keys (units in the names): ``f_peak_hz``, ``f_resolution_hz``, ``phase_rad``,
    ``phase_uncertainty_rad``, ``coherence``, ``reference_probes``, ``symmetry``,
    ``mode``, ``mode_symmetric_share``, ``mode_antisymmetric_share``,
    ``mode_probe_x_m``, ``probe_source``, ``reference_probe_y_m``, ``wave_speed_m_s``, ``wave_speed_uncertainty_m_s``,
    ``wavelength_m``, ``wavelength_uncertainty_m``, ``wave_station_x_m``,
    ``pod_f_hz``, ``pod_f_resolution_hz``, ``pod_wavelength_m``,
    ``pod_wavelength_uncertainty_m``, ``pod_energy_fraction``, the liquid-core length
    over the frames (:func:`~sphstudy.analysis.core_length.liquid_core_length`, with
    ``liquid_diameter_m`` as D_l) ``core_length_median_m``, ``core_length_p10_m``,
    ``core_length_p90_m``, ``core_length_median_D_l``, ``profiles`` and their
    ``profile_statistics`` (:func:`~sphstudy.analysis.profiles.profile_statistics`: the extrema
    and each gas jet's peak and width), ``peak_resolved``,
    ``undetermined_reason``, the record description ``n_probes``, ``n_samples``,
    ``sampling_rate_hz``, ``record_length_s`` (the whole record) and ``start_up_s``,
    ``analysed_length_s`` (what is left of it).
    """
    if not (math.isfinite(min_periods) and min_periods > 0):
        raise ValueError(f"min_periods must be a finite number > 0, got {min_periods!r}")
    if segments_per_record is not None:
        if isinstance(segments_per_record, bool) or not isinstance(segments_per_record, int) or segments_per_record < 1:
            raise ValueError(f"segments_per_record must be a whole number >= 1, got {segments_per_record!r}")
        if nperseg is not None:
            raise ValueError("give nperseg or segments_per_record, not both")
    if probes not in PROBE_CHOICES:
        raise ValueError(f"probes must be one of {', '.join(PROBE_CHOICES)}, got {probes!r}")
    dataset = load_probes(source, min_frequency_hz=f_min_hz)
    spectral = dict(nperseg=nperseg, f_min_hz=f_min_hz, f_max_hz=f_max_hz)
    x_target_m = downstream_diameters * liquid_diameter_m
    dt = sampling_interval_s(dataset["time"].values)
    if start_up_s is None:
        start_up_s = default_start_up_s(dataset.attrs)
    record = dataset
    dataset = discard_start_up(record, start_up_s)
    result: dict = {
        "n_probes": record.sizes["probe"],
        "n_samples": record.sizes["time"],
        "sampling_rate_hz": 1 / dt,
        "record_length_s": record.sizes["time"] * dt,
        "start_up_s": float(start_up_s),
        "analysed_length_s": dataset.sizes["time"] * dt,
        "probe_source": "record",
        "reference_probe_y_m": None,
    }

    notes: list[str] = []  # why a quantity is None
    if str(record.attrs.get("liquid", "")).startswith("none"):  # `sphstudy run` of PG6, PG8, AG4, AG6
        notes.append(f"gas-only run (liquid: {record.attrs['liquid']!r}): no liquid to follow, so no frequency, "
                     f"mode or wave; the LDA line's profiles and their statistics are the result")
    pairs = top_bottom_pairs(dataset)
    if dataset.sizes["time"] < MIN_SAMPLES:
        reason = (f"the record ({result['record_length_s']:.4g} s) leaves {dataset.sizes['time']} samples "
                  f"after the start-up of {start_up_s:.4g} s, fewer than {MIN_SAMPLES}")
        notes.append(f"no spectral analysis: {reason}")
        return json_ready(_nothing_resolved(result, notes, reason if pairs else None))
    if segments_per_record is not None:
        spectral["nperseg"] = segment_for_share(dataset.sizes["time"], segments_per_record)
    try:
        stations = line_stations(dataset)
    except ValueError as exc:
        stations = []
        notes.append(f"wave speed: {exc}")
    reference = reference_probes(dataset, x_target_m, pairs, stations)
    silent = silent_probes_because(dataset, tuple(dict.fromkeys(reference)))
    probe_set = dataset  # the probes the spectra read
    if probes == IMAGE_EDGE or (probes == "auto" and silent is not None and "image" in dataset):
        try:
            probe_set = image_edge_probes(dataset)
            if probe_set.sizes["time"] < MIN_SAMPLES:
                raise ValueError(f"{probe_set.sizes['time']} frames after the start-up, fewer than {MIN_SAMPLES}")
        except ValueError as exc:
            if probes == IMAGE_EDGE:
                raise
            silent = f"{silent}; image edge probes: {exc}"
        else:
            if probes == "auto":
                notes.append(f"probes: the record's see no liquid pass ({silent}); read from the images' pixels "
                             f"at the jet's mean edge instead")
            pairs = top_bottom_pairs(probe_set)
            stations = [top for top, _ in pairs]  # same side, one per station, sorted by x
            reference = reference_probes(probe_set, x_target_m, pairs, stations)
            silent = silent_probes_because(probe_set, tuple(dict.fromkeys(reference)))
            silent = None if silent is None else f"image edge probes: {silent}"
            spectral["nperseg"] = segment_in_frames(probe_set, dataset, spectral["nperseg"], segments_per_record)
            result["probe_source"] = IMAGE_EDGE
    result["reference_probe_y_m"] = [float(probe_set["probe_y"].values[k]) for k in reference]
    liquid = probe_set["liquid"]
    if silent is not None:
        notes.append(f"frequency, symmetry, mode and wave speed undetermined: {silent}")
        result.update(
            dict.fromkeys(("f_peak_hz", "f_resolution_hz", "f_peak_over_next", "phase_rad", "phase_uncertainty_rad",
                           "coherence", "mode_symmetric_share", "mode_antisymmetric_share", "mode_probe_x_m")),
            reference_probes=list(reference), peak_resolved=False, undetermined_reason=silent,
            symmetry="undetermined", mode="undetermined",
        )
        return _images_and_profiles(dataset, result, notes, stations=[], f_min_hz=f_min_hz, f_max_hz=f_max_hz,
                                    segments_per_record=segments_per_record, liquid_diameter_m=liquid_diameter_m)
    spectrum = cross_spectrum(liquid.isel(probe=reference[0]), liquid.isel(probe=reference[1]), **spectral)
    result.update(
        f_peak_hz=spectrum.attrs["f_peak_hz"],
        f_resolution_hz=spectrum.attrs["f_resolution_hz"],
        f_peak_over_next=spectrum.attrs["peak_over_next"],
        phase_rad=spectrum.attrs["phase_rad"],
        phase_uncertainty_rad=spectrum.attrs["phase_uncertainty_rad"],
        coherence=spectrum.attrs["coherence_at_peak"],
        reference_probes=list(reference),
        symmetry=None,
        mode=None,
        mode_symmetric_share=None,
        mode_antisymmetric_share=None,
        mode_probe_x_m=None,
    )
    # The periods are counted in the series analysed: the frames' when the images' pixels are read.
    analysed_s = probe_set.sizes["time"] * sampling_interval_s(probe_set["time"].values)
    reason = unsupported_because(result["f_peak_hz"], result["f_resolution_hz"], analysed_s, min_periods=min_periods)
    result.update(peak_resolved=peak_is_resolved(result["f_peak_hz"], result["f_resolution_hz"]),
                  undetermined_reason=reason if pairs else None)
    if pairs:
        symmetry = pair_symmetry(
            probe_set,
            reference,
            max_phase_deviation_rad=max_phase_deviation_rad,
            min_coherence=min_coherence,
            **spectral,
        )
        mode = jet_mode(probe_set, reference, min_share=min_share)
        result.update(
            symmetry=symmetry.symmetry,
            mode=mode.mode,
            mode_symmetric_share=mode.symmetric_share,
            mode_antisymmetric_share=mode.antisymmetric_share,
            mode_probe_x_m=mode.probe_x_m,
        )
        if reason is not None:
            result.update(symmetry="undetermined", mode="undetermined")
            notes.append(f"symmetry and mode undetermined: {reason}")
    else:
        notes.append("symmetry and mode: no top/bottom pair (same probe_x, probe_y of opposite sign)")

    return _images_and_profiles(dataset, result, notes, stations=stations, f_min_hz=f_min_hz, f_max_hz=f_max_hz,
                                segments_per_record=segments_per_record, liquid_diameter_m=liquid_diameter_m,
                                spectral=spectral, probe_set=probe_set)


def _images_and_profiles(dataset: xr.Dataset, result: dict, notes: list[str], *, stations: list[int],
                         f_min_hz, f_max_hz, segments_per_record, liquid_diameter_m, spectral=None,
                         probe_set: xr.Dataset | None = None) -> dict:
    """``result`` completed with the wave speed (at its ``f_peak_hz``, from ``stations`` of
    ``probe_set``, default ``dataset``), the POD and the liquid-core length of the images, and
    the LDA line's profiles."""
    probe_set = dataset if probe_set is None else probe_set
    result.update(
        wave_speed_m_s=None,
        wave_speed_uncertainty_m_s=None,
        wavelength_m=None,
        wavelength_uncertainty_m=None,
        wave_station_x_m=None,
    )
    if len(stations) >= 2:
        try:
            wave = wave_speed(probe_set, f_hz=result["f_peak_hz"], stations=stations, **spectral)
        except ValueError as exc:  # e.g. no phase lag: report, keep the other results
            notes.append(f"wave speed: {exc}")
        else:
            result.update(
                wave_speed_m_s=wave.wave_speed_m_s,
                wave_speed_uncertainty_m_s=wave.wave_speed_uncertainty_m_s,
                wavelength_m=wave.wavelength_m,
                wavelength_uncertainty_m=wave.wavelength_uncertainty_m,
                wave_station_x_m=list(wave.station_x_m),
            )
    elif stations:
        notes.append("wave speed: need at least two probes on a line along x")

    result.update(
        pod_f_hz=None,
        pod_f_resolution_hz=None,
        pod_wavelength_m=None,
        pod_wavelength_uncertainty_m=None,
        pod_energy_fraction=None,
    )
    if "image" in dataset:
        pod = snapshot_pod(dataset, nperseg=pod_segment(dataset, segments_per_record), f_min_hz=f_min_hz, f_max_hz=f_max_hz)
        result.update(
            pod_f_hz=float(pod["peak_frequency"].values[0]),
            pod_f_resolution_hz=pod.attrs["f_resolution_hz"],
            pod_wavelength_m=pod.attrs["wavelength_m"],
            pod_wavelength_uncertainty_m=pod.attrs["wavelength_uncertainty_m"],
            pod_energy_fraction=[float(v) for v in pod["energy_fraction"].values[:4]],
        )

    result.update(dict.fromkeys(CORE_LENGTH_KEYS))
    if "image" in dataset:
        core = liquid_core_length(dataset, liquid_diameter_m=liquid_diameter_m)
        result.update(
            core_length_median_m=core.attrs["median_m"],
            core_length_p10_m=core.attrs["p10_m"],
            core_length_p90_m=core.attrs["p90_m"],
            core_length_median_D_l=core.attrs["median_D_l"],
        )

    result["profiles"] = result["profile_statistics"] = None
    if "u" in dataset:
        profiles = velocity_profiles(dataset)
        result["profiles"] = {
            "line_y_m": profiles["line_y"].values.tolist(),
            **{f"{name}_m_s": profiles[name].values.tolist() for name in ("u_mean", "u_rms", "v_mean", "v_rms")},
        }
        result["profile_statistics"] = profile_statistics(profiles)
    result["notes"] = notes
    return json_ready(result)


def _nothing_resolved(result: dict, notes: list[str], reason: str | None) -> dict:
    """``result`` with every spectral, wave, POD, core-length and profile quantity None (too little record)."""
    verdict = "undetermined" if reason is not None else None
    keys = ("f_peak_hz", "f_resolution_hz", "f_peak_over_next", "phase_rad", "phase_uncertainty_rad", "coherence",
            "reference_probes", "mode_symmetric_share", "mode_antisymmetric_share", "mode_probe_x_m", "wave_speed_m_s",
            "wave_speed_uncertainty_m_s", "wavelength_m", "wavelength_uncertainty_m", "wave_station_x_m",
            "pod_f_hz", "pod_f_resolution_hz", "pod_wavelength_m", "pod_wavelength_uncertainty_m",
            "pod_energy_fraction", *CORE_LENGTH_KEYS, "profiles", "profile_statistics")
    return {**result, **dict.fromkeys(keys), "symmetry": verdict, "mode": verdict, "peak_resolved": False,
            "undetermined_reason": reason, "notes": notes}


def reference_probes(
    dataset: xr.Dataset, x_target_m: float, pairs: list[tuple[int, int]], stations: list[int]
) -> tuple[int, int]:
    """The probe pair whose cross-spectrum gives the headline frequency (see :func:`analyze`)."""
    if pairs:
        x = dataset["probe_x"].values
        return min(pairs, key=lambda pair: abs(x[pair[0]] - x_target_m))
    if len(stations) >= 2:
        return stations[0], stations[1]
    return 0, 0


def json_ready(value):
    """``value`` with numpy scalars turned into Python ones and NaN/inf into None."""
    if isinstance(value, dict):
        return {key: json_ready(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(item) for item in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
