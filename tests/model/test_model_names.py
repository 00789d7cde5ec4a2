"""The model's names: every MJCF element is named (the dm_control convention), the names module and the
MJCF files agree, and the named accessors address the right coordinates."""
from __future__ import annotations

import mujoco
import numpy as np
import pytest

from slung_mj import Simulator, make_config, override
from slung_mj.model import names
from slung_mj.model.build import MJCF_DIR

_OBJECTS = {
    "body": (mujoco.mjtObj.mjOBJ_BODY, "nbody"), "joint": (mujoco.mjtObj.mjOBJ_JOINT, "njnt"),
    "geom": (mujoco.mjtObj.mjOBJ_GEOM, "ngeom"), "site": (mujoco.mjtObj.mjOBJ_SITE, "nsite"),
    "camera": (mujoco.mjtObj.mjOBJ_CAMERA, "ncam"), "light": (mujoco.mjtObj.mjOBJ_LIGHT, "nlight"),
    "material": (mujoco.mjtObj.mjOBJ_MATERIAL, "nmat"), "texture": (mujoco.mjtObj.mjOBJ_TEXTURE, "ntex"),
    "tendon": (mujoco.mjtObj.mjOBJ_TENDON, "ntendon"), "actuator": (mujoco.mjtObj.mjOBJ_ACTUATOR, "nu"),
    "sensor": (mujoco.mjtObj.mjOBJ_SENSOR, "nsensor"), "key": (mujoco.mjtObj.mjOBJ_KEY, "nkey"),
}
COMBOS = [("elastic", "point"), ("rigid", "point"), ("rigid", "box"), ("chain", "point"), ("chain", "box"),
          ("elastic", "none")]


@pytest.mark.parametrize(("sling", "load"), COMBOS)
@pytest.mark.parametrize("mount", ["free", "translating"])
def test_every_element_is_named(sling, load, mount):
    sim = Simulator(override(make_config("bo105"), [f"sling.kind={sling}", f"load.kind={load}"]), mount=mount)
    m = sim.model
    unnamed = []
    for kind, (obj, count) in _OBJECTS.items():
        for i in range(getattr(m, count)):
            if kind == "body" and i == 0:
                continue  # the world body
            if not mujoco.mj_id2name(m, obj, i):
                unnamed.append(f"{kind} {i}")
    assert not unnamed, f"unnamed elements: {unnamed}"


def test_names_match_the_mjcf():
    """The names module's helicopter names are those of mjcf/helicopter.xml, actuators in ctrl order."""
    callback = mujoco.get_mjcb_control()  # the compiler's own mj_forward must not meet slung-mj's callback
    mujoco.set_mjcb_control(None)
    try:
        m = mujoco.MjModel.from_xml_path(str(MJCF_DIR / "scene.xml"))
    finally:
        mujoco.set_mjcb_control(callback)
    for site in (names.HOOK, names.CG, names.IMU, names.MAIN_HUB, names.TAIL_HUB):
        assert m.site(site).id >= 0
    assert m.body(names.HELICOPTER).id == 1
    assert m.geom(names.GROUND).id >= 0
    assert {m.geom(i).name for i in range(m.ngeom)} - {names.GROUND} == set(names.HELICOPTER_GEOMS)
    assert m.material(names.MATERIAL_ROPE).id >= 0 and m.material(names.MATERIAL_LOAD).id >= 0
    actuators = tuple(m.actuator(i).name for i in range(m.nu))
    assert actuators == names.HELICOPTER_ACTUATORS
    assert len(names.HELICOPTER_ACTUATORS) == names.CTRL_HELICOPTER.stop
    for sensor in (names.SENSOR_ACCELEROMETER, names.SENSOR_GYRO):
        assert m.sensor(sensor).id >= 0


def test_named_accessors():
    """named.qpos/qvel address each joint's and body's coordinates in MuJoCo's layout."""
    cfg = override(make_config("bo105"), ["sling.kind=elastic", "load.kind=point"])
    sim = Simulator(cfg)
    m = sim.model
    load_x = m.joint(names.LOAD_SLIDE.format(axis="x"))
    assert sim.named.qpos.index(names.LOAD) == slice(load_x.qposadr[0], load_x.qposadr[0] + 3)
    assert sim.named.qpos.index(names.HELICOPTER) == slice(0, 7)
    assert sim.named.qvel.index(names.HELICOPTER) == slice(0, 6)
    sim.named.qvel[names.LOAD_SLIDE.format(axis="z")] = 1.5
    assert sim.data.qvel[load_x.dofadr[0] + 2] == 1.5
    np.testing.assert_array_equal(sim.named.qpos[names.LOAD], sim.data.qpos[load_x.qposadr[0]:load_x.qposadr[0] + 3])
    with pytest.raises(KeyError, match="no such joint or body"):
        sim.named.qpos["rotor"]


def test_hover_keyframe_is_a_hover():
    """The model's 'hover' keyframe: the load hanging still under the hook at the hover trim's controls."""
    cfg = override(make_config("bo105"), ["sling.kind=elastic", "load.kind=point"])
    sim = Simulator(cfg)
    key = sim.model.key(names.KEY_HOVER)
    mujoco.mj_resetDataKeyframe(sim.model, sim.data, key.id)
    sim.forward()
    fs = sim.flight_state()
    assert abs(fs.euler[0]) < 0.1 and abs(fs.euler[1]) < 0.1
    ss = sim.sling_state()
    assert abs(ss.cable_angle_long) < 1e-6 and abs(ss.cable_angle_lat) < 1e-6
