#!/usr/bin/env bash
# Reduced-scene regime runs of docs/regimes.md (one thread, one simulation at a time).
# Usage: scripts/regimes/run_reduced.sh [OUTDIR]   (default /tmp/regimes); ~12 min on one core.
set -euo pipefail
cd "$(dirname "$0")/../.."
O=${1:-/tmp/regimes}; mkdir -p "$O"
DEM="./build/bin/dem"; S=campaigns/scenes
# 40 MPa: frictionless consolidation (settles at t = 2.77), then shear with the paper's friction.
$DEM run $S/reduced.json --out $O/red_c40.h5 --threads 1
$DEM run --restart $O/red_c40.h5 --drive $S/shear_40MPa.json --out $O/red_s40.h5 --until 11 --threads 1
# 40 MPa, optional: fast pre-shear to the critical state, then back to V = 0.004.
$DEM run --restart $O/red_s40.h5 --drive $S/preshear_40MPa.json --out $O/red_pre40.h5 --until 16 --threads 1
$DEM run --restart $O/red_pre40.h5 --drive $S/shear_40MPa.json --out $O/red_post40.h5 --until 24 --threads 1
# 4 MPa: frictionless consolidation (servo gain 1e-5: settles at t = 9.98), then shear.
$DEM run $S/reduced_4MPa.json --out $O/red_c4.h5 --threads 1
$DEM run --restart $O/red_c4.h5 --drive $S/shear_4MPa.json --out $O/red_s4.h5 --until 19 --threads 1
