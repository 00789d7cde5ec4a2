"""Checks on the files slung-mj reads, made before a file is opened for reading.

A name is only a claim: a FIFO called ``trajectory.mcap`` blocks the reader for ever (opening a FIFO for
reading waits for a writer), a device such as ``/dev/zero`` never ends, a folder cannot be read at all, and
an ``.rrd`` of random bytes is no recording.  Each is refused with a :class:`~slung_mj.config.ConfigError`
(exit 2 on the command line) that names the file and what it is.  Importable without the heavy SDKs.
"""
from __future__ import annotations

import os
import stat
from pathlib import Path

from ..config import ConfigError

#: the file header of a Rerun recording (rerun-sdk 0.41, ``re_log_encoding``): the magic ``RRF2``, the
#: version of the SDK that wrote it (4 bytes), then the encoding options: compression (0 off, 1 LZ4),
#: serializer (2 protobuf) and two reserved bytes
RRD_MAGIC = b"RRF2"
RRD_HEADER_BYTES = 12
RRD_COMPRESSIONS = (0, 1)
RRD_SERIALIZERS = (2,)


def _kind(mode: int) -> str:
    """What a non-regular file is, in words."""
    for test, words in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                        (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                        (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return words
    return "not a regular file"


def regular_file(path: str | os.PathLike, what: str = "a file", error: type[ConfigError] = ConfigError) -> Path:
    """``path`` (links followed) if it is a regular file; else ``error`` (a ConfigError) naming it and what it is.

    ``what`` names the expected content in the message (e.g. ``"an MCAP log"``).  Raises FileNotFoundError
    for a path that does not exist (a dangling link included).
    """
    path = Path(path)
    try:
        mode = os.stat(path).st_mode  # stat, not open: opening a FIFO for reading would block here
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such file") from None
    except OSError as exc:
        raise error(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if not stat.S_ISREG(mode):
        raise error(f"{path}: {_kind(mode)}, not a regular file; expected {what}")
    return path


def check_rrd(path: str | os.PathLike) -> Path:
    """``path`` if it is a regular file that starts with a Rerun recording's header (:data:`RRD_MAGIC`, a
    version, known encoding options); else ConfigError naming the file and what is wrong.  Only the header is
    read: a recording cut short after it is still offered to the viewer, which reads what there is."""
    path = regular_file(path, "a Rerun recording (.rrd)")
    with open(path, "rb") as fh:
        head = fh.read(RRD_HEADER_BYTES)
    if len(head) < RRD_HEADER_BYTES:
        raise ConfigError(f"{path}: {len(head)} bytes, shorter than a Rerun recording's "
                          f"{RRD_HEADER_BYTES}-byte header; not a Rerun recording (.rrd)")
    if head[:4] != RRD_MAGIC:
        raise ConfigError(f"{path}: not a Rerun recording (starts with {head[:4]!r}, expected {RRD_MAGIC!r})")
    if head[8] not in RRD_COMPRESSIONS or head[9] not in RRD_SERIALIZERS:
        raise ConfigError(f"{path}: a Rerun header with unknown encoding options (compression {head[8]}, "
                          f"serializer {head[9]}; expected compression 0 or 1, serializer 2): a damaged file")
    return path
