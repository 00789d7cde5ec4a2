"""The log files written by a second process, so that encoding them (CSV text, protobuf, Rerun's Arrow
batches, zstd and zlib) runs beside the physics instead of between its steps.

:class:`WriterProcess` is one :class:`~slung_mj.io.record.Sink` to the run's :class:`~slung_mj.io.record.Record`;
the sinks it stands for (CSV, MCAP, Rerun, NPZ) live in a child Python process (``python -c``, not
multiprocessing, so that a user's script is never imported a second time).  The run starts it first
(:meth:`WriterProcess.start`), so that the child imports its libraries (rerun alone takes half a second)
while the run builds and trims; :meth:`~WriterProcess.open` then names the sinks, and
:meth:`~WriterProcess.wait_open` raises here whatever error opening them raised there.

Blocks of rows go to the child as columns (pickled, over a pipe), at most :data:`QUEUE_BLOCKS` blocks ahead:
a run faster than its writer waits for it, so memory stays bounded.  The files hold exactly what they hold
when the sinks run in the run's own process (the same sink classes write them, from the same numbers).

Failures keep the meaning they have in one process:

* a write that fails in the child (a full or read-only disk) is raised as
  :class:`~slung_mj.io.record.LogWriteError` at the run's next block, or at its close; the other sinks still
  get the rows, as :meth:`Record.flush <slung_mj.io.record.Record.flush>` does;
* the child ignores SIGINT and SIGTERM (a terminal's Ctrl-C reaches the whole process group): the run
  stops between two steps and closes it;
* if the run's process dies (SIGKILL, a crash), the child reads the end of its pipe and finishes every
  file with the rows it received, the Rerun recording and the MCAP's summary included.
"""
from __future__ import annotations

import atexit
import contextlib
import importlib
import json
import os
import pickle
import queue
import signal
import subprocess
import sys
import threading

from .record import BlockSink, LogWriteError, close_sinks, rows_of, write_block_to

#: blocks (of the Record's 50 rows) the run may be ahead of its writer before it waits
QUEUE_BLOCKS = 64
#: how often the run looks whether its writer is still alive while it waits for it [s]
POLL_S = 0.5

_BOOT = ("import json, sys; sys.path[:0] = json.loads(sys.argv[1]); "
         "from slung_mj.io.writer import _serve; _serve(*sys.argv[2:])")


def available() -> bool:
    """Whether a writer process can be started here (POSIX: the pipes are handed to the child by number; and
    an interpreter to start: not so in some embedded Pythons)."""
    return os.name == "posix" and bool(sys.executable)


def resolve(name: str):
    """``"package.module:Class"`` -> the class (its module imported)."""
    module, _, attr = name.partition(":")
    return getattr(importlib.import_module(module), attr)


def _portable(exc: BaseException) -> BaseException:
    """``exc`` if it pickles (it crosses the process boundary), else a RuntimeError with its text."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001 - any exception that does not survive pickling is described instead
        return RuntimeError(f"{type(exc).__name__}: {exc}")


def _serve(fd_in: str, fd_out: str, preload: str) -> None:  # pragma: no cover - runs in the child
    """The child: import, open the sinks it is sent, write every block to each, close them all."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    inbox = os.fdopen(int(fd_in), "rb")
    outbox = os.fdopen(int(fd_out), "wb")

    def send(*msg) -> None:
        with contextlib.suppress(OSError):  # the run is gone: nobody to tell
            pickle.dump(msg, outbox, protocol=pickle.HIGHEST_PROTOCOL)
            outbox.flush()

    def receive():
        """The next message; None at the run's close, or when its process is gone (the pipe's end)."""
        try:
            return pickle.load(inbox)
        except (EOFError, OSError, pickle.UnpicklingError):
            return None

    for name in json.loads(preload):  # while the run builds and trims
        importlib.import_module(name)
    specs = receive()
    if specs is None:
        return
    sinks = []
    try:
        for name, args, kwargs in specs:
            sinks.append(resolve(name)(*args, **kwargs))
    except BaseException as exc:  # noqa: BLE001 - reported to the run, which raises it
        for s in sinks:
            with contextlib.suppress(Exception):
                s.close()
        send("error", _portable(exc))
        return
    send("open", None)
    broken = None  # a sink that raised something other than an OSError: stop writing, report at close
    while (columns := receive()) is not None:
        if broken is not None:
            continue
        try:  # as Record.flush does: a full disk does not keep the other sinks from the rows
            for err in write_block_to(sinks, rows_of(columns), columns):
                send("write_error", err)
        except BaseException as exc:  # noqa: BLE001 - reported at close
            broken = _portable(exc)
    errors, first = close_sinks(sinks)
    send("closed", errors, broken or (None if first is None else _portable(first)))


_PRESTARTED: WriterProcess | None = None


def preload_for(mcap: bool, rrd: bool, spawn: bool = False, connect: str | None = None) -> tuple[str, ...]:
    """The modules a writer imports ahead for these outputs (CSV and NPZ are always written; Rerun for a file
    or a live viewer)."""
    return ("slung_mj.io.record", *(("slung_mj.io.mcap_log",) if mcap else ()),
            *(("slung_mj.io.rerun_log",) if rrd or spawn or connect else ()))


def prestart(preload: tuple[str, ...] = ()) -> None:
    """Start a writer now, for the next :meth:`WriterProcess.start` with the same ``preload`` to take (the
    command line calls it first thing, so that the child's start overlaps the run's own imports).  One that
    no run takes is closed at exit."""
    global _PRESTARTED
    if _PRESTARTED is None and available():
        try:
            _PRESTARTED = WriterProcess(preload)
        except OSError:  # the run tries again, and falls back to writing the files itself
            return
        atexit.register(_discard_prestarted)


def _discard_prestarted() -> None:
    global _PRESTARTED
    w, _PRESTARTED = _PRESTARTED, None
    if w is not None:
        with contextlib.suppress(Exception):
            w.close()


class WriterProcess(BlockSink):
    """The run's file sinks in a child process (see the module docstring).

    Use: ``w = WriterProcess.start(preload)``; later ``w.open([("module:Class", args, kwargs), ...])`` and
    ``w.wait_open()``; then it is a sink like any other, and :meth:`close` finishes the files and waits
    for the child.
    """

    path = "the log writer process"

    def __init__(self, preload: tuple[str, ...] = ()):
        to_child_r, to_child_w = os.pipe()
        from_child_r, from_child_w = os.pipe()
        try:
            self._proc = subprocess.Popen(
                [sys.executable, "-c", _BOOT, json.dumps(sys.path), str(to_child_r), str(from_child_w),
                 json.dumps(list(preload))],
                pass_fds=(to_child_r, from_child_w), stdin=subprocess.DEVNULL)
        finally:
            os.close(to_child_r)
            os.close(from_child_w)
        self._to = os.fdopen(to_child_w, "wb")
        self._from = os.fdopen(from_child_r, "rb")
        self._outgoing: queue.Queue = queue.Queue(maxsize=QUEUE_BLOCKS)
        self._incoming: queue.Queue = queue.Queue()
        # the pickling and the pipe's waits happen in threads, so that the run goes on meanwhile
        self._sender = threading.Thread(target=self._send_loop, name="slung-mj log sender", daemon=True)
        self._receiver = threading.Thread(target=self._receive_loop, name="slung-mj log receiver", daemon=True)
        self._sender.start()
        self._receiver.start()
        self._preload = tuple(preload)
        self._opened = self._closed = False
        #: the child ended before it had finished the files (killed, out of memory): they may disagree
        self.died = False
        self._errors: list[LogWriteError] = []  # write errors the child reported
        self._raised = 0  # how many of them were raised here

    @classmethod
    def start(cls, preload: tuple[str, ...] = ()) -> WriterProcess:
        """Start the child; it imports ``preload`` (module names) and waits for :meth:`open`.  A writer
        :func:`prestart` started with the same ``preload`` is taken instead (it is already warm)."""
        global _PRESTARTED
        w, _PRESTARTED = _PRESTARTED, None
        if w is not None and w._preload == tuple(preload) and w._proc.poll() is None:
            return w
        if w is not None:
            w.close()
        return cls(preload)

    def _send_loop(self) -> None:
        while True:
            item = self._outgoing.get()
            try:
                pickle.dump(item, self._to, protocol=pickle.HIGHEST_PROTOCOL)
                self._to.flush()
            except OSError:  # the child is gone; the run learns it from the receiver
                pass
            if item is None:
                with contextlib.suppress(OSError):
                    self._to.close()
                return

    def _receive_loop(self) -> None:
        while True:
            try:
                msg = pickle.load(self._from)
            except (EOFError, OSError, pickle.UnpicklingError):
                # the child closed its end: it has exited (or is exiting); reap it here, off the run's path
                with contextlib.suppress(Exception):
                    self._from.close()
                with contextlib.suppress(Exception):
                    self._proc.wait(timeout=60)
                self._incoming.put(("gone",))
                return
            self._incoming.put(msg)

    def open(self, specs: list[tuple]) -> None:
        """The sinks to open in the child: ``("module:Class", args, kwargs)``, the arguments picklable."""
        self._outgoing.put(list(specs))

    def wait_open(self, timeout: float = 120.0) -> None:
        """Wait until the child has opened every sink; raise here what opening one raised there."""
        msg = self._next(timeout)
        if msg[0] == "error":
            self._closed = True
            self._outgoing.put(None)
            self._proc.wait(timeout=30)
            raise msg[1]
        self._opened = True

    def _gone(self) -> LogWriteError:
        self.died = True
        code = self._proc.wait(timeout=30)
        return LogWriteError.with_text(None, f"could not write the logs: the log writer process ended (exit code "
                                             f"{code})")

    def _take(self, msg):
        """A message of the child's: a write error is kept aside (None), its end raised; the others returned."""
        if msg[0] == "write_error":
            self._errors.append(msg[1])
            return None
        if msg[0] == "gone":
            self._incoming.put(msg)  # for whoever asks next
            raise self._gone()
        return msg

    def _next(self, timeout: float):
        """The child's next message other than a write error."""
        while True:
            try:
                msg = self._take(self._incoming.get(timeout=timeout))
            except queue.Empty:
                raise LogWriteError.with_text(None, f"could not write the logs: the log writer process sent "
                                                    f"nothing for {timeout:g} s") from None
            if msg is not None:
                return msg

    def _raise_errors(self) -> None:
        while True:
            try:
                self._take(self._incoming.get_nowait())
            except queue.Empty:
                break
        if self._errors:
            self._raised = max(self._raised, 1)
            raise self._errors[0]

    def write_block(self, rows: list[dict], columns: dict) -> None:
        self._raise_errors()
        self._outgoing.put(columns)

    def close(self, timeout: float | None = None) -> None:
        """Finish every file and wait for the child.  A file that could not be finished raises
        LogWriteError (all of them named); another error of a sink is raised as it was."""
        if self._closed:
            return
        self._closed = True
        if timeout is None:  # the Rerun sink's own flush and disconnect wait at most this each
            from ..config import ConfigError
            from ..env import RRD_FLUSH_TIMEOUT_DEFAULT, rrd_flush_timeout

            try:
                timeout = 2 * rrd_flush_timeout() + 60.0
            except ConfigError:  # the Rerun sink refused it as it opened, and that is the run's error: close
                timeout = 2 * RRD_FLUSH_TIMEOUT_DEFAULT + 60.0
        self._outgoing.put(None)
        finished = False
        try:
            if not self._opened:  # closed before its sinks were open (the run failed first): nothing to finish
                return
            _, errors, broken = self._next(timeout)
            finished = True
        finally:
            if not finished:  # it failed: make sure it is gone
                try:
                    self._proc.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    self._proc.kill()
                    self._proc.wait()
            # once it said "closed" every file is finished: its interpreter's own exit (0.1-0.2 s) is not waited
            # for (subprocess reaps it)
            self._sender.join(timeout=5)
        if broken is not None:
            raise broken
        errors = [e.strerror for e in self._errors[self._raised:]] + errors  # not those raised at a write
        if errors:
            raise LogWriteError.with_text(None, "; ".join(errors))
