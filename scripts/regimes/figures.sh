#!/usr/bin/env bash
# Numbers and figures of docs/regimes.md from the run files of run_reduced.sh / run_paper.sh.
# Usage: scripts/regimes/figures.sh [OUTDIR]; needs python3 with h5py, numpy, matplotlib
set -euo pipefail
cd "$(dirname "$0")/../.."
O=${1:-/tmp/regimes}; PY=${PYTHON:-/usr/bin/python3}; A="$PY scripts/regimes/analyze.py"; F=docs/figures
$A $O/red_s40.h5 2.77 11 --png $F/reduced_40MPa.png --title "reduced, frictionless consolidation, shear at 40 MPa (V=0.004, damping 0)"
$A $O/red_post40.h5 16.5 24 --png $F/reduced_40MPa_after_preshear.png --title "reduced, 40 MPa, V=0.004 after 5 t0 pre-shear at V=0.2 (damping 0)"
$A $O/red_s4.h5 10.3 19 --png $F/reduced_4MPa.png --title "reduced, frictionless consolidation, shear at 4 MPa (V=0.004, damping 0)"
[ -f $O/paper_s40.h5 ] && $A $O/paper_s40.h5 4.06 --png $F/paper_40MPa.png --title "paper scene, frictionless consolidation, shear at 40 MPa (V=0.004, damping 0)"
$PY scripts/regimes/packing.py $O/red_c40.h5 20
