#!/usr/bin/env bash
# Copies the small results of runs/seed_lift_sweep into results/seed_lift_sweep (no snapshots,
# no checkpoints): each run's profiles.h5, summary.json, config.json and its time series decimated
# to every 10th row (0.01 s); without arguments also the sweep's analysis CSVs and the six runs of
# issue 13, with run names only those runs.
#   bash results/seed_lift_sweep/export.sh                       # issue 13's six runs and the analysis
#   bash results/seed_lift_sweep/export.sh hoerner_s2017 ...     # runs added later
set -euo pipefail
cd "$(dirname "$0")/../.."
src=runs/seed_lift_sweep; dst=results/seed_lift_sweep
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then
  runs=(none_s2017 none_s2018 none_s2019 zdf_s2017 zdf_s2018 zdf_s2019)
  mkdir -p $dst/analysis
  for f in profiles.csv v_z.csv eps_f.csv orientation.csv regime.csv axial_profile.csv cases_profiles.csv \
           cases_regime.csv comparison.csv bed_diagnostics.csv pressure_spectrum.csv; do
    cp $src/analysis/$f $dst/analysis/
  done
  awk -F, 'NR == 1 || (NR % 10) == 2' $src/analysis/bed_series.csv > $dst/analysis/bed_series.csv
fi
bash scripts/study/keep_runs.sh $src $dst "${runs[@]}"
