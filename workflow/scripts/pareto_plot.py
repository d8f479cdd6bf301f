"""Run time against error for one validation case, the Pareto front marked (called by rule
pareto_plot).  A run is on the front when no other run of the case is both faster and more
accurate: those are the resolutions worth choosing."""

import csv
import sys


def pareto_front(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the non-dominated (wall time, error) points, fastest first.

    A point is dominated when another is no slower and no less accurate, and better in one of the
    two.  Sorted by time (then error), a point is on the front exactly when its error is below every
    error seen so far.
    """
    order = sorted(range(len(points)), key=lambda i: points[i])
    front, best_error = [], float("inf")
    for i in order:
        if points[i][1] < best_error:
            front.append(i)
            best_error = points[i][1]
    return front


def plot(rows: list[dict], case: str, path: str) -> None:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 4.5), layout="constrained")
    ax = fig.subplots()
    points = [(float(r["wall_s"]), float(r["error"])) for r in rows]
    for kernel, marker in (("quintic", "o"), ("wendland_c2", "^")):
        mine = [i for i, r in enumerate(rows) if r["kernel"] == kernel]
        if mine:
            ax.plot([points[i][0] for i in mine], [points[i][1] for i in mine], marker, ls="none", label=kernel,
                    ms=7, alpha=0.8)
    for (wall_s, error), row in zip(points, rows):
        ax.annotate(f"n={row['n']}", (wall_s, error), textcoords="offset points", xytext=(5, 4), fontsize="small")
    front = pareto_front(points)
    ax.step([points[i][0] for i in front], [points[i][1] for i in front], "k--", where="post", lw=1,
            label="Pareto front")
    ax.plot([points[i][0] for i in front], [points[i][1] for i in front], "o", mfc="none", mec="k", ms=12)
    positive = all(e > 0 for _, e in points)
    ax.set_xscale("log")
    if positive:
        ax.set_yscale("log")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"error ({rows[0]['metric'][:60]}...)" if len(rows[0]["metric"]) > 60 else rows[0]["metric"])
    ax.yaxis.label.set_fontsize("small")
    ax.set_title(f"{case}: run time against error")
    ax.legend(fontsize="small")
    fig.savefig(path, dpi=100)


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    with open(snakemake.input.table, newline="") as handle:
        rows = [r for r in csv.DictReader(handle) if r["case"] == snakemake.wildcards.vcase]
    if not rows:
        raise ValueError(f"no run of {snakemake.wildcards.vcase} in {snakemake.input.table}")
    plot(rows, snakemake.wildcards.vcase, snakemake.output.figure)
