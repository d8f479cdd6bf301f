#!/usr/bin/env bash
# The runs of results/dx0.3mm/study/: Table 2 cases at the study preset's time and sampling with
# dx = 0.3 mm, two at a time (one thread each), through results/study/run_lanes.sh.
#
#   bash results/dx0.3mm/run_lanes.sh PL8 AL2M6 PG8 AG6      # from the repository root
set -euo pipefail
DX=0.0003 OUT=results/dx0.3mm/study LANES=2 THREADS=1 exec bash "$(dirname "$0")/../study/run_lanes.sh" "$@"
