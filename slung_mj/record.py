"""The trajectory Record (columns of arrays, one row per log tick) and the Sink protocol.

The run loop samples the simulator into a :class:`Record` at the log rate; sinks
(CSV now; MCAP, Rerun and MP4 in the logging issue) read rows from it and
never touch the physics.  Every column has a unit and a frame, listed in
:data:`COLUMNS`; quantities are already converted to flight-mechanics terms
(body FRD, earth NED, Euler 3-2-1, SI).
"""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Protocol

import numpy as np

from .sim import Simulator

#: name -> (unit, description)
COLUMNS: dict[str, tuple[str, str]] = {
    "t": ("s", "sim time"),
    "x": ("m", "CG north, earth NED"), "y": ("m", "CG east"), "z": ("m", "CG down (altitude = -z)"),
    "phi": ("rad", "roll, Euler 3-2-1"), "theta": ("rad", "pitch"), "psi": ("rad", "heading"),
    "u": ("m/s", "body FRD inertial velocity"), "v": ("m/s", ""), "w": ("m/s", ""),
    "p": ("rad/s", "body FRD rates"), "q": ("rad/s", ""), "r": ("rad/s", ""),
    "airspeed": ("m/s", "true airspeed of the CG"),
    "theta_0": ("rad", "collective"), "theta_1s": ("rad", "longitudinal cyclic"),
    "theta_1c": ("rad", "lateral cyclic"), "theta_0t": ("rad", "tail-rotor collective"),
    "thrust": ("N", "main-rotor thrust"), "ct": ("-", "thrust coefficient"),
    "inflow_ratio": ("-", "lambda_0"), "beta_0": ("rad", "coning"),
    "beta_1c": ("rad", "longitudinal flapping (+ forward)"), "beta_1s": ("rad", "lateral flapping"),
    "power": ("W", "main-rotor shaft power"), "induced_power": ("W", ""), "torque": ("N m", "main-rotor torque"),
    "tail_thrust": ("N", "tail-rotor thrust (+ starboard)"),
    "tension": ("N", "sling tension at the hook"), "sling_length": ("m", "hook-to-load distance"),
    "cable_angle_long": ("rad", "theta_C, HALAS eq. 22"), "cable_angle_lat": ("rad", "phi_C, HALAS eq. 23"),
    "load_x": ("m", "load CG, earth NED"), "load_y": ("m", ""), "load_z": ("m", ""),
    "load_vx": ("m/s", "load velocity, earth NED"), "load_vy": ("m/s", ""), "load_vz": ("m/s", ""),
    "hook_x": ("m", "hook, earth NED"), "hook_y": ("m", ""), "hook_z": ("m", ""),
}


def sample(sim: Simulator) -> dict[str, float]:
    """One row of the record from the simulator's current state (call after ``sim.forward()``)."""
    fs = sim.flight_state()
    ss = sim.sling_state()
    rs = sim.rotor_state()
    c = sim.controls
    return {
        "t": fs.t, "x": fs.position[0], "y": fs.position[1], "z": fs.position[2],
        "phi": fs.euler[0], "theta": fs.euler[1], "psi": fs.euler[2],
        "u": fs.velocity_body[0], "v": fs.velocity_body[1], "w": fs.velocity_body[2],
        "p": fs.rates[0], "q": fs.rates[1], "r": fs.rates[2], "airspeed": fs.airspeed,
        "theta_0": c.theta_0, "theta_1s": c.theta_1s, "theta_1c": c.theta_1c, "theta_0t": c.theta_0t,
        "thrust": rs.thrust, "ct": rs.thrust_coefficient, "inflow_ratio": rs.inflow_ratio, "beta_0": rs.beta_0,
        "beta_1c": rs.beta_1c, "beta_1s": rs.beta_1s, "power": rs.power, "induced_power": rs.induced_power,
        "torque": rs.torque, "tail_thrust": rs.tail_thrust,
        "tension": ss.tension, "sling_length": ss.length,
        "cable_angle_long": ss.cable_angle_long, "cable_angle_lat": ss.cable_angle_lat,
        "load_x": ss.load_position[0], "load_y": ss.load_position[1], "load_z": ss.load_position[2],
        "load_vx": ss.load_velocity[0], "load_vy": ss.load_velocity[1], "load_vz": ss.load_velocity[2],
        "hook_x": ss.hook_position[0], "hook_y": ss.hook_position[1], "hook_z": ss.hook_position[2],
    }


class Sink(Protocol):
    """Receives the rows of a run as they are recorded."""

    def write(self, row: dict[str, float]) -> None: ...

    def close(self) -> None: ...


class Record:
    """Columns of floats, one row per log tick; :meth:`arrays` gives numpy arrays."""

    def __init__(self, sinks: list[Sink] | None = None):
        self._rows: dict[str, list[float]] = {name: [] for name in COLUMNS}
        self.sinks = list(sinks or [])

    def __len__(self) -> int:
        return len(self._rows["t"])

    def append(self, row: dict[str, float]) -> None:
        for name, col in self._rows.items():
            col.append(row[name])
        for s in self.sinks:
            s.write(row)

    def arrays(self) -> dict[str, np.ndarray]:
        return {name: np.asarray(col, dtype=float) for name, col in self._rows.items()}

    def close(self) -> None:
        for s in self.sinks:
            s.close()


class CsvSink:
    """Streams rows to CSV as they come, flushed every ``flush_every`` rows: a crash loses at most those."""

    def __init__(self, path: Path, flush_every: int = 50):
        self.path = Path(path)
        self._fh = open(self.path, "x", newline="")  # never overwrite a file already written
        self._w = csv.writer(self._fh)
        self._w.writerow([f"{n} [{COLUMNS[n][0]}]" for n in COLUMNS])
        self._n = 0
        self._every = flush_every

    def write(self, row: dict[str, float]) -> None:
        self._w.writerow([repr(float(row[n])) for n in COLUMNS])
        self._n += 1
        if self._n % self._every == 0:
            self._fh.flush()

    def close(self) -> None:
        if not self._fh.closed:
            self._fh.flush()
            os.fsync(self._fh.fileno())
            self._fh.close()


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename: readers never see half a file."""
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def save_npz(path: Path, arrays: dict[str, np.ndarray], meta: dict) -> None:
    """Trajectory arrays plus units and metadata (JSON in ``__meta__``) as .npz, atomically."""
    import io

    buf = io.BytesIO()
    units = json.dumps({n: COLUMNS[n][0] for n in arrays})
    np.savez_compressed(buf, **arrays, __units__=np.array(units), __meta__=np.array(json.dumps(meta)))
    write_atomic(path, buf.getvalue())


def load_npz(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """Read a trajectory written by :func:`save_npz`: (arrays, metadata)."""
    with np.load(path) as z:
        meta = json.loads(str(z["__meta__"]))
        arrays = {k: z[k] for k in z.files if not k.startswith("__")}
    return arrays, meta
