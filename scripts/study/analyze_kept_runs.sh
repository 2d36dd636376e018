#!/usr/bin/env bash
# Analyses kept results folders (results/<study>/<run>/: config.json, summary.json, profiles.h5,
# timeseries_every_10th_row.csv) together, pooled per lift model, without rerunning:
#   bash scripts/study/analyze_kept_runs.sh OUT_DIR RESULTS_DIR [FROM_S[-TO_S]] [SWEEP_FILE]
# Each run folder of RESULTS_DIR named in SWEEP_FILE (default: the sweep of configs/ whose
# output_dir is runs/<name of RESULTS_DIR>, the one that made them) becomes a seed of that run's
# "case"; cases come in the order the sweep lists them in (the first is the reference of the
# comparisons), runs in sweep order within a case. The runs and cases are the sweep's own reading
# (`fluidbed sweep SWEEP_FILE --list`).
# Analysed by scripts/study/analyze_kept_folders.sh (the window: to the end of the runs without TO_S).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 2 ]; then echo "usage: $0 OUT_DIR RESULTS_DIR [FROM_S[-TO_S]] [SWEEP_FILE]" >&2; exit 2; fi
out=$1; results=$2; from=${3:-1}; sweep=${4:-}

if [ -z "$sweep" ]; then
  wanted=runs/$(basename "$results")
  found=()
  for f in configs/*.json; do
    # Only sweep files list; the folder column is OUTPUT_DIR/RUN.
    if build/fluidbed sweep "$f" --list 2> /dev/null | awk -F, -v w="$wanted/" 'NR > 1 && index($4, w) == 1 { hit = 1 } END { exit !hit }'; then
      found+=("$f")
    fi
  done
  if [ ${#found[@]} -ne 1 ]; then
    echo "$0: ${#found[@]} sweeps in configs/ have output_dir $wanted; name the sweep file as the 4th argument" >&2; exit 1
  fi
  sweep=${found[0]}
fi
listing=$(build/fluidbed sweep "$sweep" --list)

# "CASE=FOLDER" per kept run, grouped by case in the order the cases first appear.
pairs=()
while IFS= read -r case_name; do
  while IFS=, read -r name run_case _; do
    if [ "$run_case" = "$case_name" ] && [ -f "$results/$name/profiles.h5" ]; then pairs+=("$case_name=$results/$name"); fi
  done <<< "$(tail -n +2 <<< "$listing")"
done <<< "$(tail -n +2 <<< "$listing" | cut -d, -f2 | awk '!seen[$0]++')"
if [ ${#pairs[@]} -eq 0 ]; then echo "$0: no run folder of the sweep with profiles.h5 in $results" >&2; exit 1; fi
bash scripts/study/analyze_kept_folders.sh "$out" "$from" "${pairs[@]}"
