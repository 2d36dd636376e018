#!/usr/bin/env bash
# Analyses kept results folders (results/<study>/<run>/: config.json, summary.json, profiles.h5,
# timeseries_every_10th_row.csv) together, pooled per lift model, without rerunning:
#   bash scripts/study/analyze_kept_runs.sh OUT_DIR RESULTS_DIR [FROM_S]
# Every run folder of RESULTS_DIR whose name starts with none_, hoerner_, zastawny_ or zdf_ becomes a
# seed of its model's case. The folders are staged in a scratch copy with the series named
# timeseries.csv, as `fluidbed analyze` reads it (docs/analysis.md, "Kept results folders").
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 2 ]; then echo "usage: $0 OUT_DIR RESULTS_DIR [FROM_S]" >&2; exit 2; fi
out=$1; results=$2; from=${3:-1}
stage=$(mktemp -d); trap 'rm -rf "$stage"' EXIT
dirs=(); cases=()
for prefix in none hoerner zastawny zdf; do
  case $prefix in
    none) name="no lift" ;; hoerner) name="Hoerner" ;; zastawny) name="Zastawny" ;; zdf) name="Zastawny + Di Felice" ;;
  esac
  for run in "$results"/${prefix}_s*; do
    [ -f "$run/profiles.h5" ] || continue
    r=$stage/$(basename "$run"); mkdir -p "$r"
    cp "$run/config.json" "$run/summary.json" "$run/profiles.h5" "$r/"
    cp "$run/timeseries_every_10th_row.csv" "$r/timeseries.csv"
    dirs+=("$r"); cases+=("$name")
  done
done
if [ ${#dirs[@]} -eq 0 ]; then echo "$0: no run folders with profiles.h5 in $results" >&2; exit 1; fi
build/fluidbed analyze "${dirs[@]}" --case "${cases[@]}" --from "$from" --out "$out"
