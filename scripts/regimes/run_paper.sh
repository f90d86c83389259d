#!/usr/bin/env bash
# Paper-scene 40 MPa reference run of docs/regimes.md (one thread; the documented run went to 18 in
# three bit-exact continuations, which this single command reproduces).
# ~60-120 s per t0 of shear on one shared core.
# Usage: scripts/regimes/run_paper.sh [OUTDIR] [UNTIL]
set -euo pipefail
cd "$(dirname "$0")/../.."
O=${1:-/tmp/regimes}; U=${2:-12}; mkdir -p "$O"
DEM="./build/bin/dem"; S=campaigns/scenes
$DEM run $S/paper.json --out $O/paper_c40.h5 --threads 1            # settles at t = 4.06
$DEM run --restart $O/paper_c40.h5 --drive $S/shear_40MPa.json --out $O/paper_s40.h5 --until "$U" --threads 1
