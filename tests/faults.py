"""Sinks that fail on purpose, for the fault-injection tests (importable by the log writer process, which
gets the test run's ``sys.path``)."""
from __future__ import annotations

from slung_mj.io.mcap_log import McapSink
from slung_mj.io.record import CsvSink, NpzSink
from slung_mj.io.rerun_log import RerunSink

#: blocks a failing sink writes before it raises
GOOD_BLOCKS = 3


class _FailsOnFourthBlock:
    """A sink whose encoder breaks (a bug, not a full disk) on its fourth block."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._injected_blocks = 0

    def write_block(self, rows, columns):
        if self._injected_blocks == GOOD_BLOCKS:
            raise RuntimeError(f"injected {type(self).__name__} fault")
        self._injected_blocks += 1
        super().write_block(rows, columns)


class FailingCsvSink(_FailsOnFourthBlock, CsvSink):
    pass


class FailingMcapSink(_FailsOnFourthBlock, McapSink):
    pass


class FailingRerunSink(_FailsOnFourthBlock, RerunSink):
    pass


class FailingNpzSink(_FailsOnFourthBlock, NpzSink):
    pass
