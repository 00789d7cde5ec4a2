"""Named access to MuJoCo's state arrays, in the dm_control style: ``sim.named.qpos["load"]``.

A key is a joint name (its own coordinates) or a body name (the coordinates of all of that body's joints,
which MuJoCo stores contiguously).  Indexing gives a numpy view of ``MjData``'s array, so it can be read
and written; :meth:`NamedArray.index` gives the slice, for arrays of the same layout held elsewhere (a
copy of ``qpos``, a finite-difference state).
"""
from __future__ import annotations

import mujoco
import numpy as np

_QPOS_SIZE = {mujoco.mjtJoint.mjJNT_FREE: 7, mujoco.mjtJoint.mjJNT_BALL: 4, mujoco.mjtJoint.mjJNT_SLIDE: 1,
              mujoco.mjtJoint.mjJNT_HINGE: 1}
_DOF_SIZE = {mujoco.mjtJoint.mjJNT_FREE: 6, mujoco.mjtJoint.mjJNT_BALL: 3, mujoco.mjtJoint.mjJNT_SLIDE: 1,
             mujoco.mjtJoint.mjJNT_HINGE: 1}


def _slices(model: mujoco.MjModel, adr: np.ndarray, size: dict) -> dict[str, slice]:
    out: dict[str, slice] = {}
    for j in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        start = int(adr[j])
        sl = slice(start, start + size[int(model.jnt_type[j])])
        if name:
            out[name] = sl
    for b in range(model.nbody):
        n = int(model.body_jntnum[b])
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
        if n == 0 or not name or name in out:
            continue
        j0, j1 = int(model.body_jntadr[b]), int(model.body_jntadr[b]) + n - 1
        out[name] = slice(int(adr[j0]), int(adr[j1]) + size[int(model.jnt_type[j1])])
    return out


class NamedArray:
    """One MjData array addressed by joint or body name."""

    def __init__(self, data: mujoco.MjData, field: str, slices: dict[str, slice]):
        self._data, self._field, self._slices = data, field, slices

    def index(self, name: str) -> slice:
        """The slice of joint or body ``name`` in this array's layout."""
        try:
            return self._slices[name]
        except KeyError:
            raise KeyError(f"{self._field}[{name!r}]: no such joint or body with coordinates; "
                           f"names: {', '.join(sorted(self._slices))}") from None

    def __getitem__(self, name: str) -> np.ndarray:
        return getattr(self._data, self._field)[self.index(name)]

    def __setitem__(self, name: str, value) -> None:
        getattr(self._data, self._field)[self.index(name)] = value

    def keys(self) -> list[str]:
        return list(self._slices)


class Named:
    """``qpos`` (by ``jnt_qposadr``), ``qvel`` and ``qacc`` (by ``jnt_dofadr``) of one MjData by name."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        pos = _slices(model, model.jnt_qposadr, _QPOS_SIZE)
        dof = _slices(model, model.jnt_dofadr, _DOF_SIZE)
        self.qpos = NamedArray(data, "qpos", pos)
        self.qvel = NamedArray(data, "qvel", dof)
        self.qacc = NamedArray(data, "qacc", dof)
