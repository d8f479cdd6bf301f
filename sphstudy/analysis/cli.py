"""``sphstudy analyze FILE [--json] [--plots DIR]``: the analysis from the command line.

Exit codes: 0 success, 2 bad usage or bad input (message on stderr, no traceback).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

PROG = "sphstudy analyze"

#: Keys of the human-readable table, in order, with their units.  ``peak_resolved`` and
#: ``undetermined_reason`` stand beside the peak so that a frequency the analysis does not count
#: (too near 0 Hz, or from probes that see no liquid) is not read as a result: the wave speed
#: printed below it is then the phase lags' at that frequency, not the waves'.
TABLE_KEYS = (
    "f_peak_hz", "f_resolution_hz", "peak_resolved", "phase_rad", "phase_uncertainty_rad", "coherence", "symmetry",
    "mode", "undetermined_reason", "mode_symmetric_share", "mode_antisymmetric_share", "probe_source", "reference_probe_y_m", "wave_speed_m_s",
    "wave_speed_uncertainty_m_s", "wavelength_m", "wavelength_uncertainty_m", "pod_f_hz",
    "pod_f_resolution_hz", "pod_wavelength_m", "pod_wavelength_uncertainty_m",
    "core_length_median_m", "core_length_median_D_l", "n_probes", "n_samples", "sampling_rate_hz", "record_length_s",
)  # fmt: skip


def _positive_float(text: str) -> float:
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return value


def _non_negative_float(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a number >= 0, got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Analyse a probe file (netCDF, see the probe schema): spectra, symmetry, "
        "jet mode, wave speed, wavelength, POD of images, velocity profiles.",
    )
    parser.add_argument("file", metavar="FILE", help="probe file (netCDF)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    parser.add_argument("--plots", metavar="DIR", help="write PNG plots (spectrum, profiles, POD modes) in DIR")
    parser.add_argument("--fmin", type=_positive_float, metavar="HZ", help="lowest frequency of interest, Hz")
    parser.add_argument("--fmax", type=_positive_float, metavar="HZ", help="highest frequency of interest, Hz")
    segment = parser.add_mutually_exclusive_group()
    segment.add_argument("--nperseg", type=int, metavar="N", help="Welch segment, samples (default: record / 4)")
    segment.add_argument(
        "--segments", type=int, metavar="K", dest="segments_per_record",
        help="Welch segment = the record after the start-up / K: 1 is the paper's one FFT over it (finest bins, "
        "no coherence), 4 the default",
    )  # fmt: skip
    parser.add_argument(
        "--probes", choices=("auto", "record", "image-edge"), default="auto",
        help="probes for the frequency, symmetry, mode and wave speed: the record's own, pixels of the images at "
        "the jet's measured mean edge, or auto (default): the record's unless they see no liquid pass",
    )  # fmt: skip
    parser.add_argument(
        "--liquid-diameter", type=_positive_float, default=2e-3, metavar="M",
        help="liquid diameter D_l, metres (default 0.002); symmetry and mode use the pair nearest 2 D_l",
    )  # fmt: skip
    parser.add_argument(
        "--start-up", type=_non_negative_float, metavar="S", dest="start_up_s",
        help="start-up discarded, seconds (default: 3 convective times of the cavity, 3 x 40 mm / U_gas, "
        "for a file from `sphstudy run`; 0 for a file without its U_gas_m_s attribute)",
    )  # fmt: skip
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``sphstudy analyze``; return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse already printed usage/help; hand back its code
        return exc.code if isinstance(exc.code, int) else 2

    from .plots import write_plots
    from .schema import load_probes
    from .summary import analyze, pod_segment
    from .edge_probes import PROBE_SOURCE as IMAGE_EDGE
    from .edge_probes import image_edge_probes, segment_in_frames
    from .support import discard_start_up

    spectral = dict(nperseg=args.nperseg, f_min_hz=args.fmin, f_max_hz=args.fmax)
    try:
        dataset = load_probes(args.file, min_frequency_hz=args.fmin)
        result = analyze(dataset, liquid_diameter_m=args.liquid_diameter, start_up_s=args.start_up_s,
                         segments_per_record=args.segments_per_record, probes=args.probes, **spectral)
        if args.plots and result["reference_probes"] is None:
            result["notes"].append("plots: none written, no spectrum after the start-up")
        elif args.plots:  # of what was analysed: the record after the start-up
            reference = tuple(result["reference_probes"])
            analysed = discard_start_up(dataset, result["start_up_s"])
            probe_set = analysed
            if result["probe_source"] == IMAGE_EDGE:
                probe_set = image_edge_probes(analysed)
                spectral["nperseg"] = segment_in_frames(probe_set, analysed, args.nperseg, args.segments_per_record)
            elif args.segments_per_record is not None:
                spectral["nperseg"] = max(analysed.sizes["time"] // args.segments_per_record, 2)
            written = write_plots(analysed, args.plots, reference_probes=reference, probe_set=probe_set,
                                  liquid_diameter_m=args.liquid_diameter,
                                  pod_nperseg=pod_segment(analysed, args.segments_per_record), **spectral)
            result["plots"] = [str(path) for path in written]
    except (OSError, ValueError) as exc:  # bad input: ProbeSchemaError is a ValueError
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2

    if args.json:
        print(json.dumps(result, allow_nan=False))
    else:
        print(format_table(result))
    return 0


def format_table(result: dict) -> str:
    """The result as aligned ``key  value`` lines (``n/a`` for None)."""
    lines = [f"{key:<30} {_format_value(result.get(key))}" for key in TABLE_KEYS]
    if result.get("profiles"):
        n_points = len(result["profiles"]["line_y_m"])
        lines.append(f"{'profiles':<30} {n_points} points on the LDA line (values with --json)")
    # The profiles' extrema and each gas jet's peak and width: a gas-only run's whole result.
    lines += [f"{key:<30} {_format_value(value)}" for key, value in (result.get("profile_statistics") or {}).items()]
    lines += [f"{'plot':<30} {path}" for path in result.get("plots", [])]
    lines += [f"{'note':<30} {note}" for note in result.get("notes", [])]
    return "\n".join(lines)


def _format_value(value) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(_format_value(item) for item in value) + "]"
    return str(value)


if __name__ == "__main__":
    raise SystemExit(main())
