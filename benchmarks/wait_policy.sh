#!/usr/bin/env bash
# Threads beside other work (docs/performance.md): the paper case for 0.02 s (200 CFD steps,
# whole process) with each OpenMP wait setting, on the idle machine and beside one busy process
# (a shell spin loop). Needs runs/paper_bed/initial.h5 (build/fluidbed run configs/paper_bed.json).
# Usage: bash benchmarks/wait_policy.sh [REPETITIONS]     (about 2 min per repetition)
set -euo pipefail
cd "$(dirname "$0")/.."
binary=build/fluidbed
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {  # label threads env...
  local label=$1 threads=$2; shift 2
  local start end
  start=$(date +%s.%N)
  env "$@" "$binary" run configs/paper_zastawny_difelice.json --end 0.02 --output "$out/run" --threads "$threads" >/dev/null 2>&1
  end=$(date +%s.%N)
  printf "%-36s threads=%s busy=%-3s %6.2f s\n" "$label" "$threads" "$busy" "$(echo "$end - $start" | bc)"
}
for busy in no yes; do
  spinner=""
  if [ "$busy" = yes ]; then ( while :; do :; done ) & spinner=$!; fi
  for _ in $(seq "${1:-2}"); do
    run "1 thread" 1 FLUIDBED_WAIT=default
    run "fluidbed default (GOMP_SPINCOUNT=300)" 2 FLUIDBED_WAIT=default
    run "libgomp default" 2 FLUIDBED_WAIT_POLICY_SET=1
    run "OMP_WAIT_POLICY=passive" 2 OMP_WAIT_POLICY=passive
  done
  if [ -n "$spinner" ]; then kill "$spinner"; fi
done
