"""Rerun recordings of a run.  The only module in slung-mj that imports rerun (its API changes between
versions; this one is written for rerun-sdk 0.41).

Contents
--------
* ``/world`` (view coordinates: right-handed, z up; MuJoCo's world: x north, y west, z up):
  ``/world/helicopter`` (Transform3D per row, with static child geometry: the helicopter the MP4 draws,
  part for part, :mod:`slung_mj.io.shapes`), ``/world/load`` (Transform3D + box or sphere), ``/world/sling``
  (a line strip per row), ``/world/hook`` (point).
* ``/plots/<topic>/<field>``: every scalar of the record as a time series (topics as in the MCAP log), angles
  and angular rates in deg and deg/s as the command line and the video give them (``units.PLOT_UNITS``), the
  rest in SI.
* All on the ``sim_time`` timeline (seconds since the run's start), sent with ``send_columns`` in blocks.
* A default blueprint: the 3D view beside the key plots (cable angles, tension, attitude, controls).

:class:`RerunSink` streams rows in blocks (to a file, a spawned viewer or a running one);
:func:`write_rrd` writes a whole trajectory at once.
"""
from __future__ import annotations

import errno
import logging
import math
import os
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..env import rrd_flush_timeout
from ..frames import ned_to_world, wxyz_to_xyzw
from ..units import plot_unit
from .errors import ViewerError
from .record import BlockSink
from .schema import SINGLE, Schema
from .shapes import axis_z, fallback_parts

TIMELINE = "sim_time"
APP_ID = "slung_mj"
KEY_PLOTS = ("/plots/sling/state/cable_angle_long", "/plots/sling/state/cable_angle_lat")

_log = logging.getLogger("slung_mj.io")


def _plot_path(topic: str, field: str) -> str:
    return f"/plots{topic}/{field}"


def blueprint() -> rrb.Blueprint:
    """3D view on the left; cable angles, tension, attitude and controls on the right."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="/world", name="helicopter + slung load"),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/plots/sling/state", name="cable angles [deg]",
                                   contents=["/plots/sling/state/cable_angle_long",
                                             "/plots/sling/state/cable_angle_lat"]),
                rrb.TimeSeriesView(origin="/plots/sling/state/tension", name="sling tension [N]"),
                rrb.TimeSeriesView(origin="/plots/helicopter/state", name="attitude [deg]",
                                   contents=["/plots/helicopter/state/phi", "/plots/helicopter/state/theta"]),
                rrb.TimeSeriesView(origin="/plots/controls/applied", name="controls [deg]"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=False,
    )


def formation_blueprint(schema: Schema) -> rrb.Blueprint:
    """A formation's: the 3D view on the left; the lines' tensions, the separation and each helicopter's
    power on the right."""
    names = schema.helicopters
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="/world", name="formation + slung load"),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/plots", name="line tensions [N]",
                                   contents=[f"/plots/{n}/line/tension" for n in names]),
                rrb.TimeSeriesView(origin="/plots/formation/separation", name="separation [m]"),
                rrb.TimeSeriesView(origin="/plots", name="main-rotor power [W]",
                                   contents=[f"/plots/{n}/rotor/power" for n in names]),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=False,
    )


def _static_scene(rec: rr.RecordingStream, scene: dict, schema: Schema = SINGLE) -> None:
    rec.log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    for name in schema.helicopters:  # one helicopter: /world/helicopter; a formation's: /world/helicopter_1, ...
        _helicopter(rec, scene.get("helicopter_parts") or fallback_parts(scene), name)
    kind = scene.get("load_kind", "none")
    size = scene.get("load_size", (2.4, 1.8, 1.8))
    if kind == "box":
        rec.log("/world/load/body", rr.Boxes3D(half_sizes=[[s / 2 for s in size]], colors=[[64, 102, 191]],
                                               fill_mode="solid"), static=True)
    elif kind == "point":
        rec.log("/world/load/body", rr.Ellipsoids3D(half_sizes=[[size[0] / 4] * 3], colors=[[64, 102, 191]],
                                                    fill_mode="solid"), static=True)


def _helicopter(rec: rr.RecordingStream, parts: list[dict], name: str = "helicopter") -> None:
    """The helicopter's parts (:func:`slung_mj.io.shapes.body_parts`, body frame FLU) as static children of
    ``/world/<name>``, one entity each (``/world/helicopter/tail_boom``, ...)."""
    for p in parts:
        kind, half, quat = p["kind"], p["half"], wxyz_to_xyzw(np.asarray(p["quat"], dtype=float))
        colour = [[int(round(255 * c)) for c in p["rgba"]]]
        if kind == "ellipsoid":
            arch = rr.Ellipsoids3D(half_sizes=[half], centers=[p["pos"]], quaternions=[quat], colors=colour,
                                   fill_mode="solid")
        elif kind == "box":
            arch = rr.Boxes3D(half_sizes=[half], centers=[p["pos"]], quaternions=[quat], colors=colour,
                              fill_mode="solid")
        elif kind == "cylinder":
            arch = rr.Cylinders3D(lengths=[2 * half[2]], radii=[half[0]], centers=[p["pos"]], quaternions=[quat],
                                  colors=colour, fill_mode="solid")
        else:  # a capsule starts at its translation and runs along its +z axis
            start = np.asarray(p["pos"]) - half[2] * axis_z(p["quat"])
            arch = rr.Capsules3D(lengths=[2 * half[2]], radii=[half[0]], translations=[start], quaternions=[quat],
                                 colors=colour)
        rec.log(f"/world/{name}/{p['name']}", arch, static=True)


def _send_block(rec: rr.RecordingStream, rows: dict[str, np.ndarray], has_load: bool, schema: Schema = SINGLE,
                qpos_at: dict[str, int] | None = None) -> None:
    t = rows["t"]
    idx = [rr.TimeColumn(TIMELINE, duration=t)]
    single = schema.kind == "single"
    for name in schema.helicopters:  # each one's CG and attitude (its free joint's quaternion in qpos)
        pre, a = ("", 0) if single else (f"{name}.", int((qpos_at or {})[name]))
        pos = ned_to_world(np.stack([rows[pre + "x"], rows[pre + "y"], rows[pre + "z"]], axis=1))
        quat = wxyz_to_xyzw(rows["qpos"][:, a + 3:a + 7])
        rec.send_columns(f"/world/{name}", indexes=idx,
                         columns=rr.Transform3D.columns(translation=pos, quaternion=quat))
        hook = ned_to_world(np.stack([rows[pre + "hook_x"], rows[pre + "hook_y"], rows[pre + "hook_z"]], axis=1))
        rec.send_columns("/world/hook" if single else f"/world/{name}_hook", indexes=idx,
                         columns=rr.Points3D.columns(positions=hook).partition([1] * len(t)))
    if has_load:
        lpos = ned_to_world(np.stack([rows["load_x"], rows["load_y"], rows["load_z"]], axis=1))
        lq = wxyz_to_xyzw(rows["load_quat"])
        rec.send_columns("/world/load", indexes=idx, columns=rr.Transform3D.columns(translation=lpos, quaternion=lq))
        legs = rows.get("leg_points", rows.get("line_points"))
        if legs is not None and legs.size:  # a bridle, a formation: each line a strip of two points
            pts = ned_to_world(legs.reshape(len(t), -1, 2, 3))
        else:  # one rope: its polyline
            pts = ned_to_world(rows["sling_points"].reshape(len(t), -1, 3))[:, None]
        n = pts.shape[1]
        rec.send_columns("/world/sling", indexes=idx,
                         columns=rr.LineStrips3D.columns(strips=list(pts.reshape(-1, pts.shape[2], 3)),
                                                         colors=[[242, 204, 51]] * (n * len(t)),
                                                         radii=[0.04] * (n * len(t))).partition([n] * len(t)))
    for topic, pairs in schema.topics.items():
        if topic == "/load/state" and not has_load:
            continue
        for field, column in pairs:
            if field == "t" or column in schema.vectors:
                continue
            factor = plot_unit(schema.columns[column][0])[1]
            values = rows[column] if factor == 1.0 else np.asarray(rows[column], dtype=float) * factor
            rec.send_columns(_plot_path(topic, field), indexes=idx, columns=rr.Scalars.columns(scalars=values))


def _series_names(rec: rr.RecordingStream, schema: Schema = SINGLE) -> None:
    for topic, pairs in schema.topics.items():
        for field, column in pairs:
            if field == "t" or column in schema.vectors:
                continue
            unit = plot_unit(schema.columns[column][0])[0]
            rec.log(_plot_path(topic, field), rr.SeriesLines(names=[f"{field} [{unit}]"]), static=True)


class RerunSink(BlockSink):
    """Streams record rows to Rerun in blocks of ``block`` rows with ``send_columns``.

    Args:
        path: write an .rrd file (new; never overwritten).
        spawn: also start a Rerun viewer and stream to it.
        connect: URL of a running viewer (e.g. ``rerun+http://127.0.0.1:9876/proxy``) to stream to.
        scene: geometry for the static 3D scene (see :func:`scene_info`).
        meta: run metadata; the scenario name becomes the recording name.
        schema: the rows' layout (:class:`~slung_mj.io.schema.Schema`): a formation's helicopters are
            ``/world/helicopter_1``, ... (their free joints' qpos addresses in the scene's ``helicopter_qpos``),
            their plots ``/plots/helicopter_1/state/x``, ...
    """

    def __init__(self, path: Path | None = None, *, spawn: bool = False, connect: str | None = None,
                 scene: dict | None = None, meta: dict | None = None, block: int | None = None,
                 schema: Schema = SINGLE):
        self.rec = rr.RecordingStream(APP_ID)
        sinks = []
        self._part = None
        if path is not None:
            path = Path(path)
            # written as NAME.part and renamed when Rerun has written everything: a run killed or a disk
            # that filled leaves no .rrd that claims to be whole (replay converts the MCAP instead)
            self._part = path.with_name(path.name + ".part")
            for p in (path, self._part):
                if p.exists():
                    raise FileExistsError(f"{p} exists: a run never overwrites a file")
            sinks.append(rr.FileSink(str(self._part)))
        if connect:
            sinks.append(rr.GrpcSink(connect))
        if spawn:
            sinks.append(rr.GrpcSink(spawn_local_viewer()))
        self._live = bool(connect or spawn)
        # how long closing waits for the SDK to write the file [s]: read (and checked) now, so that a bad
        # SLUNG_MJ_RRD_FLUSH_TIMEOUT stops the run before it starts, not when it ends
        self._file_timeout = None if self._live else rrd_flush_timeout()
        if block is None:
            # a viewer watching gets a block every 5 s at the default 50 Hz; a file only, larger and fewer
            # blocks (each send_columns call per plotted field has a fixed cost)
            block = 250 if self._live else 2000
        if sinks:
            self.rec.set_sinks(*sinks)
        self.path = path
        self._scene = scene or {}
        self._has_load = self._scene.get("load_kind", "none") != "none"
        if meta and "scenario" in meta:
            self.rec.send_recording_name(str(meta["scenario"]))
        self.schema = schema
        self.rec.send_blueprint(blueprint() if schema.kind == "single" else formation_blueprint(schema))
        _static_scene(self.rec, self._scene, schema)
        _series_names(self.rec, schema)
        self._block = block
        self._blocks: list[dict] = []  # column blocks not sent yet
        self._pending = 0
        self._closed = False

    def write_block(self, rows: list[dict], columns: dict[str, np.ndarray]) -> None:
        self._blocks.append(columns)
        self._pending += len(rows)
        if self._pending >= self._block:
            self._flush()

    def _flush(self) -> None:
        if not self._blocks:
            return
        blocks, self._blocks, self._pending = self._blocks, [], 0
        cols = blocks[0] if len(blocks) == 1 else {k: np.concatenate([b[k] for b in blocks]) for k in blocks[0]}
        _send_block(self.rec, cols, self._has_load, self.schema, self._scene.get("helicopter_qpos"))

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._flush()
            # neither a viewer that has gone (or never took data) nor a file that cannot be written (the
            # SDK's writer stops on a full disk and its flush would wait for ever) may hold the run's end
            timeout = VIEWER_FLUSH_TIMEOUT if self._live else self._file_timeout
            error = None
            try:
                self.rec.flush(timeout_sec=timeout)
            except Exception as exc:  # noqa: BLE001 - the SDK raises its own error type on the timeout
                error = exc
            if not _disconnect(self.rec, timeout) and error is None:
                error = TimeoutError(f"the Rerun SDK did not close within {timeout:g} s")
            if error is not None and self._live:
                _log.warning("Rerun: not all data delivered within %g s (%s)", timeout, error)
            if self._part is not None:
                if error is not None and not self._live:
                    raise OSError(errno.EIO, f"Rerun did not finish writing within {timeout:g} s (a full disk?); "
                                             f"the partial recording is {self._part.name}")
                os.replace(self._part, self.path)


def _disconnect(rec: rr.RecordingStream, timeout: float) -> bool:
    """Close ``rec``'s sinks, waiting at most ``timeout`` [s]: after its file writer has failed (a full disk)
    the SDK's disconnect waits for ever.  Returns False if it did not finish; the SDK's own exit handler,
    which would wait for the same writer, is then unregistered."""
    import threading

    t = threading.Thread(target=rec.disconnect, name="rerun-disconnect", daemon=True)
    t.start()
    t.join(timeout)
    if t.is_alive():
        _log.warning("Rerun: the recording did not close within %g s; left behind", timeout)
        rr.unregister_shutdown()
        return False
    return True


def write_rrd(arrays: dict[str, np.ndarray], path: Path, *, scene: dict | None = None,
              meta: dict | None = None, schema: Schema = SINGLE) -> Path:
    """Write a whole trajectory (``Record.arrays()`` layout, of ``schema``) to a new .rrd file."""
    sink = RerunSink(path, scene=scene, meta=meta, block=10**9, schema=schema)
    n = len(arrays["t"])
    has_load = bool(n) and math.isfinite(float(arrays["load_x"][0])) if "load_x" in arrays else False
    if scene is None:
        sink._has_load = has_load
    if n:
        _send_block(sink.rec, arrays, sink._has_load, schema, sink._scene.get("helicopter_qpos"))
    sink.close()
    return Path(path)


def spawn_viewer(path: Path, *, wait: float = 3.0, bind: str = "127.0.0.1") -> None:
    """Open an .rrd in the Rerun viewer (the ``rerun`` program shipped with rerun-sdk).

    The viewer's gRPC server listens on ``bind`` (an IP address; ``0.0.0.0`` or ``::`` for every interface):
    loopback by default, where the ``rerun`` program's own default is every interface, which would serve the
    recording to the whole network.  Raises ViewerError, with the viewer's own message, when there is no
    display or the viewer exits within ``wait`` seconds [s]: its failure is never lost.
    """
    import subprocess

    _require_display("; write the recording with --save FILE.rrd and open it where there is a display")
    proc, log = _start_viewer(["--bind", bind, os.path.abspath(path)])  # absolute: never read as an option
    try:
        proc.wait(timeout=wait)
    except subprocess.TimeoutExpired:
        return  # the viewer is up
    if proc.returncode != 0:
        raise _exited(proc, log)


#: how long the end of a run waits for a live viewer to take the last data [s]
VIEWER_FLUSH_TIMEOUT = 5.0


def spawn_local_viewer(port: int = 9876, timeout: float = 15.0) -> str:
    """A Rerun viewer listening on loopback only (127.0.0.1, not every interface), started unless one already
    listens on ``port``; returns its ``rerun+http`` address.  Raises ViewerError when there is no display or it
    is not up within ``timeout`` [s]."""
    import time

    url = f"rerun+http://127.0.0.1:{port}/proxy"
    try:
        check_viewer_url(url, timeout=0.5)
        return url  # a viewer is already there
    except ViewerError:
        pass
    _require_display("")
    proc, log = _start_viewer(["--bind", "127.0.0.1", "--port", str(port)], start_new_session=True)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise _exited(proc, log)
        try:
            check_viewer_url(url, timeout=0.5)
            return url
        except ViewerError:
            time.sleep(0.2)
    proc.kill()
    raise ViewerError(f"the Rerun viewer did not listen on 127.0.0.1:{port} within {timeout:g} s")


def _require_display(advice: str) -> None:
    reason = no_display()
    if reason:
        raise ViewerError(f"cannot open the Rerun viewer: {reason}{advice}")


def _start_viewer(args: list[str], **popen):
    """The ``rerun`` viewer process with ``args``, its stderr in a temporary file (a pipe nobody reads would
    fill and stop a long-lived viewer); returns (process, that file)."""
    import subprocess
    import sys
    import tempfile

    log = tempfile.TemporaryFile(mode="w+")  # noqa: SIM115 - lives as long as the viewer process
    proc = subprocess.Popen([sys.executable, "-m", "rerun", *args], stdout=subprocess.DEVNULL, stderr=log,
                            text=True, **popen)
    return proc, log


def _exited(proc, log) -> ViewerError:
    """The error of a viewer that exited, with the last line it wrote."""
    log.seek(0)
    lines = log.read().strip().splitlines()
    return ViewerError(f"the Rerun viewer exited with status {proc.returncode}: {lines[-1] if lines else ''}")


def no_display() -> str | None:
    """Why no viewer window can open here (Linux without DISPLAY or WAYLAND_DISPLAY), or None."""
    import os
    import sys

    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    return None


def check_viewer_url(url: str, timeout: float = 3.0) -> None:
    """Raise ViewerError unless a gRPC (HTTP/2) server answers at the host and port of ``url`` within
    ``timeout`` [s] (a ``rerun+http://host:port/proxy`` address).

    A TCP connection alone is not enough: a server that accepts it but never speaks gRPC stalls the Rerun SDK
    inside the run.  Over plain HTTP the check sends HTTP/2's client preface and an empty SETTINGS frame and
    waits for the server's own SETTINGS frame, which every HTTP/2 server sends first (RFC 9113, sec. 3.4).
    """
    import socket
    from urllib.parse import urlparse

    u = urlparse(url.replace("rerun+http", "http", 1).replace("rerun+https", "https", 1))
    host, port = u.hostname, u.port or (443 if u.scheme == "https" else 9876)
    if not host:
        raise ViewerError(f"--connect {url!r}: no host in the address (e.g. rerun+http://127.0.0.1:9876/proxy)")
    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            if u.scheme == "https":
                return  # TLS first: the connection is as far as a check without credentials goes
            sock.settimeout(timeout)
            # client preface, then a SETTINGS frame: length 0, type 0x4, flags 0, stream 0
            sock.sendall(b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + b"\x00\x00\x00\x04\x00\x00\x00\x00\x00")
            head = b""
            while len(head) < 9:
                chunk = sock.recv(9 - len(head))
                if not chunk:
                    break
                head += chunk
    except TimeoutError:
        raise ViewerError(f"--connect {url}: {host}:{port} accepts connections but does not answer as a Rerun "
                          f"viewer (no HTTP/2 reply within {timeout:g} s); start a viewer there (rerun) or leave "
                          "out --connect") from None
    except OSError as exc:
        raise ViewerError(f"--connect {url}: nothing listens at {host}:{port} ({exc.strerror or exc}); start a "
                          f"viewer there (rerun) or leave out --connect") from None
    if len(head) < 9 or head[3] != 0x4:
        raise ViewerError(f"--connect {url}: {host}:{port} is not a Rerun viewer (it did not answer with HTTP/2); "
                          "start a viewer there (rerun) or leave out --connect")
