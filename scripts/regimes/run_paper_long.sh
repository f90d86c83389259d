#!/usr/bin/env bash
# Paper-size reference runs of docs/regimes.md §4.5 (one thread, one run at a time).
# 40 MPa: frictionless consolidation, a 1 L0 pre-shear at V = 0.2 to the critical state (the paper
# sheared ~300 t0; this budget cannot), then the paper's V = 0.004 for SHEAR_T0.
# 4 MPa: frictionless consolidation to t = 12, then V = 0.004 for SHEAR_T0 (its plateau comes within
# ~1 t0). At paper size the 4 MPa consolidation does not meet the scene's settle rule (K stays
# ~4-20 under damping 100 with servo gains 1e-5 and 3e-6: the layer keeps creeping), so it runs a
# copy of the scene without the settle rule to t = 12, where sigma_n is within 1 %.
# ~75 s of compute per t0 on one core; about an hour in all with the defaults.
# Usage: scripts/regimes/run_paper_long.sh [OUTDIR] [SHEAR_T0]   (defaults /tmp/regimes, 15)
set -euo pipefail
cd "$(dirname "$0")/../.."
O=${1:-/tmp/regimes}; T=${2:-15}; mkdir -p "$O"
DEM="${DEM:-./build/bin/dem}"; S=campaigns/scenes
end_time() { $DEM inspect "$1" | sed -n 's/^  time \([0-9.e+-]*\) t0.*/\1/p'; }
add() { /usr/bin/python3 -c "import sys; print(float(sys.argv[1]) + float(sys.argv[2]))" "$1" "$2"; }

[ -f "$O/paper_c40.h5" ] || $DEM run $S/paper.json --out "$O/paper_c40.h5" --threads 1
pre_end=$(add "$(end_time "$O/paper_c40.h5")" 5)
[ -f "$O/paper_pre40.h5" ] || $DEM run --restart "$O/paper_c40.h5" --drive $S/preshear_40MPa.json \
    --out "$O/paper_pre40.h5" --until "$pre_end" --threads 1
[ -f "$O/paper_long40.h5" ] || $DEM run --restart "$O/paper_pre40.h5" --drive $S/shear_40MPa.json \
    --out "$O/paper_long40.h5" --until "$(add "$pre_end" "$T")" --threads 1 --checkpoint-every 2

if [ ! -f "$O/paper_c4.h5" ]; then
    /usr/bin/python3 -c "import json, sys; d = json.load(open(sys.argv[1])); d['run'].pop('settle')
json.dump(d, open(sys.argv[2], 'w'), indent=1)" $S/paper_4MPa.json "$O/paper_4MPa_fixed_time.json"
    $DEM run "$O/paper_4MPa_fixed_time.json" --out "$O/paper_c4.h5" --threads 1 --until 12
fi
[ -f "$O/paper_long4.h5" ] || $DEM run --restart "$O/paper_c4.h5" --drive $S/shear_4MPa.json \
    --out "$O/paper_long4.h5" --until "$(add "$(end_time "$O/paper_c4.h5")" "$T")" --threads 1 \
    --checkpoint-every 2
