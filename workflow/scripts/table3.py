"""Table 3 of the paper with this campaign's modes beside it (called by rule table3_csv)."""

import csv
import json
import sys
from pathlib import Path

from sphstudy.report_tables import write_html_table

COLUMNS = ("case", "mode_experiment", "mode_paper_simulation", "mode_this_run", "agreement_experiment",
           "agreement_paper_simulation", "f_peak_hz", "f_resolution_hz", "symmetry", "probe_source", "undetermined_reason")


def agreement(observed: str | None, reference: str | None) -> str:
    """yes (same mode), partial (one of two modes in common, e.g. Puls./Flap. against Flap.), no, or n/a."""
    if observed is None or reference is None:
        return "n/a"
    seen, expected = set(observed.split("/")), set(reference.split("/"))
    if seen == expected:
        return "yes"
    return "partial" if seen & expected else "no"


def mode_shown(summary: dict) -> str:
    """This run's mode as Table 3 spells it; "undetermined" where the record supports no verdict
    (too short after the start-up, no resolved peak), empty where the analysis gave none."""
    if summary["mode_table3"] is not None:
        return summary["mode_table3"]
    return "undetermined" if summary.get("mode") == "undetermined" else ""


def table3_rows(summaries: list[dict]) -> list[dict]:
    """One row per case; an agreement only where this run has a mode ("n/a" otherwise)."""
    rows = []
    for summary in summaries:
        mode = summary["mode_table3"]
        rows.append({
            "case": summary["case"],
            "mode_experiment": summary["mode_experiment"],
            "mode_paper_simulation": summary["mode_paper_simulation"],
            "mode_this_run": mode_shown(summary),
            "agreement_experiment": agreement(mode, summary["mode_experiment"]),
            "agreement_paper_simulation": agreement(mode, summary["mode_paper_simulation"]),
            "f_peak_hz": summary["f_peak_hz"],
            "f_resolution_hz": summary["f_resolution_hz"],
            "symmetry": summary["symmetry"],
            "probe_source": summary.get("probe_source"),
            "undetermined_reason": summary.get("undetermined_reason"),
        })
    return rows


def write_csv(rows: list[dict], path: str, columns=COLUMNS) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        writer.writerows({key: "" if row[key] is None else row[key] for key in columns} for row in rows)


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    summaries = [json.loads(Path(path).read_text()) for path in snakemake.input.summaries]
    rows = table3_rows(summaries)
    write_csv(rows, snakemake.output.table)
    write_html_table(rows, COLUMNS, snakemake.output.html, f"Table 3, preset {snakemake.config['preset']}: jet modes")
