#!/usr/bin/env bash
# The runs of results/dx0.3mm/study/: Table 2 cases at the study preset's time and sampling with
# dx = 0.3 mm, two at a time (one thread each), with the campaign's own command line, so that
# `sphstudy campaign --preset study --set dx_m=3e-4 --out results/dx0.3mm --cases ...` then finds
# them done and runs only the analyses.  Each run resumes from its checkpoint when it has one.
# (The lock is a file of its own: sed -i replaces the queue file, and a lock on it would go too.)
#
#   bash results/dx0.3mm/run_lanes.sh PL8 AL2M6 PG8 AG6      # from the repository root
set -euo pipefail
cd "$(dirname "$0")/../.."
out=results/dx0.3mm/study
mkdir -p "$out/logs/simulate"
queue=$(mktemp)
printf '%s\n' "$@" > "$queue"
lane() {
    while true; do
        case=$(flock "$queue.lock" bash -c "head -n1 '$queue'; sed -i 1d '$queue'")
        [ -z "$case" ] && return
        [ -f "$out/$case/$case.nc" ] && { echo "$case: done already"; continue; }
        echo "$(date +%T) $case: start"
        OMP_WAIT_POLICY=PASSIVE python -P -m sphstudy.cli run "$case" --preset study --dx 0.0003 --threads 1 \
            --resume --out "$out/$case" > "$out/logs/simulate/$case.log" 2>&1 \
            && echo "$(date +%T) $case: done" || echo "$(date +%T) $case: failed, see $out/logs/simulate/$case.log"
    done
}
lane & lane & wait
rm -f "$queue" "$queue.lock"
