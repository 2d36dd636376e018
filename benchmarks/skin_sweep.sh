#!/usr/bin/env bash
# The Verlet skin against the DEM stage's time (issue 12; docs/performance.md "2026-12-22"): the
# paper case for 0.3 s at 2 threads from a given bed, once per skin, nothing else running:
#   bash benchmarks/skin_sweep.sh BED.h5 OUT_DIR [SKIN_M ...]      (default skins 0.001 0.0015 0.00225 0.003)
# Prints the DEM stage's wall time and the DEM steps per list rebuild; OUT_DIR/skin_<m>.json are the
# runs' summary.json files.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then echo "usage: $0 BED.h5 OUT_DIR [SKIN_M ...]" >&2; exit 2; fi
bed=$1; out=$2; shift 2
skins=("$@"); [ ${#skins[@]} -gt 0 ] || skins=(0.001 0.0015 0.00225 0.003)
[ -f "$bed" ] || { echo "$0: $bed: not found" >&2; exit 2; }
mkdir -p "$out"; scratch=$(mktemp -d); trap 'rm -rf "$scratch"' EXIT
for skin in "${skins[@]}"; do
  /usr/bin/python3 - "$skin" "$bed" "$scratch" <<'PY'
import json, sys
skin, bed, scratch = sys.argv[1:]
c = json.load(open("configs/paper_zastawny_difelice.json"))
c.setdefault("dem", {}).setdefault("neighbor", {})["skin"] = float(skin)
c["particles"]["initial"]["file"] = bed
c["output"] = {"dir": f"{scratch}/run_{skin}", "snapshot_interval": 0, "checkpoint_interval": 0}
json.dump(c, open(f"{scratch}/skin_{skin}.json", "w"), indent=1)
PY
  build/fluidbed run "$scratch/skin_$skin.json" --end 0.3 --threads 2 > "$scratch/run_$skin.log" 2>&1 ||
    { echo "$0: skin $skin failed: $(tail -1 "$scratch/run_$skin.log")" >&2; exit 1; }
  cp "$scratch/run_$skin/summary.json" "$out/skin_$skin.json"
  /usr/bin/python3 -c "
import json; s = json.load(open('$out/skin_$skin.json'))
print('skin $skin m: DEM stage %.1f s, %d rebuilds, %.0f DEM steps per rebuild, wall %.1f s'
      % (s['stage_wall_time_s']['dem'], s['neighbor_builds'], s['dem_steps'] / s['neighbor_builds'], s['wall_time_s']))"
done
