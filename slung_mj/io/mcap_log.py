"""MCAP logs: a protobuf channel for every topic of the record, plus Foxglove 3D messages.

Layout
------
* One protobuf channel per topic of :data:`slung_mj.io.schema.TOPICS` (``/helicopter/state``,
  ``/load/state``, ``/sling/state``, ``/controls/pilot``, ``/controls/autopilot``, ``/controls/applied``,
  ``/rotor/main``, ``/rotor/tail``, ``/hook/reaction``, ``/wind``, ``/mujoco/qpos``).  Each message type
  (``slung_mj.helicopter.State``, ...) is described by its own ``.proto`` (proto2: ``optional float`` or
  ``double`` per field, ``repeated float [packed]`` or ``double`` per array, in the topic's field order),
  stored in the file as the schema; :func:`proto_source` prints it with each field's unit.  The precision
  (:data:`PRECISIONS`) is the run's choice: ``float32`` (the default; each value rounded to the nearest
  float32, NaN kept) or ``float64`` (exact).  The time ``t`` and ``/mujoco/qpos`` are doubles whatever it
  is (:data:`EXACT_FIELDS`, :data:`EXACT_TOPICS`).  The messages are encoded directly in protobuf's wire
  format (a tag and 4 or 8 bytes per field), which is what the protobuf library itself writes for these
  types (``tests/io/test_logging.py`` checks it).  Logs of earlier versions, one JSON channel per topic, read
  the same.
* ``/tf``: ``foxglove.FrameTransforms`` (protobuf, from ``foxglove-schemas-protobuf``), world ->
  helicopter and world -> load.  ``/scene``: ``foxglove.SceneUpdate``: the helicopter and the load once,
  locked to their frames (they move with ``/tf``), and the sling's polyline at every row; with ``float32``
  their numbers are rounded to float32 as well (Foxglove's schemas are doubles: the rounding makes them
  compress as floats do).  The helicopter is the one the MP4 draws, part for part (the scene's
  ``helicopter_parts``, :mod:`slung_mj.io.shapes`: cabin, canopy, tail boom, fin, tailplane, mast, rotor
  discs, skids), so its heading reads; a scene without them gets a cabin and a rotor disc.
  Frame ``world`` is MuJoCo's: x north, y west, z up (as Foxglove expects, z up); frame ``helicopter`` its
  body frame (x forward, y left, z up).
* ``layout``: a Foxglove layout file beside the log (:mod:`slung_mj.io.foxglove`; the run folder's
  ``foxglove_layout.json``).
* Metadata ``slung_mj``: the full configuration, package and dependency versions, seed, time epoch;
  ``slung_mj.units``: the unit and meaning of every field.
* Log and publish time, and the ``/tf`` and ``/scene`` timestamps: the wall clock at the run's start
  (``start_ns``, ns since 1970 UTC) plus the sim time, so that Foxglove shows the run's date and time of
  day.  The sim time itself is every record message's ``t`` (double; t = 0 at the trimmed start), which
  is what :func:`read_record` reads; the start is in the metadata (``wall_clock_start``, ISO 8601 UTC, and
  ``log_time_start_ns``).  Logs of earlier versions counted the log time from 0 (sim time); they read
  the same.

Crash safety: messages go into zstd chunks of about 256 KiB, each flushed to the OS as soon as it
is complete, so a killed process leaves every completed chunk readable (:func:`read_mcap` reads such a
file); ``close()`` (also on Ctrl-C) writes the summary and footer.
"""
from __future__ import annotations

import json
import logging
import math
import re
import struct
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from mcap.exceptions import EndOfFile, InvalidMagic, RecordLengthLimitExceeded
from mcap.exceptions import McapError as ReaderError
from mcap.reader import StreamReader
from mcap.writer import CompressionType, Writer
from mcap_protobuf.schema import build_file_descriptor_set

try:  # mcap decompresses zstd chunks with zstandard when installed (its dependency), and raises its error
    from zstandard import ZstdError
except ImportError:  # pragma: no cover - then mcap raises its own UnsupportedCompressionError
    ZstdError = ReaderError

from .. import __version__
from ..config import ConfigError
from ..files import dumps
from .foxglove import add_parts
from .record import BlockSink
from .schema import SINGLE, TOPICS, Schema
from .shapes import fallback_parts

CHUNK_SIZE = 256 * 1024
#: the record channels' number formats (``Outputs.mcap_precision``, ``slung-mj run --mcap-precision``)
PRECISIONS = ("float32", "float64")
#: always IEEE doubles, whatever the precision: the full MuJoCo state (exact replay) and the time
EXACT_TOPICS = ("/mujoco/qpos",)
EXACT_FIELDS = ("t",)


def _check_precision(precision: str) -> None:
    if precision not in PRECISIONS:
        raise ConfigError(f"mcap precision = {precision!r}: allowed {', '.join(PRECISIONS)}")


def _is_double(topic: str, field: str, precision: str) -> bool:
    """Whether ``field`` of ``topic`` is written as a double (else a float)."""
    _check_precision(precision)
    return precision == "float64" or topic in EXACT_TOPICS or field in EXACT_FIELDS


def _message_name(topic: str) -> str:
    """``/helicopter/state`` -> ``slung_mj.helicopter.State``."""
    *pkg, last = topic.strip("/").split("/")
    return ".".join(["slung_mj", *pkg, last[:1].upper() + last[1:]])


def file_descriptor_set(topic: str, precision: str = "float64", schema: Schema = SINGLE) -> bytes:
    """The serialised ``FileDescriptorSet`` of ``topic``'s message type (the MCAP schema's data), its fields
    doubles or floats as :func:`_is_double` says for ``precision``."""
    from google.protobuf import descriptor_pb2 as dp

    full = _message_name(topic)
    package, name = full.rsplit(".", 1)
    f = dp.FileDescriptorProto(name=full.replace(".", "/") + ".proto", package=package, syntax="proto2")
    msg = f.message_type.add(name=name)
    for i, (field, column) in enumerate(schema.topics[topic], 1):
        vector = column in schema.vectors
        kind = dp.FieldDescriptorProto.TYPE_DOUBLE if _is_double(topic, field, precision) \
            else dp.FieldDescriptorProto.TYPE_FLOAT
        fd = msg.field.add(name=field, number=i, type=kind,
                           label=dp.FieldDescriptorProto.LABEL_REPEATED if vector
                           else dp.FieldDescriptorProto.LABEL_OPTIONAL)
        if vector:
            fd.options.packed = True
    return dp.FileDescriptorSet(file=[f]).SerializeToString()


def proto_source(topic: str, precision: str = "float64", schema: Schema = SINGLE) -> str:
    """The ``.proto`` text of ``topic``'s message type, each field with its unit and meaning."""
    full = _message_name(topic)
    package, name = full.rsplit(".", 1)
    lines = ['syntax = "proto2";', f"package {package};", "", f"message {name} {{"]
    for i, (field, column) in enumerate(schema.topics[topic], 1):
        unit, doc = schema.unit_doc(column)
        number = "double" if _is_double(topic, field, precision) else "float"
        vector = column in schema.vectors
        kind = f"repeated {number}" if vector else f"optional {number}"
        opt = " [packed = true]" if vector else ""
        lines.append(f"  {kind} {field} = {i}{opt};  // [{unit}] {doc}".rstrip())
    return "\n".join([*lines, "}", ""])


def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


class _Encoder:
    """Protobuf wire format of one topic's messages, a block of rows at a time: per row the scalar fields as
    a packed numpy record (tag, double or float, tag, ...), then each array as a packed field (tag, length,
    doubles or floats).  A float is the double rounded to nearest (IEEE), as the protobuf library does; NaN
    stays NaN, and a value beyond float32's range (3.4e38) becomes infinite."""

    def __init__(self, topic: str, precision: str = "float64", schema: Schema = SINGLE):
        pairs = schema.topics[topic]
        nums = {f: i for i, (f, _) in enumerate(pairs, 1)}
        # (message field, record column) of the scalars, then of the arrays
        self.scalars = [(f, c) for f, c in pairs if c not in schema.vectors]
        # wire type 1: 64-bit, 5: 32-bit
        self._tags = [_varint((nums[f] << 3) | (1 if _is_double(topic, f, precision) else 5))
                      for f, _ in self.scalars]
        # 2: length-delimited
        self.vectors = [(c, _varint((nums[f] << 3) | 2), "<f8" if _is_double(topic, f, precision) else "<f4")
                        for f, c in pairs if c in schema.vectors]
        # the protobuf library writes fields in field-number order; this encoding writes the scalars first,
        # so a topic's arrays must be its last fields for the two to agree
        arrays = [nums[f] for f, c in pairs if c in schema.vectors]
        if arrays and min(arrays) < max(nums[f] for f, _ in self.scalars):
            raise ValueError(f"{topic}: the array fields must come after the scalar fields")
        # a row's scalars: a packed record of (tag, value) pairs
        fields = []
        for k, (tag, (f, _)) in enumerate(zip(self._tags, self.scalars, strict=True)):
            fields += [(f"tag{k}", f"S{len(tag)}"), (f"v{k}", "<f8" if _is_double(topic, f, precision) else "<f4")]
        self._record = np.dtype(fields)  # no padding: a list of fields packs them

    def encode_block(self, columns: dict[str, np.ndarray]) -> list[bytes]:
        """Each row's message, for a block of columns (arrays of the block's length)."""
        n = len(columns["t"])
        rec = np.empty(n, dtype=self._record)
        with np.errstate(over="ignore"):  # beyond float32's range: infinite, as the protobuf library gives it
            for k, (tag, (_, c)) in enumerate(zip(self._tags, self.scalars, strict=True)):
                rec[f"tag{k}"] = tag
                rec[f"v{k}"] = columns[c]
        size = self._record.itemsize
        raw = rec.tobytes()
        out = [raw[i * size:(i + 1) * size] for i in range(n)]
        for name, tag, dtype in self.vectors:
            with np.errstate(over="ignore"):
                data = np.asarray(columns[name], dtype=float).reshape(n, -1).astype(dtype)
            width = data.shape[1] * data.itemsize
            if width:  # an empty packed field is left out
                head, raw = tag + _varint(width), data.tobytes()
                out = [m + head + raw[i * width:(i + 1) * width] for i, m in enumerate(out)]
        return out


_log = logging.getLogger("slung_mj.io")


class McapSink(BlockSink):
    """Writes record rows to an MCAP file as they come.

    Args:
        path: new file (never overwritten).
        meta: run metadata (configuration, versions, seed, ...), stored as MCAP metadata.
        scene: dict with ``load_kind``, ``load_size`` [m], ``rotor_radius`` [m], ``fuselage`` (l, w, h) [m]
            and ``helicopter_parts`` (:func:`slung_mj.io.shapes.body_parts`) for the Foxglove scene.
        precision: the record channels' numbers, ``float32`` or ``float64``.
        start_ns: the wall clock at the run's start [ns since 1970, UTC], the log times' origin (default:
            now); a rewrite of the same run (a salvage) passes the same.
        layout: also write the Foxglove layout file (:func:`slung_mj.io.foxglove.write_layout`) there.
        schema: the rows' layout (:class:`~slung_mj.io.schema.Schema`): a formation's draws each helicopter in
            its own frame (``helicopter_1``, ...) and each line from its hook to the load.
    """

    def __init__(self, path: Path, meta: dict, scene: dict | None = None, precision: str = "float32",
                 start_ns: int | None = None, layout: Path | None = None, schema: Schema = SINGLE):
        _check_precision(precision)  # before the file exists
        self.path = Path(path)
        self.start_ns = time.time_ns() if start_ns is None else int(start_ns)
        self.precision = precision
        # the 3D topics' doubles are rounded to float32 too (their schema is Foxglove's): what a viewer draws
        self._visual = (lambda v: float(np.float32(v))) if precision == "float32" else float
        self._fh = open(self.path, "xb")  # noqa: SIM115 - the sink owns the handle; close() closes it
        self._w = Writer(self._fh, chunk_size=CHUNK_SIZE, compression=CompressionType.ZSTD)
        self._w.start(profile="", library=f"slung-mj {__version__}")
        self._scene = scene or {}
        self.schema = schema
        self._channels = {}
        self._encoders = {}
        for topic in schema.topics:
            sid = self._w.register_schema(name=_message_name(topic), encoding="protobuf",
                                          data=file_descriptor_set(topic, precision, schema))
            self._channels[topic] = self._w.register_channel(topic=topic, message_encoding="protobuf",
                                                             schema_id=sid)
            self._encoders[topic] = _Encoder(topic, precision, schema)
        self._static_scene_sent = False
        for topic, cls in (("/tf", FrameTransforms), ("/scene", SceneUpdate)):
            sid = self._w.register_schema(name=cls.DESCRIPTOR.full_name, encoding="protobuf",
                                          data=build_file_descriptor_set(cls).SerializeToString())
            self._channels[topic] = self._w.register_channel(topic=topic, message_encoding="protobuf", schema_id=sid)
        info = {k: dumps(v) if not isinstance(v, str) else v for k, v in meta.items()}
        info["time_epoch"] = ("log_time = log_time_start_ns (the wall clock at the run's start, ns since 1970 UTC) "
                              "+ sim time in ns; the sim time is each message's t (t = 0 at the trimmed start)")
        info["precision"] = (f"{precision}: the record channels' numbers (t and {', '.join(EXACT_TOPICS)} are "
                             f"always float64); /tf and /scene are rounded to it")
        info["wall_clock_start"] = datetime.fromtimestamp(self.start_ns / 1e9, UTC).isoformat()
        info["log_time_start_ns"] = str(self.start_ns)
        self._w.add_metadata("slung_mj", info)
        units = {}
        for column in dict.fromkeys(c for pairs in schema.topics.values() for _, c in pairs):
            unit, doc = schema.unit_doc(column)
            units[column] = f"[{unit}] {doc}".strip()
        self._w.add_metadata("slung_mj.units", units)
        self._closed = False
        if layout is not None:
            from .foxglove import write_layout

            write_layout(layout, None if schema.kind == "single" else schema.helicopters)

    def write_block(self, rows: list[dict], columns: dict[str, np.ndarray]) -> None:
        """The rows of a block, their record messages encoded together (a single row is a block of one)."""
        add, channels = self._w.add_message, self._channels
        # (channel, the block's messages) per record topic, in the topics' order; the load's only with a load
        record = [(channels[topic], enc.encode_block(columns), topic == "/load/state")
                  for topic, enc in self._encoders.items()]
        tf_channel, scene_channel = channels["/tf"], channels["/scene"]
        single = self.schema.kind == "single"
        with np.errstate(over="ignore"):  # a diverging run's values beyond float32's range: infinite, quietly
            for i, row in enumerate(rows):
                ns = self.start_ns + int(round(row["t"] * 1e9))
                has_load = (not single or math.isfinite(row["tension"])) and math.isfinite(row["load_x"])
                for channel, msgs, load_topic in record:
                    if has_load or not load_topic:
                        add(channel, log_time=ns, publish_time=ns, data=msgs[i])
                add(tf_channel, log_time=ns, publish_time=ns, data=self._transforms(row, ns, has_load))
                if not self._static_scene_sent:
                    self._static_scene_sent = True
                    add(scene_channel, log_time=ns, publish_time=ns,
                        data=self._static_scene(ns, has_load).SerializeToString())
                if has_load:
                    add(scene_channel, log_time=ns, publish_time=ns, data=self._sling(row, ns))
                # the writer emits a whole chunk at a time; pushing it to the OS at once keeps a crash from
                # losing any completed chunk (a no-op between chunks)
                self._fh.flush()

    def _frames(self) -> list[tuple[str, str, int]]:
        """(frame, record column prefix, the free joint's first qpos address) of each helicopter: a
        formation's from its scene's ``helicopter_qpos`` (name -> address), one helicopter's at 0."""
        if self.schema.kind == "single":
            return [("helicopter", "", 0)]
        where = self._scene.get("helicopter_qpos", {})
        return [(name, f"{name}.", int(where[name])) for name in self.schema.helicopters]

    def _transforms(self, row, ns, has_load) -> bytes:
        q, r = row["qpos"], self._visual
        msg = FrameTransforms()
        for frame, pre, a in self._frames():
            tf = msg.transforms.add(parent_frame_id="world", child_frame_id=frame)
            tf.timestamp.FromNanoseconds(ns)
            # NED -> world
            tf.translation.x, tf.translation.y, tf.translation.z = (r(row[pre + "x"]), r(-row[pre + "y"]),
                                                                    r(-row[pre + "z"]))
            tf.rotation.w, tf.rotation.x, tf.rotation.y, tf.rotation.z = (r(v) for v in q[a + 3:a + 7])
        if has_load:
            tl = msg.transforms.add(parent_frame_id="world", child_frame_id="load")
            tl.timestamp.FromNanoseconds(ns)
            tl.translation.x, tl.translation.y, tl.translation.z = (r(row["load_x"]), r(-row["load_y"]),
                                                                    r(-row["load_z"]))
            tl.rotation.w, tl.rotation.x, tl.rotation.y, tl.rotation.z = (r(v) for v in row["load_quat"])
        return msg.SerializeToString()

    def _static_scene(self, ns, has_load) -> SceneUpdate:
        """The helicopter and the load, sent once: locked to their frames, they move with ``/tf``."""
        su = SceneUpdate()
        sc = self._scene
        for frame, _, _ in self._frames():
            heli = su.entities.add(frame_id=frame, id=frame, frame_locked=True)
            heli.timestamp.FromNanoseconds(ns)
            add_parts(heli, sc.get("helicopter_parts") or fallback_parts(sc), self._visual)
        if has_load:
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

    def _sling(self, row, ns) -> bytes:
        """The sling's polyline now, or a bridle's lines (replacing the last one: the same entity id)."""
        su = SceneUpdate()
        sling = su.entities.add(frame_id="world", id="sling")
        sling.timestamp.FromNanoseconds(ns)
        line = sling.lines.add(type=0, thickness=0.05, scale_invariant=False)
        line.pose.orientation.w = 1.0
        line.color.r, line.color.g, line.color.b, line.color.a = 0.95, 0.8, 0.2, 1.0
        legs = np.asarray(row.get("leg_points", row.get("line_points", ())), dtype=float).reshape(-1, 3)
        # one rope: its polyline; a bridle or a formation: each line as a segment, LINE_LIST (type 2)
        pts = legs if len(legs) else np.asarray(row["sling_points"], dtype=float).reshape(-1, 3)
        if len(legs):
            line.type = 2
        if self.precision == "float32":
            pts = pts.astype(np.float32).astype(float)
        for x, y, z in pts.tolist():
            line.points.add(x=x, y=-y, z=-z)  # NED -> world
        return su.SerializeToString()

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

    Raises McapError for an empty file, one that is not an MCAP or a damaged one (the reader's own errors,
    named), and for a FIFO, a device or a folder before opening it; any other error propagates.
    """
    from .inputs import regular_file

    path = regular_file(path, "an MCAP log", McapError)
    # no record is longer than the file: a damaged length field is an error here, not 4 GiB read into memory
    limit = max(1, path.stat().st_size)
    with open(path, "rb") as fh:
        n = 0
        try:
            for rec in StreamReader(fh, skip_magic=False, emit_chunks=False, record_size_limit=limit).records:
                n += 1
                yield rec
        except InvalidMagic as exc:
            raise McapError(f"{path}: not an MCAP file ({exc})") from None
        except (EndOfFile, RecordLengthLimitExceeded, struct.error):  # a file that ends inside a record
            if n == 0:
                raise McapError(f"{path}: empty, or not an MCAP file") from None
            _log.warning("%s ends inside a record (a run that was killed): read its %d complete records", path, n)
        except (ReaderError, ValueError, ZstdError, RuntimeError) as exc:
            # an unsupported compression, a CRC that does not match, a chunk that does not decompress (zstd,
            # lz4: RuntimeError), text that is not UTF-8: a damaged file
            raise McapError(f"{path}: a damaged MCAP file, record {n + 1} cannot be read "
                            f"({type(exc).__name__}: {exc})") from None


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
            ch = channels.get(rec.channel_id)
            if ch is None:
                raise McapError(f"{path}: a message on channel {rec.channel_id}, which no channel record "
                                "declares before it (a damaged file)")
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
    except (ValueError, RecursionError):  # not JSON, or nested too deeply to decode: kept as the text
        return v


def _protobuf_decoder(schema):
    """``bytes -> {field: value}`` for a slung_mj protobuf schema, from the descriptor stored in the file."""
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    pool = descriptor_pool.DescriptorPool()
    for f in descriptor_pb2.FileDescriptorSet.FromString(schema.data).file:
        pool.Add(f)
    desc = pool.FindMessageTypeByName(schema.name)
    cls = message_factory.GetMessageClass(desc)
    # protobuf >= 6 has is_repeated; earlier versions only the label
    fields = [(f.name, f.is_repeated if hasattr(f, "is_repeated") else f.label == f.LABEL_REPEATED)
              for f in desc.fields]

    def decode(data: bytes) -> dict:
        msg = cls.FromString(data)
        return {name: (list(getattr(msg, name)) if rep else getattr(msg, name)) for name, rep in fields}

    return decode


def read_mcap(path: Path) -> dict[str, dict[str, np.ndarray]]:
    """numpy arrays per record channel and field: ``{topic: {field: array (T,) or (T, k)}}`` (the protobuf
    channels of this version, the JSON channels of earlier ones)."""
    from google.protobuf.message import Error as ProtobufError

    cols: dict[str, dict[str, list]] = {}
    decoders: dict[int, object] = {}
    for schema, channel, message in _iter_messages(Path(path)):
        try:
            if channel.message_encoding == "json" and channel.topic in TOPICS:
                msg = {k: _unclean(v) for k, v in json.loads(message.data).items()}
            elif channel.message_encoding == "protobuf" and schema is not None \
                    and schema.name.startswith("slung_mj.") and schema.name == _message_name(channel.topic):
                decode = decoders.get(schema.id)
                if decode is None:
                    decode = decoders[schema.id] = _protobuf_decoder(schema)
                msg = decode(message.data)
            else:
                continue
        except (ProtobufError, ValueError, TypeError, AttributeError, KeyError, RecursionError) as exc:
            # a schema or message that does not decode: written by another tool under our names, or damaged
            raise McapError(f"{path}: the message on {channel.topic} at log time {message.log_time} ns does not "
                            f"decode as its schema says ({type(exc).__name__}: {exc})") from None
        dst = cols.setdefault(channel.topic, {})
        for k, v in msg.items():
            dst.setdefault(k, []).append(v)
    out: dict[str, dict[str, np.ndarray]] = {}
    for topic, fields in cols.items():
        out[topic] = {}
        for k, v in fields.items():
            try:
                out[topic][k] = np.array(v, dtype=float)
            except (ValueError, TypeError):  # text, or arrays whose length changes from message to message
                raise McapError(f"{path}: {topic} field {k} is not a number, or an array of one length, in "
                                "every message") from None
    return out


def _unclean(v):
    if isinstance(v, list):
        return [math.nan if x is None else x for x in v]
    return math.nan if v is None else v


def _schema_of(topics) -> Schema:
    """The record's layout, from its topics: a formation's where helicopters have their own
    (``/helicopter_1/state``, ...), else one helicopter's."""
    from .schema import formation_schema

    names = sorted((t.split("/")[1] for t in topics if _FORMATION_STATE.fullmatch(t)),
                   key=lambda n: int(n.rsplit("_", 1)[1]))
    return formation_schema(names) if names else SINGLE


_FORMATION_STATE = re.compile(r"/helicopter_[0-9]+/state")


def read_record(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """The trajectory record (as :meth:`slung_mj.io.record.Record.arrays` gives it) and metadata from an MCAP:
    a formation's columns named as its schema names them (``helicopter_1.x``, :func:`~slung_mj.io.schema.
    formation_schema`)."""
    topics = read_mcap(path)
    layout = _schema_of(topics)
    # a row's messages may straddle the last chunk a killed run finished: keep the rows every topic holds
    lengths = {topic: len(fields.get("t", [])) for topic, fields in topics.items() if topic in layout.topics}
    n = min(lengths.values(), default=0)
    if lengths and max(lengths.values()) > n:
        _log.warning("%s: the last row is incomplete (a run that was killed): read %d whole rows", path, n)
        topics = {topic: {k: v[:n] for k, v in fields.items()} for topic, fields in topics.items()}
    arrays: dict[str, np.ndarray] = {}
    for topic, pairs in layout.topics.items():
        for field, column in pairs:
            if column in arrays:
                continue
            if topic in topics and field in topics[topic]:
                arrays[column] = topics[topic][field]
            elif column not in layout.vectors:
                arrays[column] = np.full(n, np.nan)
    return arrays, read_metadata(path)
