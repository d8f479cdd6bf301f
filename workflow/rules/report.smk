# What the HTML report (`snakemake --report`) shows besides the results: the campaign's own record
# (preset, cases, resources, software versions), so a reader knows what produced the numbers.

localrules: campaign_record


rule campaign_record:
    input:
        records=[f"{RUN}/{case}/{case}.json" for case in SELECTED],
    output:
        record=report(f"{RUN}/campaign.json", caption="../report/campaign.rst", category="6. Campaign record"),
    params:
        campaign={key: CAMPAIGN[key] for key in ("preset", "cases", "dx_m", "t_end_s", "resources")},
    log:
        f"{RUN}/logs/campaign_record.log",
    script:
        "../scripts/campaign_record.py"
