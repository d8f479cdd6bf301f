"""One case's probe file -> its summary.json (called by rule analyse_case).

Never fails on a short or quiet record: a quantity the data cannot give is null, with a note
saying why (a smoke-preset run lasts a fraction of one period of the jet).  A file that breaks the
probe schema is a simulation bug and does fail the job, loudly.
"""

import json
import sys
from pathlib import Path

import numpy as np
from sphstudy.analysis import analyze, dimotakis_speed, load_probes, mean_liquid_speed, velocity_profiles
from sphstudy.analysis.profiles import profile_statistics
from sphstudy.analysis.support import MIN_PEAK_BINS, default_start_up_s, discard_start_up
from sphstudy.atomizer.gas_quality import gas_quality
from sphstudy.cases.table import CASES, FLUIDS, NOZZLES

#: The analysis reports "pulsating"/"flapping"/"Puls./Flap."; Table 3 abbreviates.
TABLE3_SPELLING = {"pulsating": "Puls.", "flapping": "Flap.", "Puls./Flap.": "Puls./Flap."}

SPECTRAL_KEYS = (
    "f_peak_hz", "f_resolution_hz", "f_peak_over_next", "phase_rad", "coherence", "symmetry", "mode",
    "probe_source", "reference_probe_y_m",
    "mode_symmetric_share",
    "mode_antisymmetric_share", "mode_probe_x_m", "wave_speed_m_s", "wave_speed_uncertainty_m_s",
    "wavelength_m", "wavelength_uncertainty_m", "pod_f_hz", "pod_f_resolution_hz", "pod_wavelength_m",
    "core_length_median_m", "core_length_p10_m", "core_length_p90_m", "core_length_median_D_l",
)
RUN_ATTRIBUTES = ("dx_m", "t_end_s", "wall_time_s", "steps", "n_particles")

#: What the analysis says about the record it judged (sphstudy.analysis.support): the start-up
#: it discarded, the length left, and why no mode or symmetry is given (null when one is).
SUPPORT_KEYS = ("start_up_s", "analysed_length_s", "peak_resolved", "undetermined_reason")
#: What follows from the peak frequency, nulled with it when the peak is not resolved (not more
#: than MIN_PEAK_BINS resolution steps above 0 Hz: the "peak" is then the record length).
FROM_THE_PEAK = ("f_peak_hz", "f_peak_over_next", "phase_rad", "coherence", "wave_speed_m_s",
                 "wave_speed_uncertainty_m_s", "wavelength_m", "wavelength_uncertainty_m")


def liquid_speeds(dataset, info, start_up_s: float) -> dict:
    """The liquid's mean speed from mass conservation at the probe pairs' stations, and Dimotakis'
    convection speed (sphstudy.analysis.liquid_speed); ValueError when the record cannot give them."""
    u_liquid = dataset.attrs.get("U_liquid_m_s")
    if u_liquid is None or "image" not in dataset:
        raise ValueError("the probe file has no images or no U_liquid_m_s attribute")
    analysed = discard_start_up(dataset, start_up_s)
    if analysed.sizes["frame"] == 0:
        raise ValueError(f"no image frame after the start-up of {start_up_s:.4g} s")
    mean = mean_liquid_speed(analysed, float(u_liquid) * NOZZLES[info.nozzle]["D_l"])
    stations = sorted({float(x) for x in dataset["probe_x"].values})
    speed = [float(mean["speed"].sel(x=x, method="nearest")) for x in stations]
    return {
        "liquid_speed_station_x_m": stations,
        "liquid_speed_m_s": [v if np.isfinite(v) else None for v in speed],
        "dimotakis_speed_m_s": dimotakis_speed(FLUIDS[info.liquid]["rho"], float(u_liquid), FLUIDS["Gas"]["rho"],
                                               info.U_gas),
    }


def summarise(probes_path: str, record_path: str, case: str, spectrum_segments: int | None = None) -> dict:
    """The summary of one case: Table 2 inputs, analysis results (null where impossible), run cost.

    ``spectrum_segments``: Welch segments over the record after the start-up (the campaign's
    config key of that name; None: the analysis's default quarter-record segment).
    """
    info = CASES[case]
    dataset = load_probes(probes_path)  # schema violations propagate: a broken file is not a result
    run_record = json.loads(Path(record_path).read_text())
    summary = {
        "case": case,
        "nozzle": info.nozzle,
        "liquid": info.liquid,
        "mdot_gas_kg_h": info.mdot_gas_kg_h,
        "U_gas_m_s": info.U_gas,
        "mode_experiment": info.mode_experiment,
        "mode_paper_simulation": info.mode_paper_simulation,
        "preset": dataset.attrs.get("preset"),
        "n_samples": int(dataset.sizes["time"]),
        "record_length_s": float(dataset["time"].values[-1] - dataset["time"].values[0]),
        "spectrum_segments": spectrum_segments,
        **{key: None for key in SPECTRAL_KEYS},
        **{key: None for key in SUPPORT_KEYS},
        "mode_table3": None,
        "liquid_speed_station_x_m": None,
        "liquid_speed_m_s": None,
        "dimotakis_speed_m_s": None,
        "profiles": None,
        "profile_statistics": None,
        "gas_quality": None,
        "run": {**{key: _plain(dataset.attrs.get(key)) for key in RUN_ATTRIBUTES}, "record": run_record},
        "notes": [],
    }
    if info.liquid is None:
        summary["notes"].append("gas-only case: no liquid signal, the LDA-line profiles only")
    else:
        try:
            result = analyze(dataset, liquid_diameter_m=NOZZLES[info.nozzle]["D_l"],
                             segments_per_record=spectrum_segments)
        except ValueError as error:  # too short for a spectrum, or probes that never see liquid
            summary["notes"].append(f"no spectral analysis: {error}")
        else:
            summary.update({key: result.get(key) for key in (*SPECTRAL_KEYS, *SUPPORT_KEYS)})
            summary["notes"] += result["notes"]
            peak, resolution = result["f_peak_hz"], result["f_resolution_hz"]
            if peak is not None and not result["peak_resolved"]:
                summary.update({key: None for key in FROM_THE_PEAK})
                summary["notes"].append(
                    f"record too short for a frequency: peak {peak:.4g} Hz is not more than {MIN_PEAK_BINS} "
                    f"resolution steps ({resolution:.4g} Hz) above 0 Hz; frequency and wave speed left empty")
            # "undetermined" (the record after the start-up supports no verdict) has no Table 3 spelling.
            summary["mode_table3"] = TABLE3_SPELLING.get(result["mode"])
        try:
            summary.update(liquid_speeds(dataset, info, summary["start_up_s"] if summary["start_up_s"] is not None
                                         else default_start_up_s(dataset.attrs)))
        except ValueError as error:
            summary["notes"].append(f"no liquid speed: {error}")
    # The profiles (Fig. 6) and the numerical quality of the gas (issue 12's measures: co-flow
    # noise, exit peak, particle count) over the record the analysis judged: after the start-up
    # it discards (a gas-only case has no spectral analysis: the same default).
    start_up_s = summary["start_up_s"] if summary["start_up_s"] is not None else default_start_up_s(dataset.attrs)
    if "u" in dataset:
        analysed = discard_start_up(dataset, start_up_s)
        profiles_from_s = start_up_s
        if analysed.sizes["time"] < 2:  # a smoke or demo record, all start-up: the whole of it
            analysed, profiles_from_s = dataset, 0.0
            summary["notes"].append(f"profiles over the whole record: it is shorter than the start-up "
                                    f"({start_up_s:.4g} s)")
        profiles = velocity_profiles(analysed)
        summary["profiles"] = {
            "t_from_s": profiles_from_s,
            "line_y_m": profiles["line_y"].values.tolist(),
            **{f"{name}_m_s": profiles[name].values.tolist() for name in ("u_mean", "u_rms", "v_mean", "v_rms")},
        }
        summary["profile_statistics"] = profile_statistics(profiles)
    else:
        summary["notes"].append("no LDA line in the probe file: no profiles")
    try:
        summary["gas_quality"] = gas_quality(Path(probes_path).parent, Path(probes_path).stem, t_from=start_up_s)
    except (KeyError, ValueError) as error:  # no LDA line or mass records, or a record inside the start-up
        summary["notes"].append(f"no gas quality: {error}")
    return summary


def _plain(value):
    return value.item() if hasattr(value, "item") else value


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    summary = summarise(snakemake.input.probes, snakemake.input.record, snakemake.wildcards.case,
                        snakemake.params.spectrum_segments)
    Path(snakemake.output.summary).write_text(json.dumps(summary, indent=1, allow_nan=False) + "\n")
    print(f"{summary['case']}: mode {summary['mode_table3']}, f_peak {summary['f_peak_hz']} Hz; "
          f"notes: {summary['notes']}", file=log)
