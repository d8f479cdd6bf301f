#!/usr/bin/env bash
# Table 2 cases at the study preset, run in lanes with the campaign's own command line, so that
# `sphstudy campaign --preset study ...` then finds them done and runs only the analyses.  Each run
# resumes from its checkpoint when it has one, so a lane killed at the end of a session loses at
# most one checkpoint interval (600 s) and the same command goes on from there.
# (The lock is a file of its own: sed -i replaces the queue file, and a lock on it would go too.)
#
#   bash results/study/run_lanes.sh AL2M5 PL4                  # the preset's 0.2025 mm, one lane of 2 threads
#   LANES=2 THREADS=1 bash results/study/run_lanes.sh PL4 PL8   # two cases at once, 1 thread each
#   DX=0.0003 OUT=results/dx0.3mm/study LANES=2 THREADS=1 bash results/study/run_lanes.sh PG6
#
# LANES (default 1) cases run at once with THREADS (default 2) threads each; DX (default: the
# preset's spacing) and OUT (default results/study, the campaign's folder for this preset).
set -euo pipefail
cd "$(dirname "$0")/../.."
lanes=${LANES:-1}
threads=${THREADS:-2}
out=${OUT:-results/study}
dx_flag=()
[ -n "${DX:-}" ] && dx_flag=(--dx "$DX")
mkdir -p "$out/logs/simulate"
queue=$(mktemp)
printf '%s\n' "$@" > "$queue"
lane() {
    while true; do
        case=$(flock "$queue.lock" bash -c "head -n1 '$queue'; sed -i 1d '$queue'")
        [ -z "$case" ] && return
        [ -f "$out/$case/$case.nc" ] && { echo "$case: done already"; continue; }
        echo "$(date +%T) $case: start"
        OMP_WAIT_POLICY=PASSIVE python -P -m sphstudy.cli run "$case" --preset study "${dx_flag[@]}" \
            --threads "$threads" --resume --out "$out/$case" > "$out/logs/simulate/$case.log" 2>&1 \
            && echo "$(date +%T) $case: done" || echo "$(date +%T) $case: failed, see $out/logs/simulate/$case.log"
    done
}
for _ in $(seq "$lanes"); do lane & done
wait
rm -f "$queue" "$queue.lock"
