# ESyS-Particle side of the peer benchmark (bench/peers/README.md). Run by bench/peers/peers.py as
#   mpirun -np W+1 esysparticle bench/peers/esys_shear.py      (W workers + the master rank)
# with PEERS_ESYS_CONFIG naming a JSON file written by peers.py (or bench/validate/validate.py):
# the particle file, box, contact constants, step count, the steps at which to save observables,
# where to write the result. Optional keys (bench/validate): "scaling" (ESyS's radius scaling of
# the pair stiffnesses, its own default; false when absent), "mass" ("density": (4/3) pi r^3, the
# default; "r3": ESyS's default for particles made without a mass), "ke_raw_steps" (steps at
# which every gouge particle's kinetic energy is saved, one line per step).
#
# Tags: 1 + 4 * bin for gouge particles (bin = radius bin for the wall stiffness), 2 + 2^20 for
# the fixed bottom layer, 3 + 2^20 for the moving top layer; the kind is tag & 3. ESyS sorts the
# two tags of a pair by value before it matches them against a tagged group's (tag1, tag2), so
# the layer tags must sort above every gouge tag.
import json
import math
import os
import time

from esys.lsm import (LsmMpi, NRotElasticPrms, NRotElasticWallPrms, RotFrictionPrms,
                      InteractionScalarFieldSaverPrms, TaggedParticleScalarFieldSaverPrms,
                      TaggedParticleVectorFieldSaverPrms)
from esys.lsm.geometry import SimpleSphere
from esys.lsm.util import BoundingBox, Vec3

GOUGE, KIND = 1, 3
LAYER_BIT = 1 << 20
BOTTOM, TOP = 2 + LAYER_BIT, 3 + LAYER_BIT

cfg = json.load(open(os.environ["PEERS_ESYS_CONFIG"]))
out_dir = cfg["out_dir"]
lx, lz, dt, steps = cfg["lx"], cfg["lz"], cfg["dt"], cfg["steps"]
bins, rlo, rhi = cfg["wall_bins"], cfg["gouge_rmin"], cfg["gouge_rmax"]
assert 1 + 4 * (bins - 1) < LAYER_BIT

rows = []
with open(cfg["particles"]) as f:
    for line in f:
        if not line.strip() or line.startswith("#"):
            continue
        t = line.split()
        rows.append((int(t[0]), float(t[1]), float(t[2]), float(t[3]), float(t[4]), t[5]))
ys = [r[2] for r in rows]
rmax = max(r[4] for r in rows)

sim = LsmMpi(numWorkerProcesses=cfg["workers"], mpiDimList=[cfg["workers"], 1, 1])
sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.0 * rmax + 2.0 * cfg["skin"],
                        verletDist=cfg["skin"])
sim.setNumTimeSteps(steps)
sim.setTimeStepSize(dt)
sim.setSpatialDomain(BoundingBox(Vec3(0.0, min(ys) - 2.0 * rmax, -1.0),
                                 Vec3(lx, max(ys) + 2.0 * rmax, lz + 1.0)),
                     circDimList=[True, False, False])


def radius_bin(r):
    return min(bins - 1, max(0, int((r - rlo) / (rhi - rlo) * bins)))


# The moving top layer: ESyS's moveTaggedParticlesBy forces a full neighbour-table rebuild on
# every call (about 20 times the cost of a step here), so the top layer is instead a dynamic,
# non-rotating set with its mass multiplied by HEAVY and the velocity V: over a run of 1e4 steps
# the contact forces change its velocity by less than 1e-6 V, so it moves as a kinematic layer.
HEAVY = 1e12
scaling = bool(cfg.get("scaling", False))
kind_of = {"gouge": GOUGE, "substrate_roughness": BOTTOM, "driver_roughness": TOP}
spheres = []
for pid, x, y, z, r, group in rows:
    kind = kind_of[group]
    volume = r ** 3 if cfg.get("mass", "density") == "r3" else 4.0 / 3.0 * math.pi * r ** 3
    mass = volume * (HEAVY if kind == TOP else 1.0)
    tag = GOUGE + 4 * radius_bin(r) if kind == GOUGE else kind
    spheres.append(SimpleSphere(centre=Vec3(x % lx, y, z), radius=r, id=pid, tag=tag, mass=mass))
sim.createParticles(spheres)  # one bulk transfer: createParticle costs a broadcast per particle

kn, ks, k_block = cfg["kn"], cfg["ks"], cfg["k_block"]
friction = [("gg", GOUGE, GOUGE, cfg["mu_gouge"]), ("gb", GOUGE, BOTTOM, cfg["mu_block"]),
            ("gt", GOUGE, TOP, cfg["mu_block"])]
for name, a, b, mu in friction:
    sim.createInteractionGroupTagged(
        RotFrictionPrms(name=name, normalK=kn, dynamicMu=mu, staticMu=mu, shearK=ks,
                        scaling=scaling), a, KIND, b, KIND)
elastic = [("bb", BOTTOM, BOTTOM), ("tt", TOP, TOP), ("bt", BOTTOM, TOP)]
for name, a, b in elastic:
    sim.createInteractionGroupTagged(NRotElasticPrms(name=name, normalK=k_block, scaling=scaling),
                                     a, KIND, b, KIND)

# ESyS scales a wall contact's stiffness by pi * r (always, in 3D): one wall group per radius bin
# with normalK = K / (pi * r_bin) gives every gouge particle the literal K within half a bin.
# With "scaling" the wall keeps ESyS's own pi r K, as a script using its defaults gets.
sim.createWall(name="zlo", posn=Vec3(0.0, 0.0, 0.0), normal=Vec3(0.0, 0.0, 1.0))
sim.createWall(name="zhi", posn=Vec3(0.0, 0.0, lz), normal=Vec3(0.0, 0.0, -1.0))
for b in range(bins):
    r_bin = rlo + (b + 0.5) * (rhi - rlo) / bins
    for wall in ("zlo", "zhi"):
        prms = NRotElasticWallPrms(name="%s%d" % (wall, b), wallName=wall,
                                   normalK=cfg["k_wall"] / (1.0 if scaling else math.pi * r_bin))
        sim.createInteractionGroupTagged(prms, GOUGE + 4 * b, LAYER_BIT - 1)

sim.setParticleNonDynamic(BOTTOM)  # fixed: ESyS does not integrate it
for tag in (BOTTOM, TOP):
    sim.setParticleNonRotational(tag)
sim.setTaggedParticleVelocity(TOP, Vec3(cfg["v_top"], 0.0, 0.0))

# Observables, saved by ESyS's own field savers at the requested steps (SUM over particles or
# interactions); nothing else is written.
fields = {}


def saver_range(steps_list):
    """Evenly spaced save steps as ESyS wants them."""
    incr = steps_list[1] - steps_list[0] if len(steps_list) > 1 else 1
    return dict(beginTimeStep=min(steps_list), endTimeStep=max(steps_list), timeStepIncr=incr)


def path(name):
    fields[name] = os.path.join(out_dir, name + ".dat")
    return fields[name]


sim.createFieldSaver(TaggedParticleVectorFieldSaverPrms(
    fieldName="force", fileName=path("force_top"), fileFormat="SUM", tag=TOP, mask=KIND,
    **saver_range(cfg["force_steps"])))
sim.createFieldSaver(TaggedParticleScalarFieldSaverPrms(
    fieldName="e_kin", fileName=path("ke_gouge"), fileFormat="SUM", tag=GOUGE, mask=KIND,
    **saver_range(cfg["velocity_steps"])))
for name, _, _, _ in friction:  # touching pairs with a gouge particle; slipping, sticking
    for field in ("count", "slipping", "sticking"):
        sim.createFieldSaver(InteractionScalarFieldSaverPrms(
            interactionName=name, fieldName=field, fileName=path("%s_%s" % (field, name)),
            fileFormat="SUM", **saver_range(cfg["force_steps"])))
if cfg.get("ke_raw_steps"):
    sim.createFieldSaver(TaggedParticleScalarFieldSaverPrms(
        fieldName="e_kin", fileName=path("ke_raw"), fileFormat="RAW_SERIES", tag=GOUGE,
        mask=KIND, **saver_range(cfg["ke_raw_steps"])))

sim.runTimeStep()  # step 1 includes ESyS's first full neighbour search: not timed
start = time.perf_counter()
for _ in range(steps - 1):
    sim.runTimeStep()
seconds = time.perf_counter() - start
particles = sim.getNumParticles()
with open(os.path.join(out_dir, "result.json"), "w") as f:
    json.dump({"seconds": seconds, "timed_steps": steps - 1, "particles": particles,
               "fields": fields}, f)
sim.exit()
