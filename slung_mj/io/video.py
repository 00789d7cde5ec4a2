"""Offscreen MP4 rendering of a run or a log (H.264, yuv420p, 30 fps), with a text overlay.

MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` when ``mujoco`` is first imported: the command
line sets it (``osmesa`` by default, ``egl`` when asked) before importing anything that imports
mujoco; :func:`check_gl` says what to do if that came too late.

The renderer replays recorded ``qpos`` (no re-simulation): frames fall on exact multiples of
1/fps, each interpolated between the two recorded rows around it with ``mj_differentiatePos`` and
``mj_integratePos`` (exact for free, ball and slide joints).  The camera is a free camera aimed at the
midpoint of helicopter and load, far enough to keep both in view; presets ``chase`` (behind the tail and
above the helicopter, looking along its heading), ``side`` (from the helicopter's left, port side) and
``ground`` (a fixed observer on the ground, 45 m south and 45 m east of the start).  The overlay (Pillow)
shows, bottom left, the time, height, heading and airspeed, the cable angles and the tension, and bottom right
the four controls.  A time-lapse (``speed`` > 1) or slow motion (< 1) and a part of the run (``start``,
``end``) take their frames at ``start + k speed / fps`` of sim time.

The drawn copy of the model differs from the simulated one in how it looks only: no shadow pass (the sun's
shadow map fell nowhere in view, took two thirds of each frame's time and washed the frame out, the ground
near white); at the default quality ``fast`` no multisampling either (about 40 % of the rest in software
OpenGL), with x264's ``veryfast`` preset, while ``high`` keeps the scene's 4x multisampling and uses x264's
``medium``.  An offscreen buffer the size of the frame, a rope drawn thick enough to see, and a chain sling's
links in alternating colours (a solid rope is a tendon; bands are links).  The overlay's text is copied from
glyphs Pillow draws once.
"""
from __future__ import annotations

import functools
import math
import os
from pathlib import Path

import numpy as np

from ..frames import ned_to_world
from .record import SinkBase

CAMERAS = ("chase", "side", "ground")
#: the drawing qualities (``--quality``): the first is the default
QUALITIES = ("fast", "high")
#: x264's preset at each quality: ``veryfast`` encodes a 720p frame in half ``medium``'s time, about 20 % larger
X264_PRESETS = {"fast": "veryfast", "high": "medium"}
MAX_SIZE = (1920, 1080)
FPS = 30
#: the frame rates and speeds a video may have (frames per second of video; sim seconds per video second)
FPS_RANGE = (1, 120)
SPEED_RANGE = (0.01, 10000.0)
#: the chain links' colours, alternating from the hook (RGB 0..1): the rope's yellow and a dark band
LINK_COLOURS = ((0.95, 0.8, 0.2), (0.12, 0.12, 0.14))


class VideoError(ValueError):
    """Bad video settings (the message names the option)."""


def check_gl() -> None:
    """Raise (naming MUJOCO_GL) unless mujoco can render offscreen: MUJOCO_GL set before mujoco was imported,
    to a backend (osmesa, egl, ...), not to one that turns rendering off."""
    import sys

    from ..env import mujoco_gl

    mujoco_gl(render=True)
    mj = sys.modules.get("mujoco")
    if mj is None:  # mujoco will load the backend MUJOCO_GL names, which mujoco_gl has checked
        return
    # the backend mujoco loaded when it was imported (it reads MUJOCO_GL then, and only then)
    loaded = getattr(getattr(mj, "GLContext", None), "__module__", "mujoco.none").rpartition(".")[2]
    wanted = os.environ.get("MUJOCO_GL", "").strip().lower()
    # glx, wgl and cgl are the platforms' names for what mujoco loads as its glfw context
    if not wanted or loaded != {"glx": "glfw", "wgl": "glfw", "cgl": "glfw"}.get(wanted, wanted):
        raise VideoError(f"mujoco was imported with the {loaded} OpenGL backend"
                         + (f", before MUJOCO_GL={wanted} was set" if wanted else " (MUJOCO_GL was not set)")
                         + "; set MUJOCO_GL=osmesa (or egl) in the environment before mujoco is imported to "
                           "render offscreen")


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


def check_timing(*, fps: int = FPS, speed: float = 1.0, start: float = 0.0, end: float | None = None) -> None:
    """Raise VideoError (naming the option) unless ``fps`` is a whole number of frames per second in
    :data:`FPS_RANGE`, ``speed`` (sim seconds per video second) is in :data:`SPEED_RANGE`, and ``start`` and
    ``end`` [s of sim time] are finite, ``start`` >= 0 and ``end`` > ``start``."""
    if isinstance(fps, bool) or not isinstance(fps, (int, np.integer)) or not FPS_RANGE[0] <= fps <= FPS_RANGE[1]:
        raise VideoError(f"--fps {fps!r}: a whole number of frames per second, {FPS_RANGE[0]}..{FPS_RANGE[1]}")
    if not (isinstance(speed, (int, float)) and SPEED_RANGE[0] <= speed <= SPEED_RANGE[1]):
        raise VideoError(f"--speed {speed!r}: sim seconds per video second, {SPEED_RANGE[0]:g}..{SPEED_RANGE[1]:g} "
                         "(4: a 4x time-lapse, 0.5: half speed)")
    if not (isinstance(start, (int, float)) and math.isfinite(start) and start >= 0):
        raise VideoError(f"--start {start!r}: a sim time >= 0 s")
    if end is not None and not (isinstance(end, (int, float)) and math.isfinite(end) and end > start):
        raise VideoError(f"--end {end!r}: a sim time after --start ({start:g} s)")


def frame_count(start: float, end: float, fps: int = FPS, speed: float = 1.0) -> int:
    """How many frames a video of sim time ``start``..``end`` [s] has: one at ``start`` and one every
    ``speed / fps`` s of sim time up to ``end`` (the tolerance keeps a frame that lands on ``end``)."""
    return int(math.floor((end - start) * fps / speed + 1e-6)) + 1 if end >= start else 0


def _camera(mujoco, preset: str, heli_w, load_w, heading: float, first_target, extent: float = 0.0):
    """The free camera of ``preset``, aimed at the midpoint of helicopter and load (world positions [m],
    MuJoCo world frame: x north, y west, z up), far enough back to frame them, or ``extent`` [m] (a formation's
    largest distance between its bodies) where that is more.

    ``heading`` [rad] is the helicopter's nose direction in the world frame, counter-clockwise from north seen
    from above (``atan2`` of its body x axis' y and x), which is the convention of MuJoCo's camera azimuth:
    the camera looks along azimuth ``a`` and sits ``distance`` back from its target, against that direction.
    So ``chase`` looks along the nose (azimuth = heading) and sits behind the tail; ``side`` looks towards
    starboard (heading - 90 deg) and sits to port, the helicopter's left."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    mid = 0.5 * (heli_w + load_w) if load_w is not None else heli_w
    span = max(float(np.linalg.norm(heli_w - load_w)) if load_w is not None else 0.0, extent)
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


def _num(row: dict, name: str) -> float:
    """``row[name]`` as a float, NaN when the row has no such column (a log of an earlier version)."""
    v = row.get(name, math.nan)
    return float(v) if v is not None else math.nan


def _fmt(value: float, spec: str, unit: str) -> str:
    """``value`` formatted, with its unit, or ``--`` where it is not finite (no load, no record)."""
    return f"{value:{spec}} {unit}" if math.isfinite(value) else f"-- {unit}"


def overlay_lines(row: dict, speed: float = 1.0) -> tuple[list[tuple[str, str]], list[tuple[str, str]]]:
    """The overlay's text as (label, value) pairs, (bottom left, bottom right), for a record row (SI, earth
    NED, Euler 3-2-1).

    Left: sim time (and the time-lapse factor), height above the ground (``-z``: the ground plane is at the
    NED origin's height), heading (``psi``, 0..360 deg from north, clockwise), true airspeed [kt]; with a
    load, the cable angles [deg] and the sling tension [kN].  Right: the four controls applied [deg]; in a task's
    episode, where the row carries them, the step's ``reward``, the ``return`` so far and the load's distance
    to its ``target`` (earth NED [m], drawn in the scene by :meth:`SceneRenderer.render`)."""
    from ..units import kt

    psi = _num(row, "psi")
    left = [("t", _fmt(_num(row, "t"), ".2f", "s") + (f" (x{speed:g})" if speed != 1 else "")),
            ("height", _fmt(-_num(row, "z"), ".1f", "m")),
            # rounded first, then wrapped: 359.97 deg reads 0.0, not 360.0
            ("heading", _fmt(round(math.degrees(psi), 1) % 360.0 if math.isfinite(psi) else psi, ".1f", "deg")),
            ("airspeed", _fmt(kt(_num(row, "airspeed")), ".1f", "kt"))]
    if math.isfinite(_num(row, "cable_angle_long")):
        left += [("cable angle long", _fmt(math.degrees(_num(row, "cable_angle_long")), "+.2f", "deg")),
                 ("cable angle lat", _fmt(math.degrees(_num(row, "cable_angle_lat")), "+.2f", "deg")),
                 ("tension", _fmt(_num(row, "tension") / 1000.0, ".2f", "kN"))]
    right = [(label, _fmt(math.degrees(_num(row, name)), "+.2f", "deg"))
             for label, name in (("collective", "theta_0"), ("long. cyclic", "theta_1s"),
                                 ("lat. cyclic", "theta_1c"), ("tail rotor", "theta_0t"))]
    # a task's episode (the row carries them): the step's reward, the return so far, the load's distance
    # from its target
    right += [(label, f"{_num(row, name):{spec}}") for label, name, spec in (("reward", "reward", ".3f"),
                                                                            ("return", "return", ".1f"))
              if name in row]
    if row.get("target") is not None and math.isfinite(_num(row, "load_x")):
        miss = np.asarray(row["target"], dtype=float) - (_num(row, "load_x"), _num(row, "load_y"), _num(row, "load_z"))
        right.append(("load to target", _fmt(float(np.linalg.norm(miss)), ".1f", "m")))
    return left, right


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        return ImageFont.load_default()


class _Glyphs:
    """The overlay's font at one size as white-on-black masks, one per character, drawn by Pillow once and
    then copied into each frame: laying out the overlay's 20-odd strings with Pillow on every frame cost 9 ms,
    as much as a 640 x 480 frame's render.  A string is its characters at their advances (Pillow's
    ``getlength`` of each character: no kerning, which the default font barely has)."""

    def __init__(self, size: int):
        from PIL import Image, ImageDraw

        self.font, self._image, self._draw = _font(size), Image, ImageDraw
        ascent, descent = self.font.getmetrics()
        self.height = ascent + descent
        self.pad = max(2, size // 3)  # room for a glyph's overhang (a negative left bearing)
        self._cache: dict[str, tuple[np.ndarray, float]] = {}

    def glyph(self, ch: str) -> tuple[np.ndarray, float]:
        """``ch``'s mask (uint8, (height, width), drawn ``pad`` pixels in) and its advance [pixels]."""
        if ch not in self._cache:
            advance = float(self.font.getlength(ch))
            im = self._image.new("L", (int(math.ceil(advance)) + 2 * self.pad, self.height))
            self._draw.Draw(im).text((self.pad, 0), ch, fill=255, font=self.font)
            self._cache[ch] = (np.asarray(im), advance)
        return self._cache[ch]

    def width(self, text: str) -> float:
        """The advance of ``text`` [pixels]."""
        return sum(self.glyph(ch)[1] for ch in text)

    def draw(self, img: np.ndarray, x: float, y: int, text: str) -> None:
        """``text`` in white on ``img`` (RGB, in place), its left edge at ``x`` and its top at ``y``: each glyph
        lightens the pixels under it (on the overlay's black box, exactly Pillow's white text)."""
        h, w = img.shape[:2]
        for ch in text:
            mask, advance = self.glyph(ch)
            x0, y0 = int(round(x)) - self.pad, y
            gx, gy = max(0, -x0), max(0, -y0)
            x1, y1 = min(w, x0 + mask.shape[1]), min(h, y0 + mask.shape[0])
            if x1 > x0 + gx and y1 > y0 + gy:
                region = img[y0 + gy:y1, x0 + gx:x1]
                np.maximum(region, mask[gy:y1 - y0, gx:x1 - x0, None], out=region)
            x += advance


@functools.lru_cache(maxsize=8)
def _glyphs(size: int) -> _Glyphs:
    return _Glyphs(size)


def _overlay(img: np.ndarray, row: dict, speed: float = 1.0) -> np.ndarray:
    """``img`` with the overlay's two text boxes drawn in its bottom corners (:func:`overlay_lines`), labels
    left-aligned and values right-aligned: the cameras keep the helicopter in the upper half and the load
    near the centre.  Drawn in place (a read-only ``img`` is copied first)."""
    img = img if img.flags.writeable else img.copy()
    h, w = img.shape[:2]
    size = max(10, h // 36)
    glyphs = _glyphs(size)
    pad, step = size // 2, size + 3
    for pairs, right in zip(overlay_lines(row, speed), (False, True), strict=True):
        label_w = max(glyphs.width(label) for label, _ in pairs)
        value_w = max(glyphs.width(value) for _, value in pairs)
        box_w = int(label_w + value_w) + 3 * pad
        box_h = step * len(pairs) + pad
        x0 = max(w - box_w - 1, 0) if right else 0
        img[max(h - box_h, 0):, x0:x0 + box_w + 1] = 0
        for i, (label, value) in enumerate(pairs):
            y = h - box_h + pad // 2 + i * step
            glyphs.draw(img, x0 + pad, y, label)
            glyphs.draw(img, x0 + box_w - pad - glyphs.width(value), y, value)
    return img


def check_quality(quality: str) -> None:
    """Raise VideoError unless ``quality`` is one of :data:`QUALITIES`."""
    if quality not in QUALITIES:
        raise VideoError(f"--quality {quality!r}: allowed {', '.join(QUALITIES)}")


def drawn_copy(model, size: tuple[int, int], quality: str = QUALITIES[0]):
    """A copy of MjModel ``model`` as the videos draw it; nothing that the physics reads changes.

    * No light casts a shadow: the scene's sun did, at two thirds of each frame's time (OSMesa), and its
      shadow map, spread over the whole scene, put no shadow anywhere in the cameras' views, while its pass
      brightened the whole frame (mean pixel 219 against 133: the ground's checker near white).
    * At quality ``fast``, no multisampling (``offsamples`` 0; 720p frames in 37 ms instead of 62 on
      llvmpipe); ``high`` keeps the scene's.
    * The offscreen buffer is ``size`` (width, height) [pixels]: the scene's is 1920 x 1080 for every video.
    * The rope is drawn at least 0.1 m wide (a 16 mm rope is under a pixel wide at 30 m), a chain's links
      at least 0.06 m in radius and in alternating colours (:data:`LINK_COLOURS`), hook first, so that a
      chain does not look like a tendon; each keeps its transparency.
    """
    import copy
    import re

    import mujoco

    check_quality(quality)
    model = copy.copy(model)
    model.light_castshadow[:] = 0
    if quality == "fast":
        model.vis.quality.offsamples = 0
    model.vis.global_.offwidth, model.vis.global_.offheight = size
    model.tendon_width[:] = np.maximum(model.tendon_width, 0.1)
    for g in range(model.ngeom):
        link = re.fullmatch(r"sling_(\d+)", mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "")
        if link is None:
            continue
        model.geom_size[g, 0] = max(model.geom_size[g, 0], 0.06)
        mat = model.geom_matid[g]
        alpha = model.mat_rgba[mat, 3] if mat >= 0 else model.geom_rgba[g, 3]
        model.geom_matid[g] = -1  # the geom's own colour, not the rope material's
        model.geom_rgba[g] = (*LINK_COLOURS[int(link.group(1)) % 2], alpha)
    return model


#: the target marker of a task's video: its radius [m] and colour
TARGET_RADIUS = 0.6
TARGET_RGBA = (0.9, 0.15, 0.1, 0.55)


class SceneRenderer:
    """Offscreen frames of the model posed at a ``qpos``, from a camera preset (the MP4 writer's and the task
    suite's ``Physics.render``).

    Args:
        model: the MjModel (a copy is drawn, see :func:`drawn_copy`; the caller's is not touched).
        size: (width, height) [pixels], up to 1920 x 1080; the offscreen buffer is made this size.
        camera: ``chase``, ``side`` or ``ground``.
        quality: ``fast`` or ``high`` (see :func:`drawn_copy`).
    """

    def __init__(self, model, size=(1280, 720), camera: str = "chase", quality: str = QUALITIES[0]):
        check_gl()
        import mujoco

        if camera not in CAMERAS:
            raise VideoError(f"--camera {camera!r}: allowed {', '.join(CAMERAS)}")
        w, h = (int(v) for v in size)
        if not (1 <= w <= MAX_SIZE[0] and 1 <= h <= MAX_SIZE[1]):
            raise VideoError(f"--size {w}x{h}: width and height 1..{MAX_SIZE[0]} x 1..{MAX_SIZE[1]}")
        self.mujoco = mujoco
        model = drawn_copy(model, (w, h), quality)
        self.model = model
        self.data = mujoco.MjData(model)
        self.renderer = mujoco.Renderer(model, height=h, width=w)
        self._option = mujoco.MjvOption()
        # the collision group (3) holds the skids; MuJoCo draws groups 0-2 by default
        self._option.geomgroup[3] = 1
        self.camera = camera
        self._target0 = None
        # the helicopter, or every helicopter of a formation (``helicopter_1/helicopter``, ...): the camera aims
        # between their middle and the load
        self._hids = [b for b in range(model.nbody)
                      if model.body(b).name == "helicopter" or model.body(b).name.endswith("/helicopter")]
        self._hid = self._hids[0]
        # the load: ``load``, or ``load/load`` where a spreader bar is a load of the rig too
        self._lid = next((model.body(n).id for n in ("load", "load/load") if _has_body(model, n)), -1)

    def scene(self, qpos) -> None:
        """Pose the model at ``qpos`` and update the renderer's scene from the camera preset."""
        mj = self.mujoco
        d = self.data
        d.qpos[:] = qpos
        # mj_fwdPosition, not mj_kinematics: the tendon paths (the rigid and elastic slings) are computed
        # there, and without them the rope is not drawn
        mj.mj_fwdPosition(self.model, d)
        heli = d.xpos[self._hids].mean(axis=0) if len(self._hids) > 1 else d.xpos[self._hid].copy()
        load = d.xpos[self._lid].copy() if self._lid >= 0 else None
        if self._target0 is None:
            self._target0 = heli.copy()
        xm = d.xmat[self._hid]
        heading = math.atan2(xm[3], xm[0])
        extent = 0.0
        if len(self._hids) > 1:  # a formation: every helicopter and the load in the frame
            pts = d.xpos[self._hids + ([self._lid] if self._lid >= 0 else [])]
            extent = float(np.max(np.linalg.norm(pts[:, None] - pts[None], axis=2)))
        self.renderer.update_scene(d, camera=_camera(mj, self.camera, heli, load, heading, self._target0, extent),
                                   scene_option=self._option)

    def render(self, qpos, target=None) -> np.ndarray:
        """The frame at ``qpos``: RGB, uint8, shape (height, width, 3); ``target`` (earth NED [m], optional) is
        drawn as a translucent red sphere of :data:`TARGET_RADIUS` with a post down to the ground."""
        self.scene(qpos)
        if target is not None:
            self._mark(ned_to_world(np.asarray(target, dtype=float)))
        return self.renderer.render()

    def _mark(self, pos) -> None:
        """Add the target's marker to the renderer's scene (after the model's own geoms; the scene has room)."""
        mj, scn = self.mujoco, self.renderer.scene
        for kind, size, at in ((mj.mjtGeom.mjGEOM_SPHERE, [TARGET_RADIUS, 0, 0], pos),
                               (mj.mjtGeom.mjGEOM_CYLINDER, [0.05, pos[2] / 2, 0], [pos[0], pos[1], pos[2] / 2])):
            if scn.ngeom >= scn.maxgeom or size[1] < 0:
                return
            mj.mjv_initGeom(scn.geoms[scn.ngeom], kind, np.asarray(size, dtype=float), np.asarray(at, dtype=float),
                            np.eye(3).ravel(), np.asarray(TARGET_RGBA, dtype=np.float32))
            scn.ngeom += 1

    def close(self) -> None:
        self.renderer.close()


class VideoWriter(SinkBase):
    """Renders rows of a run into an MP4 as they come (the ``run --mp4`` sink) or from a whole log.

    Args:
        model: the run's MjModel (rebuilt from the configuration when rendering a log).
        path: new .mp4 file.
        size: (width, height), even, up to 1920 x 1080.
        camera: ``chase``, ``side`` or ``ground``.
        quality: ``fast`` (the default: no multisampling, x264 ``veryfast``) or ``high`` (4x, ``medium``).
        fps: frames per second of video.
        speed: sim seconds per video second (4: a 4x time-lapse).
        start, end: the sim times [s] of the first frame and the latest one (None: as long as rows come).
        progress: a progress bar on stderr (tqdm), when ``end`` or ``total_time`` says how many frames come.
        total_time: the sim time [s] the rows are expected to reach (a run's duration), for the bar.
    """

    def __init__(self, model, path: Path, *, size=(1280, 720), camera: str = "chase", quality: str = QUALITIES[0],
                 fps: int = FPS, speed: float = 1.0, start: float = 0.0, end: float | None = None,
                 progress: bool = False, total_time: float | None = None):
        import imageio_ffmpeg

        check_timing(fps=fps, speed=speed, start=start, end=end)
        self.frames_source = SceneRenderer(model, size, camera, quality)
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
        self.fps, self.speed, self.start = int(fps), float(speed), float(start)
        self.end = math.inf if end is None else float(end)
        self.frames = 0
        self._next = self.start  # the sim time of the next frame [s]
        self._prev = None
        self._gen = imageio_ffmpeg.write_frames(str(self.path), (w, h), fps=self.fps, codec="libx264",
                                                pix_fmt_out="yuv420p", quality=7, macro_block_size=2,
                                                output_params=["-preset", X264_PRESETS[quality]])
        self._gen.send(None)
        self._bar = None
        last = self.end if end is not None else total_time
        if progress and last:
            try:
                from tqdm import tqdm

                self._bar = tqdm(total=frame_count(self.start, last, self.fps, self.speed), unit="frame",
                                 desc="render", leave=False)
            except ImportError:
                pass
        self._closed = False

    def write(self, row: dict) -> None:
        """Add every frame whose time falls between the previous row and this one (and not after ``end``)."""
        prev = self._prev
        self._prev = row
        if prev is None:
            if self._next - 1e-9 <= row["t"] <= self.end + 1e-9:
                self._frame(row, row["qpos"])
            return
        t0, t1 = prev["t"], row["t"]
        while self._next <= min(t1, self.end) + 1e-9:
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
        img = _overlay(self.frames_source.render(qpos, row.get("target")), row, self.speed)
        self._gen.send(np.ascontiguousarray(img))
        self.frames += 1
        # from the frame count, not by adding: no drift over a long video
        self._next = self.start + self.frames * self.speed / self.fps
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


def render_arrays(model, arrays: dict, path: Path, *, start: float = 0.0, end: float | None = None,
                  **kwargs) -> int:
    """Render a recorded trajectory (``Record.arrays()`` layout), sim times ``start``..``end`` [s] (default
    the whole of it); ``kwargs`` as :class:`VideoWriter`'s.  Returns the number of frames."""
    names = [k for k in arrays if k != "qpos" and np.ndim(arrays[k]) == 1]
    t = np.asarray(arrays["t"], dtype=float)
    last = float(t[-1]) if len(t) else 0.0
    check_timing(start=start, end=end)  # before the comparisons with the log, which need numbers
    if not len(t):
        raise VideoError("no recorded rows to render")
    if start > last:
        raise VideoError(f"--start {start:g} s: after the end of the log ({last:g} s)")
    end = last if end is None else min(float(end), last)
    vw = VideoWriter(model, path, start=start, end=end, total_time=last, **kwargs)
    # the rows from the last one at or before start to the first one at or after end: the frames between
    # them are interpolated, and the rows outside are never read
    first = max(int(np.searchsorted(t, start, side="right")) - 1, 0)
    stop = min(int(np.searchsorted(t, end, side="left")) + 1, len(t))
    try:
        for i in range(first, stop):
            row = {k: float(arrays[k][i]) for k in names}
            row["qpos"] = arrays["qpos"][i]
            vw.write(row)
    finally:
        vw.close()
    return vw.frames
