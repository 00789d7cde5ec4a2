"""Sinks that fail on purpose, for the fault-injection tests (importable by the log writer process, which
gets the test run's ``sys.path``)."""
from __future__ import annotations

from slung_mj.io.mcap_log import McapSink

#: blocks a failing sink writes before it raises
GOOD_BLOCKS = 3


class FailingMcapSink(McapSink):
    """An MCAP sink whose encoder breaks (a bug, not a full disk) on its fourth block."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._blocks = 0

    def write_block(self, rows, columns):
        if self._blocks == GOOD_BLOCKS:
            raise RuntimeError("injected encoder fault")
        self._blocks += 1
        super().write_block(rows, columns)
