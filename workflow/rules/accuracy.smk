# The accuracy study: every validation case of the chosen sweep at each resolution and kernel,
# one job per run, then a table and a run-time-against-error plot (Pareto front) per case.


rule validate_case:
    output:
        record=f"{ACCURACY}/runs/{{vcase}}/{{kernel}}_n{{n}}.json",
    threads: CAMPAIGN["accuracy_threads"]
    resources:
        mem_mb=2000,
        runtime=60,
    log:
        f"{ACCURACY}/logs/{{vcase}}/{{kernel}}_n{{n}}.log",
    shell:
        "$SPHSTUDY validate {wildcards.vcase} --n {wildcards.n} --kernel {wildcards.kernel}"
        " --threads {threads} --json > {output.record} 2> {log}"


localrules: accuracy_csv, pareto_plot


rule accuracy_csv:
    input:
        records=[accuracy_run_path(*run) for run in CAMPAIGN["accuracy"]],
    output:
        table=report(ACCURACY_TABLE, caption="../report/accuracy.rst", category="5. Accuracy study"),
        html=report(f"{ACCURACY}/accuracy.html", caption="../report/accuracy.rst", category="5. Accuracy study"),
    log:
        f"{ACCURACY}/logs/accuracy_csv.log",
    script:
        "../scripts/accuracy_table.py"


rule pareto_plot:
    input:
        table=ACCURACY_TABLE,
    output:
        figure=report(
            f"{ACCURACY}/{{vcase}}_pareto.png",
            caption="../report/pareto.rst",
            category="5. Accuracy study",
            labels={"case": "{vcase}"},
        ),
    log:
        f"{ACCURACY}/logs/{{vcase}}_pareto.log",
    script:
        "../scripts/pareto_plot.py"
