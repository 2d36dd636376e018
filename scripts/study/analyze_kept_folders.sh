#!/usr/bin/env bash
# Analyses kept results folders (results/<study>/<run>/: config.json, summary.json, profiles.h5,
# timeseries_every_10th_row.csv) of any studies together, each under the case it is named with:
#   bash scripts/study/analyze_kept_folders.sh OUT_DIR FROM_S "CASE=FOLDER" ["CASE=FOLDER" ...]
# Folders of one case are pooled as seeds; every case is compared with the first (fluidbed analyze
# --case). The folders are staged in a scratch copy with the series named timeseries.csv, as
# `fluidbed analyze` reads it (docs/analysis.md, "Kept results folders").
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 3 ]; then echo "usage: $0 OUT_DIR FROM_S CASE=FOLDER [CASE=FOLDER ...]" >&2; exit 2; fi
out=$1; from=$2; shift 2
stage=$(mktemp -d); trap 'rm -rf "$stage"' EXIT
dirs=(); cases=(); k=0
for pair in "$@"; do
  case $pair in *=*) ;; *) echo "$0: $pair: expected CASE=FOLDER" >&2; exit 2 ;; esac
  name=${pair%%=*}; run=${pair#*=}
  for f in config.json summary.json profiles.h5 timeseries_every_10th_row.csv; do
    [ -f "$run/$f" ] || { echo "$0: $run/$f: not found (a kept results folder has config.json, summary.json, profiles.h5, timeseries_every_10th_row.csv)" >&2; exit 2; }
  done
  # One scratch folder each, so that two studies' runs of the same name do not collide; the run
  # keeps its own name (the analysis' "run" column).
  k=$((k + 1)); r=$stage/$k/$(basename "$run"); mkdir -p "$r"
  cp "$run/config.json" "$run/summary.json" "$run/profiles.h5" "$r/"
  cp "$run/timeseries_every_10th_row.csv" "$r/timeseries.csv"
  dirs+=("$r"); cases+=("$name")
done
build/fluidbed analyze "${dirs[@]}" --case "${cases[@]}" --from "$from" --out "$out"
