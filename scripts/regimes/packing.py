#!/usr/bin/python3
"""Packing diagnostics of a run file's final state: coordination and packing fraction of the gouge.
packing.py RUN.h5 LX"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import gouge
try:
    st = gouge.run_file(sys.argv[1]).state()
    lx = float(sys.argv[2])
except gouge.BadInput as e:
    sys.stderr.write("packing.py: %s\n" % e); sys.exit(2)
x = st['position'][:]; r = st['radius'][:]; g = st['group'][:]
# gouge group: the most common group
vals, cnt = np.unique(g, return_counts=True); gg = vals[np.argmax(cnt)]
n = len(r); Z = np.zeros(n, int); Zf = np.zeros(n, int)
d = x[:, None, :] - x[None, :, :]
d[:, :, 0] -= lx * np.round(d[:, :, 0] / lx)
dist = np.sqrt((d ** 2).sum(-1)); ov = r[:, None] + r[None, :] - dist
np.fill_diagonal(ov, -1)
touch = ov > 0
isg = g == gg
Zg = (touch & (isg[:, None] | isg[None, :]))[isg].sum(1)
print("gouge particles", isg.sum(), "mean contacts per gouge particle", Zg.mean().round(2),
      "rattlers(<2)", (Zg < 2).sum(), "Z>=4 among non-rattlers", (Zg[Zg >= 2] ).mean().round(2))
ov_g = ov[touch & isg[:, None] & isg[None, :]]
print("gouge-gouge overlap median", np.median(ov_g) if len(ov_g) else 0)
y = x[isg, 1]; ylo, yhi = np.percentile(y, 5), np.percentile(y, 95)
band = (y > ylo) & (y < yhi)
lz = 5.464101615137754
vol = (4 / 3 * np.pi * r[isg][band] ** 3).sum()
print("gouge band y", ylo.round(2), yhi.round(2), "packing fraction (5-95% band)", (vol / (lx * lz * (yhi - ylo))).round(3))
