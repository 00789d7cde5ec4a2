"""The full linear model's states are named by joint and DOF (they were dq0..v8)."""
from __future__ import annotations

import mujoco

from slung_mj import make_config, override
from slung_mj.analysis.linearize import dof_names, linearize_condition


def test_full_model_states_name_each_joint_dof():
    cfg = override(make_config("bo105"), ["sling.kind=chain", "sling.segments=2", "load.kind=box", "load.mass=500kg"])
    lm = linearize_condition(cfg, model="full")
    nv = lm.A.shape[0] // 2
    assert len(set(lm.states)) == 2 * nv  # no two states share a name
    assert lm.states[:6] == tuple(f"dq:helicopter.{d}" for d in ("x", "y", "z", "rx", "ry", "rz"))
    assert all(s.startswith("dq:") for s in lm.states[:nv]) and all(s.startswith("v:") for s in lm.states[nv:])


def test_dof_names_follow_qvel_order():
    m = mujoco.MjModel.from_xml_string("""<mujoco><worldbody>
      <body name="a"><freejoint name="f"/><geom size=".1"/>
        <body name="b"><joint name="h" type="hinge"/><joint type="ball"/><geom size=".1"/></body></body>
    </worldbody></mujoco>""")
    assert dof_names(m) == ("f.x", "f.y", "f.z", "f.rx", "f.ry", "f.rz", "h.hinge", "joint2.rx", "joint2.ry",
                            "joint2.rz")
    assert len(dof_names(m)) == m.nv
