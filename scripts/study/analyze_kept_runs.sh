#!/usr/bin/env bash
# Analyses kept results folders (results/<study>/<run>/: config.json, summary.json, profiles.h5,
# timeseries_every_10th_row.csv) together, pooled per lift model, without rerunning:
#   bash scripts/study/analyze_kept_runs.sh OUT_DIR RESULTS_DIR [FROM_S[-TO_S]] [SWEEP_FILE]
# Each run folder of RESULTS_DIR named in SWEEP_FILE (default: the sweep of configs/ whose
# output_dir is runs/<name of RESULTS_DIR>, the one that made them) becomes a seed of that run's
# "case"; cases come in the order the sweep lists them in (the first is the reference of the
# comparisons), runs in sweep order within a case.
# Analysed by scripts/study/analyze_kept_folders.sh (the window: to the end of the runs without TO_S).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 2 ]; then echo "usage: $0 OUT_DIR RESULTS_DIR [FROM_S[-TO_S]] [SWEEP_FILE]" >&2; exit 2; fi
out=$1; results=$2; from=${3:-1}; sweep=${4:-}

# "name<TAB>case" per run, grouped by case. The sweep files carry whole-line // comments, which
# Python's json does not accept.
runs_by_case=$(/usr/bin/python3 - "$results" "$sweep" <<'EOF'
import glob, json, os, sys
def read(path):
    return json.loads("".join(line for line in open(path) if not line.lstrip().startswith("//")))
results, sweep = sys.argv[1], sys.argv[2]
if not sweep:
    wanted = "runs/" + os.path.basename(os.path.normpath(results))
    found = [p for p in sorted(glob.glob("configs/*.json")) if read(p).get("output_dir") == wanted]
    if len(found) != 1:
        sys.exit(f"analyze_kept_runs.sh: {len(found)} sweeps in configs/ have output_dir {wanted}; "
                 "name the sweep file as the 4th argument")
    sweep = found[0]
runs = read(sweep)["runs"]
cases = list(dict.fromkeys(r.get("case", r["name"]) for r in runs))
for c in cases:
    for r in runs:
        if r.get("case", r["name"]) == c:
            print(f"{r['name']}\t{c}")
EOF
)

pairs=()
while IFS=$'\t' read -r name case_name; do
  if [ -f "$results/$name/profiles.h5" ]; then pairs+=("$case_name=$results/$name"); fi
done <<< "$runs_by_case"
if [ ${#pairs[@]} -eq 0 ]; then echo "$0: no run folder of the sweep with profiles.h5 in $results" >&2; exit 1; fi
bash scripts/study/analyze_kept_folders.sh "$out" "$from" "${pairs[@]}"
