"""Foxglove: the helicopter's parts as ``foxglove.SceneEntity`` primitives, and the layout file that opens an
MCAP of a run with a 3D panel following the helicopter beside plots of the cable angles, the tension and the
controls (the counterpart of the Rerun blueprint, :func:`slung_mj.io.rerun_log.blueprint`).

The layout is Foxglove's layout JSON (what *Layouts -> Import from file* reads, and *Export* writes):
``configById`` holds each panel's settings under ``"<panel type>!<id>"``, ``layout`` their arrangement (a
tree of row and column splits).  The plots read the record channels by message path (``/sling/state.tension``)
against the log time: the wall clock of the run (see :mod:`slung_mj.io.mcap_log`).
"""
from __future__ import annotations

import json
from pathlib import Path

from ..files import write_atomic
from .shapes import axis_z

#: the 3D panel's and the plots' ids in the layout
PANEL_3D = "3D!helicopter"
PLOTS = {
    "Plot!cable_angles": ("cable angles [rad]", [("/sling/state.cable_angle_long", "theta_C, longitudinal"),
                                                 ("/sling/state.cable_angle_lat", "phi_C, lateral")]),
    "Plot!tension": ("sling tension [N]", [("/sling/state.tension", "tension at the hook")]),
    "Plot!controls": ("controls applied [rad]", [("/controls/applied.theta_0", "collective"),
                                                 ("/controls/applied.theta_1s", "longitudinal cyclic"),
                                                 ("/controls/applied.theta_1c", "lateral cyclic"),
                                                 ("/controls/applied.theta_0t", "tail rotor")]),
}


def add_parts(entity, parts: list[dict], r=float) -> None:
    """Add the parts (:func:`slung_mj.io.shapes.body_parts`: body frame FLU, which is the entity's frame) to the
    ``SceneEntity`` as spheres (ellipsoids), cubes, cylinders, and a capsule as a cylinder with a sphere on
    each end (Foxglove has no capsule).  Sizes are full extents, as Foxglove's primitives take them; ``r``
    rounds each number (float32 logs)."""
    for p in parts:
        kind, (hx, hy, hz) = p["kind"], p["half"]
        prim = {"ellipsoid": entity.spheres, "box": entity.cubes}.get(kind, entity.cylinders).add()
        _pose(prim.pose, p["pos"], p["quat"], r)
        prim.size.x, prim.size.y, prim.size.z = r(2 * hx), r(2 * hy), r(2 * hz)
        if kind in ("cylinder", "capsule"):
            prim.bottom_scale = prim.top_scale = 1.0
        _colour(prim.color, p["rgba"])
        if kind == "capsule":
            ax = axis_z(p["quat"])
            for sign in (-1.0, 1.0):
                end = entity.spheres.add()
                _pose(end.pose, [c + sign * hz * a for c, a in zip(p["pos"], ax, strict=True)], (1.0, 0, 0, 0), r)
                end.size.x = end.size.y = end.size.z = r(2 * hx)
                _colour(end.color, p["rgba"])


def _pose(pose, pos, quat, r) -> None:
    pose.position.x, pose.position.y, pose.position.z = (r(v) for v in pos)
    pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z = (r(v) for v in quat)


def _colour(c, rgba) -> None:
    c.r, c.g, c.b, c.a = rgba


def formation_plots(names) -> dict:
    """A formation's plots (helicopters ``names``): each line's tension, each main rotor's power, the
    separation."""
    return {
        "Plot!tension": ("line tensions [N]", [(f"/{n}/line.tension", n) for n in names]),
        "Plot!power": ("main-rotor power [W]", [(f"/{n}/rotor.power", n) for n in names]),
        "Plot!separation": ("separation [m]", [("/formation.separation", "between the CGs")]),
    }


def layout(plots: dict | None = None, follow: str = "helicopter") -> dict:
    """The Foxglove layout (see the module's text): the 3D panel on the left, following the ``follow`` frame's
    position (the camera keeps its own orientation, so the helicopter's heading shows), the three plots
    (:data:`PLOTS`, or a formation's: :func:`formation_plots`, following the ``load``) stacked on the right."""
    plots_ = PLOTS if plots is None else plots
    config = {PANEL_3D: {
        "followTf": follow, "followMode": "follow-position",
        # the camera 40 m from the helicopter, looking down 30 deg from the horizontal (phi from the zenith)
        "cameraState": {"perspective": True, "distance": 40.0, "phi": 60.0, "thetaOffset": 200.0,
                        "target": [0, 0, 0], "targetOffset": [0, 0, 0], "targetOrientation": [0, 0, 0, 1],
                        "fovy": 45.0, "near": 0.5, "far": 5000.0},
        "scene": {"transforms": {"showLabel": False}},
        "transforms": {}, "topics": {"/scene": {"visible": True}},
        "layers": {"grid": {"layerId": "foxglove.Grid", "instanceId": "grid", "label": "ground, 10 m squares",
                            "visible": True, "frameLocked": True, "frameId": "world", "size": 400, "divisions": 40,
                            "lineWidth": 1, "color": "#9aa58aff", "position": [0, 0, 0], "rotation": [0, 0, 0],
                            "order": 1}},
    }}
    for pid, (title, paths) in plots_.items():
        config[pid] = {"title": title, "paths": [{"value": v, "label": label, "enabled": True,
                                                  "timestampMethod": "receiveTime"} for v, label in paths],
                       "showXAxisLabels": True, "showYAxisLabels": True, "showLegend": True, "legendDisplay": "top",
                       "isSynced": True, "xAxisVal": "timestamp"}
    plots = list(plots_)
    return {"configById": config, "globalVariables": {}, "userNodes": {},
            "playbackConfig": {"speed": 1.0},
            "layout": {"direction": "row", "first": PANEL_3D, "splitPercentage": 60,
                       "second": {"direction": "column", "first": plots[0], "splitPercentage": 33,
                                  "second": {"direction": "column", "first": plots[1], "second": plots[2],
                                             "splitPercentage": 50}}}}


def write_layout(path: Path, helicopters: tuple[str, ...] | None = None) -> Path:
    """Write :func:`layout` to ``path`` (JSON, replaced atomically: a salvage of the run writes it again);
    ``helicopters``: a formation's names (its plots, the camera on the load)."""
    spec = layout() if helicopters is None else layout(formation_plots(helicopters), follow="load")
    write_atomic(Path(path), (json.dumps(spec, indent=2) + "\n").encode())
    return Path(path)
