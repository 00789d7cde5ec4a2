"""Scenario sweeps: parameter grids, Latin-hypercube samples and seed studies, run serially, on a local process
pool, or on a Dask cluster, with one code path.

Each case is a run of the scenario with its own ``--set`` assignments, written to ``OUT/case-NNNN/``; one
table (``OUT/sweep.csv``) collects every case in input order: its inputs, its status and reason, and the
summary metrics.  A failed or diverged case is recorded with its reason and does not stop the sweep.
Workers are plain processes with their own simulators (MuJoCo's callback is process-wide); each case is the
same deterministic run wherever it runs, so the results equal a serial sweep's bit for bit.

Sampling: ``key=START:STOP:COUNT`` grids (all combinations), ``key=LOW:HIGH`` ranges sampled by a
Latin hypercube (``scipy.stats.qmc.LatinHypercube``, seeded), and ``seed=FIRST:LAST`` for Monte Carlo over
the run's random seed (turbulence, sensor noise).  The cases are counted before any is built (at most
:data:`MAX_CASES` unless ``max_cases`` says more, never more than :data:`MAX_CASES_CEILING`), and every
distinct grid value is checked against its field's declared range before anything runs.  They are built by
:mod:`slung_mj.runs.sweep_cases` (``SweepCase``, ``grid``, ``latin_hypercube``, ``make_cases`` and the
limits), imported here so that ``from slung_mj.runs.sweep import ...`` finds them.

Provenance.  ``OUT/sweep.json`` records the sweep (scenario, ``--set`` assignments and the hash of the
configuration they give, duration, every case's inputs); ``OUT/case-NNNN/case.json`` records the case
(scenario, SHA-256 of its resolved configuration, seed, duration, slung-mj version, and the run folder
that holds its result).  A folder that is not empty is used only with ``resume`` (the same sweep, case for
case) or ``extend`` (more cases of the same scenario, ``--set`` and duration); either way a case is kept
only if its record, its run's ``config.json`` and ``summary.json`` show the very case asked for, finished
``ok``, by this slung-mj version; any other case is run again.
"""
from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import math
import socket
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..config import ConfigError, override, to_dict
from ..files import dumps, to_json, write_atomic
from .sweep_cases import (  # noqa: F401 - the sweep's public names, re-exported
    MAX_AXIS,
    MAX_CASES,
    MAX_CASES_CEILING,
    SweepCase,
    case_difference,
    checked_cases,
    extended_cases,
    grid,
    latin_hypercube,
    make_cases,
)

#: the summary entries the table keeps
METRICS = ("sim_time", "realtime_factor", "max_cable_angle_deg", "max_tension_N", "max_tension_over_weight",
           "swing_settling_time_s", "position_error_m")

#: seconds a sweep waits for a Dask scheduler to answer before giving up: with the command's own start-up,
#: an unreachable scheduler is reported within 10 s
SCHEDULER_TIMEOUT = 8.0

MANIFEST = "sweep.json"
CASE_RECORD = "case.json"
_FORMAT = 1


# ----------------------------------------------------------------------------- provenance


def package_version() -> str:
    """slung-mj's version as installed (its distribution's metadata, as a run's ``config.json`` records it),
    else the package's ``__version__``."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("slung-mj")
    except PackageNotFoundError:
        from .. import __version__

        return __version__


def config_sha256(config: dict) -> str:
    """SHA-256 (hex) of a configuration as plain data (:func:`slung_mj.config.to_dict`, or the ``config`` of a
    run's ``config.json``): its canonical JSON (sorted keys, no spaces; floats as Python writes them, which
    read back exactly), so a configuration and its record hash alike."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def _write_json(path: Path, obj) -> None:
    """Strict JSON to ``path`` (:func:`slung_mj.files.dumps`) through a temporary file and a rename
    (:func:`slung_mj.files.write_atomic`): a reader (a resume) sees the old file or the new one, never half of
    one."""
    write_atomic(path, dumps(obj, indent=1).encode())


def _read_json(path: Path):
    """The JSON in ``path``, or None if it is missing or not JSON."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def _runs(folder: Path) -> list[str]:
    """The names of the run folders in a case folder (none if it does not exist)."""
    try:
        return sorted(p.name for p in folder.iterdir() if p.is_dir())
    except OSError:
        return []


def _row(summary: dict, run: Path | None) -> dict:
    return {"status": summary.get("status"), "reason": summary.get("reason"), "run": None if run is None else str(run),
            **{k: summary.get(k) for k in METRICS}}


def run_case(scenario: str, assignments: Sequence[str], duration: float, folder: str, inputs: dict | None = None) \
        -> dict:
    """One case, in whichever process runs it: its row of the table (status, reason, metrics). Never raises
    for a bad case: the failure is the row.

    ``duration`` [s].  ``folder/case.json`` records the case before it runs (scenario, SHA-256 of the resolved
    configuration, seed, duration, slung-mj version, the run folders already there) and, once it has run, the
    run folder that holds its result and the hash of the configuration that run's ``config.json`` records.
    """
    from .runner import Outputs, run_scenario, scenario_config
    from .scenario import get

    case = Path(folder)
    record = {"format": _FORMAT, "scenario": scenario, "config_sha256": None, "seed": None, "duration_s": duration,
              "slung_mj": package_version(), "assignments": list(assignments), "inputs": inputs or {},
              "earlier_runs": _runs(case), "run": None, "status": "running"}
    try:
        sc = get(scenario)
        cfg = scenario_config(sc, list(assignments))
        record.update(config_sha256=config_sha256(to_dict(cfg)), seed=cfg.seed)
        case.mkdir(parents=True, exist_ok=True)
        _write_json(case / CASE_RECORD, record)
        res = run_scenario(sc, assignments=list(assignments), duration=duration, out=case,
                           outputs=Outputs(csv=False, mcap=False, rrd=False, writer_process=False), keep_arrays=False)
        run = Path(res.summary["folder"]) if res.summary.get("folder") else None
        row = _row(res.summary, run)
    except Exception as exc:  # noqa: BLE001 - a case that cannot run is recorded, not fatal to the sweep
        run = None
        row = {"status": "failed", "reason": f"{type(exc).__name__}: {exc}", "run": None, **{k: None for k in METRICS}}
    if run is not None:
        # what the run itself recorded, not what was asked for: a resume compares the case with what ran
        meta = _read_json(run / "config.json")
        ran = config_sha256(meta["config"]) if isinstance(meta, dict) and isinstance(meta.get("config"), dict) \
            else None
        record.update(run=run.name, config_sha256=ran)
    record["status"] = row["status"]
    # a record that cannot be written leaves the case to be run again on resume, never kept by mistake
    with contextlib.suppress(OSError):
        case.mkdir(parents=True, exist_ok=True)
        _write_json(case / CASE_RECORD, record)
    return row


def _candidate_runs(folder: Path, rec: dict) -> list:
    """The names of the run folders that may hold the case's result: the record's run, or, where the sweep
    stopped between the run's end and the record's update, the runs in ``folder`` that the record's attempt
    made (those not listed as earlier); none where the record can tell neither."""
    earlier = rec.get("earlier_runs") if isinstance(rec.get("earlier_runs"), list) else None
    if rec.get("run"):
        return [rec["run"]]
    if earlier is not None:
        return [n for n in _runs(folder) if n not in earlier]
    return []


def _finished_run_row(folder: Path, name, expect: dict, config_hash: str) -> dict | None:
    """The row of run folder ``folder/name`` if its ``config.json`` records the scenario and version
    ``expect`` asks for and a configuration hashing to ``config_hash``, and its ``summary.json`` status ok;
    else None (also for a name that is not a plain folder name: a record is not trusted to point elsewhere)."""
    if not isinstance(name, str) or Path(name).name != name or name in (".", ".."):
        return None
    run = folder / name
    meta, summary = _read_json(run / "config.json"), _read_json(run / "summary.json")
    if not (isinstance(meta, dict) and isinstance(summary, dict) and isinstance(meta.get("config"), dict)):
        return None
    try:
        ran = config_sha256(meta["config"])
    except ValueError:  # a non-finite number: not a configuration slung-mj accepts
        return None
    versions = meta.get("versions") if isinstance(meta.get("versions"), dict) else {}
    if (meta.get("scenario"), ran, versions.get("slung-mj", expect["slung_mj"])) \
            != (expect["scenario"], config_hash, expect["slung_mj"]):
        return None
    if summary.get("status") == "ok":
        return _row(summary, run)
    return None


def _kept_row(folder: Path, expect: dict, resolve: Callable[[], tuple[str, int] | None]) -> dict | None:
    """The row of case folder ``folder`` if it holds the very case asked for, finished ok; else None.

    ``expect``: the record's scenario, duration, version and format; ``resolve()``: the (configuration hash,
    seed) the case asks for, computed only for a folder whose record agrees so far.  The record's run (or,
    where the sweep stopped between the run's end and the record's, a run the record's attempt made) must
    have a ``config.json`` of that scenario, configuration and version and a ``summary.json`` with status ok.
    """
    rec = _read_json(folder / CASE_RECORD)
    if not isinstance(rec, dict) or any(rec.get(k) != v for k, v in expect.items()):
        return None
    if rec.get("status") not in ("ok", "running"):
        return None
    want = resolve()
    if want is None or (rec.get("config_sha256"), rec.get("seed")) != want:
        return None
    for name in _candidate_runs(folder, rec):
        row = _finished_run_row(folder, name, expect, want[0])
        if row is not None:
            return row
    return None


# ----------------------------------------------------------------------------- plan and run


@dataclass
class SweepPlan:
    """What a sweep does in its folder, decided before anything is written: every case its table lists (in
    order; a case's index names its folder), the rows kept from the folder, and the cases to run."""

    scenario: str
    out: Path
    duration: float  #: sim time per case [s]
    sets: tuple[str, ...]
    base_sha256: str  #: of the configuration the cases start from (scenario and ``sets``)
    cases: list[SweepCase]
    kept: dict[int, dict]
    todo: list[SweepCase]
    held: int = 0  #: the cases of the sweep the folder held before
    #: for a table of an extended sweep, whose cases set different keys: the value of a key a case leaves alone
    defaults: dict = field(default_factory=dict)

    @property
    def added(self) -> int:
        """The cases this sweep adds to the folder's."""
        return len(self.cases) - self.held

    def manifest(self) -> dict:
        return {"format": _FORMAT, "scenario": self.scenario, "duration_s": self.duration, "sets": list(self.sets),
                "base_config_sha256": self.base_sha256, "slung_mj": package_version(),
                "cases": [{"case": c.index, "inputs": c.inputs} for c in self.cases]}


def _read_manifest(out: Path) -> tuple[dict, list[SweepCase]]:
    man = _read_json(out / MANIFEST)
    if man is None:
        why = "unreadable" if (out / MANIFEST).exists() else "missing"
        raise ConfigError(f"--out {out}: not empty, and its {MANIFEST} is {why}: not a sweep folder (or one from "
                          f"before sweeps were recorded); give another --out")
    try:
        if man["format"] != _FORMAT:
            raise ValueError(f"format {man['format']!r}, this slung-mj reads {_FORMAT}")
        held = [SweepCase(int(c["case"]), {str(k): float(v) for k, v in c["inputs"].items()}) for c in man["cases"]]
        str(man["scenario"]), float(man["duration_s"]), list(man["sets"])
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise ConfigError(f"--out {out}: {MANIFEST} is not a sweep record this slung-mj reads ({exc}); give "
                          f"another --out") from None
    return man, held


def _check_same_base(man: dict, out: Path, scenario: str, duration: float, sets: Sequence[str], base: str) -> None:
    """The folder's sweep and this one: the same scenario, duration and starting configuration, or ConfigError.
    The ``--set`` text may differ if it gives the same configuration; the configuration may differ (a new
    slung-mj) if the text is the same: its cases then differ from their records and are run again."""
    if man["scenario"] != scenario:
        raise ConfigError(f"--out {out}: holds a sweep of scenario {man['scenario']!r}, not {scenario!r}; give "
                          f"another --out")
    if float(man["duration_s"]) != duration:
        raise ConfigError(f"--out {out}: its sweep's cases run {float(man['duration_s']):g} s, this one's "
                          f"{duration:g} s (--duration); give another --out")
    if list(man["sets"]) != list(sets) and man.get("base_config_sha256") != base:
        raise ConfigError(f"--out {out}: its sweep has --set {' '.join(man['sets']) or '(none)'}, this one "
                          f"{' '.join(sets) or '(none)'}: another starting configuration; give another --out")


def _folder_cases(out: Path, cases: list[SweepCase], base, *, scenario: str, duration: float, sets: tuple[str, ...],
                  base_sha: str, resume: bool, extend: bool) -> tuple[list[SweepCase], list[SweepCase], dict]:
    """What ``out`` makes of this sweep's ``cases``: ``(cases the table lists, cases the folder held before,
    defaults of an extended table)``.  An empty or missing folder holds none; one that is not empty needs
    ``resume`` (its cases must be these, case for case) or ``extend`` (these are added), and a sweep of the
    same scenario, duration [s] and starting configuration; ConfigError otherwise."""
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out}: a file, not a folder")
    if not (out.is_dir() and any(out.iterdir())):
        return cases, [], {}
    if not (resume or extend):
        what = f"a sweep of {len(m.get('cases', []))} cases" if isinstance(m := _read_json(out / MANIFEST), dict) \
            else "files"
        raise ConfigError(f"--out {out}: not empty (holds {what}); --resume finishes the sweep there, --extend "
                          f"adds cases to it, or give another --out")
    man, held = _read_manifest(out)
    _check_same_base(man, out, scenario, duration, sets, base_sha)
    if extend:
        union, defaults = extended_cases(held, cases, base)
        return union, held, defaults
    if len(held) != len(cases) or any((h.index, h.inputs) != (c.index, c.inputs)
                                      for h, c in zip(held, cases, strict=True)):
        raise ConfigError(f"--out {out}: holds another sweep ({case_difference(held, cases)}); --extend adds this "
                          f"sweep's cases to it, or give another --out")
    return cases, held, {}


def _kept_and_todo(cases: list[SweepCase], out: Path, base, expect: dict, *,
               held: bool) -> tuple[dict[int, dict], list[SweepCase]]:
    """The rows kept from the folder's case folders (by case index) and the cases to run: a case is kept
    only where the folder ``held`` cases and its folder shows it finished ok (:func:`_kept_row`)."""
    kept, todo = {}, []
    for c in cases:
        def resolve(c: SweepCase = c) -> tuple[str, int] | None:
            try:
                cfg = override(base, c.assignments)
            except ConfigError:  # a case that cannot be configured never finished
                return None
            return config_sha256(to_dict(cfg)), cfg.seed

        row = _kept_row(out / f"case-{c.index:04d}", expect, resolve) if held else None
        if row is None:
            todo.append(c)
        else:
            kept[c.index] = row
    return kept, todo


def plan_sweep(scenario: str, cases: Sequence[SweepCase], out: Path, *, duration: float | None = None,
               sets: Sequence[str] = (), resume: bool = False, extend: bool = False) -> SweepPlan:
    """Decide what a sweep does in ``out``, writing nothing; ConfigError for a folder it must not use.

    An empty or missing ``out``: every case runs.  A folder that is not empty needs ``resume`` or ``extend``
    and must hold a sweep (``sweep.json``) of the same scenario, ``sets`` and ``duration`` [s] (default the
    scenario's).  ``resume``: its cases must be this sweep's, case for case.  ``extend``: this sweep's cases
    that the folder lacks are added after its own (numbered on), so its table lists both; a case that sets
    the same values as one it holds is that case.  Either way a held case is kept if its record shows this
    case finished ok by this slung-mj version, and run again otherwise.
    """
    from .runner import MAX_DURATION, scenario_config
    from .scenario import get

    sc = get(scenario)
    duration = float(sc.duration if duration is None else duration)
    if not 0 < duration <= MAX_DURATION:  # also refuses NaN
        raise ConfigError(f"--duration = {duration:g} s: must be a positive time up to {MAX_DURATION:g} s")
    sets = tuple(sets)
    base = scenario_config(sc, list(sets))
    base_sha = config_sha256(to_dict(base))
    cases = checked_cases(cases)
    out = Path(out)
    cases, held, defaults = _folder_cases(out, cases, base, scenario=scenario, duration=duration, sets=sets,
                                          base_sha=base_sha, resume=resume, extend=extend)
    expect = {"format": _FORMAT, "scenario": scenario, "duration_s": duration, "slung_mj": package_version()}
    kept, todo = _kept_and_todo(cases, out, base, expect, held=bool(held))
    return SweepPlan(scenario, out, duration, sets, base_sha, cases, kept, todo, len(held), defaults)


def _identity(address: str, timeout: float) -> dict:
    """The ``identity`` reply of the Dask server at ``address``, within ``timeout`` [s] all told (TimeoutError
    after it).  ``Client(address, timeout=...)`` bounds only the connection: a server that accepts it and never
    answers (a port of something else, a scheduler that hangs) would hold the Client for ever."""
    import asyncio
    import threading

    from distributed.comm import connect

    async def ask() -> dict:
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity"})
            return await comm.read()
        finally:
            comm.abort()

    async def bounded() -> dict:
        return await asyncio.wait_for(ask(), timeout)

    # a thread of its own, with its own event loop: the caller may be inside one (a notebook)
    result: dict = {}

    def target() -> None:
        try:
            result["reply"] = asyncio.run(bounded())
        except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
            result["error"] = exc

    thread = threading.Thread(target=target, name="slung-mj scheduler probe", daemon=True)
    thread.start()
    thread.join(timeout + 1.0)
    if "error" in result:
        raise result["error"]
    if "reply" not in result:
        raise TimeoutError(f"no reply in {timeout:g} s")
    return result["reply"]


def connect_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT):
    """A ``dask.distributed.Client`` of the scheduler at ``address`` (``tcp://host:8786``, ``host:8786``);
    ConfigError within about ``timeout`` [s] if the address is malformed, nothing answers there, or what answers
    is not a Dask scheduler."""
    try:
        from dask.distributed import Client
        from distributed.comm import parse_address
        from distributed.comm.addressing import parse_host_port
    except ImportError:
        raise ConfigError("--scheduler: needs dask.distributed (pip install 'dask[distributed]')") from None
    option = f"--scheduler {address}"
    try:
        scheme, loc = parse_address(address)
        host, port = parse_host_port(loc) if scheme in ("tcp", "tls") else (None, None)
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"{option}: {exc}; expected an address such as tcp://host:8786") from None
    if scheme in ("tcp", "tls") and (not host or not 0 < port < 65536):
        raise ConfigError(f"{option}: expected an address such as tcp://host:8786 (a host, a port 1 to 65535)")
    deadline = time.monotonic() + timeout
    if host:
        # distributed retries a refused connection until its timeout: a plain TCP connection first makes a
        # closed port (or an unknown host) fail at once
        try:
            with socket.create_connection((host, port), timeout=timeout):
                pass
        except OSError as exc:
            raise ConfigError(f"{option}: no scheduler answers at {host}:{port} ({exc.strerror or exc})") from None
    try:
        reply = _identity(address, max(0.5, deadline - time.monotonic()))
    except Exception as exc:  # noqa: BLE001 - whatever failed, no scheduler is to be had there
        raise ConfigError(f"{option}: no Dask scheduler answered within {timeout:g} s "
                          f"({type(exc).__name__}{f': {exc}' if str(exc) else ''})") from None
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        what = reply.get("type") if isinstance(reply, dict) else None
        raise ConfigError(f"{option}: answers as {what or 'something else'}, not as a Dask scheduler")
    try:
        return Client(address, timeout=max(1.0, deadline - time.monotonic()))
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError(f"{option}: no Dask scheduler answered within {timeout:g} s ({exc})") from None


def _write_manifest(plan: SweepPlan) -> None:
    """``sweep.json`` in the plan's folder (made if missing); ConfigError if the folder cannot be written."""
    try:
        plan.out.mkdir(parents=True, exist_ok=True)
        _write_json(plan.out / MANIFEST, plan.manifest())
    except OSError as exc:
        raise ConfigError(f"--out {plan.out}: cannot write the sweep there ({exc.strerror or exc})") from None


def _run_on_cluster(client, args: list[tuple], progress: Callable[[int], None] | None) -> list[dict]:
    """:func:`run_case` of each argument tuple on a Dask cluster; the rows in the order of ``args``
    (``progress(1)`` as each case finishes, in whatever order they do)."""
    from dask.distributed import as_completed

    futures = client.map(run_case, *zip(*args, strict=True), pure=False) if args else []
    if progress:
        for _ in as_completed(futures):
            progress(1)
    return client.gather(futures)


def _run_in_pool(args: list[tuple], workers: int, progress: Callable[[int], None] | None) -> list[dict]:
    """:func:`run_case` of each argument tuple on a pool of up to ``workers`` spawned processes (each with
    its own MuJoCo callback); the rows in the order of ``args``."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=min(workers, len(args)),
                             mp_context=multiprocessing.get_context("spawn")) as pool:
        results = []
        for r in pool.map(run_case, *zip(*args, strict=True)):
            results.append(r)
            if progress:
                progress(1)
    return results


def _run_serially(args: list[tuple], progress: Callable[[int], None] | None) -> list[dict]:
    """:func:`run_case` of each argument tuple in this process, in order."""
    results = []
    for a in args:
        results.append(run_case(*a))
        if progress:
            progress(1)
    return results


def _table(plan: SweepPlan, results: list[dict]) -> list[dict]:
    """The sweep's table in case order: each case's number, inputs (an extended sweep's defaults for the keys
    a case leaves alone, in one column order on every row) and its row, kept or just run."""
    rows = dict(plan.kept) | {c.index: r for c, r in zip(plan.todo, results, strict=True)}
    table = [to_json({"case": c.index, **{k: v for k, v in plan.defaults.items() if k not in c.inputs}, **c.inputs,
                      **rows[c.index]}) for c in plan.cases]
    if plan.defaults:  # the inputs in one order on every row
        order = ["case", *plan.defaults]
        table = [{k: r[k] for k in order} | r for r in table]
    return table


def execute(plan: SweepPlan, *, workers: int | None = None, client=None,
            progress: Callable[[int], None] | None = None) -> list[dict]:
    """Carry out ``plan``: write ``sweep.json``, run ``plan.todo`` (serially; ``workers`` > 1: a local
    process pool; ``client``: a Dask cluster), write ``sweep.csv`` and ``sweep.parquet``.  Returns the rows in
    the table's order; ``progress(1)`` after each case run."""
    _write_manifest(plan)
    args = [(plan.scenario, [*plan.sets, *c.assignments], plan.duration, str(plan.out / f"case-{c.index:04d}"),
             c.inputs) for c in plan.todo]
    if client is not None:
        results = _run_on_cluster(client, args, progress)
    elif workers and workers > 1 and len(args) > 1:
        results = _run_in_pool(args, workers, progress)
    else:
        results = _run_serially(args, progress)
    table = _table(plan, results)
    _write_table(plan.out / "sweep.csv", table)
    _write_parquet(plan.out / "sweep.parquet", table)
    return table


def run_sweep(scenario: str, cases: Sequence[SweepCase], out: Path, *, duration: float | None = None,
              sets: Sequence[str] = (), workers: int | None = None, scheduler: str | None = None, client=None,
              resume: bool = False, extend: bool = False, progress: Callable[[int], None] | None = None) -> list[dict]:
    """Run ``cases`` of ``scenario`` (with ``sets`` before each case's inputs) and write ``out/sweep.csv``:
    :func:`plan_sweep` (``resume``, ``extend``: what a folder that is not empty allows), then :func:`execute`.

    Serial by default; ``workers`` > 1: a local process pool; ``scheduler`` (an address, connected to before
    anything is written) or ``client`` (a ``dask.distributed.Client``): a Dask cluster.  ``duration`` [s].
    Returns the rows in input order.
    """
    plan = plan_sweep(scenario, cases, out, duration=duration, sets=sets, resume=resume, extend=extend)
    own = connect_scheduler(scheduler) if client is None and scheduler is not None else None
    try:
        return execute(plan, workers=workers, client=client or own, progress=progress)
    finally:
        if own is not None:
            own.close()


# ----------------------------------------------------------------------------- tables


def _columns(table: list[dict]) -> dict[str, list]:
    """The table by column, in the order the keys first appear; a missing value or NaN is None."""
    keys: list[str] = []
    for row in table:
        keys += [k for k in row if k not in keys]
    return {k: [None if (v := row.get(k)) is None or (isinstance(v, float) and math.isnan(v)) else v for row in table]
            for k in keys}


def _write_table(path: Path, table: list[dict]) -> None:
    """The table as CSV, written whole then renamed into place (:func:`slung_mj.files.write_atomic`)."""
    cols = _columns(table)
    text = io.StringIO(newline="")
    w = csv.writer(text)
    w.writerow(cols)
    w.writerows(zip(*(["" if v is None else v for v in c] for c in cols.values()), strict=True))
    write_atomic(path, text.getvalue().encode())


def _write_parquet(path: Path, table: list[dict]) -> None:
    """The same table as Parquet (pyarrow, which rerun-sdk brings), written whole then renamed into place."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols = _columns(table)
    for k, values in cols.items():
        if any(isinstance(v, str) for v in values):  # a column of text and numbers (a reason) is text
            cols[k] = [None if v is None else str(v) for v in values]
    buf = io.BytesIO()
    pq.write_table(pa.table(cols), buf)
    write_atomic(path, buf.getvalue())
