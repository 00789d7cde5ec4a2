"""How a run ended, and the command-line exit status of each ending."""
from __future__ import annotations

from enum import StrEnum


class RunStatus(StrEnum):
    """The end of a run.  A ``str`` enum: it compares equal to its value and serialises as it."""

    OK = "ok"  #: ran its duration
    DIVERGED = "diverged"  #: a non-finite state, or a MuJoCo warning that the simulation is unstable
    CRASHED = "crashed"  #: the helicopter reached the ground (``envelope.min_skid_clearance``)
    UPSET = "upset"  #: attitude, rates or airspeed beyond the envelope (``envelope.max_roll``, ...)
    SATURATED = "saturated"  #: a pilot control at its travel limit for longer than ``envelope.max_saturation``
    INTERRUPTED = "interrupted"  #: Ctrl-C (exit 130) or SIGTERM (143); the files written so far are closed and kept
    FAILED = "failed"  #: a log could not be written (a full or read-only disk); what was written is kept, readable

    @property
    def exit_code(self) -> int:
        """The CLI's exit status: 0 ok, 130 interrupted, 1 any other abnormal end (2 is bad input)."""
        return EXIT_CODES[self]


#: exit status of a run or command that ended abnormally, or of an unexpected error
EXIT_FAILED = 1
#: exit status for bad input (a configuration, unit or option error)
EXIT_BAD_INPUT = 2
#: exit status of a command ended by SIGTERM (128 + 15, the shell's convention); its run is ``interrupted``
EXIT_TERMINATED = 143
EXIT_CODES = {RunStatus.OK: 0, RunStatus.DIVERGED: EXIT_FAILED, RunStatus.CRASHED: EXIT_FAILED,
              RunStatus.UPSET: EXIT_FAILED, RunStatus.SATURATED: EXIT_FAILED, RunStatus.INTERRUPTED: 130,
              RunStatus.FAILED: EXIT_FAILED}
