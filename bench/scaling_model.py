#!/usr/bin/env python3
"""The scaling model of docs/scaling.md: the time of one step of a run spread over R ranks, from
the figures bench/scaling measures on one machine and a stated network (latency, bandwidth).

    python3 bench/scaling_model.py [--latency-us 2] [--bandwidth-gbs 10] [--sample-every 100]

Per step and rank (slabs along X, each rank two neighbours):
  compute   P (n + g / 2) / (b(n) r1(n))   n = N / R owned particles, g = 2 x ghosts per face (a
                                        pair across a face is computed on both sides); r1(n) the
                                        measured one-core rate at that size, b(n) the share of it a
                                        core keeps when every core of the machine computes (two
                                        threads' rate / 2 r1), P the partitioned step's own cost
                                        (its unfused stages and waits), from the 2-rank runs
  ghosts    2 (alpha + 72 g_face / beta)   x, v, w of each ghost, one message per neighbour
  agreement alpha log2 R                the verdicts (blow-up, rebuild, stop): one small allreduce
  set sums  alpha log2 R + 32 M / beta  the servo's set force: every member's term gathered in
                                        global order (8 B key + 24 B), M members in the whole run
  samples   (alpha log2 R + 128 N / beta) / S   the whole state gathered every S steps
Rebuilds (every few thousand steps at the paper's rate) and checkpoints are left out.
"""

import argparse
import math

# Measured by bench/scaling on this project's development machine (docs/scaling.md): one-core
# particle-steps per second of the tiled paper packing at each size.
R1 = [(8568, 1.972e7), (137088, 1.338e7), (1096704, 1.088e7)]
# Two threads' rate over twice one thread's (1x2 / 2 x 1x1): both cores busy.
BUSY = [(8568, 0.855), (137088, 0.935), (1096704, 0.91)]
# The 2-rank step over the model's compute at 2 ranks: 1.12, 1.09, 1.12 at 8.5k, 137k, 1.1M.
PARTITIONED = 1.11
GHOSTS_PER_FACE = 183        # 730 ghosts at 2 ranks (4 faces): fixed by the layer's cross-section
SET_MEMBERS_PER_PARTICLE = 36 / 2142  # the servo set of one 2142-particle tile
SAMPLE_BYTES_PER_PARTICLE = 128
BYTES_PER_GHOST = 72
HALO = 2.03                  # 2 r_max + skin (L0)
TILE_LENGTH = 24.0           # Lx of one 2142-particle tile (L0)


def interpolate(points, n):
    """Log-linear in n between the measured sizes, constant beyond them."""
    if n <= points[0][0]:
        return points[0][1]
    for (n0, v0), (n1, v1) in zip(points, points[1:]):
        if n <= n1:
            f = math.log(n / n0) / math.log(n1 / n0)
            return v0 + f * (v1 - v0)
    return points[-1][1]


def r1(n):
    return interpolate(R1, n)


def step_seconds(N, R, alpha, beta, sample_every):
    n = N / R
    if R == 1:
        return {"compute": N / r1(N), "ghosts": 0, "agreement": 0, "set sums": 0, "samples": 0}
    g = 2 * GHOSTS_PER_FACE
    log_r = math.ceil(math.log2(R))
    members = SET_MEMBERS_PER_PARTICLE * N
    return {
        "compute": PARTITIONED * (n + g / 2) / (interpolate(BUSY, n) * r1(n)),
        "ghosts": 2 * (alpha + BYTES_PER_GHOST * GHOSTS_PER_FACE / beta),
        "agreement": alpha * log_r,
        "set sums": alpha * log_r + 32 * members / beta,
        "samples": (alpha * log_r + SAMPLE_BYTES_PER_PARTICLE * N / beta) / sample_every,
    }


def table(title, cases, alpha, beta, sample_every, weak):
    """Strong: speed-up over one rank on the same N. Weak: efficiency T(1 rank, n) / T(R, nR)."""
    print(title)
    print("| ranks | particles | per rank | compute µs | ghosts µs | agreement µs | set sums µs "
          "| samples µs | step µs | speed-up | efficiency |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    first = sum(step_seconds(cases[0][0], 1, alpha, beta, sample_every).values())
    for N, R in cases:
        parts = step_seconds(N, R, alpha, beta, sample_every)
        total = sum(parts.values())
        one = sum(step_seconds(N, 1, alpha, beta, sample_every).values())
        efficiency = first / total if weak else one / total / R
        print(f"| {R} | {N:.3g} | {N / R:.3g} | "
              + " | ".join(f"{1e6 * parts[k]:.3g}" for k in
                           ("compute", "ghosts", "agreement", "set sums", "samples"))
              + f" | {1e6 * total:.4g} | {one / total:.3g} | {efficiency:.0%} |")
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--latency-us", type=float, default=2.0, help="alpha, per message (µs)")
    ap.add_argument("--bandwidth-gbs", type=float, default=10.0, help="beta (GB/s per rank)")
    ap.add_argument("--sample-every", type=int, default=100, help="S, steps between samples")
    a = ap.parse_args()
    alpha, beta = a.latency_us * 1e-6, a.bandwidth_gbs * 1e9
    ranks = [1, 2, 4, 8, 16, 64, 256, 1024]
    N = 1096704
    print(f"network: alpha = {a.latency_us} µs, beta = {a.bandwidth_gbs} GB/s; a sample every "
          f"{a.sample_every} steps\n")
    table("Strong scaling, the 1.1M tiled layer (Lx = 12 288 L0: up to "
          f"{int(N / 2142 * TILE_LENGTH / HALO)} ranks):", [(N, R) for R in ranks], alpha, beta,
          a.sample_every, weak=False)
    table("Weak scaling, 137 088 particles per rank (64 tiles, 1536 L0 of X each):",
          [(137088 * R, R) for R in ranks], alpha, beta, a.sample_every, weak=True)


if __name__ == "__main__":
    main()
