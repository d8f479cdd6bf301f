"""The ``sphstudy`` command: validate, bench, analyze.

Each subcommand checks its arguments before any computation and exits with 2 and a one-line
message on bad input; a numerical blow-up exits with 3 and names the step, particle and field.
"""

from __future__ import annotations

import argparse
import json
import sys


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _json_default(obj):
    if hasattr(obj, "item"):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _print_record(record: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(record, default=_json_default))
        return
    width = max(len(k) for k in record)
    for key, value in record.items():
        if isinstance(value, float):
            value = f"{value:.6g}"
        elif isinstance(value, dict):
            value = ", ".join(f"{k}: {v:.4g}" if isinstance(v, float) else f"{k}: {v}" for k, v in value.items())
        print(f"{key:<{width}}  {value}")


def _cmd_validate(args) -> int:
    from .cases import VALIDATION_CASES, run_validation
    from .config import Numerics

    if args.name not in VALIDATION_CASES:
        print(f"sphstudy validate: error: unknown case {args.name!r}; allowed: {', '.join(VALIDATION_CASES)}",
              file=sys.stderr)
        return 2
    options = {}
    numerics = {}
    if args.kernel:
        numerics["kernel"] = args.kernel
    if args.viscosity:
        numerics["viscosity"] = args.viscosity
    if args.shifting is not None:
        numerics["shifting"] = args.shifting
    if numerics:
        if args.name == "taylor_green" and "shifting" not in numerics:
            from .cases.taylor_green import SHIFTING

            numerics["shifting"] = SHIFTING
        options["numerics"] = Numerics(**numerics)
    if args.p_back is not None:
        if args.name in ("hydrostatic", "laplace"):
            print(f"sphstudy validate: error: --p-back is fixed by the {args.name} case",
                  file=sys.stderr)
            return 2
        options["p_back"] = args.p_back
    result = run_validation(args.name, n=args.n, threads=args.threads, **options)
    _print_record(result.to_dict(), args.json)
    return 0


def _cmd_bench(args) -> int:
    from .bench import run_bench

    record = run_bench(n=args.n, steps=args.steps, repeats=args.repeats, threads=args.threads, kernel=args.kernel)
    if not args.json:
        record = {k: v for k, v in record.items() if k != "wall_s_all"}
    _print_record(record, args.json)
    return 0


def _cmd_analyze(rest: list[str]) -> int:
    from .analysis.cli import main as analyze_main

    return analyze_main(rest)


def build_parser() -> argparse.ArgumentParser:
    from .config import KERNELS, VISCOSITIES

    parser = argparse.ArgumentParser(prog="sphstudy", description="SPH for twin-fluid atomizers: validation, "
                                     "benchmarks and analysis.")
    sub = parser.add_subparsers(dest="command", required=True)

    v = sub.add_parser("validate", help="run an analytic validation case and report its error")
    v.add_argument("name", help="poiseuille, couette, taylor_green, hydrostatic or laplace")
    v.add_argument("--n", type=_positive_int, help="resolution: particles across the characteristic length")
    v.add_argument("--threads", type=_positive_int, help="OpenMP threads (default: all cores)")
    v.add_argument("--kernel", choices=KERNELS)
    v.add_argument("--viscosity", choices=VISCOSITIES, help="viscous operator (default: the paper's Eq. 7)")
    v.add_argument("--shifting", type=float, help="particle shifting coefficient A (0: off)")
    v.add_argument("--p-back", type=float, dest="p_back", help="background pressure [Pa]")
    v.add_argument("--json", action="store_true", help="print one JSON object")
    v.set_defaults(func=_cmd_validate)

    b = sub.add_parser("bench", help="throughput of the step loop (periodic Taylor-Green)")
    b.add_argument("--n", type=_positive_int, default=200, help="N x N particles (default 200)")
    b.add_argument("--steps", type=_positive_int, default=50, help="timed steps per repeat (default 50)")
    b.add_argument("--repeats", type=_positive_int, default=5, help="repeats; the median is reported (default 5)")
    b.add_argument("--threads", type=_positive_int, help="OpenMP threads (default: all cores)")
    b.add_argument("--kernel", choices=KERNELS, default="quintic")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.set_defaults(func=_cmd_bench)

    sub.add_parser("analyze", help="analyse a probe file (see `sphstudy analyze --help`)", add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == "analyze":
        return _cmd_analyze(argv[1:])
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else 2
    from .simulation import NumericalBlowUp

    try:
        return args.func(args)
    except NumericalBlowUp as exc:
        print(f"sphstudy {args.command}: numerical blow-up: {exc}", file=sys.stderr)
        return 3
    except ValueError as exc:
        print(f"sphstudy {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
