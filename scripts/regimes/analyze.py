#!/usr/bin/python3
"""Regime numbers and figure of one reference run (its series hold the whole history).

analyze.py RUN.h5 T_FROM [T_TO] [--png FIG.png] [--title TEXT] [--drop 0.01]

Prints mu mean/range, the K background (median), slip events (reports/regime.py: a drop of mu by
more than --drop within 0.05 t0, merged when closer than 0.1 t0) with their mu drop and peak K, and draws mu(t), K(t)
(log) and sigma_n(t)."""
import argparse, os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "reports"))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import gouge
import regime  # the one definition of a slip (reports/regime.py)

ap = argparse.ArgumentParser()
ap.add_argument('run'); ap.add_argument('t_from', type=float)
ap.add_argument('t_to', type=float, nargs='?', default=1e30)
ap.add_argument('--png'); ap.add_argument('--title', default='')
ap.add_argument('--drop', type=float, default=0.01)
a = ap.parse_args()
try:
    s = gouge.run_file(a.run).series_arrays()
except gouge.BadInput as e:
    sys.stderr.write("analyze.py: %s\n" % e); sys.exit(2)
t = s['time'][:]; m = (t >= a.t_from) & (t <= a.t_to)
t = t[m]; mu = s['mu'][:][m]; K = s['kinetic_energy'][:][m]; sg = s['normal_stress'][:][m]
r = regime.summary(t, mu, K, drop=a.drop)
events = [(e["t_start"], e["t_end"]) for e in r["slips"]]
bg = r["k_background"]
print(f"run {a.run}: t in [{t[0]:.3f}, {t[-1]:.3f}], {len(t)} samples")
print(f"mu mean {r['mu_mean']:.3f}  p5 {r['mu_p5']:.3f}  p95 {r['mu_p95']:.3f}  min {r['mu_min']:.3f}  max {r['mu_max']:.3f}  std {mu.std():.4f}")
print(f"sigma_n mean {sg.mean():.1f}  min {sg.min():.1f}  max {sg.max():.1f}")
print(f"K background (median outside slips) {bg:.3e}; K max {K.max():.3e} (ratio {K.max()/bg:.1f})")
print(f"slip events (mu drop > {a.drop}): {r['slip_count']}")
for e in r["slips"]:
    sel = (t >= e["t_start"]) & (t <= e["t_end"] + regime.WITHIN)
    print(f"  t {e['t_start']:.3f}-{e['t_end']:.3f}  mu {mu[sel].max():.3f} -> {mu[sel].min():.3f} (drop {e['drop']:.3f})  K peak {e['k_peak']:.3e} = {e['k_peak']/bg:.0f} x background")
if a.png:
    import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    ax[0].plot(t, mu, lw=0.8); ax[0].set_ylabel('mu')
    ax[1].semilogy(t, np.maximum(K, 1e-12), lw=0.8); ax[1].axhline(bg, color='gray', ls='--', lw=0.6)
    ax[1].set_ylabel('K_tot (gouge)')
    ax[2].plot(t, sg, lw=0.8); ax[2].set_ylabel('sigma_n (model units)'); ax[2].set_xlabel('t (t0)')
    for (t0, t1) in events:
        for x in ax: x.axvspan(t0, t1, color='red', alpha=0.15)
    ax[0].set_title(a.title, fontsize=9); fig.tight_layout(); fig.savefig(a.png, dpi=110)
    print('wrote', a.png)
