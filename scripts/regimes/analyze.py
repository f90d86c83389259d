#!/usr/bin/python3
"""Regime numbers and figure of one reference run (its series hold the whole history).

analyze.py RUN.h5 T_FROM [T_TO] [--png FIG.png] [--title TEXT] [--drop 0.01]

Prints mu mean/range, the K background (median), slip events (a drop of mu by more than --drop
within 0.05 t0, merged when closer than 0.1 t0) with their mu drop and peak K, and draws mu(t), K(t)
(log) and sigma_n(t)."""
import argparse, h5py, numpy as np

ap = argparse.ArgumentParser()
ap.add_argument('run'); ap.add_argument('t_from', type=float)
ap.add_argument('t_to', type=float, nargs='?', default=1e30)
ap.add_argument('--png'); ap.add_argument('--title', default='')
ap.add_argument('--drop', type=float, default=0.01)
a = ap.parse_args()
s = h5py.File(a.run, 'r')['series']
t = s['time'][:]; m = (t >= a.t_from) & (t <= a.t_to)
t = t[m]; mu = s['mu'][:][m]; K = s['kinetic_energy'][:][m]; sg = s['normal_stress'][:][m]
dt = np.median(np.diff(t)); w = max(1, int(round(0.05 / dt)))
events = []
i = 0
while i < len(t) - 1:
    j = min(len(t) - 1, i + w)
    seg = mu[i:j + 1]
    k = i + int(np.argmin(seg))
    if mu[i] - mu[k] > a.drop:
        # start = the local maximum before, end = the minimum after
        a0 = max(0, i - w); st = a0 + int(np.argmax(mu[a0:i + 1]))
        e = k
        while e + 1 < len(t) and mu[e + 1] <= mu[e]: e += 1
        if events and t[st] - events[-1][1] < 0.1:
            ps, pe = events[-1]; events[-1] = (ps, t[e])
        else:
            events.append((t[st], t[e]))
        i = e + 1
    else:
        i += 1
inslip = np.zeros(len(t), bool)
rows = []
for (t0, t1) in events:
    sel = (t >= t0) & (t <= t1 + 0.05)
    inslip |= (t >= t0 - 0.05) & (t <= t1 + 0.3)
    rows.append((t0, t1, mu[sel].max() - mu[sel].min(), mu[sel].max(), mu[sel].min(), K[sel].max()))
bg = np.median(K[~inslip]) if (~inslip).any() else np.median(K)
print(f"run {a.run}: t in [{t[0]:.3f}, {t[-1]:.3f}], {len(t)} samples")
print(f"mu mean {mu.mean():.3f}  p5 {np.percentile(mu,5):.3f}  p95 {np.percentile(mu,95):.3f}  min {mu.min():.3f}  max {mu.max():.3f}  std {mu.std():.4f}")
print(f"sigma_n mean {sg.mean():.1f}  min {sg.min():.1f}  max {sg.max():.1f}")
print(f"K background (median outside slips) {bg:.3e}; K max {K.max():.3e} (ratio {K.max()/bg:.1f})")
print(f"slip events (mu drop > {a.drop}): {len(rows)}")
for r in rows:
    print(f"  t {r[0]:.3f}-{r[1]:.3f}  mu {r[3]:.3f} -> {r[4]:.3f} (drop {r[2]:.3f})  K peak {r[5]:.3e} = {r[5]/bg:.0f} x background")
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
