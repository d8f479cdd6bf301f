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
    import dataclasses

    from .cases import VALIDATION_CASES, run_validation
    from .cases.registry import default_numerics

    if args.name not in VALIDATION_CASES:
        print(f"sphstudy validate: error: unknown case {args.name!r}; allowed: {', '.join(VALIDATION_CASES)}",
              file=sys.stderr)
        return 2
    overrides = {k: getattr(args, k) for k in ("kernel", "viscosity", "shifting", "riemann_dissipation", "riemann_switch",
                                               "viscosity_mean", "transport_velocity", "edac", "pressure_gradient")
                 if getattr(args, k) is not None}
    options = {}
    if overrides:
        options["numerics"] = dataclasses.replace(default_numerics(args.name), **overrides)
    if args.p_back is not None:
        if args.name not in ("poiseuille", "couette", "taylor_green", "mixing_layer", "cylinder", "cylinder_shedding"):
            print(f"sphstudy validate: error: --p-back is fixed by the {args.name} case", file=sys.stderr)
            return 2
        options["p_back"] = args.p_back
    if args.start is not None:
        if args.name not in ("laplace", "jet_laplace"):
            print(f"sphstudy validate: error: --start is for laplace and jet_laplace, not {args.name}", file=sys.stderr)
            return 2
        options["start"] = args.start
    result = run_validation(args.name, n=args.n, threads=args.threads, **options)
    _print_record(result.to_dict(), args.json)
    return 0


def _cmd_bench(args) -> int:
    from .bench import run_atomizer_bench, run_bench

    if args.cases and args.reference:
        print("sphstudy bench: error: --reference is for the Taylor-Green bench, not --cases", file=sys.stderr)
        return 2
    if args.cases:
        from .cases.table import CASES

        names = tuple(c for c in args.cases.split(",") if c)
        bad = [c for c in names if c not in CASES]
        if bad or not names:
            print(f"sphstudy bench: error: --cases: unknown {', '.join(bad) or '(none given)'}; allowed: "
                  f"{', '.join(CASES)}", file=sys.stderr)
            return 2
        schemes = tuple(x for x in (args.schemes or "").split(",") if x)
        try:
            record = run_atomizer_bench(names, dx=args.dx, steps=args.steps, repeats=args.repeats,
                                        threads=args.threads, schemes=schemes)
        except ValueError as exc:
            print(f"sphstudy bench: error: --schemes: {exc}", file=sys.stderr)
            return 2
        if args.record:
            from .bench import write_record

            path = write_record(args.record, record, f"bench-{'-'.join(names)}-t{record['threads']}")
            print(f"record written to {path}", file=sys.stderr)
        if args.json:
            print(json.dumps(record, default=_json_default))
        else:
            for c, r in record["cases"].items():
                print(f"{c:<12} {r['particles']:>8d} particles  {r['particle_steps_per_s'] / 1e6:6.3f} M particle-steps/s "
                      f"(median of {args.repeats}, {record['threads']} threads, dx = {args.dx:g} m)")
            print(f"peak RSS {record['peak_rss_mib']:.0f} MiB")
        return 0

    before = None
    refs = []
    if args.reference:
        from .bench import run_reference

        before = lambda: refs.append(run_reference(args.reference, args.n, threads=args.threads))  # noqa: E731
    record = run_bench(n=args.n, steps=args.steps, repeats=args.repeats, threads=args.threads, kernel=args.kernel,
                       before_repeat=before)
    if refs:
        import statistics

        rates = [r["particle_steps_per_s"] for r in refs]
        record["reference"] = {"binary": args.reference, "particle_steps_per_s": statistics.median(rates),
                               "particle_steps_per_s_all": rates}
        record["ratio_to_reference"] = record["particle_steps_per_s"] / statistics.median(rates)
    if args.record:
        from .bench import write_record

        path = write_record(args.record, record, f"bench-n{args.n}-t{record['threads']}")
        print(f"record written to {path}", file=sys.stderr)
    if not args.json:
        record = {k: v for k, v in record.items() if k not in ("wall_s_all", "reference")}
    _print_record(record, args.json)
    return 0


def _float_list(text: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be comma-separated numbers, got {text!r}") from None
    if not values or any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"must be positive numbers, got {text!r}")
    return values


def stress_table(rows: list[dict]) -> str:
    """The map as Markdown tables, one per interface pressure; the cells either side of the edge
    in bold (the last stable multiplier and the first that failed)."""
    from .cases.shear_layer_stress import edges

    e = {(x["interface_pressure"], x["density_ratio"]): x for x in edges(rows)}
    lines = []
    for ip in dict.fromkeys(r["interface_pressure"] for r in rows):
        ratios = list(dict.fromkeys(r["density_ratio"] for r in rows if r["interface_pressure"] == ip))
        mults = sorted({r["multiplier"] for r in rows if r["interface_pressure"] == ip})
        lines += [f"interface pressure: {ip}", "",
                  "| dt factors x default | " + " | ".join(f"rho_l/rho_g = {q:g}" for q in ratios) + " |",
                  "|---|" + "---|" * len(ratios)]
        for m in mults:
            cells = []
            for q in ratios:
                r = next(r for r in rows if r["multiplier"] == m and r["density_ratio"] == q
                         and r["interface_pressure"] == ip)
                edge = e[(ip, q)]
                if r["stable"] is None:
                    cell = "(not run)"
                elif r["stable"]:
                    cell = f"stable ({r['dt_binding']})"
                    cell = f"**{cell}, last stable**" if m == edge["last_stable"] and edge["first_unstable"] else cell
                else:
                    reason = r["reason"].split(": ", 1)[-1][:70]
                    cell = f"unstable at step {r['steps']}: {reason}"
                    cell = f"**{cell}**" if m == edge["first_unstable"] else cell
                cells.append(cell.replace("|", "/"))
            lines.append(f"| {m:g} (C_acoustic = {0.25 * m:g}) | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def _cmd_stress(args) -> int:
    import time

    from .cases.shear_layer_stress import INTERFACE_PRESSURES, edges, plot_map, scaled_numerics, stability_map

    bad = [ip for ip in args.interface_pressure if ip not in INTERFACE_PRESSURES]
    if bad:
        print(f"sphstudy stress: error: --interface-pressure: unknown {', '.join(bad)}; allowed "
              f"{', '.join(INTERFACE_PRESSURES)}", file=sys.stderr)
        return 2
    for m in args.multipliers:
        try:
            scaled_numerics(m)
        except ValueError as exc:
            print(f"sphstudy stress: error: --multipliers: {exc}", file=sys.stderr)
            return 2

    def show(r):
        if not args.json:
            verdict = ("not run" if r["stable"] is None else "stable" if r["stable"] else "UNSTABLE: " + r["reason"])
            print(f"{r['interface_pressure']:<16} x{r['multiplier']:<5g} rho_l/rho_g = {r['density_ratio']:<7g} "
                  f"{r['steps']:>6d} steps  {verdict}", file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    rows = stability_map(args.multipliers, args.ratios, n=args.n, steps=args.steps, threads=args.threads,
                         progress=show, interface_pressures=tuple(args.interface_pressure))
    wall = time.perf_counter() - t0
    if args.record:
        from pathlib import Path

        out = Path(args.record)
        out.mkdir(parents=True, exist_ok=True)
        record = {"command": "sphstudy stress " + " ".join(sys.argv[2:] if sys.argv[1:2] == ["stress"] else []),
                  "n": args.n, "steps": args.steps, "threads": args.threads, "wall_s": wall, "runs": rows}
        (out / "stability_map.json").write_text(json.dumps({k: v for k, v in record.items() if k != "edges"} | {
            "edges": None}, indent=1, default=_json_default) + "\n")  # the runs first, whatever follows
        record["edges"] = edges(rows)
        (out / "stability_map.json").write_text(json.dumps(record, indent=1, default=_json_default) + "\n")
        (out / "stability_map.md").write_text(stress_table(rows) + "\n")
        plot_map(rows, out / "stability_map.png")
        print(f"record written to {out}/stability_map.{{json,md,png}}", file=sys.stderr)
    if args.json:
        print(json.dumps(rows, default=_json_default))
        return 0
    print(stress_table(rows))
    for x in edges(rows):
        where = (f"between x{x['last_stable']:g} and x{x['first_unstable']:g}" if x["first_unstable"]
                 else f"above x{x['largest_tried']:g} (none failed)")
        print(f"edge, {x['interface_pressure']}, rho_l/rho_g = {x['density_ratio']:g}: {where}")
    return 0


def _cmd_cases(args) -> int:
    from .cases.table import rows

    records = rows()
    if args.json:
        print(json.dumps(records, default=_json_default))
        return 0

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    print(f"{'case':<6} {'nozzle':<6} {'liquid':<8} {'mdot_g':>6} {'U_g':>6} {'GLR':>4} {'Re_g':>7} {'We':>5} "
          f"{'Oh':>5} {'M':>6}   {'paper Re_g/We/M':<18} {'exp. mode':<12} {'paper sim. mode':<12}")
    print(f"{'':<6} {'':<6} {'':<8} {'kg/h':>6} {'m/s':>6} {'-':>4} {'x1000':>7} {'-':>5} {'-':>5} {'-':>6}")
    for r in records:
        pr = r["printed"]
        paper = "/".join(fmt(pr[k], "g") for k in ("Re_g_k", "We", "M"))
        re_k = r["Re_g"] / 1000
        print(f"{r['case']:<6} {r['nozzle']:<6} {r['liquid']:<8} {r['mdot_gas_kg_h']:>6g} {r['U_gas_m_s']:>6.1f} "
              f"{fmt(r['GLR'], '.1f'):>4} {re_k:>7.1f} {fmt(r['We'], '.0f'):>5} {fmt(r['Oh'], '.2f'):>5} "
              f"{fmt(r['M'], '.2f'):>6}   {paper:<18} {r['mode_experiment'] or '-':<12} "
              f"{r['mode_paper_simulation'] or '-':<12}")
    return 0


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def _cmd_run(args) -> int:
    from pathlib import Path

    import dataclasses

    from .atomizer.presets import preset
    from .atomizer.run import AtomizerRun, RunError
    from .atomizer.schemes import scheme as named_scheme
    from .cases.table import CASES

    if args.case not in CASES:
        print(f"sphstudy run: error: unknown case {args.case!r}; allowed: {', '.join(CASES)}", file=sys.stderr)
        return 2
    try:
        p = preset(args.preset).replace(dx=args.dx, t_end=args.t_end, sample_rate=args.sample_rate,
                                        frame_rate=args.frame_rate, snapshot_rate=args.snapshot_rate,
                                        checkpoint_interval=args.checkpoint_every, threads=args.threads,
                                        inflow_turbulence=args.inflow_turbulence)
        if args.frame_rate is None and p.frame_rate > p.sample_rate:
            p = p.replace(frame_rate=p.sample_rate)
        sch = named_scheme(args.scheme)
        if args.p_back_over_dynamic is not None:
            try:
                sch = dataclasses.replace(sch, p_back_over_dynamic=args.p_back_over_dynamic)
            except ValueError as exc:
                raise RunError(f"--p-back-over-dynamic: {exc}") from None
        run = AtomizerRun(args.case, p, Path(args.out), progress=not args.no_progress, scheme=sch)
        record = run.run(resume=args.resume)
    except RunError as exc:
        print(f"sphstudy run: error: {exc}", file=sys.stderr)
        return 2
    _print_record({k: v for k, v in record.items() if k != "mass_balance"}
                  | {"mass_balance_residual": record["mass_balance"]["relative_residual_max"],
                     "outputs": str(Path(args.out) / f"{args.case}.nc")}, args.json)
    return 0


def _cmd_analyze(rest: list[str]) -> int:
    from .analysis.cli import main as analyze_main

    return analyze_main(rest)


def build_parser() -> argparse.ArgumentParser:
    from .cases.registry import VALIDATION_CASES
    from .config import KERNELS, PRESSURE_GRADIENTS, VISCOSITIES, VISCOSITY_MEANS

    parser = argparse.ArgumentParser(prog="sphstudy", description="SPH for twin-fluid atomizers: validation, "
                                     "benchmarks and analysis.")
    sub = parser.add_subparsers(dest="command", required=True)

    v = sub.add_parser("validate", help="run an analytic validation case and report its error")
    v.add_argument("name", help="one of: " + ", ".join(VALIDATION_CASES))
    v.add_argument("--n", type=_positive_int, help="resolution: particles across the characteristic length")
    v.add_argument("--threads", type=_positive_int, help="OpenMP threads (default: all cores)")
    v.add_argument("--kernel", choices=KERNELS)
    v.add_argument("--viscosity", choices=VISCOSITIES, help="viscous operator (default: the paper's Eq. 7)")
    v.add_argument("--shifting", type=float, help="particle shifting coefficient A (0: off)")
    v.add_argument("--riemann", type=float, dest="riemann_dissipation", metavar="ETA",
                   help="Riemann pair-pressure dissipation, the limiter's slope eta (0: off; Zhang et al. 3)")
    v.add_argument("--no-riemann-switch", dest="riemann_switch", action="store_const", const=False,
                   help="apply the Riemann dissipation without Balsara's shear switch")
    v.add_argument("--transport-velocity", type=float, dest="transport_velocity", metavar="F",
                   help="transport-velocity formulation, background pressure F rho0 c^2 (0: off; Adami et al. 1)")
    v.add_argument("--edac", type=float, metavar="ALPHA",
                   help="EDAC pressure evolution, nu_e = ALPHA h c / 8 (0: off; Ramachandran & Puri 0.5)")
    v.add_argument("--pressure-gradient", dest="pressure_gradient", choices=PRESSURE_GRADIENTS,
                   help="pair pressure of the momentum equation: p_a + p_b (symmetric, the paper's) or p_b - p_a")
    v.add_argument("--viscosity-mean", dest="viscosity_mean", choices=VISCOSITY_MEANS,
                   help="inter-particle viscosity of two phases (default: the case's)")
    v.add_argument("--p-back", type=float, dest="p_back", help="background pressure [Pa]")
    v.add_argument("--start", choices=("answer", "gas"), help="laplace, jet_laplace: the liquid starts at the "
                   "answer's pressure (default) or at the gas pressure, so that the jump must be produced")
    v.add_argument("--json", action="store_true", help="print one JSON object")
    v.set_defaults(func=_cmd_validate)

    b = sub.add_parser("bench", help="throughput of the step loop (periodic Taylor-Green)")
    b.add_argument("--n", type=_positive_int, default=200, help="N x N particles (default 200)")
    b.add_argument("--steps", type=_positive_int, default=50, help="timed steps per repeat (default 50)")
    b.add_argument("--repeats", type=_positive_int, default=5, help="repeats; the median is reported (default 5)")
    b.add_argument("--threads", type=_positive_int, help="OpenMP threads (default: all cores)")
    b.add_argument("--kernel", choices=KERNELS, default="quintic")
    b.add_argument("--cases", help="atomizer scenes instead, e.g. PG6,PL6 (timed in turn)")
    b.add_argument("--dx", type=_positive_float, default=0.3e-3, help="particle spacing of --cases [m] (default 3e-4)")
    b.add_argument("--schemes", help="with --cases: time each case under each open-flow scheme, e.g. paper,quiet")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--record", metavar="DIR", help="also write the result as JSON with the command, commit, CPU, "
                   "compiler flags, threads and date into DIR (e.g. results/bench)")
    b.add_argument("--reference", metavar="BINARY", help="compiled ../shared/bench/fused_loop_reference.cpp: run it "
                   "(N = --n, 100 steps, same threads) before each repeat and report the ratio to it")
    b.set_defaults(func=_cmd_bench)

    s = sub.add_parser("stress", help="stability map of the shear layer: time-step safety x density ratio")
    s.add_argument("--multipliers", type=_float_list, default=[1.0, 2.0, 4.0, 8.0, 16.0, 24.0, 32.0, 40.0],
                   help="multipliers of the default time-step factors, up to 40 (every factor then 10 x 0.25 "
                   "or less; default 1,2,4,8,16,24,32,40); above the first that fails, not run")
    s.add_argument("--interface-pressure", dest="interface_pressure", type=lambda t: [v for v in t.split(",") if v],
                   default=["density_weighted", "sum"],
                   help="interface pressures: density_weighted (Hu & Adams, the default), sum (the paper's plain "
                   "sum); default both")
    s.add_argument("--record", metavar="DIR", help="also write stability_map.json, .md and .png into DIR "
                   "(e.g. results/stress)")
    s.add_argument("--ratios", type=_float_list, default=[1.0, 10.0, 100.0, 1000.0],
                   help="liquid/gas density ratios (default 1,10,100,1000)")
    s.add_argument("--n", type=_positive_int, default=8, help="particles across the liquid layer (default 8)")
    s.add_argument("--steps", type=_positive_int, default=3000, help="steps per run (default 3000)")
    s.add_argument("--threads", type=_positive_int)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_stress)

    c = sub.add_parser("cases", help="the paper's Table 2 with Eq. 1's numbers computed from the inputs")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=_cmd_cases)

    from .atomizer.presets import PRESETS
    from .cases.table import CASES

    r = sub.add_parser("run", help="simulate a Table 2 case of the paper (atomizer scene)",
                       description="Simulate a Table 2 case; writes OUT/CASE.nc (probes, LDA line, images, "
                       "mass balance), OUT/CASE.json, OUT/CASE.png and OUT/CASE.checkpoint.npz.")
    r.add_argument("case", help="one of: " + ", ".join(CASES))
    r.add_argument("--preset", default="smoke", choices=list(PRESETS),
                   help="resolution and duration (default smoke; see the README)")
    from .atomizer.schemes import DEFAULT_SCHEME, SCHEMES

    r.add_argument("--scheme", default=DEFAULT_SCHEME, choices=list(SCHEMES),
                   help=f"open-flow scheme: 'paper' (constant-pressure outlet, impulsive start) or 'quiet' "
                   f"(non-reflecting outlet, inflow ramp); default {DEFAULT_SCHEME} (sphstudy/atomizer/schemes.py)")
    r.add_argument("--p-back-over-dynamic", dest="p_back_over_dynamic", type=float,
                   help="override: background pressure / (rho_g U_g^2) in (0, 100] (paper scheme 1, quiet 5)")
    r.add_argument("--out", default="results/runs", help="output folder (default results/runs)")
    r.add_argument("--resume", action="store_true", help="continue from OUT/CASE.checkpoint.npz if it exists")
    r.add_argument("--dx", type=_positive_float, help="override: particle spacing [m]")
    r.add_argument("--t-end", dest="t_end", type=_positive_float, help="override: simulated time [s]")
    r.add_argument("--sample-rate", dest="sample_rate", type=_positive_float, help="override: probes/LDA rate [Hz]")
    r.add_argument("--frame-rate", dest="frame_rate", type=_positive_float, help="override: image rate [Hz]")
    r.add_argument("--snapshot-rate", dest="snapshot_rate", type=float, help="override: particle snapshots [Hz]")
    r.add_argument("--checkpoint-every", dest="checkpoint_every", type=_positive_float,
                   help="override: wall-clock seconds between checkpoints")
    r.add_argument("--inflow-turbulence", dest="inflow_turbulence", type=float,
                   help="override: gas inflow fluctuation intensity u'/U in [0, 0.5]")
    r.add_argument("--threads", type=_positive_int, help="override: OpenMP threads")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--json", action="store_true", help="print the run record as one JSON object")
    r.set_defaults(func=_cmd_run)

    from .campaign import add_parser as add_campaign_parser

    add_campaign_parser(sub)

    sub.add_parser("analyze", help="analyse a probe file (see `sphstudy analyze --help`)", add_help=False)
    sub.add_parser("gas-quality", help="noise, drain and pressure of a run's gas (see `sphstudy gas-quality --help`)",
                   add_help=False)
    sub.add_parser("kill-test", help="SIGKILL a short run at random moments, resume it, compare with an "
                   "uninterrupted run (see `sphstudy kill-test --help`)", add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == "analyze":
        return _cmd_analyze(argv[1:])
    if argv and argv[0] == "gas-quality":
        from .atomizer.gas_quality import main as gas_quality_main

        return gas_quality_main(argv[1:])
    if argv and argv[0] == "kill-test":
        from .atomizer.kill_test import main as kill_test_main

        return kill_test_main(argv[1:])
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
