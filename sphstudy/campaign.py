"""``sphstudy campaign``: the Table 2 sweep, the accuracy study and the report, through snakemake.

The workflow itself lives in the repository's ``workflow/`` folder (``workflow/Snakefile``); this
module checks the campaign's parameters, finds that folder and starts snakemake on it.  The same
:func:`check_config` runs inside the Snakefile, so ``snakemake --config ...`` called by hand is held
to the same rules as this command.

Where the workflow is looked for, first match wins (see :func:`find_workflow`):

1. ``--workflow-dir DIR``;
2. ``./workflow`` in the current directory (running from a checkout);
3. the checkout this package was imported from (an editable or development install);
4. a copy shipped inside the package, ``sphstudy/workflow`` (if the build installs one).
"""

from __future__ import annotations

import argparse
import os
import shlex
import site
import subprocess
import sys
from pathlib import Path

#: The simulation presets of ``sphstudy run`` (the simulation's own table wins once it exists).
FALLBACK_PRESETS = ("smoke", "demo", "study", "quick", "paper")

#: What ``--target`` may ask for -> the workflow's target rule, and whether the HTML report follows.
TARGETS = {
    "table3": ("table3", False),
    "accuracy": ("accuracy", False),
    "report": ("atomizer", True),
    "all": ("all", True),
}

#: Accuracy-study resolutions are particle counts across a case's length; below 4 no kernel
#: support fits, and run_validation refuses them too.
MIN_RESOLUTION = 4


def preset_names() -> tuple[str, ...]:
    """Names of the simulation presets, from the simulation's table where it is installed."""
    try:
        from .atomizer.presets import PRESETS
    except ImportError:  # the atomizer is being written; its names are fixed by the run contract
        return FALLBACK_PRESETS
    return tuple(PRESETS)


def preset_threads(name: str) -> int:
    """The threads a preset asks for (1 until the simulation's table exists)."""
    try:
        from .atomizer.presets import PRESETS
    except ImportError:
        return 1
    return int(PRESETS[name].threads)


def case_names() -> tuple[str, ...]:
    from .cases.table import CASES

    return tuple(CASES)


def _allowed(values) -> str:
    return ", ".join(str(v) for v in values)


def parse_cases(value) -> list[str]:
    """``"all"``, a comma-separated string or a list of Table 2 names -> the list of names, in table order."""
    names = case_names()
    if value is None or value == "all" or value == ["all"]:
        return list(names)
    items = value.split(",") if isinstance(value, str) else list(value)
    chosen = [str(item).strip() for item in items if str(item).strip()]
    if not chosen:
        raise ValueError(f"config 'cases': empty; allowed: all, or a list of {_allowed(names)}")
    unknown = [name for name in chosen if name not in names]
    if unknown:
        raise ValueError(f"config 'cases': unknown case {unknown[0]!r}; allowed: all, or any of {_allowed(names)}")
    return [name for name in names if name in chosen]


def _positive_number(key: str, value, *, integer: bool, allow_none: bool = False):
    if value is None and allow_none:
        return None
    allowed = ("a whole number" if integer else "a number") + " > 0" + (", or null" if allow_none else "")
    numeric = not isinstance(value, bool) and isinstance(value, (int, float))
    if not numeric or (integer and value != int(value)) or not value > 0:
        raise ValueError(f"config {key!r}: {value!r} is not allowed; allowed: {allowed}")
    return int(value) if integer else float(value)


def check_config(config: dict) -> dict:
    """Check the workflow's config and return the checked values (the input is not changed).

    Raises ``ValueError`` naming the key, the value and what is allowed.  Returned keys: ``preset``,
    ``cases`` (list), ``results``, ``dx_m``, ``t_end_s`` (None: the preset's), ``spectrum_segments``, ``resources``
    (threads, mem_mb, runtime_min of the chosen preset), ``accuracy_sweep`` (name) and ``accuracy``
    (list of (validation case, kernel, n)), ``accuracy_threads``.
    """
    from .cases.registry import VALIDATION_CASES
    from .config import KERNELS

    presets = preset_names()
    preset = config.get("preset")
    if preset not in presets:
        raise ValueError(f"config 'preset': unknown preset {preset!r}; allowed: {_allowed(presets)}")
    checked = {"preset": preset, "cases": parse_cases(config.get("cases", "all"))}
    results = config.get("results", "results")
    if not isinstance(results, str) or not results.strip():
        raise ValueError(f"config 'results': must be a folder name, got {results!r}")
    checked["results"] = results.rstrip("/")
    checked["dx_m"] = _positive_number("dx_m", config.get("dx_m"), integer=False, allow_none=True)
    checked["t_end_s"] = _positive_number("t_end_s", config.get("t_end_s"), integer=False, allow_none=True)
    checked["spectrum_segments"] = _positive_number("spectrum_segments", config.get("spectrum_segments", 1),
                                                    integer=True)

    resources = config.get("resources") or {}
    if preset not in resources:
        raise ValueError(f"config 'resources': no entry for preset {preset!r}; give threads, mem_mb, runtime_min")
    chosen = resources[preset]
    checked["resources"] = {
        key: _positive_number(f"resources.{preset}.{key}", chosen.get(key), integer=True, allow_none=key == "threads")
        for key in ("threads", "mem_mb", "runtime_min")
    }
    if checked["resources"]["threads"] is None:  # the preset's own count: declared once, in the preset
        checked["resources"]["threads"] = preset_threads(preset)

    accuracy = config.get("accuracy") or {}
    sweeps = accuracy.get("sweeps") or {}
    # accuracy_sweep (top level) is the command-line override: --config cannot set a nested key alone.
    sweep_name = config.get("accuracy_sweep") or accuracy.get("sweep", "default")
    if sweep_name not in sweeps:
        raise ValueError(f"config 'accuracy_sweep': unknown sweep {sweep_name!r}; allowed: {_allowed(sweeps)}")
    runs = []
    for name, spec in (sweeps[sweep_name] or {}).items():
        where = f"accuracy.sweeps.{sweep_name}.{name}"
        if name not in VALIDATION_CASES:
            raise ValueError(f"config {where!r}: unknown validation case {name!r}; allowed: "
                             f"{_allowed(VALIDATION_CASES)}")
        kernels = spec.get("kernels") or ["quintic"]
        for kernel in kernels:
            if kernel not in KERNELS:
                raise ValueError(f"config '{where}.kernels': unknown kernel {kernel!r}; allowed: {_allowed(KERNELS)}")
        resolutions = spec.get("n")
        if not resolutions:
            raise ValueError(f"config '{where}.n': give a list of resolutions (whole numbers >= {MIN_RESOLUTION})")
        for n in resolutions:
            if isinstance(n, bool) or not isinstance(n, int) or n < MIN_RESOLUTION:
                raise ValueError(f"config '{where}.n': resolution {n!r} is not allowed; allowed: whole numbers "
                                 f">= {MIN_RESOLUTION}")
        runs += [(name, kernel, n) for kernel in kernels for n in resolutions]
    checked["accuracy_sweep"] = sweep_name
    checked["accuracy"] = runs
    checked["accuracy_threads"] = _positive_number("accuracy.threads", accuracy.get("threads", 1), integer=True)
    return checked


def find_workflow(workflow_dir: str | os.PathLike | None = None) -> Path:
    """The folder holding ``Snakefile`` (see the module docstring for the search order)."""
    if workflow_dir is not None:
        candidates = [Path(workflow_dir)]
    else:
        package = Path(__file__).resolve().parent
        candidates = [Path.cwd() / "workflow", package.parent / "workflow", package / "workflow"]
    for candidate in candidates:
        if (candidate / "Snakefile").is_file():
            return candidate.resolve()
    raise FileNotFoundError(
        "cannot find the campaign workflow (a folder with a Snakefile); looked in "
        + ", ".join(str(c) for c in candidates)
        + ": run from the sphstudy repository or pass --workflow-dir"
    )


def job_command() -> str:
    """The shell command with which workflow jobs run sphstudy: this interpreter, ``-P -m sphstudy.cli``.

    ``-P`` keeps the working directory off ``sys.path``.  Jobs run in the campaign's folder, which is
    usually the root of a checkout: without it, ``python -m`` would import the checkout's source
    folder ``sphstudy/`` (which holds no compiled ``_core``) instead of the installed package.
    """
    return f"{shlex.quote(sys.executable)} -P -m sphstudy.cli"


def child_environment() -> dict:
    """The environment for snakemake and its jobs: they must import this very sphstudy.

    A development checkout is importable only from its own folder; put it on PYTHONPATH so jobs
    started elsewhere (another working directory, a SLURM node) see the same package.  An
    installed package is left to the interpreter's own search path.  ``PYTHONSAFEPATH`` keeps the
    working directory off ``sys.path`` in every Python that snakemake starts (its jobs, SLURM's
    job steps), for the reason given in :func:`job_command`.
    """
    environment = dict(os.environ)
    environment["PYTHONSAFEPATH"] = "1"
    root = str(Path(__file__).resolve().parent.parent)
    installed = {str(Path(p).resolve()) for p in site.getsitepackages() + [site.getusersitepackages()]}
    if root not in installed:
        environment["PYTHONPATH"] = os.pathsep.join(p for p in (root, environment.get("PYTHONPATH")) if p)
    return environment


def snakemake_command(args, workflow: Path) -> tuple[list[str], list[str] | None]:
    """The snakemake command line for ``args``, and the one that writes the report (or None)."""
    rule, wants_report = TARGETS[args.target]
    config = [f"preset={args.preset}", f"results={args.out}"]
    if args.cases is not None:
        config.append(f"cases={args.cases}")
    if args.accuracy_sweep is not None:
        config.append(f"accuracy_sweep={args.accuracy_sweep}")
    config += args.set
    # --config takes every word up to the next option: keep targets before it, options after.
    base = [sys.executable, "-P", "-m", "snakemake", rule, "--snakefile", str(workflow / "Snakefile"),
            "--directory", str(Path.cwd()), "--config", *config]
    if args.profile is not None:
        profile = Path(args.profile)
        if not profile.is_dir():  # a name: one of the profiles shipped with the workflow
            profile = workflow / "profiles" / args.profile
        base += ["--profile", str(profile)]
    run = base + ["--cores", str(args.cores), "--rerun-incomplete", "--printshellcmds", *args.snakemake_args]
    if args.dry_run:
        run.append("--dry-run")
    if args.unlock:
        return base + ["--unlock"], None
    report = None
    if wants_report and not args.dry_run:
        report = base + ["--report", str(Path(args.out) / args.preset / "report.html")]
    return run, report


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``campaign`` subcommand to an argparse subparsers object."""
    p = subparsers.add_parser(
        "campaign",
        help="run the Table 2 campaign, the accuracy study and the report (snakemake)",
        description="Run the snakemake campaign: every Table 2 case at a preset, analysed into "
        "results/<preset>/ (table3.csv, figures, report.html), and the accuracy study in results/accuracy/.",
    )
    p.add_argument("--preset", default="demo", help="simulation preset, one of: " + _allowed(preset_names())
                   + " (default demo: all 13 cases, 6-30 minutes on 2 cores as fast as the machine is: README, Quickstart)")
    p.add_argument("--cases", help="comma-separated Table 2 names (default: all)")
    p.add_argument("--cores", default="all", help="cores snakemake may use at once (default: all)")
    p.add_argument("--profile", help="snakemake profile: a folder, or the name of one shipped in "
                   "workflow/profiles (e.g. slurm)")
    p.add_argument("--target", default="all", choices=list(TARGETS),
                   help="what to build (default all: the atomizer study, the accuracy study and the report)")
    p.add_argument("--accuracy-sweep", dest="accuracy_sweep",
                   help="accuracy sweep from the workflow config (default: its 'default')")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="any other workflow config key, e.g. --set dx_m=2e-5 (see workflow/config/config.yaml)")
    p.add_argument("--snakemake-arg", dest="snakemake_args", action="append", default=[], metavar="ARG",
                   help="pass ARG on to snakemake, e.g. --snakemake-arg=--keep-going (repeatable)")
    p.add_argument("--out", default="results", help="results folder (default results)")
    p.add_argument("--workflow-dir", dest="workflow_dir", help="folder holding the Snakefile (default: see docs)")
    p.add_argument("--dry-run", action="store_true", help="show the jobs, run nothing")
    p.add_argument("--unlock", action="store_true", help="remove a stale lock left by a killed campaign, run nothing")
    p.set_defaults(func=run)
    return p


def _check_arguments(args) -> str | None:
    """A one-line complaint about the first bad argument, or None."""
    presets = preset_names()
    if args.preset not in presets:
        return f"--preset: unknown preset {args.preset!r}; allowed: {_allowed(presets)}"
    if args.cases is not None:
        try:
            parse_cases(args.cases)
        except ValueError as exc:
            return "--cases: " + str(exc).split(": ", 1)[1]
    for entry in args.set:
        key, equals, _ = entry.partition("=")
        if not equals or not key.isidentifier():
            return f"--set: expected KEY=VALUE, got {entry!r}"
    if args.cores != "all" and not (args.cores.isdigit() and int(args.cores) > 0):
        return f"--cores: must be a whole number > 0 or 'all', got {args.cores!r}"
    return None


def run(args) -> int:
    """Check the arguments, then run snakemake (and its report); returns the exit status."""
    problem = _check_arguments(args)
    if problem is None:
        try:
            workflow = find_workflow(args.workflow_dir)
        except FileNotFoundError as exc:
            problem = f"--workflow-dir: {exc}"
    if problem is None and args.profile is not None:
        if not Path(args.profile).is_dir() and not (workflow / "profiles" / args.profile).is_dir():
            shipped = sorted(p.name for p in (workflow / "profiles").iterdir() if p.is_dir())
            problem = f"--profile: no profile {args.profile!r}; allowed: a folder, or one of {_allowed(shipped)}"
    if problem is not None:
        print(f"sphstudy campaign: error: {problem}", file=sys.stderr)
        return 2
    command, report = snakemake_command(args, workflow)
    environment = child_environment()
    print("+ " + shlex.join(command), file=sys.stderr, flush=True)
    status = subprocess.run(command, env=environment).returncode
    if status == 0 and report is not None:
        print("+ " + shlex.join(report), file=sys.stderr, flush=True)
        status = subprocess.run(report, env=environment).returncode
    return status


def main(argv: list[str] | None = None) -> int:
    """``python -m sphstudy.campaign ...``: the same as ``sphstudy campaign ...``."""
    parser = argparse.ArgumentParser(prog="sphstudy")
    add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["campaign", *(sys.argv[1:] if argv is None else argv)])
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
