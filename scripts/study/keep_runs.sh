#!/usr/bin/env bash
# Copies the small results of finished runs into a results folder, as the studies commit them (no
# snapshots, no checkpoints): each run's profiles.h5, summary.json, config.json and its time series
# decimated to every 10th row (0.01 s), the kept folder `fluidbed analyze` reads (docs/analysis.md,
# "Kept results folders").
#   bash scripts/study/keep_runs.sh RUNS_DIR RESULTS_DIR RUN [RUN ...]
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 3 ]; then echo "usage: $0 RUNS_DIR RESULTS_DIR RUN [RUN ...]" >&2; exit 2; fi
src=$1; dst=$2; shift 2
for r in "$@"; do
  for f in profiles.h5 summary.json config.json timeseries.csv; do
    [ -f "$src/$r/$f" ] || { echo "$0: $src/$r/$f: not found (has the run finished?)" >&2; exit 1; }
  done
  mkdir -p "$dst/$r"
  cp "$src/$r/profiles.h5" "$src/$r/summary.json" "$src/$r/config.json" "$dst/$r/"
  awk 'NR == 1 || (NR % 10) == 1' "$src/$r/timeseries.csv" > "$dst/$r/timeseries_every_10th_row.csv.tmp"
  mv "$dst/$r/timeseries_every_10th_row.csv.tmp" "$dst/$r/timeseries_every_10th_row.csv"
done
du -sh "$dst"
