"""The helicopter's drawn parts, read from the MuJoCo model the MP4 renders, for the other 3D views (the MCAP's
Foxglove scene, the Rerun recording): one description of the shape, so that every view shows the same
helicopter (cabin, canopy, tail boom, fin, tailplane, mast, main- and tail-rotor discs, skids).

A part is a plain dict (it travels to the log writer process and into the MCAP's scene):

* ``name``: the MuJoCo geom's name;
* ``kind``: ``ellipsoid``, ``box``, ``cylinder`` or ``capsule``;
* ``pos`` [m], ``quat`` (w, x, y, z): the part's centre and axes in the helicopter's MuJoCo body frame (FLU:
  x forward, y left, z up; origin at the CG);
* ``half`` [m]: half extents along the part's own axes: the semi-axes of an ellipsoid, the half sizes of a
  box, (radius, radius, half length) of a cylinder, and of a capsule's cylinder (its round ends add the
  radius at each end of its z axis);
* ``rgba``: colour and opacity, 0..1 (the geom's material's, else its own).
"""
from __future__ import annotations

import numpy as np

#: MuJoCo geom type -> part kind (the helicopter has no other types)
_KINDS = {"mjGEOM_ELLIPSOID": "ellipsoid", "mjGEOM_BOX": "box", "mjGEOM_CYLINDER": "cylinder",
          "mjGEOM_CAPSULE": "capsule"}


def body_parts(model, body: str = "helicopter") -> list[dict]:
    """The parts of ``body`` that the MP4 draws (see the module's text), in geom order: every geom of the body
    of a kind above that is not invisible (alpha 0: the cabin's collision box).  ``model``: an MjModel."""
    import mujoco

    kinds = {int(getattr(mujoco.mjtGeom, k)): v for k, v in _KINDS.items()}
    bid = model.body(body).id
    parts = []
    for g in np.flatnonzero(model.geom_bodyid == bid):
        kind = kinds.get(int(model.geom_type[g]))
        mat = int(model.geom_matid[g])
        rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g]
        if kind is None or rgba[3] <= 0.0:
            continue
        size = model.geom_size[g]
        half = {"ellipsoid": size, "box": size}.get(kind, (size[0], size[0], size[1]))
        parts.append({"name": mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, int(g)) or f"geom{g}",
                      "kind": kind, "pos": tuple(float(v) for v in model.geom_pos[g]),
                      "quat": tuple(float(v) for v in model.geom_quat[g]),
                      "half": tuple(float(v) for v in half),
                      "rgba": tuple(round(float(v), 4) for v in rgba)})  # float32 in the model: 0.85, not 0.8500000238
    return parts


def axis_z(quat) -> np.ndarray:
    """The part's own z axis (a cylinder's or capsule's axis) in the body frame, for its ``quat`` (w, x, y, z)."""
    w, x, y, z = quat
    return np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


def fallback_parts(scene: dict) -> list[dict]:
    """A cabin and a rotor disc, from the scene's sizes, where it lists no parts (a scene of a caller that
    built no model): body frame FLU, as :func:`body_parts`."""
    lf, wf, hf = scene.get("fuselage", (4.0, 1.6, 1.7))
    r = scene.get("rotor_radius", 5.0)
    return [{"name": "cabin", "kind": "ellipsoid", "pos": (0.0, 0.0, 0.0), "quat": (1.0, 0.0, 0.0, 0.0),
             "half": (lf / 2, wf / 2, hf / 2), "rgba": (0.85, 0.25, 0.15, 1.0)},
            {"name": "main_rotor_disc", "kind": "cylinder", "pos": tuple(scene.get("hub_flu", (0.0, 0.0, 1.5))),
             "quat": (1.0, 0.0, 0.0, 0.0), "half": (r, r, 0.025), "rgba": (0.1, 0.1, 0.1, 0.35)}]
