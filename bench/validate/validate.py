"""Cross-code shear check: gouge against ESyS-Particle (and LIGGGHTS) on one sheared layer.

Run through bench/validate/run; what is compared and how to read it: bench/validate/README.md.
The layer is the paper scene at Lx = 24 consolidated by gouge at 40 MPa (the peer benchmark's base
tile, bench/peers). Two modes:
  volume: its HCP sheets and bonds dropped, the two roughness layers kinematic; the top layer
          moves at V in X, nothing moves in Y (constant volume); also LIGGGHTS (literal only);
  load:   the whole layer, both blocks bonded; the driver's outer HCP sheet moves at V in X under
          a constant normal force (gouge: its massless servo; ESyS-Particle: a bonded wall placed
          by applyForceToWall), the substrate's outer sheet fixed.
Each code shears it long enough to reach a steady state; the statistics of the second half are
compared, with error bars from block averages and from a repeat whose packing differs from the
first by one gouge particle moved 1e-12 L0.
"""

import argparse
import json
import math
import os
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "bench", "peers"))
import peers  # noqa: E402  (the packing, the gouge scene, the MPI launch, the ESyS driver)
sys.path.insert(0, os.path.join(ROOT, "reports"))
import regime  # noqa: E402  (the one definition of a slip)

NUDGE_DX = 1e-12  # L0: a round-off-size change of one gouge particle's X
BLOCKS = 5  # block averages over the second half
TOP_CONTRIBUTIONS = 3  # K background also reported without this many largest particle shares

# The conventions each code can run with. "literal": the paper's constants as numbers (gouge's
# default). "esys-default": what an ESyS-Particle script gets when it leaves the defaults alone:
# pair stiffness K (ri + rj) / 4, wall pi r K, mass r^3 (gouge: stiffness_scaling "radius",
# density 3 / (4 pi)).
CONVENTIONS = ("literal", "esys-default")
CODES = ("gouge", "esys", "liggghts")
# LIGGGHTS has no bonds here and no radius-scaled stiffness: constant volume, literal constants.
LIGGGHTS_MODES, LIGGGHTS_CONVENTIONS = ("volume",), ("literal",)


def log(msg):
    print("[validate] " + msg, file=sys.stderr, flush=True)


def nudged_packing(meta, workdir):
    """The packing file with its first gouge particle moved NUDGE_DX along X."""
    path = os.path.join(workdir, "pack_nudged.txt")
    with open(meta["file"]) as f, open(path + ".tmp", "w") as g:
        done = False
        for line in f:
            t = line.split()
            if not done and t and not line.startswith("#") and t[5] == "gouge":
                t[1] = "%.17g" % (float(t[1]) + NUDGE_DX)
                line = " ".join(t) + "\n"
                done = True
            g.write(line)
    os.replace(path + ".tmp", path)
    return dict(meta, file=path)


def layer_gap(meta):
    """Mean gouge thickness: lowest top-layer centre minus highest bottom-layer centre."""
    rows = peers.read_particle_file(meta["file"])
    top = [r[2] - r[4] for r in rows if r[5] == "driver_roughness"]
    bottom = [r[2] + r[4] for r in rows if r[5] == "substrate_roughness"]
    gouge = [r[4] for r in rows if r[5] == "gouge"]
    return np.percentile(top, 10) - np.percentile(bottom, 90), 2.0 * float(np.mean(gouge))


def run_gouge(args, meta, convention, phases, every, out_dir):
    (v, steps), = phases
    scene = peers.gouge_scene(meta, peers.DT, every)
    scene["boundary_sets"][1]["x"]["velocity"] = v
    if convention == "esys-default":
        scene["stiffness_scaling"] = "radius"
        scene["density"] = 3.0 / (4.0 * math.pi)
    path = os.path.join(out_dir, "scene.json")
    json.dump(scene, open(path, "w"), indent=1)
    out = os.path.join(out_dir, "run.h5")
    peers.run_cmd([args.dem, "run", path, "--out", out, "--steps", str(steps), "--threads", "1"],
                  log_path=os.path.join(out_dir, "log.txt"))
    s, area, ke = read_gouge_run(out)
    series = {"step": s["step"], "fx": -s["shear_stress"] * area, "fy": s["normal_stress"] * area,
              "ke": s["kinetic_energy"], "slipping": s["slipping"], "sticking": s["sticking"]}
    os.remove(out)
    return series, ke


def read_gouge_run(path):
    """A gouge run file's series, stress area and its gouge particles' final kinetic energies
    (largest first)."""
    with h5py.File(path, "r") as f:
        s = {k: f["series/" + k][:] for k in ("step", "shear_stress", "normal_stress",
                                             "kinetic_energy", "slipping", "sticking",
                                             "thickness")}
        area = float(f["run/area"][0])
        group = f["state/group"][:]
        v = f["state/velocity"][:]
        w = f["state/angular_velocity"][:]
        r = f["state/radius"][:]
        m = f["state/mass"][:]
    ke = 0.5 * m * np.einsum("ij,ij->i", v, v) + 0.2 * m * r ** 2 * np.einsum("ij,ij->i", w, w)
    return s, area, np.sort(ke[group == 0])[::-1]  # group 0: gouge; I = (2/5) m r^2


def run_esys(args, meta, convention, phases, every, out_dir):
    (v, steps), = phases
    samples = list(range(0, steps + 1, every))
    shift = 1  # ESyS reports step s's forces at its step s + 1 (bench/peers/peers.py)
    cfg = {"particles": os.path.abspath(meta["file"]), "lx": meta["lx"], "lz": meta["lz"],
           "dt": peers.DT, "steps": steps + shift, "workers": peers.ESYS_MIN_WORKERS,
           "skin": peers.SKIN, "kn": peers.KN, "ks": peers.KS, "k_block": peers.K_BLOCK,
           "k_wall": peers.K_WALL, "mu_gouge": peers.MU_GOUGE, "mu_block": peers.MU_BLOCK,
           "v_top": v, "wall_bins": peers.ESYS_WALL_BINS, "gouge_rmin": peers.GOUGE_R[0],
           "gouge_rmax": peers.GOUGE_R[1], "force_steps": [t + shift for t in samples],
           "velocity_steps": samples, "ke_raw_steps": [steps - every, steps],
           "scaling": convention == "esys-default",
           "mass": "r3" if convention == "esys-default" else "density",
           "out_dir": os.path.abspath(out_dir)}
    path = os.path.join(out_dir, "config.json")
    json.dump(cfg, open(path, "w"), indent=1)
    env = dict(os.environ, PEERS_ESYS_CONFIG=os.path.abspath(path))
    peers.run_cmd(peers.mpirun(peers.ESYS_MIN_WORKERS + 1, oversubscribe=True) +
                  ["esysparticle", os.path.join(ROOT, "bench", "peers", "esys_shear.py")],
                  cwd=out_dir, env=env, log_path=os.path.join(out_dir, "log.txt"))
    res = json.load(open(os.path.join(out_dir, "result.json")))
    if res["particles"] != meta["particles"]:
        raise RuntimeError("ESyS-Particle lost particles: %d of %d left" %
                           (res["particles"], meta["particles"]))

    def column(name):
        return np.array([list(map(float, l.split())) for l in open(res["fields"][name])
                         if l.strip()])

    def total(field):
        return sum(column(n)[:, 0] for n in res["fields"] if n.startswith(field + "_"))

    force = column("force_top")
    n = min(len(force), len(samples))
    series = {"step": np.array(samples[:n], dtype=float), "fx": force[:n, 0],
              "fy": force[:n, 1], "ke": column("ke_gouge")[:n, 0],
              "slipping": total("slipping")[:n], "sticking": total("sticking")[:n]}
    # RAW_SERIES: one line per saved step, one value per gouge particle; the last is step `steps`
    lines = [l for l in open(res["fields"]["ke_raw"]) if l.strip()]
    ke = np.array([float(v) for v in lines[-1].split()])
    return series, np.sort(ke)[::-1]


def run_liggghts(args, meta, convention, phases, every, out_dir):
    """The peer benchmark's LIGGGHTS input (bench/peers: hooke/stiffness with tangential
    history, the same per-kind constants, frictionless Z walls; the layers moved by fix move) at
    speed V, one process. LIGGGHTS reports the touching pairs, not which of them slide: no R_s,
    and no per-particle kinetic energy at the end."""
    (v, steps), = phases
    inp = peers.write_liggghts(meta, steps, every, out_dir, v=v)
    res = peers.run_lmp_family("liggghts", inp, 1, list(range(0, steps + 1, every)), meta,
                               out_dir)
    steps_seen = sorted(res["obs"])
    obs = [res["obs"][k] for k in steps_seen]
    series = {"step": np.array(steps_seen, dtype=float),
              "fx": np.array([o["fx_top"] for o in obs]),
              "fy": np.array([o["fy_top"] for o in obs]),
              "ke": np.array([o["ke_gouge"] for o in obs]),
              "contacts": np.array([o["contacts"] for o in obs])}
    return series, np.array([])

# ---------------------------------------------------------------------------------------------
# Constant normal load: the whole bonded layer of the base tile.

SIGMA_N = 6000.0  # 40 MPa
K_DRIVE_BOND = 1e10 / math.pi  # ESyS's wall bond is pi r K: 1e10 per HCP particle, near rigid
ESYS_SERVO_EVERY = 1  # steps between two placements of ESyS's driving wall
# With mass r^3 the outer sheet is 4 pi / 3 lighter: its wall springs are softened as much, so
# that their omega dt (0.73 with the literal mass) stays the same.
R3_MASS_RATIO = 3.0 / (4.0 * math.pi)


def convention_scene(convention):
    """The scene keys of a convention (gouge's names; ESyS gets the same through its config)."""
    if convention == "esys-default":
        return {"stiffness_scaling": "radius", "mass": "r3"}
    return {}


def load_base(pargs, convention):
    """The consolidated base tile of a convention: the peer benchmark's (literal), or the same
    paper scene with the convention's keys, consolidated by gouge the same way (made once)."""
    if convention == "literal":
        return peers.base_packing(pargs)
    return peers.base_packing(pargs, convention_scene(convention), convention)


def load_packing(base, workdir, name):
    """The base tile as a particle file with every group, plus its bonds and outer sheets."""
    with h5py.File(base, "r") as f:
        ids = f["state/id"][:]
        x = f["state/position"][:]
        r = f["state/radius"][:]
        group = f["state/group"][:]
        lx = float(f["run/lx"][0])
        bonds = np.stack([f["bonds/i"][:], f["bonds/j"][:]], axis=1)
        names = json.loads(bytes(f["boundary/names"][:]).decode())
        sets = {n: [int(i) for i in f["boundary/%d/members" % k][:]] for k, n in enumerate(names)}
        walls = f["forcefield/walls"][:]
    zs = sorted(w[1] for w in walls if int(w[0]) == 2)
    group_names = ("gouge", "substrate_hcp", "substrate_roughness", "driver_hcp",
                   "driver_roughness")
    path = os.path.join(workdir, name + ".txt")
    with open(path + ".tmp", "w") as out:
        out.write("# the base tile, every group: id x y z radius group\n")
        for k in range(len(ids)):
            out.write("%d %.17g %.17g %.17g %.17g %s\n" % (ids[k], x[k, 0] % lx, x[k, 1],
                                                           x[k, 2], r[k], group_names[group[k]]))
    os.replace(path + ".tmp", path)
    return {"file": path, "base": base, "lx": lx, "lz": zs[1] - zs[0], "particles": len(ids),
            "gouge": int(np.sum(group == 0)), "bonds": bonds.tolist(),
            "substrate_outer": sets["substrate_outer"], "driver_outer": sets["driver_outer"],
            "rmin": float(r.min()), "rmax": float(r.max())}


def loaded_gouge(base):
    """Id of the gouge particle carrying the largest force in the base state (gouge's
    "loaded_gouge" nudge target, in contact by construction)."""
    with h5py.File(base, "r") as f:
        group, force, ids = f["state/group"][:], f["state/force"][:], f["state/id"][:]
    norm = np.where(group == 0, np.linalg.norm(force, axis=1), -1.0)
    return int(ids[int(np.argmax(norm))])


def nudged_layer(meta, workdir):
    """The layer with one loaded gouge particle moved NUDGE_DX along X: ESyS reads it from the
    particle file, gouge gets the same move as a drive-patch nudge."""
    pid = loaded_gouge(meta["base"])
    path = os.path.join(workdir, os.path.basename(meta["file"])[:-4] + "_nudged.txt")
    with open(meta["file"]) as f, open(path + ".tmp", "w") as g:
        for line in f:
            t = line.split()
            if t and not line.startswith("#") and int(t[0]) == pid:
                t[1] = "%.17g" % (float(t[1]) + NUDGE_DX)
                line = " ".join(t) + "\n"
            g.write(line)
    os.replace(path + ".tmp", path)
    return dict(meta, file=path, nudge={"particle": pid, "dx": NUDGE_DX})


def tether_stiffness(meta, convention):
    """The spring ESyS-Particle puts between its driving wall and each particle of the driver's
    outer sheet (its wall bond, pi r K_DRIVE_BOND, softened with the mass under mass r^3): what
    gouge's tethered driver gives the same sheet."""
    radius = {r[0]: r[4] for r in peers.read_particle_file(meta["file"])}
    radii = {radius[i] for i in meta["driver_outer"]}
    if len(radii) != 1:
        raise RuntimeError("the driver's outer sheet has %d radii; one expected" % len(radii))
    soften = R3_MASS_RATIO if convention == "esys-default" else 1.0
    return math.pi * radii.pop() * K_DRIVE_BOND * soften


def shear_patch(v, ramp, tether=None, v_before=0.0):
    """The shear stage's patch at speed V, ramped from v_before; with `tether`, the driver's
    outer sheet on springs of that stiffness to a plate that carries the load exactly
    (ESyS-Particle's driving sheet)."""
    patch = json.load(open(os.path.join(ROOT, "campaigns", "scenes", "shear_40MPa.json")))
    patch["description"] = "cross-code check: constant load, V = %g" % v
    for bset in patch["boundary_sets"]:
        if bset["name"] == "driver_outer":
            bset["x"] = {"velocity": v, "ramp_time": ramp}
            if v_before:
                bset["x"]["initial_velocity"] = v_before
            if tether:
                bset["tether"] = tether
                servo = bset["y"]["servo"]
                bset["y"]["servo"] = {"stress": servo["stress"], "push": servo["push"]}
    return patch


def run_gouge_load(args, meta, convention, phases, every, out_dir):
    """One restart per phase, each from the previous one's run file."""
    start = meta["base"]
    tether = tether_stiffness(meta, convention) if args.driver == "tethered" else None
    for k, (v, steps) in enumerate(phases):
        patch = os.path.join(out_dir, "patch%d.json" % k)
        # A plate on undamped springs stopped at once rings for the rest of the run (ESyS's wall
        # had the same): the tethered plate goes from the previous speed to the next, as ESyS's.
        v_before = phases[k - 1][0] if k > 0 and (tether or args.speed_change == "continuous") \
            else 0.0
        body = shear_patch(v, args.ramp, tether, v_before)
        if k == 0 and "nudge" in meta:
            body["nudge"] = meta["nudge"]
        json.dump(body, open(patch, "w"), indent=1)
        out = os.path.join(out_dir, "run%d.h5" % k)
        peers.run_cmd([args.dem, "run", "--restart", start, "--drive", patch, "--out", out,
                       "--steps", str(steps), "--threads", "1"],
                      log_path=os.path.join(out_dir, "log%d.txt" % k))
        if start != meta["base"]:
            os.remove(start)
        start = out
    s, area, ke = read_gouge_run(start)  # its series continues the base's and every phase's
    with h5py.File(meta["base"], "r") as f:
        step = s["step"] - float(f["run/step"][0])
    keep = step > 0  # every `every` steps: the base scene's sample_every (main())
    series = {"step": step[keep], "fx": -s["shear_stress"][keep] * area,
              "fy": s["normal_stress"][keep] * area, "ke": s["kinetic_energy"][keep],
              "slipping": s["slipping"][keep], "sticking": s["sticking"][keep],
              "thickness": s["thickness"][keep]}
    os.remove(start)
    return series, ke


def run_esys_load(args, meta, convention, phases, every, out_dir):
    area = meta["lx"] * meta["lz"]
    cfg = {"particles": meta["file"], "lx": meta["lx"], "lz": meta["lz"], "dt": peers.DT,
           "steps": sum(n for _, n in phases), "workers": peers.ESYS_MIN_WORKERS,
           "skin": peers.SKIN,
           "kn": peers.KN, "ks": peers.KS, "k_block": peers.K_BLOCK, "k_bond": peers.K_BLOCK,
           "k_wall": peers.K_WALL, "mu_gouge": peers.MU_GOUGE,
           "k_drive_bond": K_DRIVE_BOND * (R3_MASS_RATIO if convention == "esys-default" else 1),
           "mu_block": peers.MU_BLOCK, "wall_bins": 200, "rmin": meta["rmin"] - 1e-9,
           "rmax": meta["rmax"] + 1e-9, "bonds": meta["bonds"],
           "substrate_outer": meta["substrate_outer"], "driver_outer": meta["driver_outer"],
           "normal_force": SIGMA_N * area, "ramp_time": args.ramp,
           "scaling": convention == "esys-default",
           "mass": "r3" if convention == "esys-default" else "density",
           "servo_every": ESYS_SERVO_EVERY,
           "phases": [{"v": v, "steps": n} for v, n in phases],
           "sample_every": every, "out_dir": os.path.abspath(out_dir)}
    path = os.path.join(out_dir, "config.json")
    json.dump(cfg, open(path, "w"))
    env = dict(os.environ, VALIDATE_ESYS_CONFIG=os.path.abspath(path))
    peers.run_cmd(peers.mpirun(peers.ESYS_MIN_WORKERS + 1, oversubscribe=True) +
                  ["esysparticle", os.path.join(HERE, "esys_layer.py")],
                  cwd=out_dir, env=env, log_path=os.path.join(out_dir, "log.txt"))
    wall = json.load(open(os.path.join(out_dir, "wall.json")))
    if wall["particles"] != meta["particles"]:
        raise RuntimeError("ESyS-Particle lost particles: %d of %d left" %
                           (wall["particles"], meta["particles"]))
    rows = np.array(wall["rows"])

    def column(name):
        return np.array([float(l.split()[0]) for l in open(os.path.join(out_dir, name))
                         if l.strip()])

    n = len(rows)
    slipping = sum(column("slipping_%s.dat" % g)[:n] for g in ("gg", "gs", "gd"))
    sticking = sum(column("sticking_%s.dat" % g)[:n] for g in ("gg", "gs", "gd"))
    y_sub = np.mean([r[2] for r in peers.read_particle_file(meta["file"])
                     if r[0] in set(meta["substrate_outer"])])
    # The wall's force (signed: +x while it drags the sheet forward) is what the layer resists
    # with; fx is the force on the sheet, as gouge reports it.
    series = {"step": rows[:, 0], "fx": -rows[:, 1], "fy": np.abs(rows[:, 2]),
              "ke": column("ke_gouge.dat")[:n], "slipping": slipping, "sticking": sticking,
              "thickness": rows[:, 5] - y_sub}
    return series, np.array([])


FAST_WINDOW = 17  # samples: the running mean that the fast fluctuation of mu is taken about


def fast_fluctuation(mu):
    """The fast fluctuation of mu: the root of the median squared residual about its running
    mean over FAST_WINDOW samples (the median keeps the slips out). A driving sheet on undamped
    springs shows here: its oscillation is in the force the wall measures."""
    k = FAST_WINDOW
    if len(mu) < 3 * k:
        return math.nan
    residual = (mu - np.convolve(mu, np.ones(k) / k, mode="same"))[k:-k]
    return float(np.sqrt(np.median(residual ** 2)))


SMOOTH_WINDOW = 9  # samples (0.027 t0 at 200 steps a sample): shorter than a slip's 0.05 t0


def smoothed(t, mu):
    """mu and its times under a centred running mean of SMOOTH_WINDOW samples. A driving sheet on
    undamped springs (ESyS-Particle's, gouge's tethered one) rings every ~9 steps; sampled every
    200 steps that is noise of ~5e-3 in mu, whose swings past 0.01 the slip rule would join into
    one slip as long as the phase. Averaged over 9 samples it falls to ~1/6 of the rule's drop."""
    k = SMOOTH_WINDOW // 2
    mean = np.convolve(mu, np.ones(SMOOTH_WINDOW) / SMOOTH_WINDOW, mode="same")
    return t[k:len(t) - k], mean[k:len(mu) - k]


def mu_at(series, rows):
    """mu = tau / sigma at the given samples (fx is the force on the sheet, against the drive)."""
    return -series["fx"][rows] / series["fy"][rows]


def phase_regimes(series, first, last):
    """The slip statistics of a phase (steps (first, last]): on mu as sampled, and smoothed."""
    sel = (series["step"] > first) & (series["step"] <= last)
    t, mu = series["step"][sel] * peers.DT, mu_at(series, sel)
    ts, mus = smoothed(t, mu)
    k = SMOOTH_WINDOW // 2
    return (regime.summary(t, mu, series["ke"][sel]),
            regime.summary(ts, mus, series["ke"][sel][k:len(mu) - k]))


def second_half(series, first, last):
    """Indices of the second half of the samples in steps (first, last]."""
    rows = np.nonzero((series["step"] > first) & (series["step"] <= last))[0]
    return rows[len(rows) // 2:]


def statistics(series, ke_final, gouge_count, area, first, last):
    """Statistics over the second half of the samples in steps (first, last], block-average
    error bars."""
    half = second_half(series, first, last)
    mu = mu_at(series, half)
    sigma = series["fy"][half] / area
    ke = series["ke"][half]
    if "slipping" in series:
        contacts = (series["slipping"] + series["sticking"])[half]
        rs = series["slipping"][half] / np.maximum(series["sticking"][half], 1)
    else:  # a code that counts touching pairs only (LIGGGHTS)
        contacts = series["contacts"][half]
        rs = np.full(len(half), np.nan)

    def block(x):
        blocks = np.array_split(x, BLOCKS)
        means = np.array([b.mean() for b in blocks])
        return float(x.mean()), float(means.std(ddof=1) / math.sqrt(BLOCKS)), means

    out = {}
    fields = [("mu", mu), ("sigma_n", sigma), ("ke", ke), ("z", 2.0 * contacts / gouge_count),
              ("rs", rs)]
    if "thickness" in series:
        fields.append(("thickness", series["thickness"][half]))
    for name, x in fields:
        mean, err, means = block(x)
        t = np.arange(len(x), dtype=float)
        # change over the half, from a fit (none for a measure the code does not report)
        slope = float(np.polyfit(t, x, 1)[0]) * len(x) if np.all(np.isfinite(x)) else math.nan
        out[name] = {"mean": mean, "err": err, "p5": float(np.percentile(x, 5)),
                     "p95": float(np.percentile(x, 95)), "trend": slope,
                     "blocks": [float(b) for b in means]}
    out["ke"]["median"] = float(np.median(ke))
    out["mu"]["fast"] = fast_fluctuation(mu)
    tot = float(ke_final.sum()) if len(ke_final) else float("nan")
    top = float(ke_final[:TOP_CONTRIBUTIONS].sum()) if len(ke_final) else float("nan")
    out["ke_final"] = {"total": tot, "without_top": tot - top,
                       "top_share": top / tot if tot > 0 else float("nan")}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", choices=("volume", "load"), default="volume",
                    help="constant volume (kinematic roughness layers) or constant normal load "
                         "(the whole bonded layer); default volume")
    ap.add_argument("--v", type=float, default=0.2, help="top-layer speed, L0/t0 (default 0.2)")
    ap.add_argument("--ramp", type=float, default=0.1,
                    help="load mode: time over which V is reached, t0 (default 0.1)")
    ap.add_argument("--time", type=float, default=10.0, help="shear time, t0 (default 10)")
    ap.add_argument("--then-v", type=float, default=0.004,
                    help="load mode: speed of a second phase, L0/t0 (default 0.004, the paper's)")
    ap.add_argument("--then-time", type=float, default=0.0,
                    help="load mode: length of the second phase, t0 (default 0: none)")
    ap.add_argument("--sample-every", type=int, default=500,
                    help="volume mode: steps between samples (load mode samples as its base "
                         "tile does)")
    ap.add_argument("--codes", default="gouge,esys",
                    help="subset of %s (default gouge,esys; liggghts: volume mode, literal "
                         "conventions)" % ",".join(CODES))
    ap.add_argument("--conventions", default="literal",
                    help="subset of %s (default literal)" % ",".join(CONVENTIONS))
    ap.add_argument("--repeats", type=int, default=2,
                    help="runs per code and convention: the packing, then nudged (default 2)")
    ap.add_argument("--driver", choices=("rigid", "tethered"), default="rigid",
                    help="load mode, gouge: how the driver's outer sheet is driven: rigid (one "
                         "body on gouge's massless servo; default) or tethered (ESyS-Particle's "
                         "idiom: each particle on a spring to a plate that carries the load "
                         "exactly, placed every step); its runs are named gouge-tethered")
    ap.add_argument("--speed-change", choices=("from-rest", "continuous"), default=None,
                    help="load mode, gouge: how the second phase's speed is reached: from rest "
                         "(the rigid driver's default) or from the first phase's speed, as ESyS's "
                         "wall does (the tethered driver's, and its only choice); a rigid run "
                         "from the first phase's speed is named gouge-continuous")
    ap.add_argument("--workdir", default=os.path.join(ROOT, "build", "validate"))
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "bin", "dem"))
    args = ap.parse_args()
    codes = args.codes.split(",")
    conventions = args.conventions.split(",")
    for name, got, allowed in (("--codes", codes, CODES), ("--conventions", conventions,
                                                           CONVENTIONS)):
        bad = [c for c in got if c not in allowed]
        if bad:
            ap.error("%s: unknown %s (choose from %s)" % (name, ",".join(bad), ",".join(allowed)))
    if args.v <= 0 or args.time <= 0 or args.sample_every < 1 or args.repeats not in (1, 2):
        ap.error("--v and --time must be > 0, --sample-every >= 1, --repeats 1 or 2")
    if args.driver == "tethered" and args.mode != "load":
        ap.error("--driver tethered is for --mode load")
    if args.driver == "tethered" and args.speed_change == "from-rest":
        ap.error("--driver tethered changes speed continuously: a plate on undamped springs "
                 "stopped at once rings for the rest of the run")
    if args.speed_change is None:
        args.speed_change = "continuous" if args.driver == "tethered" else "from-rest"
    if args.then_time and (args.mode != "load" or args.then_v <= 0 or args.then_time < 0):
        ap.error("--then-time is for --mode load, with --then-v > 0")
    if "liggghts" in codes and (args.mode not in LIGGGHTS_MODES or
                                any(c not in LIGGGHTS_CONVENTIONS for c in conventions)):
        ap.error("--codes liggghts runs in --mode %s with --conventions %s only (no bonded "
                 "blocks, no radius-scaled stiffness in its input)" %
                 ("/".join(LIGGGHTS_MODES), ",".join(LIGGGHTS_CONVENTIONS)))
    args.workdir = os.path.abspath(args.workdir)
    args.dem = os.path.abspath(args.dem)
    os.makedirs(args.workdir, exist_ok=True)

    pargs = argparse.Namespace(workdir=args.workdir, dem=args.dem, base=None)
    meta = peers.make_packing(pargs, 2000)
    gap, dbar = layer_gap(meta)
    if args.mode == "volume":
        packings = [meta, nudged_packing(meta, args.workdir)][:args.repeats]
        runner = {"gouge": run_gouge, "esys": run_esys, "liggghts": run_liggghts}
    else:
        by_convention, everies = {}, set()
        for convention in conventions:
            base = load_base(pargs, convention)
            name = "layer" if convention == "literal" else "layer_" + convention
            layers = [load_packing(base, args.workdir, name)]
            if args.repeats > 1:
                layers.append(nudged_layer(layers[0], args.workdir))
            by_convention[convention] = layers
            with h5py.File(base, "r") as f:  # a restart keeps its scene's sampling: ESyS too
                everies.add(int(f["run/sample_every"][0]))
        if len(everies) > 1:
            ap.error("the base tiles sample at different intervals (%s steps): remove one from "
                     "%s/pack" % (", ".join(map(str, sorted(everies))), args.workdir))
        args.sample_every = everies.pop()
        meta = by_convention[conventions[0]][0]
        runner = {"gouge": run_gouge_load, "esys": run_esys_load}
    phases = [(args.v, args.time)] + ([(args.then_v, args.then_time)] if args.then_time else [])
    phases = [(v, int(round(t / peers.DT)) // args.sample_every * args.sample_every)
              for v, t in phases]
    for v, n in phases:  # the second half must hold every block twice over
        if n // args.sample_every < 4 * BLOCKS:
            ap.error("a phase of %d steps holds %d samples (one every %d steps): at least %d are "
                     "needed; lengthen --time/--then-time" % (n, n // args.sample_every,
                                                              args.sample_every, 4 * BLOCKS))
    area = meta["lx"] * meta["lz"]
    results = {"mode": args.mode, "particles": meta["particles"], "gouge": meta["gouge"],
               "lx": meta["lx"], "lz": meta["lz"], "gap": gap, "phases": [], "runs": []}
    for v, n in phases:
        inertial = v / gap * dbar / math.sqrt(SIGMA_N)
        results["phases"].append({"v": v, "steps": n, "inertial_number_40MPa": inertial})
        log("%d particles (%d gouge), gap %.2f: V = %g for %d steps (%.3g t0), inertial number "
            "%.1e at 40 MPa" % (meta["particles"], meta["gouge"], gap, v, n, n * peers.DT,
                                inertial))
    for convention in conventions:
        if args.mode == "load":
            packings = by_convention[convention]
        for code in codes:
            for k, pack in enumerate(packings):
                results["runs"].append(one_run(args, code, runner[code], k, pack, convention,
                                               phases, area))
    path = os.path.join(args.workdir, "results.json")
    json.dump(results, open(path + ".tmp", "w"), indent=1)
    os.replace(path + ".tmp", path)
    print_table(results)
    log("wrote " + path)


def one_run(args, code, runner, repeat, pack, convention, phases, area):
    """One code on one packing (repeat 0: as consolidated, 1: nudged) through every phase; its
    statistics per phase (kept on disk)."""
    if code == "gouge" and args.driver == "tethered":
        code = "gouge-tethered"
    elif code == "gouge" and args.speed_change == "continuous":
        code = "gouge-continuous"
    tag = "%s_%s_%s" % (code, convention, "nudged" if repeat else "base")
    out_dir = os.path.join(args.workdir, tag)
    os.makedirs(out_dir, exist_ok=True)
    done = os.path.join(out_dir, "stats.json")
    if os.path.exists(done):
        log("%s: done before, reusing %s" % (tag, done))
        row = json.load(open(done))
        saved = os.path.join(out_dir, "series.npz")
        if os.path.exists(saved):  # runs from before the fast fluctuation was a statistic
            series, first = dict(np.load(saved)), 0
            for phase in row["phases"]:
                last = first + phase["steps"]
                mu = mu_at(series, second_half(series, first, last))
                phase["stats"]["mu"].setdefault("fast", fast_fluctuation(mu))
                if "regime_smoothed" not in phase["stats"]:
                    phase["stats"]["regime_smoothed"] = phase_regimes(series, first, last)[1]
                first = last
        return row
    log("%s: running" % tag)
    series, ke_final = runner(args, pack, convention, phases, args.sample_every, out_dir)
    row = {"code": code, "convention": convention, "repeat": repeat,
           "phases": []}
    first = 0
    for p, (v, n) in enumerate(phases):
        last = first + n
        stats = statistics(series, ke_final if p == len(phases) - 1 else np.array([]),
                           pack["gouge"], area, first, last)
        stats["regime"], stats["regime_smoothed"] = phase_regimes(series, first, last)
        row["phases"].append({"v": v, "steps": n, "stats": stats})
        s = stats
        log("%s, V = %g: mu %.4f +- %.4f (p5-p95 %.3f-%.3f), sigma_n %.0f, K median %.3g, "
            "Z %.2f, %d slips over the phase" % (
                tag, v, s["mu"]["mean"], s["mu"]["err"], s["mu"]["p5"], s["mu"]["p95"],
                s["sigma_n"]["mean"], s["ke"]["median"], s["z"]["mean"],
                s["regime"]["slip_count"]))
        first = last
    np.savez_compressed(os.path.join(out_dir, "series.npz"), **series)
    json.dump(row, open(done + ".tmp", "w"), indent=1)
    os.replace(done + ".tmp", done)
    return row


def print_table(results):
    print("second half of each phase; ± is the standard error of %d block means" % BLOCKS)
    print("| code | convention | run | V | mu mean | mu p5-p95 | sigma_n | thickness | K median | "
          "K final (without top %d) | Z | R_s | slips (median drop) | slips smoothed (median "
          "drop, recurrence) | mu fast |" % TOP_CONTRIBUTIONS)
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | "
          "--- |")
    for row in results["runs"]:
        for phase in row["phases"]:
            s = phase["stats"]
            thick = s.get("thickness")
            print("| %s | %s | %s | %g | %.4f ± %.4f | %.3f–%.3f | %.0f ± %.0f | %s | %.3g | "
                  "%.3g (%.3g) | %.2f | %.3f | %d (%.3f) | %s | %.1e |" % (
                      row["code"], row["convention"], "nudged" if row["repeat"] else "base",
                      phase["v"], s["mu"]["mean"], s["mu"]["err"], s["mu"]["p5"],
                      s["mu"]["p95"], s["sigma_n"]["mean"], s["sigma_n"]["err"],
                      "%.4f ± %.4f" % (thick["mean"], thick["err"]) if thick else "–",
                      s["ke"]["median"], s["ke_final"]["total"], s["ke_final"]["without_top"],
                      s["z"]["mean"], s["rs"]["mean"], s["regime"]["slip_count"],
                      s["regime"]["slip_drop_median"], smoothed_slips(s),
                      s["mu"].get("fast", math.nan)))


def smoothed_slips(stats):
    """'count (median drop, median recurrence)' of the smoothed slip statistics."""
    g = stats.get("regime_smoothed")
    if not g:
        return "–"

    def number(x):
        return "–" if x is None or not math.isfinite(x) else "%.3g" % x

    return "%d (%s, %s)" % (g["slip_count"], number(g["slip_drop_median"]),
                           number(g["slip_recurrence_median"]))


if __name__ == "__main__":
    main()
