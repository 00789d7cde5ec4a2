"""MCAP messages with their times counted from the run's start: the log times (and the /tf and /scene
timestamps) are the wall clock at the start plus the sim time, so two runs of the same flight agree only
once each is counted from its own start."""
from __future__ import annotations

from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

from slung_mj.io.mcap_log import _iter_messages, read_metadata


def _shift(stamp, start_ns: int) -> None:
    stamp.FromNanoseconds(stamp.ToNanoseconds() - start_ns)


def relative_messages(path) -> list[tuple[str, int, bytes]]:
    """(topic, log time - start [ns], payload) of every message of ``path``, in file order; the /tf and
    /scene payloads re-encoded with their timestamps made relative the same way."""
    start = int(read_metadata(path)["log_time_start_ns"])
    out = []
    for _, channel, msg in _iter_messages(path):
        data = msg.data
        if channel.topic == "/tf":
            m = FrameTransforms.FromString(data)
            for tf in m.transforms:
                _shift(tf.timestamp, start)
            data = m.SerializeToString()
        elif channel.topic == "/scene":
            m = SceneUpdate.FromString(data)
            for e in m.entities:
                _shift(e.timestamp, start)
            data = m.SerializeToString()
        out.append((channel.topic, msg.log_time - start, data))
    return out
