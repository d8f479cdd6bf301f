# The analysis of one case's probe file into its summary (mode, symmetry, peak frequency with its
# resolution, wave speed, wavelength, LDA-line profile statistics, and the run's cost).


rule analyse_case:
    input:
        probes=rules.simulate.output.probes,
        record=rules.simulate.output.record,
        code=ANALYSIS_CODE,
    output:
        summary=f"{RUN}/{{case}}/summary.json",
    params:
        # A change reruns the analyses (cheap), never the simulations.
        spectrum_segments=CAMPAIGN["spectrum_segments"],
    resources:
        mem_mb=2000,
        runtime=15,
    log:
        f"{RUN}/logs/analyse/{{case}}.log",
    script:
        "../scripts/analyse_case.py"
