"""A load resting on the ground works through contact: set down with a slack sling, then a pick-up.

The helicopter translates (attitude held) on a stiff height servo that lowers it until the load
lands, holds, and climbs until the sling is taut and the load lifts off.  Checks: while resting, the
ground carries the load's weight (statics, 2 %) and the sling is slack; after the pick-up the load is
airborne and hangs on the sling; no MuJoCo warning at any time.
"""
from __future__ import annotations

import mujoco
import numpy as np
import pytest

from slung_mj.model import names
from slung_mj.units import G0
from tests.helpers import fixed_hook_sim

G = G0  # standard gravity, the configuration's default


def _profile(t):
    """Hook height change [m] and its rate: down 3 m in 3 s, hold to 7 s, up 6 m in 4 s, hold."""
    if t < 3.0:
        return -t, -1.0
    if t < 7.0:
        return -3.0, 0.0
    if t < 11.0:
        return -3.0 + 1.5 * (t - 7.0), 1.5
    return 3.0, 0.0


def _ground_force_on_load(sim):
    m, d = sim.model, sim.data
    gid = m.geom("load").id
    ground = m.geom("ground").id
    total = 0.0
    f = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        if {c.geom1, c.geom2} == {gid, ground}:
            mujoco.mj_contactForce(m, d, i, f)
            total += f[0]  # normal force
    return total


@pytest.mark.parametrize("sling,load", [("rigid", "point"), ("elastic", "point"), ("elastic", "box"),
                                        ("rigid", "box"), ("chain", "point"), ("chain", "box")])
def test_set_down_and_pick_up(sling, load):
    extra = ["sling.axial_stiffness=1e6", "sling.mass_per_length=0.5"] if sling == "chain" else []
    extra.append("sling.damping_ratio=0.4")  # the snap load on the pick-up rings down within the test
    sim = fixed_hook_sim(f"sling.kind={sling}", "sling.length=8", f"load.kind={load}", "load.mass=600",
                         "load.swivel=false", *extra, mount="translating")
    cfg = sim.config
    m_h = cfg.airframe.mass
    d = sim.data
    # start with the load's lowest point 1 m above the ground
    low = (cfg.load.size[2] / 2 if load == "box" else cfg.load.size[0] / 4)
    lift = d.xpos[sim.load_bid][2] - low - 1.0
    # the translating mount's slides, world x y z: a real pick-up is never exactly overhead, 0.3 m to one side
    sim.named.qpos[names.HELICOPTER] = (0.0, 0.3, -lift)
    sim.set_state(position=(0.0, -0.3, -(40.0 - lift)))
    z0 = float(d.xpos[sim.hid][2])
    dt = sim.timestep
    rest, airborne = [], []
    for _ in range(int(round(15.0 / dt))):
        t = sim.time
        dz, vz = _profile(t)
        e, ed = z0 + dz - d.xpos[sim.hid][2], vz - sim.named.qvel[names.HELICOPTER][2]
        fz = m_h * G + sim.sling_tension() + m_h * (16.0 * e + 8.0 * ed)
        sim.applied_wrench = (0.0, 0.0, -fz, 0.0, 0.0, 0.0)
        sim.step(1)
        if 5.5 < t < 6.5:
            rest.append((_ground_force_on_load(sim), sim.sling_tension(), d.xpos[sim.load_bid][2]))
        if t > 14.0:
            airborne.append((sim.sling_tension(), d.xpos[sim.load_bid][2] - low))
    assert sum(int(d.warning[i].number) for i in range(len(d.warning))) == 0
    rest = np.array(rest)
    airborne = np.array(airborne)
    weight = cfg.load.mass * G
    assert abs(np.mean(rest[:, 0]) / weight - 1) < 0.02, np.mean(rest[:, 0])
    sling_weight = sim.sling.mass * G
    assert np.max(rest[:, 1]) <= sling_weight + 1e-6 * weight  # slack: at most the chain's own weight
    assert np.min(airborne[:, 1]) > 1.0  # lifted clear of the ground
    assert abs(np.mean(airborne[:, 0]) / (weight + sling_weight) - 1) < 0.05
