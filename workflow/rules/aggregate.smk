# The comparisons with the paper, built from the per-case summaries: Table 3, Fig. 6, Fig. 8 and
# one line per case.  Cheap, so they run on the submitting machine even under SLURM.

localrules: table3_csv, cases_csv, fig6_profiles, fig8_frequency


rule table3_csv:
    input:
        summaries=[summary_path(case) for case in LIQUID],
    output:
        table=report(TABLE3, caption="../report/table3.rst", category="1. Table 3: jet modes"),
        html=report(f"{RUN}/table3.html", caption="../report/table3.rst", category="1. Table 3: jet modes"),
    log:
        f"{RUN}/logs/table3.log",
    script:
        "../scripts/table3.py"


rule cases_csv:
    input:
        summaries=[summary_path(case) for case in SELECTED],
    output:
        table=report(CASES_TABLE, caption="../report/cases.rst", category="4. Every case"),
        html=report(f"{RUN}/cases.html", caption="../report/cases.rst", category="4. Every case"),
    log:
        f"{RUN}/logs/cases.log",
    script:
        "../scripts/cases_table.py"


rule fig6_profiles:
    input:
        summaries=[summary_path(case) for case in GAS_ONLY],
    output:
        figure=report(FIG6, caption="../report/fig6.rst", category="2. Fig. 6: gas-only profiles"),
        data=FIG6_DATA,
    log:
        f"{RUN}/logs/fig6.log",
    script:
        "../scripts/fig6_profiles.py"


rule fig8_frequency:
    input:
        summaries=[summary_path(case) for panel in FIG8_PANELS.values() for case in panel],
    output:
        figure=report(FIG8, caption="../report/fig8.rst", category="3. Fig. 8: frequency against gas flow"),
        data=FIG8_DATA,
    params:
        panels=FIG8_PANELS,
    log:
        f"{RUN}/logs/fig8.log",
    script:
        "../scripts/fig8_frequency.py"
