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
    "hook_fx": ("N", "sling force on the helicopter at the hook, body FRD"), "hook_fy": ("N", ""), "hook_fz": ("N", ""),
    "hook_mx": ("N m", "its moment about the CG, body FRD"), "hook_my": ("N m", ""), "hook_mz": ("N m", ""),
    "ap_theta_0": ("rad", "autopilot (stabiliser) command"), "ap_theta_1s": ("rad", ""), "ap_theta_1c": ("rad", ""),
    "ap_theta_0t": ("rad", ""),
    "pilot_theta_0": ("rad", "pilot input added to the autopilot"), "pilot_theta_1s": ("rad", ""),
    "pilot_theta_1c": ("rad", ""), "pilot_theta_0t": ("rad", ""),
    "wind_n": ("m/s", "wind, earth NED"), "wind_e": ("m/s", ""), "wind_d": ("m/s", ""),
}

#: name -> (unit, description) of the array-valued channels (one array per row)
VECTORS: dict[str, tuple[str, str]] = {
    "qpos": ("SI", "MuJoCo generalized positions (world frame, quaternions w-x-y-z): for exact replay"),
    "sling_points": ("m", "sling polyline hook -> load, earth NED, flattened (K x 3)"),
    "segment_tensions": ("N", "tension in each chain link, hook first (tendon slings: one value)"),
    "load_quat": ("-", "load attitude, MuJoCo world, quaternion w-x-y-z"),
}


#: channel -> the record fields it carries (MCAP topics and Rerun plot groups use the same grouping)
TOPICS: dict[str, tuple[str, ...]] = {
    "/helicopter/state": ("t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "airspeed"),
    "/load/state": ("t", "load_x", "load_y", "load_z", "load_vx", "load_vy", "load_vz", "load_quat"),
    "/sling/state": ("t", "tension", "sling_length", "cable_angle_long", "cable_angle_lat", "hook_x", "hook_y",
                     "hook_z", "sling_points", "segment_tensions"),
    "/controls/pilot": ("t", "pilot_theta_0", "pilot_theta_1s", "pilot_theta_1c", "pilot_theta_0t"),
    "/controls/autopilot": ("t", "ap_theta_0", "ap_theta_1s", "ap_theta_1c", "ap_theta_0t"),
    "/controls/applied": ("t", "theta_0", "theta_1s", "theta_1c", "theta_0t"),
    "/rotor/main": ("t", "thrust", "ct", "inflow_ratio", "beta_0", "beta_1c", "beta_1s", "power", "induced_power",
                    "torque"),
    "/rotor/tail": ("t", "tail_thrust"),
    "/hook/reaction": ("t", "hook_fx", "hook_fy", "hook_fz", "hook_mx", "hook_my", "hook_mz"),
    "/wind": ("t", "wind_n", "wind_e", "wind_d"),
    "/mujoco/qpos": ("t", "qpos"),
}


def sample(sim: Simulator, autopilot=None, pilot=None) -> dict:
    """One row of the record from the simulator's current state (call after ``sim.forward()``).

    Args:
        autopilot, pilot: the two parts of the applied controls (4 values each) [rad].
    Returns:
        floats for :data:`COLUMNS` and numpy arrays for :data:`VECTORS`.
    """
    fs = sim.flight_state()
    hf, hm = sim.hook_reaction()
    ap = tuple(autopilot) if autopilot is not None else sim.controls.as_tuple()
    pl = tuple(pilot) if pilot is not None else (0.0, 0.0, 0.0, 0.0)
    wind = sim.config.wind.velocity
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
        "hook_fx": float(hf[0]), "hook_fy": float(hf[1]), "hook_fz": float(hf[2]),
        "hook_mx": float(hm[0]), "hook_my": float(hm[1]), "hook_mz": float(hm[2]),
        "ap_theta_0": ap[0], "ap_theta_1s": ap[1], "ap_theta_1c": ap[2], "ap_theta_0t": ap[3],
        "pilot_theta_0": pl[0], "pilot_theta_1s": pl[1], "pilot_theta_1c": pl[2], "pilot_theta_0t": pl[3],
        "wind_n": wind[0], "wind_e": wind[1], "wind_d": wind[2],
        "qpos": np.array(sim.data.qpos, dtype=float),
        "sling_points": sim.sling_points().reshape(-1),
        "segment_tensions": np.asarray(sim.segment_tensions(), dtype=float).reshape(-1),
        "load_quat": np.array(sim.data.xquat[sim.load_bid] if sim.has_load else (1.0, 0.0, 0.0, 0.0), dtype=float),
    }


def scene_info(cfg) -> dict:
    """Geometry the 3D sinks draw (MCAP scene, Rerun), from a configuration: sizes [m], MuJoCo body axes (FLU)."""
    af = cfg.airframe
    g = af.geometry
    hub, tail = af.main_rotor.hub_position, af.tail_rotor.hub_position
    return {
        "fuselage": (g.fuselage_length, g.fuselage_width, g.fuselage_height),
        "hub_flu": (hub[0], -hub[1], -hub[2]),
        "tail_flu": (tail[0], -tail[1], -tail[2]),
        "rotor_radius": af.main_rotor.radius, "tail_radius": af.tail_rotor.radius,
        "load_kind": cfg.load.kind, "load_size": tuple(cfg.load.size),
    }


class Sink(Protocol):
    """Receives the rows of a run as they are recorded."""

    def write(self, row: dict[str, float]) -> None: ...

    def close(self) -> None: ...


class Record:
    """Columns of floats, one row per log tick; :meth:`arrays` gives numpy arrays."""

    def __init__(self, sinks: list[Sink] | None = None):
        self._rows: dict[str, list] = {name: [] for name in (*COLUMNS, *VECTORS)}
        self.sinks = list(sinks or [])

    def __len__(self) -> int:
        return len(self._rows["t"])

    def append(self, row: dict[str, float]) -> None:
        for name, col in self._rows.items():
            col.append(row[name])
        for s in self.sinks:
            s.write(row)

    def arrays(self) -> dict[str, np.ndarray]:
        """Scalar columns as shape (T,), array channels as (T, k)."""
        out = {}
        for name, col in self._rows.items():
            if name in VECTORS:
                out[name] = np.array(col, dtype=float) if col else np.zeros((0, 0))
            else:
                out[name] = np.asarray(col, dtype=float)
        return out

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
    units = json.dumps({n: (COLUMNS.get(n) or VECTORS[n])[0] for n in arrays})
    np.savez_compressed(buf, **arrays, __units__=np.array(units), __meta__=np.array(json.dumps(meta)))
    write_atomic(path, buf.getvalue())


def load_npz(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """Read a trajectory written by :func:`save_npz`: (arrays, metadata)."""
    with np.load(path) as z:
        meta = json.loads(str(z["__meta__"]))
        arrays = {k: z[k] for k in z.files if not k.startswith("__")}
    return arrays, meta
