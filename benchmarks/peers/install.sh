#!/usr/bin/env bash
# Install the peer codes for benchmarks/peers (issue 6): LIGGGHTS 3.8 and OpenFOAM v1912,
# both from the Debian (bookworm) archive. Idempotent: does nothing if both are present.
set -euo pipefail

pkgs=()
command -v liggghts >/dev/null 2>&1 || pkgs+=(liggghts)
dpkg -s openfoam >/dev/null 2>&1 || pkgs+=(openfoam)

if [ ${#pkgs[@]} -eq 0 ]; then
    echo "install.sh: liggghts and openfoam already installed"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${pkgs[@]}"
echo "install.sh: installed ${pkgs[*]}"
