"""Offscreen MP4 rendering of a run or a log (H.264, yuv420p, 30 fps), with a text overlay.

MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` when ``mujoco`` is first imported: the command
line sets it (``osmesa`` by default, ``egl`` when asked) before importing anything that imports
mujoco; :func:`check_gl` says what to do if that came too late.

The renderer replays recorded ``qpos`` (no re-simulation): frames fall on exact multiples of
1/fps, each interpolated between the two recorded rows around it with ``mj_differentiatePos`` and
``mj_integratePos`` (exact for free, ball and slide joints).  The camera is a free camera aimed at the
midpoint of helicopter and load, far enough to keep both in view; presets ``chase`` (behind the tail and
above the helicopter, looking along its heading), ``side`` (from the helicopter's left, port side) and
``ground`` (a fixed observer on the ground, 45 m south and 45 m east of the start).  The overlay (Pillow) shows
time, airspeed, cable angles and tension.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from .record import SinkBase

CAMERAS = ("chase", "side", "ground")
MAX_SIZE = (1920, 1080)
FPS = 30


class VideoError(ValueError):
    """Bad video settings (the message names the option)."""


def check_gl() -> None:
    """Raise (naming MUJOCO_GL) unless mujoco can render offscreen: MUJOCO_GL set before mujoco was imported,
    to a backend (osmesa, egl, ...), not to one that turns rendering off."""
    import sys

    from ..env import mujoco_gl

    mujoco_gl(render=True)
    if "mujoco" in sys.modules and not os.environ.get("MUJOCO_GL"):
        raise VideoError("MUJOCO_GL was not set before mujoco was imported; set MUJOCO_GL=osmesa (or egl) "
                         "in the environment to render offscreen")


def parse_size(text: str) -> tuple[int, int]:
    """``"1280x720"`` -> (1280, 720); even sizes up to 1920 x 1080 (H.264 yuv420p needs even sizes)."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise VideoError(f"--size {text!r}: expected WIDTHxHEIGHT, e.g. 1280x720") from None
    if not (16 <= w <= MAX_SIZE[0] and 16 <= h <= MAX_SIZE[1]) or w % 2 or h % 2:
        raise VideoError(f"--size {text!r}: width and height must be even, 16..{MAX_SIZE[0]} x 16..{MAX_SIZE[1]}")
    return w, h


#: the free cameras' elevations [deg] (negative: looking down): the chase camera looks down enough to sit
#: above the helicopter with a load hanging below it, the side camera nearly level
CHASE_ELEVATION = -25.0
SIDE_ELEVATION = -5.0


def _camera(mujoco, preset: str, heli_w, load_w, heading: float, first_target):
    """The free camera of ``preset``, aimed at the midpoint of helicopter and load (world positions [m],
    MuJoCo world frame: x north, y west, z up).

    ``heading`` [rad] is the helicopter's nose direction in the world frame, counter-clockwise from north seen
    from above (``atan2`` of its body x axis' y and x), which is the convention of MuJoCo's camera azimuth:
    the camera looks along azimuth ``a`` and sits ``distance`` back from its target, against that direction.
    So ``chase`` looks along the nose (azimuth = heading) and sits behind the tail; ``side`` looks towards
    starboard (heading - 90 deg) and sits to port, the helicopter's left."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    mid = 0.5 * (heli_w + load_w) if load_w is not None else heli_w
    span = float(np.linalg.norm(heli_w - load_w)) if load_w is not None else 0.0
    dist = max(20.0, 1.3 * span + 10.0)
    if preset == "chase":
        cam.lookat[:] = mid
        cam.distance = dist
        cam.azimuth = math.degrees(heading)
        cam.elevation = CHASE_ELEVATION
    elif preset == "side":
        cam.lookat[:] = mid
        cam.distance = dist
        cam.azimuth = math.degrees(heading) - 90.0
        cam.elevation = SIDE_ELEVATION
    else:  # ground observer: fixed spot on the ground, 45 m south and 45 m east of the start, eye 1.8 m high
        eye = np.array([first_target[0] - 45.0, first_target[1] - 45.0, 1.8])
        d = mid - eye
        cam.lookat[:] = mid
        cam.distance = float(np.linalg.norm(d))
        cam.azimuth = math.degrees(math.atan2(d[1], d[0]))
        cam.elevation = math.degrees(math.asin(d[2] / cam.distance))
    return cam


def _overlay(img: np.ndarray, row: dict) -> np.ndarray:
    from PIL import Image, ImageDraw, ImageFont

    from ..units import kt

    h = img.shape[0]
    pil = Image.fromarray(img)
    draw = ImageDraw.Draw(pil)
    size = max(12, h // 32)
    try:
        font = ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        font = ImageFont.load_default()
    lines = [f"t = {row['t']:6.2f} s", f"airspeed {kt(row['airspeed']):5.1f} kt"]
    if math.isfinite(row["cable_angle_long"]):
        lines += [f"cable angle long {math.degrees(row['cable_angle_long']):+6.2f} deg",
                  f"cable angle lat  {math.degrees(row['cable_angle_lat']):+6.2f} deg",
                  f"tension {row['tension'] / 1000.0:6.2f} kN"]
    pad = size // 2
    box_h = (size + 4) * len(lines) + pad
    # bottom left: the cameras keep the helicopter in the upper half and the load near the centre
    y0 = h - box_h
    draw.rectangle([0, y0, int(size * 16), h], fill=(0, 0, 0))
    for i, line in enumerate(lines):
        draw.text((pad, y0 + pad // 2 + i * (size + 4)), line, fill=(255, 255, 255), font=font)
    return np.asarray(pil)


class SceneRenderer:
    """Offscreen frames of the model posed at a ``qpos``, from a camera preset (the MP4 writer's and the task
    suite's ``Physics.render``).

    Args:
        model: the MjModel (a copy is drawn, with a rope thick enough to see; the caller's is not touched).
        size: (width, height), up to the model's offscreen buffer.
        camera: ``chase``, ``side`` or ``ground``.
    """

    def __init__(self, model, size=(1280, 720), camera: str = "chase"):
        check_gl()
        import copy

        import mujoco

        if camera not in CAMERAS:
            raise VideoError(f"--camera {camera!r}: allowed {', '.join(CAMERAS)}")
        w, h = size
        if w > model.vis.global_.offwidth or h > model.vis.global_.offheight:
            raise VideoError(f"--size {w}x{h}: above the model's offscreen buffer "
                             f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}")
        self.mujoco = mujoco
        # a copy, drawn with a thicker rope (a 16 mm rope is under a pixel wide at 30 m)
        model = copy.copy(model)
        model.tendon_width[:] = np.maximum(model.tendon_width, 0.1)
        for g in range(model.ngeom):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
            if name.startswith("sling_"):
                model.geom_size[g, 0] = max(model.geom_size[g, 0], 0.06)
        self.model = model
        self.data = mujoco.MjData(model)
        self.renderer = mujoco.Renderer(model, height=h, width=w)
        self._option = mujoco.MjvOption()
        # the collision group (3) holds the skids; MuJoCo draws groups 0-2 by default
        self._option.geomgroup[3] = 1
        self.camera = camera
        self._target0 = None
        self._hid = model.body("helicopter").id
        self._lid = model.body("load").id if _has_body(model, "load") else -1

    def scene(self, qpos) -> None:
        """Pose the model at ``qpos`` and update the renderer's scene from the camera preset."""
        mj = self.mujoco
        d = self.data
        d.qpos[:] = qpos
        # mj_fwdPosition, not mj_kinematics: the tendon paths (the rigid and elastic slings) are computed
        # there, and without them the rope is not drawn
        mj.mj_fwdPosition(self.model, d)
        heli = d.xpos[self._hid].copy()
        load = d.xpos[self._lid].copy() if self._lid >= 0 else None
        if self._target0 is None:
            self._target0 = heli.copy()
        xm = d.xmat[self._hid]
        heading = math.atan2(xm[3], xm[0])
        self.renderer.update_scene(d, camera=_camera(mj, self.camera, heli, load, heading, self._target0),
                                   scene_option=self._option)

    def render(self, qpos) -> np.ndarray:
        """The frame at ``qpos``: RGB, uint8, shape (height, width, 3)."""
        self.scene(qpos)
        return self.renderer.render()

    def close(self) -> None:
        self.renderer.close()


class VideoWriter(SinkBase):
    """Renders rows of a run into an MP4 as they come (the ``run --mp4`` sink) or from a whole log.

    Args:
        model: the run's MjModel (rebuilt from the configuration when rendering a log).
        path: new .mp4 file.
        size: (width, height), even, up to 1920 x 1080.
        camera: ``chase``, ``side`` or ``ground``.
    """

    def __init__(self, model, path: Path, *, size=(1280, 720), camera: str = "chase", fps: int = FPS,
                 progress: bool = False, total_time: float | None = None):
        import imageio_ffmpeg

        self.frames_source = SceneRenderer(model, size, camera)
        self.model = self.frames_source.model
        self.path = Path(path)
        # claim the name first (exclusive create): ffmpeg then writes into our own new file
        try:
            with open(self.path, "xb"):
                pass
        except BaseException:
            self.frames_source.close()
            raise
        w, h = size
        self.fps = fps
        self.frames = 0
        self._next = 0.0
        self._prev = None
        self._gen = imageio_ffmpeg.write_frames(str(self.path), (w, h), fps=fps, codec="libx264",
                                                pix_fmt_out="yuv420p", quality=7, macro_block_size=2)
        self._gen.send(None)
        self._bar = None
        if progress and total_time:
            try:
                from tqdm import tqdm

                self._bar = tqdm(total=int(total_time * fps) + 1, unit="frame", desc="render", leave=False)
            except ImportError:
                pass
        self._closed = False

    def write(self, row: dict) -> None:
        """Add every frame whose time falls between the previous row and this one."""
        prev = self._prev
        self._prev = row
        if prev is None:
            if row["t"] >= self._next - 1e-9:
                self._frame(row, row["qpos"])
            return
        t0, t1 = prev["t"], row["t"]
        while self._next <= t1 + 1e-9:
            a = 0.0 if t1 <= t0 else (self._next - t0) / (t1 - t0)
            self._frame(row if a > 0.5 else prev, self._interp(prev["qpos"], row["qpos"], min(max(a, 0.0), 1.0)))

    def _interp(self, q0, q1, a):
        mj = self.frames_source.mujoco
        v = np.zeros(self.model.nv)
        mj.mj_differentiatePos(self.model, v, 1.0, np.asarray(q0, float), np.asarray(q1, float))
        q = np.array(q0, dtype=float)
        mj.mj_integratePos(self.model, q, v, a)
        return q

    def scene(self, qpos) -> None:
        """Pose the model at ``qpos`` and update the renderer's scene from the camera preset."""
        self.frames_source.scene(qpos)

    @property
    def renderer(self):
        """The ``mujoco.Renderer`` drawing the frames."""
        return self.frames_source.renderer

    def _frame(self, row, qpos) -> None:
        img = _overlay(self.frames_source.render(qpos), row)
        self._gen.send(np.ascontiguousarray(img))
        self.frames += 1
        self._next = self.frames / self.fps
        if self._bar is not None:
            self._bar.update(1)

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._gen.close()
            self.frames_source.close()
            if self._bar is not None:
                self._bar.close()


def _has_body(model, name: str) -> bool:
    try:
        model.body(name)
        return True
    except KeyError:
        return False


def render_arrays(model, arrays: dict, path: Path, **kwargs) -> int:
    """Render a whole recorded trajectory (``Record.arrays()`` layout); returns the number of frames."""
    names = [k for k in arrays if k != "qpos" and np.ndim(arrays[k]) == 1]
    vw = VideoWriter(model, path, total_time=float(arrays["t"][-1]) if len(arrays["t"]) else 0.0, **kwargs)
    try:
        for i in range(len(arrays["t"])):
            row = {k: float(arrays[k][i]) for k in names}
            row["qpos"] = arrays["qpos"][i]
            vw.write(row)
    finally:
        vw.close()
    return vw.frames
