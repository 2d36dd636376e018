#!/usr/bin/env bash
# Run the peer benchmarks (LIGGGHTS 3.8 DEM bed, OpenFOAM v1912 pisoFoam column) on 1 core.
#   benchmarks/peers/run_peers.sh [OUTDIR] [options]     (options: run_peers.sh --help)
# Uses Debian's /usr/bin/python3 on purpose (not the python3 first on PATH); standard library only.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
exec /usr/bin/python3 "$here/run_peers.py" "$@"
