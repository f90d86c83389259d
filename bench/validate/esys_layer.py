# ESyS-Particle side of the constant-load cross-check (bench/validate/README.md). Run by
# bench/validate/validate.py as
#   mpirun -np W+1 esysparticle bench/validate/esys_layer.py      (W workers + the master rank)
# with VALIDATE_ESYS_CONFIG naming a JSON file: the particle file of a consolidated gouge layer
# (id x y z radius group, all five groups), its bonds, the two outer HCP sheets, the constants,
# the drive and the sampling.
#
# The layer in ESyS-Particle's own idioms: both blocks bonded (NRotBondPrms), unbonded block pairs
# elastic (NRotElasticPrms, the bonded pairs excluded), gouge contacts RotFrictionPrms, Z walls
# NRotElasticWallPrms. The substrate's outer sheet is non-dynamic. The driver's outer sheet is
# bonded to a wall (NRotBondedWallPrms: a 3D spring pi r K from each particle to the wall) that
# moves in X (moveWallBy each step: phases of speed V, cosine ramps between them) and is placed
# each step by applyForceToWall, ESyS's quasi-static servo: the wall moves until the springs carry
# the target normal force.
#
# Conventions (config keys, both optional): "scaling" true gives every pair, bond and wall
# ESyS's own radius scaling (pair K (ri + rj) / 4, wall pi r K), false (default) the literal
# constants; "mass" "r3" gives ESyS's default mass r^3, "density" (default) (4/3) pi r^3.
#
# Tags: gouge 1 + 4 bin; block particles 2^20 + kind + 4 bin (kind 2 substrate, 3 driver), plus
# 2^21 for an outer sheet. bin is a radius bin for the literal wall stiffness (one bin when
# scaled). ESyS sorts a pair's tags by value before it matches a tagged group, so block tags sort
# above every gouge tag.
import json
import math
import os

from esys.lsm import (LsmMpi, NRotBondedWallPrms, NRotBondPrms, NRotElasticPrms,
                      NRotElasticWallPrms, RotFrictionPrms, InteractionScalarFieldSaverPrms,
                      TaggedParticleScalarFieldSaverPrms)
from esys.lsm.geometry import SimpleSphere, TaggedIdConnection
from esys.lsm.util import BoundingBox, Vec3

GOUGE, KIND = 1, 3
BLOCK_BIT, OUTER_BIT = 1 << 20, 1 << 21
BIN_MASK = BLOCK_BIT - 4  # bits 2..19: the radius bin
KIND_OF = {"gouge": 1, "substrate_hcp": 2, "substrate_roughness": 2, "driver_hcp": 3,
           "driver_roughness": 3}

cfg = json.load(open(os.environ["VALIDATE_ESYS_CONFIG"]))
lx, lz, dt, steps = cfg["lx"], cfg["lz"], cfg["dt"], cfg["steps"]
scaling = bool(cfg.get("scaling", False))
mass_rule = cfg.get("mass", "density")
assert mass_rule in ("density", "r3"), mass_rule
bins, rlo, rhi = (1 if scaling else cfg["wall_bins"]), cfg["rmin"], cfg["rmax"]
assert 4 * bins <= BLOCK_BIT

rows = []
for line in open(cfg["particles"]):
    if line.strip() and not line.startswith("#"):
        t = line.split()
        rows.append((int(t[0]), float(t[1]), float(t[2]), float(t[3]), float(t[4]), t[5]))
outer = {"substrate": set(cfg["substrate_outer"]), "driver": set(cfg["driver_outer"])}
ys = [r[2] for r in rows]
rmax = max(r[4] for r in rows)


def radius_bin(r):
    return min(bins - 1, max(0, int((r - rlo) / (rhi - rlo) * bins)))


def tag_of(pid, r, group):
    kind = KIND_OF[group]
    if kind == GOUGE:
        return GOUGE + 4 * radius_bin(r)
    is_outer = pid in outer["substrate"] or pid in outer["driver"]
    return BLOCK_BIT + kind + 4 * radius_bin(r) + (OUTER_BIT if is_outer else 0)


sim = LsmMpi(numWorkerProcesses=cfg["workers"], mpiDimList=[cfg["workers"], 1, 1])
sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.0 * rmax + 2.0 * cfg["skin"],
                        verletDist=cfg["skin"])
sim.setNumTimeSteps(steps)
sim.setTimeStepSize(dt)
sim.setSpatialDomain(BoundingBox(Vec3(0.0, min(ys) - 4.0 * rmax, -1.0),
                                 Vec3(lx, max(ys) + 4.0 * rmax, lz + 1.0)),
                     circDimList=[True, False, False])

spheres, tags = [], {}
for pid, x, y, z, r, group in rows:
    tag = tag_of(pid, r, group)
    tags[pid] = tag
    spheres.append(SimpleSphere(centre=Vec3(x % lx, y, z), radius=r, id=pid, tag=tag,
                                mass=r ** 3 if mass_rule == "r3" else 4.0 / 3.0 * math.pi * r ** 3))
sim.createParticles(spheres)
sim.createConnections([TaggedIdConnection(i, j, 0) for i, j in cfg["bonds"]])
sim.createInteractionGroup(NRotBondPrms(name="bonds", normalK=cfg["k_bond"], breakDistance=1e9,
                                        tag=0, scaling=scaling))

kn, ks = cfg["kn"], cfg["ks"]
SUB, DRV = BLOCK_BIT + 2, BLOCK_BIT + 3
friction = [("gg", GOUGE, GOUGE, cfg["mu_gouge"]), ("gs", GOUGE, SUB, cfg["mu_block"]),
            ("gd", GOUGE, DRV, cfg["mu_block"])]
for name, a, b, mu in friction:
    sim.createInteractionGroupTagged(
        RotFrictionPrms(name=name, normalK=kn, dynamicMu=mu, staticMu=mu, shearK=ks,
                        scaling=scaling), a, KIND, b, KIND)
for name, a in (("ss", SUB), ("dd", DRV)):  # unbonded block pairs: elastic repulsion
    sim.createInteractionGroupTagged(NRotElasticPrms(name=name, normalK=cfg["k_block"],
                                                     scaling=scaling), a, KIND, a, KIND)
    sim.createExclusion("bonds", name)

# ESyS scales a wall contact by pi r: one group per radius bin gives the literal K within half a
# bin, for every particle (the Z walls hold blocks and gouge alike). Scaled: one group, ESyS's
# own pi r K.
sim.createWall(name="zlo", posn=Vec3(0.0, 0.0, 0.0), normal=Vec3(0.0, 0.0, 1.0))
sim.createWall(name="zhi", posn=Vec3(0.0, 0.0, lz), normal=Vec3(0.0, 0.0, -1.0))
for b in range(bins):
    r_bin = rlo + (b + 0.5) * (rhi - rlo) / bins
    for wall in ("zlo", "zhi"):
        sim.createInteractionGroupTagged(
            NRotElasticWallPrms(name="%s%d" % (wall, b), wallName=wall,
                                normalK=cfg["k_wall"] / (1.0 if scaling else math.pi * r_bin)),
            4 * b, BIN_MASK)

# The driving wall cuts through the driver's outer sheet (ESyS bonds the tagged particles that
# touch its plane); its springs are pi r k_drive_bond each.
hcp_tag = {}
for pid, x, y, z, r, group in rows:
    if pid in outer["substrate"] or pid in outer["driver"]:
        hcp_tag["substrate" if pid in outer["substrate"] else "driver"] = tags[pid]
assert len({tags[p] for p in outer["driver"]}) == 1 and len({tags[p] for p in
                                                             outer["substrate"]}) == 1
y_drive = sum(r[2] for r in rows if r[0] in outer["driver"]) / len(outer["driver"])
sim.createWall(name="drive", posn=Vec3(0.0, y_drive, 0.0), normal=Vec3(0.0, -1.0, 0.0))
sim.createInteractionGroup(NRotBondedWallPrms(name="drive_bonds", wallName="drive",
                                              normalK=cfg["k_drive_bond"],
                                              particleTag=hcp_tag["driver"]))

sim.setParticleNonDynamic(hcp_tag["substrate"])
for tag in sorted({t for t in tags.values() if t & BLOCK_BIT}):
    sim.setParticleNonRotational(tag)

every = cfg["sample_every"]
sim.createFieldSaver(TaggedParticleScalarFieldSaverPrms(
    fieldName="e_kin", fileName=os.path.join(cfg["out_dir"], "ke_gouge.dat"), fileFormat="SUM",
    tag=GOUGE, mask=KIND, beginTimeStep=every, endTimeStep=steps, timeStepIncr=every))
for name, _, _, _ in friction:
    for field in ("slipping", "sticking"):
        sim.createFieldSaver(InteractionScalarFieldSaverPrms(
            interactionName=name, fieldName=field,
            fileName=os.path.join(cfg["out_dir"], "%s_%s.dat" % (field, name)), fileFormat="SUM",
            beginTimeStep=every, endTimeStep=steps, timeStepIncr=every))

load, ramp = cfg["normal_force"], cfg["ramp_time"]
# Steps between two placements of the wall (default 1: every step, so the springs carry exactly
# the load; measured to cost no visible time at 2k particles).
servo_every = cfg.get("servo_every", 1)
phases = [(p["v"], p["steps"]) for p in cfg["phases"]]  # each ramps from 0 to its V
assert sum(n for _, n in phases) == steps


def speed_at(step):
    """Drive speed at a step: gouge's cosine ramp from each phase start, from the previous phase's
    speed to this one's (gouge's drive patch restarts from 0; an abrupt change here would set the
    spring-held outer sheet oscillating, undamped)."""
    start, before = 0, 0.0
    for v, n in phases:
        if step <= start + n:
            s = (step - start) * dt
            if s >= ramp:
                return v
            return before + 0.5 * (v - before) * (1.0 - math.cos(math.pi * s / ramp))
        start, before = start + n, v
    return phases[-1][0]


wall = []  # step, wall force x y z, wall position x y
for step in range(1, steps + 1):
    sim.moveWallBy("drive", Vec3(speed_at(step) * dt, 0.0, 0.0))
    if step % servo_every == 1 or servo_every == 1:
        sim.applyForceToWall("drive_bonds", Vec3(0.0, -load, 0.0))
    sim.runTimeStep()
    if step % every == 0:
        f = sim.getWallForce("drive")
        p = sim.getWallPosition("drive")
        wall.append([step, f[0], f[1], f[2], p[0], p[1]])
with open(os.path.join(cfg["out_dir"], "wall.json"), "w") as out:
    json.dump({"columns": ["step", "fx", "fy", "fz", "x", "y"], "rows": wall,
               "particles": sim.getNumParticles()}, out)
sim.exit()
