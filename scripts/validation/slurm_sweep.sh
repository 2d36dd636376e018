#!/usr/bin/env bash
# A sweep run as a SLURM job array on a real one-node cluster on this machine, against the same
# sweep run locally (docs/analysis.md, "Running a sweep on a cluster"). It starts slurmctld and
# slurmd with a generated slurm.conf in a temporary folder (auth/none, one CPU, ports that are
# free), writes a tiny sweep (2 cases x 2 bed seeds of a 60-rod coupled bed, 0.3 s each, a few
# seconds per run), `fluidbed sweep --slurm`s it and submits the array. One task is stopped halfway
# the way SLURM stops a task at its time limit (SIGTERM to the batch shell, which is the run), and
# the array is submitted again: the finished runs are kept and the stopped one resumes from its
# checkpoint. Then `fluidbed sweep` gathers and analyses the folder and `fluidbed analyze` reads
# it, and everything is compared with a local `fluidbed sweep` of the same file at the same thread
# count (1): the analysis CSVs and each run's timeseries.csv byte for byte, final.h5's particle
# arrays exactly. Stops the daemons and removes the folder (KEEP=1 keeps it).
#
# Needs root (the daemons run as root) and slurm-wlm (installed with apt-get when missing). Not
# part of CI: it needs root, installs packages and starts daemons.
#
#   bash scripts/validation/slurm_sweep.sh [FLUIDBED_BINARY]   # default build/fluidbed
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
fluidbed=$(realpath "${1:-$repo/build/fluidbed}")
start=$(date +%s.%N)
say() { printf '[%5.1f s] %s\n' "$(awk -v now="$(date +%s.%N)" -v t0="$start" 'BEGIN { print now - t0 }')" "$*"; }
fail() { say "FAIL: $*"; exit 1; }

[ "$(id -u)" -eq 0 ] || { echo "slurm_sweep: run as root (slurmctld and slurmd run as root here)" >&2; exit 2; }
[ -x "$fluidbed" ] || { echo "slurm_sweep: no fluidbed binary at $fluidbed (build first: bash scripts/build.sh)" >&2; exit 2; }
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null; then
  say "installing slurm-wlm"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm >/dev/null
fi

work=$(mktemp -d /tmp/fluidbed_slurm_sweep.XXXXXX)
export SLURM_CONF=$work/slurm/slurm.conf
stop_daemons() {
  for daemon in slurmd slurmctld; do
    local pid_file=$work/slurm/$daemon.pid
    [ -f "$pid_file" ] || continue
    local pid
    pid=$(cat "$pid_file")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
}
cleanup() {
  scancel --quiet --user=root 2>/dev/null || true
  stop_daemons
  if [ "${KEEP:-0}" = 1 ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
node=$(hostname -s)
mkdir -p "$work/slurm/state" "$work/slurm/spool"
cat > "$SLURM_CONF" <<EOF
ClusterName=fluidbed_check
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/slurm/state
SlurmdSpoolDir=$work/slurm/spool
SlurmctldPidFile=$work/slurm/slurmctld.pid
SlurmdPidFile=$work/slurm/slurmd.pid
SlurmctldLogFile=$work/slurm/slurmctld.log
SlurmdLogFile=$work/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
NodeName=$node NodeAddr=127.0.0.1 CPUs=1 State=UNKNOWN
PartitionName=check Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" -c
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %t | grep -q idle || fail "the node did not come up: $(tail -3 "$work/slurm/slurmd.log")"
say "cluster up: $(sinfo -h -o '%P %D node(s) %c CPU(s) %t') ($(slurmctld -V))"

# The sweep: 60 rods in a 4 x 4 x 12 cm column on 4 x 4 x 12 cells, no lift and Zastawny + Di
# Felice, each on two generated beds (seeds 1 and 2).
mkdir -p "$work/cluster" "$work/local"
cat > "$work/cluster/base.json" <<'EOF'
{
  "domain": {"size": [0.04, 0.04, 0.12]},
  "particles": {"shape": {"length": 0.012, "width": 0.003}, "density": 1297,
                "initial": {"count": 60, "region": {"min": [0, 0, 0.005], "max": [0.04, 0.04, 0.06]},
                            "settle": {"enabled": false}}},
  "gas": {"enabled": true, "cells": [4, 4, 12], "inlet_velocity": 1.0},
  "analysis": {"heights": [0.004, 0.012], "row_y": [0.02, 0.03]},
  "output": {"snapshot_interval": 0.01},
  "time": {"end": 0.3}
}
EOF
cat > "$work/cluster/sweep.json" <<'EOF'
{
  "base": "base.json",
  "output_dir": "out",
  "analysis": {"from": 0.1},
  "runs": [
    {"name": "none_s1", "case": "no lift", "label": "no lift (seed 1)", "override": {"coupling.lift": "none", "particles.initial.seed": 1}},
    {"name": "none_s2", "case": "no lift", "label": "no lift (seed 2)", "override": {"coupling.lift": "none", "particles.initial.seed": 2}},
    {"name": "zdf_s1", "case": "Zastawny + Di Felice", "label": "Zastawny + Di Felice (seed 1)",
     "override": {"coupling.lift": "zastawny_difelice", "particles.initial.seed": 1}},
    {"name": "zdf_s2", "case": "Zastawny + Di Felice", "label": "Zastawny + Di Felice (seed 2)",
     "override": {"coupling.lift": "zastawny_difelice", "particles.initial.seed": 2}}
  ]
}
EOF
cp "$work/cluster/base.json" "$work/cluster/sweep.json" "$work/local/"

cd "$work/cluster"
"$fluidbed" sweep sweep.json --slurm --partition check --time 00:10:00 --cpus-per-task 1 > slurm_job.txt
say "fluidbed sweep --slurm wrote $(ls out/*/sweep_input.json | wc -l) run configs, out/commands.txt and out/sweep.sbatch"
wait_for_array() {
  for _ in $(seq 1800); do squeue -h -j "$1" 2>/dev/null | grep -q . || return 0; sleep 0.2; done
  fail "array $1 still queued after 6 minutes"
}

job=$(sbatch --parsable out/sweep.sbatch)
say "submitted array $job (4 tasks, one at a time on the one CPU)"
# Stop task 1 halfway through its run, as SLURM does --signal=B:TERM before the time limit.
for _ in $(seq 1500); do
  [ "$(ls out/none_s2/snapshots 2>/dev/null | wc -l)" -ge 15 ] && break
  sleep 0.1
done
[ -d out/none_s2/snapshots ] || fail "task 1 did not start"
# scancel may answer "Job can not be altered now" when the task ends under it: the run's log says.
scancel --batch --signal=TERM "${job}_1" 2>/dev/null || true
say "task 1 (none_s2) sent SIGTERM at $(ls out/none_s2/snapshots | wc -l) snapshots"
wait_for_array "$job"
say "array $job done"
grep -q "interrupted by SIGTERM" out/none_s2/run.log || fail "none_s2 was not interrupted: $(tail -2 out/none_s2/run.log)"
[ -f out/none_s2/checkpoint.h5 ] && [ ! -f out/none_s2/final.h5 ] || fail "none_s2 should hold a checkpoint and no final.h5"
for run in none_s1 zdf_s1 zdf_s2; do [ -f "out/$run/final.h5" ] || fail "$run did not finish: $(tail -2 "out/$run/run.log")"; done
say "3 runs finished; none_s2 stopped with a checkpoint ($(grep -o 'interrupted by SIGTERM at t = [0-9.e-]* s' out/none_s2/run.log))"

job2=$(sbatch --parsable out/sweep.sbatch)
say "submitted the same array again: $job2"
wait_for_array "$job2"
say "array $job2 done"
for task in 0 2 3; do grep -q "finished earlier, kept" "out/slurm-${job2}_$task.out" || fail "task $task was not kept: $(cat "out/slurm-${job2}_$task.out")"; done
grep -q "none_s2: unfinished, resumed from its checkpoint" "out/slurm-${job2}_1.out" || fail "task 1 did not resume: $(cat "out/slurm-${job2}_1.out")"
for run in none_s1 none_s2 zdf_s1 zdf_s2; do [ -f "out/$run/final.h5" ] || fail "$run did not finish: $(tail -2 "out/$run/run.log")"; done
say "all 4 runs finished (none_s2 resumed from its checkpoint; the others kept)"

"$fluidbed" sweep sweep.json --threads 1 > gather.txt || fail "gathering: $(tail -3 gather.txt)"
[ "$(grep -c 'finished earlier, kept' gather.txt)" -eq 4 ] || fail "the local sweep redid runs of the array: $(cat gather.txt)"
ls out/analysis/*.png >/dev/null || fail "no figures in out/analysis"
"$fluidbed" analyze out/none_s1 out/none_s2 out/zdf_s1 out/zdf_s2 --from 0.1 --out analyze_check --no-plots > analyze.txt ||
  fail "fluidbed analyze: $(tail -2 analyze.txt)"
say "fluidbed sweep analysed the array's folder (4 kept, $(ls out/analysis/*.png | wc -l) figures); fluidbed analyze read it too"

cd "$work/local"
"$fluidbed" sweep sweep.json --jobs 1 --threads 1 --no-plots > sweep.txt || fail "local sweep: $(tail -3 sweep.txt)"
say "local sweep done"

cd "$work"
compared=0
for csv in local/out/analysis/*.csv; do
  cmp -s "$csv" "cluster/out/analysis/$(basename "$csv")" || fail "$(basename "$csv") differs between the array and the local sweep"
  compared=$((compared + 1))
done
[ -f local/out/analysis/comparison.csv ] || fail "no comparison table"
for run in none_s1 none_s2 zdf_s1 zdf_s2; do
  cmp -s "local/out/$run/timeseries.csv" "cluster/out/$run/timeseries.csv" || fail "$run/timeseries.csv differs"
done
/usr/bin/python3 - <<'EOF' || fail "final.h5 particle data differ"
import h5py, numpy as np, sys
for run in ["none_s1", "none_s2", "zdf_s1", "zdf_s2"]:
    with h5py.File(f"local/out/{run}/final.h5") as a, h5py.File(f"cluster/out/{run}/final.h5") as b:
        names = sorted(a["particles"].keys())
        assert names == sorted(b["particles"].keys()), run
        for n in names:
            if not np.array_equal(a["particles"][n][()], b["particles"][n][()]):
                sys.exit(f"{run}: particles/{n} differ")
print(f"final.h5: particles/{{{','.join(names)}}} equal in all 4 runs")
EOF
say "identical: $compared analysis CSVs (comparison.csv among them), 4 timeseries.csv, final.h5 particle arrays"
say "PASS"
