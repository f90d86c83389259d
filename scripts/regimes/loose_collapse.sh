#!/usr/bin/env bash
# Reproduces the collapse of docs/regimes.md §2: the reduced scene consolidated WITH the paper's
# friction (loose, hypostatic packing), then sheared at 40 MPa with damping 0. ~1 min.
# Usage: scripts/regimes/loose_collapse.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
O=${1:-/tmp/regimes}; mkdir -p "$O"; PY=${PYTHON:-/usr/bin/python3}
$PY - "$O" <<'PYEOF'
import json, sys
s = json.load(open('campaigns/scenes/reduced.json'))
p = json.load(open('campaigns/scenes/shear_40MPa.json'))
s['materials'] = p['materials']          # the paper's friction already during consolidation
s['description'] = 'reduced scene consolidated with the paper friction (loose)'
json.dump(s, open(sys.argv[1] + '/reduced_friction_consol.json', 'w'), indent=1)
json.dump({"damping": 0.0, "boundary_sets": [{"name": "substrate_outer"}, {"name": "driver_outer"}]},
          open(sys.argv[1] + '/hold.json', 'w'))
PYEOF
./build/bin/dem run $O/reduced_friction_consol.json --out $O/red_c40_loose.h5 --threads 1   # settles t = 2.72
$PY scripts/regimes/packing.py $O/red_c40_loose.h5 20
# held (both outer sheets fixed, damping 0): stays at rest
./build/bin/dem run --restart $O/red_c40_loose.h5 --drive $O/hold.json --out $O/red_hold_loose.h5 --until 3.4 --threads 1
# sheared: K grows exponentially, sigma_n collapses within ~0.2 t0
./build/bin/dem run --restart $O/red_c40_loose.h5 --drive campaigns/scenes/shear_40MPa.json --out $O/red_s40_loose.h5 --until 3.7 --threads 1
$PY scripts/regimes/analyze.py $O/red_s40_loose.h5 2.70 3.7 --drop 0.05 --png docs/figures/reduced_40MPa_loose_collapse.png \
    --title "reduced, consolidated WITH friction (loose, Z=3.2), shear at 40 MPa, damping 0: collapse"
