"""The accuracy study's table: one row per validation run (called by rule accuracy_csv)."""

import csv
import json
import sys
from pathlib import Path

from sphstudy.report_tables import write_html_table

COLUMNS = ("case", "kernel", "n", "particles", "steps", "wall_s", "error", "metric")


def accuracy_row(path: str) -> dict:
    """A row from one `sphstudy validate --json` record; the kernel is the one the run was asked for
    (taken from the file name <kernel>_n<n>.json, since not every case echoes it)."""
    record = json.loads(Path(path).read_text().strip().splitlines()[-1])
    kernel = Path(path).stem.rsplit("_n", 1)[0]
    return {"case": record["name"], "kernel": kernel, "n": record["n"], "particles": record["particles"],
            "steps": record["steps"], "wall_s": record["wall_s"], "error": record["error"],
            "metric": record["metric"]}


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    rows = sorted((accuracy_row(p) for p in snakemake.input.records),
                  key=lambda r: (r["case"], r["kernel"], r["n"]))
    with open(snakemake.output.table, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    write_html_table(rows, COLUMNS, snakemake.output.html, "Accuracy study: run time and error per validation run")
