"""MCAP logs: schema-described JSON channels for every record field, plus Foxglove 3D messages.

Layout
------
* One JSON channel per topic of :data:`slung_mj.io.schema.TOPICS` (``/helicopter/state``, ``/load/state``,
  ``/sling/state``, ``/controls/pilot``, ``/controls/autopilot``, ``/controls/applied``, ``/rotor/main``,
  ``/rotor/tail``, ``/hook/reaction``, ``/wind``, ``/mujoco/qpos``), each with a JSON Schema (encoding
  ``jsonschema``) that lists its fields with units.  NaN is written as ``null``.
* ``/tf``: ``foxglove.FrameTransform`` (protobuf, from ``foxglove-schemas-protobuf``), world ->
  helicopter and world -> load.  ``/scene``: ``foxglove.SceneUpdate`` with the helicopter, sling and load.
  Frame ``world`` is MuJoCo's: x north, y west, z up (as Foxglove expects, z up).
* Metadata ``slung_mj``: the full configuration, package and dependency versions, seed, time epoch.
* Log and publish time: sim time in nanoseconds since the start of the run (t = 0 at the trimmed start;
  the epoch is the run's start, not 1970).  The wall-clock start is in the metadata.

Crash safety: messages go into zstd chunks of about 256 KiB, each flushed to the OS as soon as it
is complete, so a killed process leaves every completed chunk readable (:func:`read_mcap` reads such a
file); ``close()`` (also on Ctrl-C) writes the summary and footer.
"""
from __future__ import annotations

import json
import logging
import math
import struct
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from mcap.exceptions import EndOfFile, InvalidMagic
from mcap.reader import StreamReader
from mcap.writer import CompressionType, Writer
from mcap_protobuf.schema import build_file_descriptor_set

from .. import __version__
from ..config import ConfigError
from ..frames import ned_to_world
from .record import SinkBase
from .schema import COLUMNS, TOPICS, VECTORS

CHUNK_SIZE = 256 * 1024


def _schema(topic: str) -> dict:
    props = {}
    for name in TOPICS[topic]:
        if name in VECTORS:
            unit, doc = VECTORS[name]
            props[name] = {"type": "array", "items": {"type": ["number", "null"]}, "description": f"{doc} [{unit}]"}
        else:
            unit, doc = COLUMNS[name]
            props[name] = {"type": ["number", "null"], "description": f"{doc} [{unit}]".strip()}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": f"slung_mj{topic.replace('/', '.')}",
            "type": "object", "properties": props, "required": list(TOPICS[topic]), "additionalProperties": False}


def _clean(v):
    if isinstance(v, np.ndarray):
        return [None if not math.isfinite(x) else x for x in v.tolist()]
    v = float(v)
    return v if math.isfinite(v) else None


def _time(ns: int):
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


_log = logging.getLogger("slung_mj.io")


class McapSink(SinkBase):
    """Writes record rows to an MCAP file as they come.

    Args:
        path: new file (never overwritten).
        meta: run metadata (configuration, versions, seed, ...), stored as MCAP metadata.
        scene: dict with ``load_kind``, ``load_size`` [m], ``rotor_radius`` [m], ``fuselage`` (l, w, h) [m]
            for the Foxglove scene.
    """

    def __init__(self, path: Path, meta: dict, scene: dict | None = None):
        self.path = Path(path)
        self._fh = open(self.path, "xb")  # noqa: SIM115 - the sink owns the handle; close() closes it
        self._w = Writer(self._fh, chunk_size=CHUNK_SIZE, compression=CompressionType.ZSTD)
        self._w.start(profile="", library=f"slung-mj {__version__}")
        self._scene = scene or {}
        self._channels = {}
        for topic in TOPICS:
            sid = self._w.register_schema(name=f"slung_mj{topic.replace('/', '.')}", encoding="jsonschema",
                                          data=json.dumps(_schema(topic)).encode())
            self._channels[topic] = self._w.register_channel(topic=topic, message_encoding="json", schema_id=sid)
        for topic, cls in (("/tf", FrameTransform), ("/scene", SceneUpdate)):
            sid = self._w.register_schema(name=cls.DESCRIPTOR.full_name, encoding="protobuf",
                                          data=build_file_descriptor_set(cls).SerializeToString())
            self._channels[topic] = self._w.register_channel(topic=topic, message_encoding="protobuf", schema_id=sid)
        info = {k: json.dumps(v) if not isinstance(v, str) else v for k, v in meta.items()}
        info["time_epoch"] = "log_time = sim time in ns since the run's start (t = 0 at the trimmed start)"
        info["wall_clock_start"] = datetime.now(UTC).isoformat()
        self._w.add_metadata("slung_mj", info)
        self._closed = False

    def write(self, row: dict) -> None:
        ns = int(round(row["t"] * 1e9))
        has_load = math.isfinite(row["tension"]) and math.isfinite(row["load_x"])
        for topic, fields in TOPICS.items():
            if topic in ("/load/state",) and not has_load:
                continue
            msg = {name: _clean(row[name]) for name in fields}
            self._w.add_message(self._channels[topic], log_time=ns, publish_time=ns,
                                data=json.dumps(msg, allow_nan=False).encode())
        for tf in self._transforms(row, ns, has_load):
            self._w.add_message(self._channels["/tf"], log_time=ns, publish_time=ns, data=tf.SerializeToString())
        self._w.add_message(self._channels["/scene"], log_time=ns, publish_time=ns,
                            data=self._scene_update(row, ns, has_load).SerializeToString())
        # the writer emits a whole chunk at a time; pushing it to the OS at once keeps a crash from
        # losing any completed chunk (a no-op between chunks)
        self._fh.flush()

    def _transforms(self, row, ns, has_load):
        q = row["qpos"]
        out = []
        tf = FrameTransform(parent_frame_id="world", child_frame_id="helicopter")
        tf.timestamp.FromNanoseconds(ns)
        x, y, z = ned_to_world([row["x"], row["y"], row["z"]])
        tf.translation.x, tf.translation.y, tf.translation.z = float(x), float(y), float(z)
        tf.rotation.w, tf.rotation.x, tf.rotation.y, tf.rotation.z = (float(v) for v in q[3:7])
        out.append(tf)
        if has_load:
            tl = FrameTransform(parent_frame_id="world", child_frame_id="load")
            tl.timestamp.FromNanoseconds(ns)
            lx, ly, lz = ned_to_world([row["load_x"], row["load_y"], row["load_z"]])
            tl.translation.x, tl.translation.y, tl.translation.z = float(lx), float(ly), float(lz)
            tl.rotation.w, tl.rotation.x, tl.rotation.y, tl.rotation.z = (float(v) for v in row["load_quat"])
            out.append(tl)
        return out

    def _scene_update(self, row, ns, has_load) -> SceneUpdate:
        su = SceneUpdate()
        sc = self._scene
        heli = su.entities.add(frame_id="helicopter", id="helicopter", frame_locked=True)
        heli.timestamp.FromNanoseconds(ns)
        lf, wf, hf = sc.get("fuselage", (4.0, 1.6, 1.7))
        cab = heli.spheres.add()
        cab.size.x, cab.size.y, cab.size.z = lf, wf, hf
        cab.color.r, cab.color.g, cab.color.b, cab.color.a = 0.85, 0.25, 0.15, 1.0
        cab.pose.orientation.w = 1.0
        disc = heli.cylinders.add()
        hub = sc.get("hub_flu", (0.0, 0.0, 1.5))
        disc.pose.position.x, disc.pose.position.y, disc.pose.position.z = hub
        disc.pose.orientation.w = 1.0
        r = sc.get("rotor_radius", 5.0)
        disc.size.x, disc.size.y, disc.size.z = 2 * r, 2 * r, 0.05
        disc.color.r, disc.color.g, disc.color.b, disc.color.a = 0.1, 0.1, 0.1, 0.35
        if has_load:
            sling = su.entities.add(frame_id="world", id="sling")
            sling.timestamp.FromNanoseconds(ns)
            line = sling.lines.add(type=0, thickness=0.05, scale_invariant=False)
            line.pose.orientation.w = 1.0
            line.color.r, line.color.g, line.color.b, line.color.a = 0.95, 0.8, 0.2, 1.0
            for p in np.asarray(row["sling_points"]).reshape(-1, 3):
                wx, wy, wz = ned_to_world(p)
                line.points.add(x=float(wx), y=float(wy), z=float(wz))
            load = su.entities.add(frame_id="load", id="load", frame_locked=True)
            load.timestamp.FromNanoseconds(ns)
            size = sc.get("load_size", (2.4, 1.8, 1.8))
            prim = load.cubes.add() if sc.get("load_kind") == "box" else load.spheres.add()
            if sc.get("load_kind") == "box":
                prim.size.x, prim.size.y, prim.size.z = size
            else:
                prim.size.x = prim.size.y = prim.size.z = size[0] / 2
            prim.pose.orientation.w = 1.0
            prim.color.r, prim.color.g, prim.color.b, prim.color.a = 0.25, 0.4, 0.75, 1.0
        return su

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._w.finish()
            self._fh.close()


# ----------------------------------------------------------------------------- reading back


class McapError(ConfigError):
    """The file is not an MCAP (or holds no record): the message names the file and why."""


def _records(path: Path):
    """Every record of the file in order, read as a stream: a finished file and one cut short by a crash
    (no summary or footer) read the same way, the latter up to its last complete record, with a warning.

    Raises McapError for an empty file or one that is not an MCAP; any other error propagates.
    """
    with open(path, "rb") as fh:
        n = 0
        try:
            for rec in StreamReader(fh, skip_magic=False, emit_chunks=False).records:
                n += 1
                yield rec
        except InvalidMagic as exc:
            raise McapError(f"{path}: not an MCAP file ({exc})") from None
        except (EndOfFile, struct.error):  # what the reader raises on a file that ends inside a record
            if n == 0:
                raise McapError(f"{path}: empty, or not an MCAP file") from None
            _log.warning("%s ends inside a record (a run that was killed): read its %d complete records", path, n)


def _iter_messages(path: Path):
    """(schema, channel, message) for every message, in file order."""
    from mcap.records import Channel, Message, Schema

    schemas, channels = {}, {}
    for rec in _records(path):
        if isinstance(rec, Schema):
            schemas[rec.id] = rec
        elif isinstance(rec, Channel):
            channels[rec.id] = rec
        elif isinstance(rec, Message):
            ch = channels[rec.channel_id]
            yield schemas.get(ch.schema_id), ch, rec


def read_metadata(path: Path) -> dict:
    """The ``slung_mj`` metadata record, JSON values decoded."""
    from mcap.records import Metadata

    for rec in _records(Path(path)):
        if isinstance(rec, Metadata) and rec.name == "slung_mj":
            return {k: _maybe_json(v) for k, v in rec.metadata.items()}
    return {}


def _maybe_json(v: str):
    try:
        return json.loads(v)
    except ValueError:
        return v


def read_mcap(path: Path) -> dict[str, dict[str, np.ndarray]]:
    """numpy arrays per JSON channel and field: ``{topic: {field: array (T,) or (T, k)}}``."""
    cols: dict[str, dict[str, list]] = {}
    for _schema, channel, message in _iter_messages(Path(path)):
        if channel.message_encoding != "json":
            continue
        msg = json.loads(message.data)
        dst = cols.setdefault(channel.topic, {})
        for k, v in msg.items():
            dst.setdefault(k, []).append(_unclean(v))
    return {topic: {k: np.array(v, dtype=float) for k, v in fields.items()} for topic, fields in cols.items()}


def _unclean(v):
    if isinstance(v, list):
        return [math.nan if x is None else x for x in v]
    return math.nan if v is None else v


def read_record(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """The trajectory record (as :meth:`slung_mj.io.record.Record.arrays` gives it) and metadata from an MCAP."""
    topics = read_mcap(path)
    heli = topics.get("/helicopter/state", {})
    n = len(heli.get("t", []))
    arrays: dict[str, np.ndarray] = {}
    for topic, fields in TOPICS.items():
        for name in fields:
            if name in arrays:
                continue
            if topic in topics and name in topics[topic]:
                arrays[name] = topics[topic][name]
            elif name not in VECTORS:
                arrays[name] = np.full(n, np.nan)
    return arrays, read_metadata(path)
