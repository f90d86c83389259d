"""Peer benchmark: gouge against ESyS-Particle, LIGGGHTS and LAMMPS on the same packing.

Run through bench/peers/run (which installs the peers); see bench/peers/README.md for what is
matched and how to read the table. Needs /usr/bin/python3 (numpy, h5py).
"""

import argparse
import csv
import datetime
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# The physics every code is given (the paper's; docs/reference/units.md).
KN = KS = 5.954e7  # gouge-gouge and gouge-layer contacts, literal (no radius scaling)
K_WALL = 5.954e7  # frictionless elastic Z walls
K_BLOCK = 2.9775e7  # layer-layer contacts: elastic repulsion (both sides kinematic)
MU_GOUGE, MU_BLOCK = 0.4, 0.7  # gouge-gouge, gouge-layer
DT = 1.5e-5
V_TOP = 0.004
SKIN = 0.1
GOUGE_R = (0.35, 0.55)
BASE_LX = 24  # the base tile: the paper scene with Lx = 24 has about 2000 particles
ESYS_WALL_BINS = 100
# ESyS-Particle's circular (periodic) X boundary is an exchange between neighbouring workers along
# X: with one worker it silently drops every contact across the boundary (bench/peers/README.md).
ESYS_MIN_WORKERS = 2

GROUP = {0: "gouge", 2: "substrate_roughness", 4: "driver_roughness"}  # HCP (1, 3) is dropped
CODES = ("gouge", "gouge_ranks", "esys", "liggghts", "lammps")
LABEL = {"gouge": "gouge", "gouge_ranks": "gouge (MPI ranks)", "esys": "ESyS-Particle", "liggghts": "LIGGGHTS", "lammps": "LAMMPS"}
EXECUTABLE = {"esys": "esysparticle", "liggghts": "liggghts", "lammps": "lmp"}


def log(msg):
    print("[peers] " + msg, file=sys.stderr, flush=True)


def run_cmd(cmd, cwd=None, env=None, log_path=None):
    """Runs cmd, returns (stdout + stderr) text; raises with the log's tail on failure."""
    res = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True)
    if log_path:
        with open(log_path, "w") as f:
            f.write(res.stdout)
    if res.returncode != 0:
        tail = "\n".join(res.stdout.splitlines()[-15:])
        raise RuntimeError("%s failed (exit %d):\n%s" % (" ".join(cmd), res.returncode, tail))
    return res.stdout


# ---------------------------------------------------------------------------------------------
# The packing: the paper scene at Lx = 24 consolidated by gouge at 40 MPa (frictionless gouge,
# to gouge's settle rule), its HCP sheets and bonds dropped, tiled n times in X.

def base_packing(args, scene_keys=None, name=""):
    """The consolidated base tile (HDF5 run file), made with gouge if missing. `scene_keys`
    (e.g. another convention's) change the paper scene; such a tile is named base_lx24_<name>
    and `--base` does not stand in for it."""
    if args.base and not scene_keys:
        return args.base
    pack = os.path.join(args.workdir, "pack")
    os.makedirs(pack, exist_ok=True)
    stem = os.path.join(pack, "base_lx%d%s" % (BASE_LX, "_" + name if name else ""))
    out = stem + ".h5"
    if os.path.exists(out):
        return out
    scene = json.load(open(os.path.join(ROOT, "campaigns", "scenes", "paper.json")))
    scene["particles"]["generate"]["lx"] = BASE_LX
    scene["box"]["lx"] = BASE_LX
    scene.update(scene_keys or {})
    scene["description"] = "peer benchmark base tile: the paper scene with Lx = %d%s" % (
        BASE_LX, " (%s)" % name if name else "")
    json.dump(scene, open(stem + ".json", "w"), indent=1)
    log("consolidating the base tile %s(paper scene, Lx = %d, 40 MPa; 1-2 min on one core)"
        % (name + " " if name else "", BASE_LX))
    # dem writes its run file under a temporary name and renames it: `out` is whole or absent.
    run_cmd([args.dem, "run", stem + ".json", "--out", out, "--threads", "1"],
            log_path=stem + ".log")
    return out


def read_base(path):
    with h5py.File(path, "r") as f:
        lx = float(f["run/lx"][0])
        group = f["state/group"][:]
        x = f["state/position"][:]
        r = f["state/radius"][:]
        walls = f["forcefield/walls"][:]
    keep = np.isin(group, list(GROUP))
    zs = sorted(w[1] for w in walls if int(w[0]) == 2)
    lz = zs[1] - zs[0]
    x = x[keep].copy()
    x[:, 0] = np.mod(x[:, 0], lx)
    return lx, lz, x, r[keep], group[keep]


_WRITTEN = set()


def make_packing(args, target):
    """Particle file for about `target` particles: the base tile repeated n times in X."""
    lx0, lz, x0, r0, g0 = read_base(base_packing(args))
    n = max(1, int(round(target / len(r0))))
    pack = os.path.join(args.workdir, "pack")
    path = os.path.join(pack, "pack_x%d.txt" % n)
    meta = {"tiles": n, "lx": lx0 * n, "lz": lz, "particles": n * len(r0),
            "gouge": n * int(np.sum(g0 == 0)), "base_lx": lx0}
    if path not in _WRITTEN:  # written afresh once per invocation: the base may have changed
        _WRITTEN.add(path)
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write("# peer benchmark packing: %d x the consolidated base tile (Lx = %g), "
                    "Lx = %g, Lz = %.17g\n" % (n, lx0, meta["lx"], lz))
            f.write("# id x y z radius group\n")
            pid = 0
            for k in range(n):
                for i in range(len(r0)):
                    f.write("%d %.17g %.17g %.17g %.17g %s\n" % (
                        pid, x0[i, 0] + k * lx0, x0[i, 1], x0[i, 2], r0[i], GROUP[int(g0[i])]))
                    pid += 1
        os.replace(tmp, path)
    meta["file"] = path
    return meta


def read_particle_file(path):
    rows = []
    for line in open(path):
        if line.strip() and not line.startswith("#"):
            t = line.split()
            rows.append((int(t[0]), float(t[1]), float(t[2]), float(t[3]), float(t[4]), t[5]))
    return rows


_LAYER_CONTACTS = {}


def layer_contacts(meta):
    """Touching layer-layer pairs of the packing (periodic in X); computed once per file."""
    if meta["file"] in _LAYER_CONTACTS:
        return _LAYER_CONTACTS[meta["file"]]
    rows = [r for r in read_particle_file(meta["file"]) if r[5] != "gouge"]
    x = np.array([[r[1] % meta["lx"], r[2], r[3]] for r in rows])
    rad = np.array([r[4] for r in rows])
    count = 0
    for i in range(len(rows)):
        d = x[i + 1:] - x[i]
        d[:, 0] -= meta["lx"] * np.round(d[:, 0] / meta["lx"])
        count += int(np.sum(np.einsum("ij,ij->i", d, d) < (rad[i] + rad[i + 1:]) ** 2))
    _LAYER_CONTACTS[meta["file"]] = count
    return count


# ---------------------------------------------------------------------------------------------
# gouge

def gouge_scene(meta, dt, sample_every):
    return {
        "description": "peer benchmark: %d particles, kinematic roughness layers" %
                       meta["particles"],
        "particles": {"file": os.path.abspath(meta["file"])},
        "density": 1.0,
        "box": {"periodic_x": True, "lx": meta["lx"]},
        "walls": [{"axis": "z", "position": 0.0, "side": "+", "stiffness": K_WALL},
                  {"axis": "z", "position": meta["lz"], "side": "-", "stiffness": K_WALL}],
        "stiffness_scaling": "none",
        "materials": [
            {"between": ["gouge", "gouge"], "law": "hooke_cundall_strack", "kn": KN, "ks": KS,
             "mu_static": MU_GOUGE, "mu_dynamic": MU_GOUGE},
            {"between": ["gouge", "roughness"], "law": "hooke_cundall_strack", "kn": KN,
             "ks": KS, "mu_static": MU_BLOCK, "mu_dynamic": MU_BLOCK},
            {"between": ["roughness", "roughness"], "law": "elastic_repulsion", "k": K_BLOCK}],
        "damping": 0.0,
        "boundary_sets": [
            {"name": "bottom", "select": {"groups": ["substrate_roughness"]}},
            {"name": "top", "select": {"groups": ["driver_roughness"]},
             "x": {"velocity": V_TOP, "ramp_time": 0.0}}],
        "observe": {"stress_set": "top", "bottom_set": "bottom"},
        "run": {"dt": dt, "integrator": "symplectic_euler", "sample_every": sample_every,
                "skin": SKIN},
    }


def run_gouge(args, meta, procs, steps, sample_steps, out_dir, dem=None, ranks=False):
    """procs OpenMP threads in one process, or (ranks) procs MPI ranks of one thread each."""
    every = sample_steps[1] - sample_steps[0] if len(sample_steps) > 1 else steps
    scene = os.path.join(out_dir, "scene.json")
    json.dump(gouge_scene(meta, DT, every), open(scene, "w"), indent=1)
    out = os.path.join(out_dir, "run.h5")
    launch = mpirun(procs) if ranks and procs > 1 else []
    threads = 1 if ranks else procs
    text = run_cmd(launch + [dem or args.dem, "run", scene, "--out", out, "--steps", str(steps),
                             "--threads", str(threads)], log_path=os.path.join(out_dir, "log.txt"))
    m = re.search(r"\[info\] done: (\d+) steps in ([0-9.eE+-]+) s", text)
    if not m:
        raise RuntimeError("gouge: no timing line in " + out_dir)
    obs = {}
    with h5py.File(out, "r") as f:
        s = {k: f["series/" + k][:] for k in ("step", "shear_stress", "normal_stress",
                                             "kinetic_energy", "slipping", "sticking")}
        area = float(f["run/area"][0])
    for k, step in enumerate(s["step"]):
        step = int(round(step))
        if step in sample_steps:
            obs[step] = {"fx_top": -s["shear_stress"][k] * area,
                         "fy_top": s["normal_stress"][k] * area,
                         "ke_gouge": s["kinetic_energy"][k],
                         "contacts": s["slipping"][k] + s["sticking"][k]}
    os.remove(out)  # only the timing and the series were wanted
    return {"seconds": float(m.group(2)), "timed_steps": int(m.group(1)),
            "particles": meta["particles"], "obs": obs}


# ---------------------------------------------------------------------------------------------
# MPI launch (OpenMPI as Debian ships it)

def mpirun(np_, oversubscribe=False):
    cmd = ["mpirun", "-np", str(np_), "--bind-to", "none"]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    if oversubscribe:
        cmd += ["--oversubscribe", "--mca", "mpi_yield_when_idle", "1"]
    return cmd


# ---------------------------------------------------------------------------------------------
# ESyS-Particle

def run_esys(args, meta, procs, steps, sample_steps, out_dir):
    # ESyS runs one step more than the others: its first step (which holds its first full
    # neighbour search) is not timed, so N steps are timed as for the others. ESyS saves a step's
    # forces after it has integrated them, so its step s + 1 reports the forces (and contacts) at
    # the positions that gouge and LIGGGHTS report as step s; its velocities at step s are the
    # ones gouge's symplectic Euler holds at step s.
    shift = 1
    cfg = {"particles": os.path.abspath(meta["file"]), "lx": meta["lx"], "lz": meta["lz"],
           "dt": DT, "steps": steps + shift, "workers": procs, "skin": SKIN, "kn": KN, "ks": KS,
           "k_block": K_BLOCK, "k_wall": K_WALL, "mu_gouge": MU_GOUGE, "mu_block": MU_BLOCK,
           "v_top": V_TOP, "wall_bins": ESYS_WALL_BINS, "gouge_rmin": GOUGE_R[0],
           "gouge_rmax": GOUGE_R[1], "force_steps": [t + shift for t in sample_steps],
           "velocity_steps": sample_steps,
           "out_dir": os.path.abspath(out_dir)}
    cfg_path = os.path.join(out_dir, "config.json")
    json.dump(cfg, open(cfg_path, "w"), indent=1)
    env = dict(os.environ, PEERS_ESYS_CONFIG=os.path.abspath(cfg_path))
    # ESyS runs one master rank (the Python script) plus `procs` worker ranks.
    run_cmd(mpirun(procs + 1, oversubscribe=True) + ["esysparticle",
                                                     os.path.join(HERE, "esys_shear.py")],
            cwd=out_dir, env=env, log_path=os.path.join(out_dir, "log.txt"))
    res = json.load(open(os.path.join(out_dir, "result.json")))

    def column(name):
        return [list(map(float, l.split())) for l in open(res["fields"][name]) if l.strip()]

    force = column("force_top")
    ke = column("ke_gouge")
    counts = [column(n) for n in res["fields"] if n.startswith("count_")]
    obs = {}
    for k, step in enumerate(sample_steps):
        if k < len(force):
            obs[step] = {"fx_top": force[k][0], "fy_top": force[k][1], "ke_gouge": ke[k][0],
                         "contacts": sum(c[k][0] for c in counts)}
    if res["particles"] != meta["particles"]:
        raise RuntimeError("ESyS-Particle lost particles: %d of %d left" %
                           (res["particles"], meta["particles"]))
    return {"seconds": res["seconds"], "timed_steps": res["timed_steps"],
            "particles": res["particles"], "obs": obs}


# ---------------------------------------------------------------------------------------------
# LIGGGHTS

# The part of the input LIGGGHTS and LAMMPS share: integration, the moving layers, observables.
LMP_FAMILY_TAIL = """\
fix             integ gouge nve/sphere
fix             mvbot bottom move linear 0.0 0.0 0.0
fix             mvtop top move linear {v} 0.0 0.0
compute         ftop top reduce sum fx fy fz
compute         ket gouge ke
compute         ker gouge erotate/sphere
compute         cat all contact/atom
compute         nc all reduce sum c_cat
thermo_style    custom step c_ftop[1] c_ftop[2] c_ftop[3] c_ket c_ker c_nc
thermo_modify   norm no lost error
thermo          {every}
run             {steps}
"""


LIGGGHTS_IN = """\
# peer benchmark (bench/peers): written by peers.py
units           si
atom_style      sphere
atom_modify     map array
boundary        p f f
newton          off
communicate     single vel yes
processors      * 1 1
read_data       {data}
neighbor        {skin} bin
neigh_modify    delay 0 every 1 check yes
# types: 1 gouge, 2 bottom layer, 3 top layer, 4 the Z walls (no atoms)
fix m1 all property/global kn peratomtypepair 4 {kn}
fix m2 all property/global kt peratomtypepair 4 {kt}
fix m3 all property/global gamman peratomtypepair 4 {zero}
fix m4 all property/global gammat peratomtypepair 4 {zero}
fix m5 all property/global coefficientFriction peratomtypepair 4 {mu}
pair_style      gran model hooke/stiffness tangential history
pair_coeff      * *
timestep        {dt}
group           gouge type 1
group           bottom type 2
group           top type 3
fix             zlo gouge wall/gran model hooke/stiffness tangential history &
                primitive type 4 zplane 0.0
fix             zhi gouge wall/gran model hooke/stiffness tangential history &
                primitive type 4 zplane {lz}
""" + LMP_FAMILY_TAIL


def liggghts_matrix(pair):
    """Row-major 4x4 per-type-pair values from pair(i, j) with types 1..4."""
    return " ".join("%.10g" % pair(i, j) for i in range(1, 5) for j in range(1, 5))


def write_atom_data(meta, out_dir, types):
    """The packing as a LIGGGHTS/LAMMPS data file (atom_style sphere, density 1)."""
    rows = read_particle_file(meta["file"])
    ys = [r[2] for r in rows]
    rmax = max(r[4] for r in rows)
    kind = {"gouge": 1, "substrate_roughness": 2, "driver_roughness": 3}
    data = os.path.join(out_dir, "pack.data")
    with open(data, "w") as f:
        f.write("peer benchmark data file\n\n%d atoms\n%d atom types\n\n" % (len(rows), types))
        f.write("0 %.17g xlo xhi\n" % meta["lx"])
        f.write("%.17g %.17g ylo yhi\n" % (min(ys) - 2 * rmax, max(ys) + 2 * rmax))
        f.write("-1 %.17g zlo zhi\n\nAtoms\n\n" % (meta["lz"] + 1))
        for pid, x, y, z, r, g in rows:
            f.write("%d %d %.17g 1 %.17g %.17g %.17g\n" % (pid + 1, kind[g], 2 * r,
                                                          x % meta["lx"], y, z))
    return data


def write_liggghts(meta, steps, every, out_dir, v=V_TOP):
    data = write_atom_data(meta, out_dir, 4)

    def kn(i, j):
        if 4 in (i, j):
            return K_WALL
        return KN if 1 in (i, j) else K_BLOCK

    def kt(i, j):
        return KS if 1 in (i, j) and 4 not in (i, j) else 0.0

    def mu(i, j):
        if 4 in (i, j) or 1 not in (i, j):
            return 0.0
        return MU_GOUGE if i == j == 1 else MU_BLOCK

    text = LIGGGHTS_IN.format(data=data, skin=SKIN, kn=liggghts_matrix(kn),
                              kt=liggghts_matrix(kt), zero=liggghts_matrix(lambda i, j: 0.0),
                              mu=liggghts_matrix(mu), dt=DT, lz="%.17g" % meta["lz"], v=v,
                              every=every, steps=steps)
    path = os.path.join(out_dir, "in.shear")
    open(path, "w").write(text)
    return path


def run_lmp_family(code, inp, procs, sample_steps, meta, out_dir):
    """Runs LIGGGHTS or LAMMPS (the same command line and log format) and reads its log."""
    layer_pairs = layer_contacts(meta)
    logf = os.path.join(out_dir, "log." + code)
    run_cmd(mpirun(procs) + [EXECUTABLE[code], "-in", inp, "-log", logf, "-echo", "none",
                             "-screen", "none"], cwd=out_dir,
            log_path=os.path.join(out_dir, "log.txt"))
    text = open(logf).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                  text)
    if not m:
        raise RuntimeError(LABEL[code] + ": no loop time in " + logf)
    obs = {}
    header = False
    for line in text.splitlines():
        t = line.split()
        if t[:1] == ["Step"]:
            header = True
            continue
        if header and len(t) == 7 and t[0].isdigit():
            step = int(t[0])
            if step in sample_steps:
                # Layer-layer pairs touch throughout (both layers move rigidly): count them once
                # from the file and leave them out, so that every code reports the touching pairs
                # that involve a gouge particle.
                obs[step] = {"fx_top": float(t[1]), "fy_top": float(t[2]),
                             "ke_gouge": float(t[4]) + float(t[5]),
                             "contacts": float(t[6]) / 2 - layer_pairs}
        elif header and t[:2] == ["Loop", "time"]:
            header = False
    return {"seconds": float(m.group(1)), "timed_steps": int(m.group(3)),
            "particles": int(m.group(4)), "obs": obs}


def run_liggghts(args, meta, procs, steps, sample_steps, out_dir):
    every = sample_steps[1] - sample_steps[0] if len(sample_steps) > 1 else steps
    inp = write_liggghts(meta, steps, every, out_dir)
    return run_lmp_family("liggghts", inp, procs, sample_steps, meta, out_dir)


# ---------------------------------------------------------------------------------------------
# LAMMPS (Debian's 20220106): pair_style granular, written as a new user would from its manual

LAMMPS_IN = """\
# peer benchmark (bench/peers): written by peers.py
units           si
atom_style      sphere
atom_modify     map array
boundary        p f f
newton          off
comm_modify     vel yes
processors      * 1 1
read_data       {data}
neighbor        {skin} bin
neigh_modify    delay 0 every 1 check yes
# types: 1 gouge, 2 bottom layer, 3 top layer. hooke: F_n = kn delta, no damping (eta 0);
# linear_history: Cundall-Strack spring, kept at its length when it is rotated, capped at mu F_n.
pair_style      granular
pair_coeff      1 1 hooke {kn} 0.0 tangential linear_history {ks} 0.0 {mu_gouge}
pair_coeff      1 2 hooke {kn} 0.0 tangential linear_history {ks} 0.0 {mu_block}
pair_coeff      1 3 hooke {kn} 0.0 tangential linear_history {ks} 0.0 {mu_block}
pair_coeff      2 2 hooke {k_block} 0.0 tangential linear_nohistory 0.0 0.0
pair_coeff      2 3 hooke {k_block} 0.0 tangential linear_nohistory 0.0 0.0
pair_coeff      3 3 hooke {k_block} 0.0 tangential linear_nohistory 0.0 0.0
timestep        {dt}
group           gouge type 1
group           bottom type 2
group           top type 3
fix             zwalls gouge wall/gran granular hooke {k_wall} 0.0 &
                tangential linear_nohistory 0.0 0.0 zplane 0.0 {lz}
""" + LMP_FAMILY_TAIL


def run_lammps(args, meta, procs, steps, sample_steps, out_dir):
    every = sample_steps[1] - sample_steps[0] if len(sample_steps) > 1 else steps
    data = write_atom_data(meta, out_dir, 3)
    text = LAMMPS_IN.format(data=data, skin=SKIN, kn=KN, ks=KS, mu_gouge=MU_GOUGE,
                            mu_block=MU_BLOCK, k_block=K_BLOCK, k_wall=K_WALL, dt=DT,
                            lz="%.17g" % meta["lz"], v=V_TOP, every=every, steps=steps)
    inp = os.path.join(out_dir, "in.shear")
    open(inp, "w").write(text)
    return run_lmp_family("lammps", inp, procs, sample_steps, meta, out_dir)


def run_gouge_before(args, meta, procs, steps, sample_steps, out_dir):
    """gouge as built at an earlier commit (--dem-before), on the same inputs."""
    return run_gouge(args, meta, procs, steps, sample_steps, out_dir, dem=args.dem_before)


def run_gouge_ranks(args, meta, procs, steps, sample_steps, out_dir):
    return run_gouge(args, meta, procs, steps, sample_steps, out_dir, ranks=True)


RUNNERS = {"gouge": run_gouge, "gouge_ranks": run_gouge_ranks, "before": run_gouge_before,
           "esys": run_esys, "liggghts": run_liggghts, "lammps": run_lammps}
# The peers proper: the "faster peer" column compares gouge with the faster of these two.
MD_PEERS = ("liggghts", "lammps")


# ---------------------------------------------------------------------------------------------

def cpu_model():
    try:
        out = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def core_round_trip(args):
    """ns for a cache line to go from one core to the other and back (None without the bench).

    The host places a VM's vCPUs: ~150 ns on one core complex, ~450 across. Two-process ratios
    move with it, so the table says which it was."""
    exe = os.path.join(os.path.dirname(args.dem), "bench_throughput")
    if not os.access(exe, os.X_OK):
        return None
    try:
        out = subprocess.run([exe, "--round-trip"], stdout=subprocess.PIPE, text=True,
                             timeout=60)
        value = float(out.stdout.strip())
    except (ValueError, subprocess.TimeoutExpired):
        return None
    return None if math.isnan(value) else value


def available(code, args):
    if code in ("gouge", "gouge_ranks"):
        return os.access(args.dem, os.X_OK), "no executable " + args.dem
    if code == "before":
        return os.access(args.dem_before, os.X_OK), "no executable " + args.dem_before
    exe = EXECUTABLE[code]
    return shutil.which(exe) is not None, exe + " is not installed"


def one_run(args, code, meta, procs, steps, samples, tag):
    out_dir = os.path.join(args.workdir, "runs", tag)
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    try:
        res = RUNNERS[code](args, meta, procs, steps, samples, out_dir)
    except Exception as e:  # keep the folder: its logs say what went wrong
        raise RuntimeError("%s (inputs and logs kept in %s)" % (e, out_dir)) from e
    res["rate"] = res["timed_steps"] * res["particles"] / res["seconds"]
    if not args.keep:
        shutil.rmtree(out_dir, ignore_errors=True)
    return res


def fmt(v):
    return "%.3g" % v if v is not None else "-"


def benchmark(args, codes, sizes):
    rows = []
    for target in sizes:
        meta = make_packing(args, target)
        log("size %d: %d particles (%d gouge), Lx = %g (%d x the Lx = %g tile)" % (
            target, meta["particles"], meta["gouge"], meta["lx"], meta["tiles"],
            meta["base_lx"]))
        rates = {(c, p): [] for c in codes for p in args.procs}
        for rep in range(args.repeats):  # interleaved: drifts of the machine hit every code
            for code in codes:
                for procs in args.procs:
                    if code == "esys" and procs < ESYS_MIN_WORKERS:
                        if rep == 0:
                            log("  esys     %d proc  not run: ESyS-Particle's periodic X boundary "
                                "needs >= %d workers" % (procs, ESYS_MIN_WORKERS))
                        continue
                    tag = "%d_%s_p%d_r%d" % (meta["particles"], code, procs, rep)
                    t0 = time.time()
                    try:
                        res = one_run(args, code, meta, procs, args.steps, [args.steps], tag)
                    except RuntimeError as e:
                        log("  %-8s %d proc  repeat %d FAILED: %s" % (code, procs, rep + 1, e))
                        continue
                    rates[(code, procs)].append(res["rate"])
                    log("  %-8s %d proc  repeat %d: %.3g particle-steps/s (%.1f s stepping, "
                        "%.1f s wall)" % (code, procs, rep + 1, res["rate"], res["seconds"],
                                          time.time() - t0))
        for procs in args.procs:
            med = {c: statistics.median(rates[(c, procs)]) if rates[(c, procs)] else None
                   for c in codes}
            for c in codes:
                ratio = None
                if c != "gouge" and med.get("gouge") and med[c]:
                    ratio = med["gouge"] / med[c]
                rows.append({"target": target, "particles": meta["particles"],
                             "lx": meta["lx"], "code": c, "procs": procs, "median": med[c],
                             "runs": rates[(c, procs)], "gouge_over": ratio})
    return rows


def faster_peer_ratio(by, code="gouge"):
    """gouge's median (or `code`'s) over the faster of LIGGGHTS and LAMMPS (None without either)."""
    rates = [by[c]["median"] for c in MD_PEERS if c in by and by[c]["median"]]
    gouge = by.get(code, {}).get("median")
    return gouge / max(rates) if len(rates) == len(MD_PEERS) and gouge else None


def print_table(rows, codes, args):
    peers = [c for c in codes if c != "gouge"]
    head = ["particles", "procs"] + [LABEL[c] for c in codes]
    faster = "gouge" in codes and sum(c in codes for c in MD_PEERS) == 2
    if "gouge" in codes:
        head += ["gouge/" + LABEL[c] for c in peers]
    if faster:
        head.append("gouge/faster of LIGGGHTS, LAMMPS")
    ranks_faster = "gouge_ranks" in codes and sum(c in codes for c in MD_PEERS) == 2
    if ranks_faster:
        head.append("gouge (MPI ranks)/faster of LIGGGHTS, LAMMPS")
    lines = []
    for n, p in sorted({(r["particles"], r["procs"]) for r in rows}):
        by = {r["code"]: r for r in rows if r["particles"] == n and r["procs"] == p}
        cells = [str(n), str(p)] + [fmt(by[c]["median"]) if by[c]["median"] else "n/a"
                                    for c in codes]
        if "gouge" in codes:
            cells += ["%.2f" % by[c]["gouge_over"] if by[c]["gouge_over"] else "n/a"
                      for c in peers]
        if faster:
            ratio = faster_peer_ratio(by)
            cells.append("%.2f" % ratio if ratio else "n/a")
        if ranks_faster:
            ratio = faster_peer_ratio(by, "gouge_ranks")
            cells.append("%.2f" % ratio if ratio else "n/a")
        lines.append(cells)
    width = [max(len(h), *(len(l[k]) for l in lines)) for k, h in enumerate(head)]
    print()
    print("particle-steps per second, median of %d interleaved repeats of %d steps "
          "(stepping only)" % (args.repeats, args.steps))
    print(" | ".join(h.ljust(w) for h, w in zip(head, width)))
    print("-+-".join("-" * w for w in width))
    for l in lines:
        print(" | ".join(c.ljust(w) for c, w in zip(l, width)))
    print("procs: gouge OpenMP threads (gouge (MPI ranks): MPI ranks of one thread); LIGGGHTS "
          "and LAMMPS MPI ranks; ESyS-Particle worker ranks (plus its master rank)")
    if "before" in codes:
        print("%s: gouge built from %s, timed in the same interleaved repeats"
              % (LABEL["before"], args.dem_before))
    if "esys" in codes and min(args.procs) < ESYS_MIN_WORKERS:
        print("n/a: ESyS-Particle cannot run this periodic packing on fewer than %d workers"
              % ESYS_MIN_WORKERS)


def write_csv(rows, args):
    path = os.path.join(args.workdir, "results.csv")
    date = datetime.datetime.now().isoformat(timespec="seconds")
    cpu = cpu_model()
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["date", "cpu", "target_size", "particles", "lx", "code", "procs", "steps",
                    "repeats", "particle_steps_per_s_median", "gouge_over_code",
                    "particle_steps_per_s_runs"])
        for r in rows:
            code = LABEL["before"] if r["code"] == "before" else r["code"]
            w.writerow([date, cpu, r["target"], r["particles"], r["lx"], code, r["procs"],
                        args.steps, args.repeats, "" if r["median"] is None else
                        "%.6g" % r["median"],
                        "" if r["gouge_over"] is None else "%.4f" % r["gouge_over"],
                        " ".join("%.6g" % x for x in r["runs"])])
    os.replace(path + ".tmp", path)
    log("wrote " + path)


def sanity(args, codes):
    """Short run of every code on the smallest packing, one process, observables side by side."""
    meta = make_packing(args, min(args.sizes))
    n = args.sanity_steps
    samples = [n // 4 * k for k in range(1, 5)]
    table = {}
    for code in codes:
        procs = ESYS_MIN_WORKERS if code == "esys" else 1
        try:
            table[code] = one_run(args, code, meta, procs, n, samples, "sanity_%s" % code)["obs"]
        except RuntimeError as e:
            log("sanity run of %s FAILED: %s" % (LABEL[code], e))
            table[code] = {}
    print()
    print("sanity check: %d particles, %d steps (t = %g); gouge, LIGGGHTS and LAMMPS on one "
          "process, ESyS-Particle on %d workers" % (meta["particles"], n, n * DT,
                                                     ESYS_MIN_WORKERS))
    print("  Fx, Fy: total force on the top layer; KE: gouge kinetic energy (translation + "
          "rotation); contacts: touching particle pairs (walls excluded)")
    print("%-8s %-14s %14s %14s %12s %10s" % ("step", "code", "Fx_top", "Fy_top", "KE_gouge",
                                              "contacts"))
    out = []
    for s in samples:
        for code in codes:
            o = table[code].get(s)
            if o is None:
                print("%-8d %-14s %s" % (s, LABEL[code], "(no sample)"))
                continue
            print("%-8d %-14s %14.5g %14.5g %12.4g %10d" % (s, LABEL[code], o["fx_top"],
                                                            o["fy_top"], o["ke_gouge"],
                                                            o["contacts"]))
            out.append([meta["particles"], s, code, o["fx_top"], o["fy_top"], o["ke_gouge"],
                        o["contacts"]])
    last = samples[-1]
    ref = table.get("gouge", {}).get(last)
    if ref:
        for code in codes:
            o = table[code].get(last)
            if code == "gouge" or not o:
                continue
            print("%s / gouge at step %d: Fx %.4f, Fy %.6f, KE %.3f, contacts %.4f" % (
                LABEL[code], last, o["fx_top"] / ref["fx_top"], o["fy_top"] / ref["fy_top"],
                o["ke_gouge"] / ref["ke_gouge"], o["contacts"] / ref["contacts"]))
    path = os.path.join(args.workdir, "sanity.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["particles", "step", "code", "fx_top", "fy_top", "ke_gouge", "contacts"])
        w.writerows(out)
    log("wrote " + path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="2000,8000,32000",
                    help="wanted particle counts, comma-separated (default 2000,8000,32000)")
    ap.add_argument("--steps", type=int, default=2000, help="steps per timed run (default 2000)")
    ap.add_argument("--repeats", type=int, default=3, help="repeats, median (default 3)")
    ap.add_argument("--procs", default="1,2", help="process/thread counts (default 1,2)")
    ap.add_argument("--codes", default=",".join(CODES),
                    help="subset of " + ",".join(CODES) + " (gouge_ranks: gouge over MPI ranks)")
    ap.add_argument("--sanity-steps", type=int, default=2000,
                    help="steps of the cross-code sanity run on the smallest size (0: skip)")
    ap.add_argument("--workdir", default=os.path.join(ROOT, "build", "peers"))
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "bin", "dem"))
    ap.add_argument("--dem-before", metavar="PATH",
                    help="a second gouge dem (e.g. the previous commit's build) timed in the same "
                         "interleaved repeats, as the column 'gouge@LABEL'")
    ap.add_argument("--before-label", default="before",
                    help="LABEL of the --dem-before column (default: before), e.g. a commit")
    ap.add_argument("--base", help="consolidated base tile (a gouge run file); default: made "
                                   "once in WORKDIR/pack")
    ap.add_argument("--keep", action="store_true", help="keep every run's folder")
    args = ap.parse_args()
    args.sizes = [int(s) for s in args.sizes.split(",")]
    args.procs = [int(p) for p in args.procs.split(",")]
    if args.steps < 2 or args.repeats < 1:
        ap.error("--steps must be >= 2 and --repeats >= 1")
    args.workdir = os.path.abspath(args.workdir)
    args.dem = os.path.abspath(args.dem)
    if args.before_label != "before" and not args.dem_before:
        ap.error("--before-label names the column of --dem-before, which is missing")
    if args.dem_before:
        args.dem_before = os.path.abspath(args.dem_before)
        LABEL["before"] = "gouge@" + args.before_label
    os.makedirs(args.workdir, exist_ok=True)

    codes = []
    wanted = args.codes.split(",")
    unknown = [c for c in wanted if c not in CODES]
    if unknown:
        ap.error("unknown code(s) %s: choose from %s" % (",".join(unknown), ",".join(CODES)))
    if args.dem_before:
        wanted.insert(wanted.index("gouge") + 1 if "gouge" in wanted else 0, "before")
    for c in [c for c in ("gouge", "before") + CODES[1:] if c in wanted]:
        ok, why = available(c, args)
        if ok:
            codes.append(c)
        else:
            log("skipping %s: %s" % (LABEL[c], why))
    if not codes:
        sys.exit("[peers] nothing to run")
    load = os.getloadavg()[0]
    if load > 0.5:
        log("warning: load average %.1f: the machine is not idle, and 2-process timings "
            "suffer most (spinning OpenMP and MPI waits)" % load)
    if args.sanity_steps > 0:
        if args.sanity_steps % 4 or args.sanity_steps < 4:
            ap.error("--sanity-steps must be a multiple of 4")
        sanity(args, codes)
    round_trip = [core_round_trip(args)]
    rows = benchmark(args, codes, args.sizes)
    round_trip.append(core_round_trip(args))
    print_table(rows, codes, args)
    if None not in round_trip:
        print("core-to-core round trip: %.0f ns before, %.0f ns after (~150: one core complex, "
              "~450: across)" % tuple(round_trip))
    write_csv(rows, args)


if __name__ == "__main__":
    main()
