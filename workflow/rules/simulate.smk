# One simulation job per Table 2 case.
#
# The job depends on its params only (case, preset, overrides): no input files, no analysis code,
# so nothing but a change of what is simulated reruns it.  It always passes --resume: the
# simulation continues from its checkpoint in the case's folder (not a declared output, so
# snakemake never deletes it) and starts from scratch when there is none, which is how a killed
# campaign resumes where it stopped.


rule simulate:
    output:
        probes=f"{RUN}/{{case}}/{{case}}.nc",
        record=f"{RUN}/{{case}}/{{case}}.json",
        snapshot=report(
            f"{RUN}/{{case}}/{{case}}.png",
            caption="../report/snapshot.rst",
            category="7. Snapshots",
            labels={"case": "{case}"},
        ),
    params:
        folder=lambda wildcards: f"{RUN}/{wildcards.case}",
        preset=PRESET,
        overrides=" ".join(
            f"{flag} {value!r}"
            for flag, value in (("--dx", CAMPAIGN["dx_m"]), ("--t-end", CAMPAIGN["t_end_s"]))
            if value is not None
        ),
    threads: SIMULATION["threads"]
    resources:
        mem_mb=SIMULATION["mem_mb"],
        runtime=SIMULATION["runtime_min"],
    log:
        f"{RUN}/logs/simulate/{{case}}.log",
    shell:
        "$SPHSTUDY run {wildcards.case} --preset {params.preset} --out {params.folder} --resume"
        " --threads {threads} --no-progress {params.overrides} > {log} 2>&1"
