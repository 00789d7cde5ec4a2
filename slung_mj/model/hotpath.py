"""The compiled force callback: ``_hotpath.c``, built with the package, loaded with ctypes.

What it is
----------
:meth:`Simulator._apply_forces <slung_mj.model.sim.Simulator._apply_forces>` computes the rotor, tail-rotor
and airframe loads (and an elastic tendon's tension and a point load's drag) in Python at every physics
step, about 15 us a step.  ``_hotpath.c`` is the same computation in C, expression by expression in Python's
order of evaluation and built without fused multiply-adds, so its doubles are Python's: the golden
trajectories (``tests/golden``) are bit-identical either way, and ``tests/test_hotpath.py`` compares the two
on random states and controls.  It is installed as MuJoCo's ``mjcb_control`` (a C function pointer, so a
step never enters Python), and finds each simulator by its ``MjData`` address, so any number of simulators
share a process as before. It covers the elastic tendon's tension, the point and box loads' drag and the box's
swivel torque, for a load on a tendon or a chain (the chain's motion through MuJoCo's own
``mj_objectVelocity``, as Python calls it); a sling or load kind whose methods are not those it reproduces (a
new kind) has its Python part called back through a ctypes callback; a simulator it cannot take at all (more
surfaces than it has room for) runs its whole callback in Python.

The Python models stay the reference and the owners of every parameter: :func:`attach` copies their
attributes into the C structure, and :func:`sync` copies the C results (the last evaluation's diagnostics
and the inflow warm starts) back, so ``Simulator.rotor_state()`` reads the same either way.  The copy is made
when the simulator is built: a parameter is changed through the configuration (a new simulator), not by
assigning to a model's attribute afterwards.  What changes during a run reaches the C code as it changes: the
controls, the air, the held loads and applied wrench (the Simulator's setters), the hoist's rope (the elastic
sling's ``_rope`` array, which it reads in place).

Non-finite states
-----------------
A NaN or infinite state, control or wind (a run that diverged, a state set by hand) gives NaN or infinite
actuator values, as the Python callback gives: MuJoCo then warns (``BADCTRL``, ``BADQACC``) and a run ends as
``diverged`` with that reason.  The two table lookups that take an index from a double (the compressibility
power against the advance ratio, the fuselage tables against the angles) check for NaN and clamp the index
before they read, so that no input makes the C code read outside a table.

Choosing
--------
Read when the first simulator of a process is built, each checked (a bad value raises
:class:`~slung_mj.config.ConfigError`, exit 2 on the command line):

* ``SLUNG_MJ_HOTPATH``: ``0``, ``false``, ``no`` or ``off`` keeps the Python callback; ``1``, ``true``,
  ``yes``, ``on`` or unset uses the compiled one where it is built.  A build without the compiled library (no C
  compiler when the package was installed: the extension is optional) runs in Python, which
  :func:`available` reports.
* ``SLUNG_MJ_HOTPATH_LIBRARY``: the path of another build of ``_hotpath.c`` to load instead of the installed
  one, e.g. the AddressSanitizer build of ``tests/asan/run.sh``; it must load and match this version's layout.
"""
from __future__ import annotations

import ctypes
import importlib.machinery
import logging
import os
import weakref
from pathlib import Path

import numpy as np

from ..config import ConfigError

_log = logging.getLogger("slung_mj.hotpath")

MAX_SURFACES = 8
MAX_PARTS = 3 + MAX_SURFACES
MAX_TABLE = 16
MODE_AERO, MODE_FROZEN, MODE_APPLIED, MODE_QUIET, MODE_PYTHON = range(5)
REST_ELASTIC, REST_DRAG, REST_PYTHON, REST_BODY_VELOCITY, REST_BOX_DRAG, REST_SWIVEL = 1, 2, 4, 8, 16, 32
MOUNTS = {"free": 0, "translating": 1, "fixed": 2}

_D = ctypes.c_double
_I = ctypes.c_int
_P = ctypes.POINTER(ctypes.c_double)
PYTHON_CB = ctypes.CFUNCTYPE(None, ctypes.c_void_p)
TABLE_CB = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int)


class _Table(ctypes.Structure):
    _fields_ = [("x", _D * MAX_TABLE), ("y", _D * MAX_TABLE), ("n", _I), ("pad", _I)]


def _doubles(*names):
    return [(n, _D) for n in names]


class SlungSim(ctypes.Structure):
    """``SlungSim`` of ``_hotpath.c``, field for field (the library's ``slung_sizeof`` checks the size)."""

    _fields_ = [
        *_doubles("mr_tip", "mr_omega", "mr_k_ct", "mr_twist", "mr_gamma", "mr_lb2", "mr_s_beta",
                  "mr_hub_stiffness", "mr_kappa", "mr_delta0", "mr_delta2", "mr_mirror", "mr_force_scale",
                  "mr_power_scale", "mr_sigma", "mr_kx", "mr_k_profile"),
        ("mr_dcp", _P), ("mr_dcp_n", _I), ("pad0", _I),
        *_doubles("mu_step", "mu_max"),
        *_doubles("tr_tip", "tr_omega", "tr_k_ct", "tr_twist", "tr_kappa", "tr_delta0", "tr_delta2",
                  "tr_torque_sign", "tr_blockage", "tr_g", "tr_k3", "tr_force_scale", "tr_power_scale",
                  "tr_sigma"),
        ("af_fpos", _D * 3), ("af_table_scale", _D * 5), ("af_poly", (_D * 4) * 5), ("af_blend", _D * 2),
        *_doubles("af_half_rho", "af_drag_area"),
        ("af_polynomial", _I), ("af_nsurf", _I),
        ("af_surf", (_D * 9) * MAX_SURFACES),
        ("af_tables", _Table * 5),
        ("hub", _D * 3), ("tail", _D * 3), ("cs", _D * 2), *_doubles("rate_c", "rate_tilt", "yaw_arm"),
        ("tail_q", _I), ("mode", _I),
        ("controls", _D * 4), ("wind_world", _D * 3), ("applied", _D * 6), ("frozen", _D * 14),
        ("has_part_air", _I), ("nparts", _I),
        ("part_air", (_D * 3) * MAX_PARTS),
        ("has_load_air", _I), ("rest", _I),
        ("load_air", _D * 3),
        *_doubles("lam", "lam_t"),
        *_doubles("thrust", "ct", "inflow", "induced_velocity", "beta_0", "beta_1c", "beta_1s", "power",
                  "induced_power", "profile_power", "torque", "advance_ratio", "compressibility_power"),
        ("vortex_ring", _I), ("pad1", _I),
        *_doubles("t_thrust", "t_rotor_thrust", "t_ct", "t_inflow", "t_beta_0", "t_power", "t_torque"),
        ("d", ctypes.c_void_p), ("xmat", _P), ("qvel", _P), ("ctrl", _P), ("xfrc", _P),
        ("ten_length", _P), ("ten_velocity", _P), ("rope", _P),
        ("mount", _I), ("ctrl_sling", _I),
        ("load_vadr", _I), ("pad2", _I),
        *_doubles("load_drag", "load_cd0"),
        ("python_rest", PYTHON_CB), ("fill_table", TABLE_CB),
        ("object_velocity", ctypes.c_void_p), ("load_bid", _I), ("obj_body", _I),
        ("load_xmat", _P), ("heli_xfrc", _P), *_doubles("load_cda", "yaw_stiffness", "yaw_damping"),
    ]


# ----------------------------------------------------------------------------- the library

_LIB: ctypes.CDLL | None = None
_TRIED = False


def _library_path() -> Path | None:
    here = Path(__file__).parent
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        p = here / f"_hotpath{suffix}"
        if p.exists():
            return p
    return None


HOTPATH = "SLUNG_MJ_HOTPATH"
HOTPATH_LIBRARY = "SLUNG_MJ_HOTPATH_LIBRARY"
#: SLUNG_MJ_HOTPATH's values (stripped, lower case; empty counts as unset, the compiled callback)
HOTPATH_OFF = ("0", "false", "no", "off")
HOTPATH_ON = ("1", "true", "yes", "on")


def _wanted() -> tuple[bool, Path | None]:
    """(whether the compiled callback is wanted, the library ``SLUNG_MJ_HOTPATH_LIBRARY`` names or None), from
    the environment; raises ConfigError for a value it does not know."""
    raw = os.environ.get(HOTPATH, "")
    value = raw.strip().lower()
    if value and value not in HOTPATH_OFF + HOTPATH_ON:
        raise ConfigError(f"{HOTPATH} = {raw!r}: unknown; allowed: {', '.join(HOTPATH_OFF)} (the Python force "
                          f"callback) or {', '.join(HOTPATH_ON)} (the compiled one), or unset it")
    wanted = value not in HOTPATH_OFF
    raw_lib = os.environ.get(HOTPATH_LIBRARY, "")
    if not raw_lib.strip():
        return wanted, None
    allowed = f"allowed: the path of a shared library built from {Path(__file__).with_name('_hotpath.c')}, or unset"
    if not wanted:
        raise ConfigError(f"{HOTPATH_LIBRARY} = {raw_lib!r} with {HOTPATH} = {raw!r}: the one names a compiled "
                          f"callback to load, the other asks for the Python one; unset one of them")
    path = Path(raw_lib)
    if not path.is_file():
        raise ConfigError(f"{HOTPATH_LIBRARY} = {raw_lib!r}: no such file; {allowed}")
    return True, path


def library() -> ctypes.CDLL | None:
    """The compiled library, or None (not built, or ``SLUNG_MJ_HOTPATH=0``).

    Raises ConfigError for an unknown ``SLUNG_MJ_HOTPATH``, and for a ``SLUNG_MJ_HOTPATH_LIBRARY`` that does
    not load or does not match (asked for by name, it is not replaced by the Python callback in silence);
    nothing is remembered then, so every simulator of the process says why.
    """
    global _LIB, _TRIED
    if _TRIED:
        return _LIB
    wanted, named = _wanted()
    lib = _load(named) if wanted else None
    _LIB, _TRIED = lib, True
    return lib


def _load(named: Path | None) -> ctypes.CDLL | None:
    """The library ``named`` (raising ConfigError where it does not fit), or the installed one (None where it
    is not built or does not fit this version: the Python callback then runs, with a warning)."""
    path = named or _library_path()
    if path is None:
        _log.info("the compiled force callback is not built: the force callback runs in Python")
        return None
    try:
        lib = ctypes.CDLL(str(path))
        lib.slung_sizeof.restype = ctypes.c_size_t
    except (OSError, AttributeError) as exc:
        if named is None:
            raise
        raise ConfigError(f"{HOTPATH_LIBRARY} = {str(named)!r}: cannot be loaded as the compiled force callback "
                          f"({exc})") from None
    if lib.slung_sizeof() != ctypes.sizeof(SlungSim):
        text = (f"{path} does not match this version of slung_mj (structure size {lib.slung_sizeof()}, expected "
                f"{ctypes.sizeof(SlungSim)})")
        if named is not None:
            raise ConfigError(f"{HOTPATH_LIBRARY}: {text}; rebuild it from this version's _hotpath.c")
        _log.warning("%s: the force callback runs in Python; reinstall the package", text)
        return None
    lib.slung_register.argtypes = [ctypes.POINTER(SlungSim)]
    lib.slung_register.restype = ctypes.c_int
    lib.slung_unregister.argtypes = [ctypes.c_void_p]
    lib.slung_wrench.argtypes = [ctypes.POINTER(SlungSim), _P, _P, _P]
    lib.slung_count.restype = ctypes.c_int
    lib.slung_cb.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
    lib.slung_cb.restype = None
    _OBJECT_VELOCITY["address"] = _object_velocity()
    return lib


def _object_velocity() -> int | None:
    """The address of MuJoCo's ``mj_objectVelocity`` in the library the bindings use (None if not found)."""
    import mujoco

    for path in sorted(Path(mujoco.__file__).parent.glob("*mujoco*")):
        if path.suffix in (".so", ".dylib", ".dll") or ".so." in path.name:
            try:
                return ctypes.cast(ctypes.CDLL(str(path)).mj_objectVelocity, ctypes.c_void_p).value
            except (OSError, AttributeError):
                continue
    return None


def available() -> bool:
    """Whether the compiled force callback is in use for new simulators."""
    return library() is not None


def callback():
    """The C ``mjcb_control`` (a ctypes function object that ``mujoco.set_mjcb_control`` takes)."""
    return library().slung_cb


def is_callback(fn) -> bool:
    """Whether ``fn`` (what ``mujoco.get_mjcb_control()`` returns) is the C callback."""
    lib = library()
    if lib is None or fn is None:
        return False
    try:
        return ctypes.cast(fn, ctypes.c_void_p).value == ctypes.cast(lib.slung_cb, ctypes.c_void_p).value
    except (TypeError, ctypes.ArgumentError):  # a Python callable
        return False


# ----------------------------------------------------------------------------- Python's side of the C callback

#: MjData address -> Simulator, for the callbacks from C (weak: a simulator's end unregisters it, _release)
_BY_ADDRESS: weakref.WeakValueDictionary[int, object] = weakref.WeakValueDictionary()
#: compressibility table buffer address -> table (weak: a table goes when no rotor model holds it, as after
#: the rotor's lru cache drops it; a strong map would keep every table a sweep ever built)
_TABLES: weakref.WeakValueDictionary[int, object] = weakref.WeakValueDictionary()


def _python_rest(d_address: int) -> None:
    sim = _BY_ADDRESS.get(d_address)
    if sim is not None and sim._callback_error is None:
        try:
            sim._python_part()
        except BaseException as exc:  # noqa: BLE001 - cannot cross the C frames: the simulator raises it next
            sim._callback_error = exc


def _fill_table(address: int, i: int) -> None:
    table = _TABLES.get(address)
    if table is not None:
        table[i]  # computes the point and stores it in the buffer the C code reads


_PYTHON_REST = PYTHON_CB(_python_rest)
_FILL_TABLE = TABLE_CB(_fill_table)


# ----------------------------------------------------------------------------- one simulator


def _address(array: np.ndarray, offset: int = 0) -> ctypes.POINTER(ctypes.c_double):
    return ctypes.cast(array.ctypes.data + 8 * offset, _P)


def _covers_sling_load(sim) -> int:
    """The REST_* flags for the simulator's sling and load: what the C code does after the helicopter's part,
    or REST_PYTHON (Simulator._apply_sling_load) where a kind's methods are not those it reproduces."""
    from .load import BoxLoad, LoadModel
    from .sling.base import SlingBase
    from .sling.chain import ChainSling
    from .sling.tendon import ElasticSling, TendonSling

    sling, load = sim.sling, sim.load
    if sling is None:
        return 0
    flags = 0
    kind, lk = type(sling), type(load)
    if kind.apply is ElasticSling.apply:
        flags |= REST_ELASTIC
    elif kind.apply is not SlingBase.apply:
        return REST_PYTHON
    box = lk.apply is BoxLoad.apply and lk.drag_coefficient is BoxLoad.drag_coefficient
    if not box and (lk.apply is not LoadModel.apply or lk.drag_coefficient is not LoadModel.drag_coefficient):
        return REST_PYTHON
    swivel = box and load._swivel
    if load.has_drag or swivel:  # the load's motion: from its joints on a tendon, from the body on a chain
        if kind.load_velocity is ChainSling.load_velocity and kind.load_yaw_rate is ChainSling.load_yaw_rate \
                and _OBJECT_VELOCITY.get("address"):
            flags |= REST_BODY_VELOCITY
        elif kind.load_velocity is not TendonSling.load_velocity or kind.load_yaw_rate is not TendonSling.load_yaw_rate:
            return REST_PYTHON
    if load.has_drag:
        flags |= REST_DRAG | (REST_BOX_DRAG if box else 0)
    if swivel:
        flags |= REST_SWIVEL
    return flags


_OBJECT_VELOCITY: dict[str, int | None] = {}


def attach(sim) -> SlungSim | None:
    """The C structure of ``sim`` (a :class:`~slung_mj.model.sim.Simulator`), registered with the C callback;
    None where the compiled callback is not in use."""
    lib = library()
    if lib is None:
        return None
    h = sim.helicopter
    mr, tr, af = h.rotor, h.tail, h.airframe_aero
    s = SlungSim()
    for name in ("tip", "omega", "k_ct", "twist", "gamma", "lb2", "s_beta", "hub_stiffness", "kappa", "delta0",
                 "delta2", "mirror", "force_scale", "power_scale", "sigma", "kx", "k_profile"):
        setattr(s, f"mr_{name}", float(getattr(mr, name)))
    if mr._dcp is not None:
        buf = mr._dcp.buffer
        if len(buf) < 2:  # the C code interpolates between points i and i + 1 with 0 <= i <= n - 2
            raise ValueError(f"the compressibility table has {len(buf)} points: at least 2 needed")
        s.mr_dcp = _address(buf)
        s.mr_dcp_n = len(buf)
        _TABLES[buf.ctypes.data] = mr._dcp
    from .aero.rotor import _MU_MAX, _MU_STEP
    s.mu_step, s.mu_max = _MU_STEP, _MU_MAX
    for name in ("tip", "omega", "k_ct", "twist", "kappa", "delta0", "delta2", "torque_sign", "blockage", "g",
                 "k3", "force_scale", "power_scale", "sigma"):
        setattr(s, f"tr_{name}", float(getattr(tr, name)))
    s.af_fpos[:] = af.fpos
    s.af_table_scale[:] = af._table_scale
    for k, cs in enumerate(af._poly):
        s.af_poly[k][:] = cs
    s.af_blend[:] = af._blend
    s.af_half_rho = af._half_rho
    s.af_drag_area = float(af._drag_area or 0.0)
    s.af_polynomial = int(bool(af.polynomial))
    from .aero.airframe import _CM_R, _CN_R, _CX_R, _CY_R, _CZ_R
    for k, (xs, ys) in enumerate((_CX_R, _CZ_R, _CM_R, _CY_R, _CN_R)):
        if not 2 <= len(xs) == len(ys) <= MAX_TABLE:  # the C lookup reads points 0 to n - 1 of MAX_TABLE
            raise ValueError(f"fuselage table {k}: {len(xs)} points, {len(ys)} values; 2 to {MAX_TABLE} needed")
        s.af_tables[k].x[:len(xs)] = xs
        s.af_tables[k].y[:len(ys)] = ys
        s.af_tables[k].n = len(xs)
    s.hub[:] = h._hub
    s.tail[:] = h._tail
    s.cs[:] = h._cs
    s.rate_c, s.rate_tilt, s.yaw_arm = h._rate_c, h._rate_tilt, float(h._yaw_arm)
    s.tail_q = int(bool(h._tail_q))
    s.lam, s.lam_t = mr.lam, tr.lam
    d = sim.data
    s.d = d._address
    s.xmat = _address(d.xmat, 9 * sim.hid)
    s.qvel = _address(d.qvel)
    s.ctrl = _address(d.ctrl)
    s.mount = MOUNTS[sim.mount]
    s.rest = _covers_sling_load(sim)
    sling, load = sim.sling, sim.load
    if s.rest & REST_ELASTIC:
        s.ten_length = _address(d.ten_length, sling.tid)
        s.ten_velocity = _address(d.ten_velocity, sling.tid)
        s.rope = _address(sling._rope)
        from . import names
        s.ctrl_sling = names.CTRL_SLING
    if s.rest & (REST_DRAG | REST_SWIVEL):
        s.xfrc = _address(d.xfrc_applied, 6 * load.bid)
        s.load_drag, s.load_cd0 = float(load._drag), float(load._cd0)
        if s.rest & REST_BODY_VELOCITY:
            import mujoco

            s.object_velocity = _OBJECT_VELOCITY["address"]
            s.load_bid, s.obj_body = load.bid, int(mujoco.mjtObj.mjOBJ_BODY)
        else:
            s.load_vadr = sling.vadr
    if s.rest & (REST_BOX_DRAG | REST_SWIVEL):
        s.load_xmat = _address(d.xmat, 9 * load.bid)
        s.load_cda = float(load._cda)
    if s.rest & REST_SWIVEL:
        s.heli_xfrc = _address(d.xfrc_applied, 6 * load.heli_bid)
        s.yaw_stiffness, s.yaw_damping = float(load._kyaw), float(load._cyaw)
    s.python_rest = _PYTHON_REST
    s.fill_table = _FILL_TABLE
    if len(af.surfaces) > MAX_SURFACES or len(sim.helicopter.part_positions()) > MAX_PARTS:
        s.mode = MODE_PYTHON
    else:
        for k, row in enumerate(af.surfaces):
            s.af_surf[k][:] = row
        s.af_nsurf = len(af.surfaces)
        s.nparts = len(sim.helicopter.part_positions())
    if lib.slung_register(ctypes.byref(s)) != 0:
        raise MemoryError("the compiled force callback's registry of simulators could not grow")
    _BY_ADDRESS[s.d] = sim
    # unregistered when the simulator goes (before its MjData can: the finalizer runs as it is freed), and
    # the structure kept alive until then
    s.finalizer = weakref.finalize(sim, _release, lib, s)
    return s


def _release(lib: ctypes.CDLL, s: SlungSim) -> None:
    lib.slung_unregister(s.d)


def detach(s: SlungSim) -> None:
    """Unregister now (idempotent)."""
    s.finalizer()


def set_mode(s: SlungSim, *, frozen, quiet: bool, aero: bool) -> None:
    """The helicopter's part: held loads (``frozen``, 14 values or None), a rig's applied wrench alone
    (``quiet``), the aerodynamics, or the applied wrench then the sling and load."""
    if s.mode == MODE_PYTHON:
        return
    if frozen is not None:
        s.frozen[:] = frozen
        s.mode = MODE_FROZEN
    elif quiet:
        s.mode = MODE_QUIET
    else:
        s.mode = MODE_AERO if aero else MODE_APPLIED


def set_air(s: SlungSim, wind_world, part_air, load_air) -> None:
    """The air: at the CG (world), at each part (NED, relative to the CG's; None: the CG's), at the load
    (world; None: the CG's)."""
    s.wind_world[:] = wind_world
    s.has_part_air = int(part_air is not None)
    if part_air is not None:
        for k, p in enumerate(part_air):
            s.part_air[k][:] = p
    s.has_load_air = int(load_air is not None)
    if load_air is not None:
        s.load_air[:] = load_air


def sync(s: SlungSim, helicopter) -> None:
    """Copy the last C evaluation into the Python models (their diagnostics and inflow warm starts)."""
    mr, tr = helicopter.rotor, helicopter.tail
    mr.lam, tr.lam = s.lam, s.lam_t
    mr.thrust, mr.ct, mr.inflow, mr.induced_velocity = s.thrust, s.ct, s.inflow, s.induced_velocity
    mr.beta_0, mr.beta_1c, mr.beta_1s, mr.power = s.beta_0, s.beta_1c, s.beta_1s, s.power
    mr.induced_power, mr.profile_power, mr.torque = s.induced_power, s.profile_power, s.torque
    mr.advance_ratio, mr.compressibility_power, mr.vortex_ring = s.advance_ratio, s.compressibility_power, \
        bool(s.vortex_ring)
    tr.thrust, tr.rotor_thrust, tr.ct, tr.inflow = s.t_thrust, s.t_rotor_thrust, s.t_ct, s.t_inflow
    tr.beta_0, tr.power, tr.torque = s.t_beta_0, s.t_power, s.t_torque


def wrench(s: SlungSim, u, v, w, p, q, r, controls, local_air=None) -> tuple[float, ...]:
    """``Helicopter.wrench`` computed by the C code, with the structure's warm starts (for tests)."""
    s.controls[:] = controls
    inp = (_D * 6)(u, v, w, p, q, r)
    out = (_D * 14)()
    loc = None
    if local_air is not None:
        loc = (_D * (3 * len(local_air)))(*[x for row in local_air for x in row])
    library().slung_wrench(ctypes.byref(s), inp, loc, out)
    return tuple(out)

