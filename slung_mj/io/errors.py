"""The files wing's own errors, importable without the heavy SDKs (rerun, mcap, imageio)."""
from __future__ import annotations


class ViewerError(RuntimeError):
    """The Rerun viewer cannot be started or reached; the message says why and what to do instead."""
