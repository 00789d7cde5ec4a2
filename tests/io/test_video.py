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


def test_the_drawn_copy_casts_no_shadow_and_has_a_buffer_the_frame_s_size():
    """No shadow pass at either quality (it tripled a frame's time, put no shadow in view and washed the frame
    out); at quality fast no multisampling, while high keeps the scene's; the 1920 x 1080 buffer was allocated
    for every frame size.  The caller's model keeps all of it."""
    from slung_mj.io.video import SceneRenderer

    sim = _sim()
    samples = sim.model.vis.quality.offsamples
    assert sim.model.light_castshadow.any() and sim.model.vis.global_.offwidth == 1920 and samples > 0
    for quality in ("fast", "high"):
        r = SceneRenderer(sim.model, (96, 64), "chase", quality)
        try:
            fast = quality == "fast"
            assert not r.model.light_castshadow.any()
            assert r.model.vis.quality.offsamples == (0 if fast else samples)
            assert (r.model.vis.global_.offwidth, r.model.vis.global_.offheight) == (96, 64)
            assert r.render(sim.data.qpos.copy()).shape == (64, 96, 3)
        finally:
            r.close()
    assert sim.model.light_castshadow.any() and sim.model.vis.global_.offwidth == 1920
    assert sim.model.vis.quality.offsamples == samples


def test_a_quality_or_camera_it_does_not_know_is_refused_and_the_command_line_offers_the_same():
    import argparse

    from slung_mj.cli.options import add_video
    from slung_mj.io.video import CAMERAS, QUALITIES, VideoError, drawn_copy

    with pytest.raises(VideoError, match=r"--quality 'best': allowed fast, high"):
        drawn_copy(_sim().model, (96, 64), "best")
    p = argparse.ArgumentParser()
    add_video(p)
    choices = {a.dest: tuple(a.choices) for a in p._actions if a.choices}
    assert choices["quality"] == QUALITIES and choices["camera"] == CAMERAS


def test_the_overlay_s_text_is_pillow_s_text():
    """The glyphs copied into the frame make the strings Pillow draws itself (white on black): the same ink,
    within 3 %, and the same extent, within 2 pixels, for the overlay's characters."""
    from PIL import Image, ImageDraw

    from slung_mj.io.video import _glyphs

    g = _glyphs(20)
    for text in ("cable angle long", "+15.65 deg", "-0.22 deg", "tension 5.30 kN (x4)"):
        ours = np.zeros((g.height + 4, 400, 3), dtype=np.uint8)
        g.draw(ours, 10, 2, text)
        ref = Image.new("L", (400, g.height + 4))
        ImageDraw.Draw(ref).text((10, 2), text, fill=255, font=g.font)
        ref = np.asarray(ref)
        assert abs(int(ours[..., 0].sum()) - int(ref.sum())) <= 0.03 * ref.sum(), text
        cols = [np.flatnonzero(a.max(axis=0) > 64) for a in (ours[..., 0], ref)]
        assert abs(cols[0][0] - cols[1][0]) <= 2 and abs(cols[0][-1] - cols[1][-1]) <= 2, text
        assert abs(g.width(text) - ImageDraw.Draw(Image.new("L", (1, 1))).textlength(text, font=g.font)) <= 2


def test_a_chain_s_links_are_drawn_in_alternating_colours_a_tendon_in_one():
    """In the side camera's frame the chain's pixels are of two colours, the rope's yellow and a dark band,
    each over a good part of its length; the elastic tendon's are all one colour."""
    import mujoco

    from slung_mj.io.video import LINK_COLOURS, SceneRenderer

    shares = {}
    for sling in ("chain", "elastic"):
        sim = _sim(f"sling.kind={sling}")
        r = SceneRenderer(sim.model, (160, 240), "side")
        try:
            img = r.render(sim.data.qpos.copy()).astype(float)
            r.renderer.enable_segmentation_rendering()
            seg = r.renderer.render()
            r.renderer.disable_segmentation_rendering()
        finally:
            r.close()
        ids, types = seg[..., 0], seg[..., 1]
        if sling == "chain":
            links = [g for g in range(sim.model.ngeom) if (mujoco.mj_id2name(sim.model, mujoco.mjtObj.mjOBJ_GEOM, g)
                                                          or "").startswith("sling_")]
            mask = (types == mujoco.mjtObj.mjOBJ_GEOM) & np.isin(ids, links)
        else:
            mask = types == mujoco.mjtObj.mjOBJ_TENDON
        px = img[mask]
        assert len(px) > 40, (sling, len(px))
        dark = px.mean(axis=1) < 255 * 0.5 * (np.mean(LINK_COLOURS[0]) + np.mean(LINK_COLOURS[1]))
        shares[sling] = dark.mean()
    assert 0.25 < shares["chain"] < 0.75, shares  # two bands of colour, about half each
    assert shares["elastic"] < 0.05, shares


def test_the_overlay_gives_height_heading_airspeed_and_the_four_controls():
    from slung_mj.io.video import overlay_lines
    from slung_mj.units import KNOT

    row = {"t": 12.5, "z": -31.25, "psi": math.radians(-90.0), "airspeed": 60 * KNOT, "cable_angle_long": 0.1,
           "cable_angle_lat": -0.05, "tension": 5000.0, "theta_0": math.radians(12.0),
           "theta_1s": math.radians(-1.5), "theta_1c": math.radians(0.75), "theta_0t": math.radians(8.0)}
    left, right = (dict(pairs) for pairs in overlay_lines(row, speed=4))
    assert left["t"] == "12.50 s (x4)" and left["height"] == "31.2 m" and left["heading"] == "270.0 deg"
    assert left["airspeed"] == "60.0 kt" and left["tension"] == "5.00 kN"
    assert left["cable angle long"] == "+5.73 deg" and left["cable angle lat"] == "-2.86 deg"
    assert right == {"collective": "+12.00 deg", "long. cyclic": "-1.50 deg", "lat. cyclic": "+0.75 deg",
                     "tail rotor": "+8.00 deg"}
    # no load: no sling lines; a column a log of an earlier version lacks: "--"
    left, right = (dict(p) for p in overlay_lines({"t": 0.0, "z": -30.0, "psi": 0.0, "airspeed": 0.0,
                                                   "cable_angle_long": math.nan}))
    assert "tension" not in left and left["heading"] == "0.0 deg" and right["collective"] == "-- deg"


def test_a_task_s_overlay_gives_the_reward_the_return_and_the_distance_to_the_target():
    from slung_mj.io.video import overlay_lines

    row = {"t": 1.0, "z": -20.0, "psi": math.radians(359.97), "airspeed": 0.0, "cable_angle_long": 0.0,
           "cable_angle_lat": 0.0, "tension": 5000.0, "load_x": 3.0, "load_y": 4.0, "load_z": -2.0,
           "reward": 0.25, "return": 12.34, "target": (0.0, 0.0, -2.0)}
    left, right = (dict(p) for p in overlay_lines(row))
    assert right["reward"] == "0.250" and right["return"] == "12.3" and right["load to target"] == "5.0 m"
    assert left["heading"] == "0.0 deg"  # 359.97 deg rounds to 360.0, which is north: 0.0
    assert "reward" not in dict(overlay_lines({"t": 0.0})[1])  # a run's row: no task lines


def test_the_target_is_drawn_where_it_is():
    """The target marker: more red pixels when a target 3 m beside the load (which the chase camera looks at)
    is given than when none is."""
    from slung_mj.io.video import SceneRenderer

    sim = Simulator(override(make_config("bo105"), ["load.kind=point", "sling.length=10m"]))
    try:
        import mujoco

        mujoco.mj_forward(sim.model, sim.data)
        r = SceneRenderer(sim.model, (160, 120), "chase")
        load = frames.world_to_ned(sim.data.xpos[sim.model.body("load").id])
        plain, marked = r.render(sim.data.qpos), r.render(sim.data.qpos, target=load + (0.0, 3.0, 0.0))
        r.close()
    finally:
        sim.close()

    def red(img):
        px = img.astype(int)
        return (px[..., 0] - np.maximum(px[..., 1], px[..., 2]) > 60).mean()

    assert red(marked) > red(plain) + 0.002, (red(marked), red(plain))


def _mp4_frames(path):
    import imageio_ffmpeg

    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    return meta, sum(1 for _ in gen)


@pytest.fixture(scope="module")
def one_run(tmp_path_factory):
    from slung_mj.runs.runner import Outputs, run_scenario
    from slung_mj.runs.scenario import get

    res = run_scenario(get("hover"), duration=3.0, out=tmp_path_factory.mktemp("runs"), progress=False,
                       outputs=Outputs(rrd=False, csv=False))
    assert res.status == "ok"
    return res.folder


def test_render_takes_a_part_of_the_run_at_a_frame_rate_and_speed_with_a_progress_bar(one_run, tmp_path, capsys):
    """--start 1 --end 2.5 --fps 10 --speed 2: frames at 1, 1.2, ..., 2.4 s of sim time (8), a bar that counts
    them to the end; an end past the log's is its end."""
    from slung_mj.cli import main
    from slung_mj.io.video import frame_count

    out = tmp_path / "part.mp4"
    code = main(["render", str(one_run), "-o", str(out), "--size", "64x48", "--start", "1", "--end", "2.5",
                 "--fps", "10", "--speed", "2x", "--progress"])
    _, err = capsys.readouterr()
    assert code == 0
    meta, n = _mp4_frames(out)
    assert n == frame_count(1.0, 2.5, 10, 2.0) == 8 and abs(meta["fps"] - 10) < 1e-9
    # the progress bar counts the 8 frames (tqdm redraws at most every 0.1 s, so which counts it showed
    # before it was cleared depends on the machine's speed: the total is what is sure)
    assert "render:" in err and "/8 [" in err
    code = main(["render", str(one_run), "-o", str(tmp_path / "tail.mp4"), "--size", "64x48", "--start", "2.5",
                 "--end", "1min", "--no-progress"])
    assert code == 0 and _mp4_frames(tmp_path / "tail.mp4")[1] == frame_count(2.5, 3.0) == 16


@pytest.mark.parametrize(("args", "says"), [(["--start", "5"], "--start 5 s: after the end of the log"),
                                            (["--start", "2", "--end", "1"], "--end 1.0"),
                                            (["--fps", "0"], "--fps 0"), (["--speed", "1e9"], "--speed")])
def test_render_refuses_a_part_or_rate_it_cannot_draw(one_run, tmp_path, capsys, args, says):
    from slung_mj.cli import main

    out = tmp_path / "bad.mp4"
    code = main(["render", str(one_run), "-o", str(out), "--size", "64x48", "--no-progress", *args])
    _, err = capsys.readouterr()
    assert code == 2 and says in err, err
    assert not out.exists()


def test_check_gl_reads_the_backend_mujoco_loaded():
    """MUJOCO_GL set after mujoco was imported does not change the backend mujoco loaded: check_gl says so
    (it read the variable, and let a frame be drawn on GLFW without a display)."""
    import subprocess
    import sys

    code = ("import os, mujoco\nos.environ['MUJOCO_GL'] = 'egl'\nfrom slung_mj.io.video import check_gl\n"
            "try:\n    check_gl()\nexcept ValueError as exc:\n    print(exc)\n")
    env = {k: v for k, v in __import__("os").environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60).stdout
    assert "imported with the glfw OpenGL backend, before MUJOCO_GL=egl was set" in out, out
