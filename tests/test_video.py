"""The MP4 renderer's cameras, frames and overlay (a few small frames: OSMesa is slow)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from slung_mj import Simulator, frames, make_config, override


def _sim(*assignments, euler=(0.0, 0.0, 0.0), position=(0.0, 0.0, -30.0)):
    sim = Simulator(override(make_config("bo105"), ["load.kind=point", *assignments]), altitude=30.0)
    sim.set_state(position=position, euler=euler)
    return sim


def _eye_frd(renderer, sim) -> np.ndarray:
    """Where the camera of ``renderer``'s last scene is, relative to the helicopter's CG, in body axes FRD [m]."""
    scn = renderer.renderer.scene
    eye_w = 0.5 * (np.array(scn.camera[0].pos) + np.array(scn.camera[1].pos))  # the two eyes: mono, the same
    rel_e = frames.world_to_ned(eye_w - sim.data.xpos[sim.hid])
    return frames.mj_xmat_to_dcm(sim.data.xmat[sim.hid]).T @ rel_e


@pytest.mark.parametrize("euler_deg", [(0, 0, 0), (0, 0, 90), (0, 0, -135), (10, -8, 30)])
def test_each_camera_sits_where_its_name_says_in_the_helicopter_s_frame(euler_deg):
    """chase: behind the tail (body -x), above the helicopter (body -z), on its centre line; side: to port
    (body -y, the helicopter's left), abeam; whatever the heading (north, east, south-west) and with some
    bank and pitch.  ground: a fixed spot 1.8 m above the ground that stays put when the helicopter moves."""
    from slung_mj.io.video import SceneRenderer

    euler = tuple(math.radians(a) for a in euler_deg)
    sim = _sim(euler=euler)
    for camera in ("chase", "side"):
        r = SceneRenderer(sim.model, (64, 48), camera)
        try:
            r.scene(sim.data.qpos.copy())
            x, y, z = _eye_frd(r, sim)
            above = r.renderer.scene.camera[0].pos[2] - sim.data.xpos[sim.hid][2]  # world z up [m]
        finally:
            r.close()
        dist = math.sqrt(x * x + y * y + z * z)
        assert dist > 15.0, (camera, x, y, z)
        if camera == "chase":
            # behind by most of the distance, above (in the body frame and by the ground's vertical), and
            # within a few degrees of the centre line (the bank and pitch of the last case tilt the body frame
            # against the camera, which follows the heading only)
            assert x < -0.8 * dist and z < -0.5 and above > 2.0 and abs(y) < 0.25 * dist, (x, y, z, above)
        else:
            assert y < -0.8 * dist and abs(x) < 0.25 * dist, (x, y, z)


def test_the_ground_camera_stays_on_the_ground_where_the_run_started():
    from slung_mj.io.video import SceneRenderer

    sim = _sim()
    r = SceneRenderer(sim.model, (64, 48), "ground")
    try:
        r.scene(sim.data.qpos.copy())
        eye0 = 0.5 * (np.array(r.renderer.scene.camera[0].pos) + np.array(r.renderer.scene.camera[1].pos))
        q = sim.data.qpos.copy()
        q[0] += 40.0  # 40 m north
        q[2] += 5.0
        r.scene(q)
        eye1 = 0.5 * (np.array(r.renderer.scene.camera[0].pos) + np.array(r.renderer.scene.camera[1].pos))
    finally:
        r.close()
    # world frame: x north, y west, z up; 45 m south and 45 m east of the start, 1.8 m up
    np.testing.assert_allclose(eye0, [-45.0, -45.0, 1.8], atol=1e-6)
    np.testing.assert_allclose(eye1, eye0, atol=1e-6)
