"""Tables as small HTML pages for snakemake's report, which shows HTML inline but offers a CSV
only as a download."""

from __future__ import annotations

STYLE = ("body{font-family:sans-serif;font-size:13px} table{border-collapse:collapse} "
         "th,td{padding:3px 8px;border-bottom:1px solid #ddd;text-align:left} th{background:#f0f0f0}")


def write_html_table(rows: list[dict], columns, path: str, title: str) -> None:
    """Rows (dicts) as an HTML table with the given columns; missing values are left empty."""
    import pandas as pd

    frame = pd.DataFrame(rows, columns=list(columns)).astype(object)
    table = frame.where(frame.notna(), "").to_html(index=False, border=0)  # empty, not "None"
    with open(path, "w") as handle:
        handle.write(f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{title}</title>"
                     f"<style>{STYLE}</style></head><body><h3>{title}</h3>{table}</body></html>\n")
