#!/usr/bin/env bash
# Builds fluidbed and runs the small default case (configs/demo.json) into runs/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/fluidbed run configs/demo.json --output runs/demo "$@"
