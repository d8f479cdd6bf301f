#!/usr/bin/env bash
# What follows a study case's run, in one command, so that each case is analysed as the others:
#
#   bash results/study/analyse_case.sh AL2M6
#
# 1. the campaign's analyses over every case that has a summary (results/study/*/summary.json)
#    and this one: CASE/summary.json, table3.csv, cases.csv, fig6 and fig8, campaign.json
#    (the runs themselves are not redone: only the analysis rules are allowed);
# 2. `sphstudy analyze CASE.nc --segments 1 --plots CASE/plots` (the one-FFT spectrum, the
#    plots, POD at the summary's segment; for a gas-only case the LDA line's profiles, their
#    extrema and the jets' widths), its text kept as CASE/analysis.txt;
# 3. for a liquid case, the liquid's speed from mass conservation (liquid_speed.py), its block
#    put into liquid_speed.txt before the 0.3 mm comparison run's, or in place of its own;
# 4. the exit peak's two sides (exit_peak_sides.py), CASE's block put into exit_peak_sides.txt
#    likewise.
# Each step writes its files whole; a case whose probe file CASE/CASE.nc is gone cannot be redone.
set -euo pipefail
cd "$(dirname "$0")/../.."
case=${1:?"usage: bash results/study/analyse_case.sh CASE (a Table 2 case that has run: results/study/CASE/CASE.nc)"}
study=results/study
[ -f "$study/$case/$case.nc" ] || { echo "analyse_case.sh: no probe file $study/$case/$case.nc; run the case first (run_lanes.sh $case)" >&2; exit 2; }
cases=$case
for summary in "$study"/*/summary.json; do
    done_case=$(basename "$(dirname "$summary")")
    [ "$done_case" = "$case" ] || cases="$cases,$done_case"
done
echo "campaign analyses of $cases"
rules=(analyse_case table3_csv cases_csv fig6_profiles fig8_frequency campaign_record atomizer)
sphstudy campaign --preset study --cases "$cases" --target report \
    --snakemake-arg=--allowed-rules "${rules[@]/#/--snakemake-arg=}"
sphstudy analyze "$study/$case/$case.nc" --segments 1 --plots "$study/$case/plots" > "$study/$case/analysis.txt.tmp"
mv "$study/$case/analysis.txt.tmp" "$study/$case/analysis.txt"

# Replace CASE's block of a per-case text file (a block: a line starting "CASE " and the
# indented lines under it), or put it before the line starting with $3 (else at the end).
put_block() {
    python -P - "$1" "$2" "${3:-}" <<'PY'
import sys
from pathlib import Path
target, block, before = Path(sys.argv[1]), Path(sys.argv[2]).read_text().splitlines(), sys.argv[3]
head = block[0].split(" (")[0] + " ("
lines = target.read_text().splitlines() if target.exists() else []
kept, skipping = [], False
for line in lines:
    if line.startswith(head):
        skipping = True
        continue
    if skipping and line.startswith(" "):
        continue
    skipping = False
    kept.append(line)
at = next((i for i, line in enumerate(kept) if before and line.startswith(before)), len(kept))
target.write_text("\n".join(kept[:at] + block + kept[at:]) + "\n")
PY
}
block=$(mktemp)
case $case in
    PG*|AG*) ;;  # gas only: no liquid to follow
    *)
        python -P "$study/liquid_speed.py" "$case" > "$block"
        put_block "$study/liquid_speed.txt" "$block" "contraction/" ;;
esac
python -P "$study/exit_peak_sides.py" "$case" > "$block"
put_block "$study/exit_peak_sides.txt" "$block"
rm -f "$block"
echo "analysed $case: $study/$case/{summary.json,analysis.txt,plots/}, $study/{table3,cases}.csv, fig6, fig8"
