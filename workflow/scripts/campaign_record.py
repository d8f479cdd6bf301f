"""The campaign's record for the report: settings, cost of every run, software versions
(called by rule campaign_record)."""

import json
import platform
import sys
from importlib import metadata
from pathlib import Path


def versions() -> dict:
    out = {"python": platform.python_version()}
    for package in ("sphstudy", "snakemake", "numpy", "scipy", "xarray"):
        try:
            out[package] = metadata.version(package)
        except metadata.PackageNotFoundError:  # a development checkout is not an installed distribution
            out[package] = None
    return out


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    runs = {Path(p).stem: json.loads(Path(p).read_text()) for p in snakemake.input.records}
    record = {
        **snakemake.params.campaign,
        "total_wall_s": sum(float(r.get("wall_s") or 0) for r in runs.values()),
        "runs": runs,
        "versions": versions(),
        "machine": {"node": platform.node(), "system": platform.platform()},
    }
    Path(snakemake.output.record).write_text(json.dumps(record, indent=1) + "\n")
