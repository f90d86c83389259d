#!/usr/bin/python3
"""Print a compact table of a run file's series: summary.py RUN.h5 [t_from] [rows]"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import gouge
try:
    s = gouge.run_file(sys.argv[1]).series_arrays()
except gouge.BadInput as e:
    sys.stderr.write("summary.py: %s\n" % e); sys.exit(2)
t0 = float(sys.argv[2]) if len(sys.argv) > 2 else -1e9
rows = int(sys.argv[3]) if len(sys.argv) > 3 else 30
t = s['time'][:]; m = t >= t0
t = t[m]; K = s['kinetic_energy'][:][m]; sg = s['normal_stress'][:][m]; mu = s['mu'][:][m]
th = s['thickness'][:][m] if 'thickness' in s else np.zeros_like(t)
for i in range(0, len(t), max(1, len(t) // rows)):
    print(f"t={t[i]:.4f} K={K[i]:.3e} sig={sg[i]:8.1f} mu={mu[i]:+.3f} h={th[i]:.3f}")
print(f"mu mean {mu.mean():.3f} min {mu.min():.3f} max {mu.max():.3f}; K median {np.median(K):.2e} max {K.max():.2e}; n={len(t)}")
