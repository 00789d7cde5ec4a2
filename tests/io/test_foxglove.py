"""The MCAP's Foxglove scene draws the helicopter the MP4 draws (so its heading reads), the Rerun recording
too; the Foxglove layout beside the log refers to frames and fields the log has; log times are the run's
wall clock, and a log of the earlier kind (log time = sim time) reads the same."""
from __future__ import annotations

import json

import numpy as np
import pytest
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

from slung_mj.io.mcap_log import _iter_messages, read_metadata, read_record
from slung_mj.io.schema import TOPICS


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from slung_mj.runs.runner import Outputs, run_scenario
    from slung_mj.runs.scenario import get

    res = run_scenario(get("hover"), duration=1.0, out=tmp_path_factory.mktemp("runs"), progress=False,
                       outputs=Outputs(csv=False))
    assert res.status == "ok"
    return res


def _helicopter_entity(path):
    for _, channel, msg in _iter_messages(path):
        if channel.topic == "/scene":
            entities = {e.id: e for e in SceneUpdate.FromString(msg.data).entities}
            if "helicopter" in entities:
                return entities["helicopter"]
    raise AssertionError("no helicopter entity in /scene")


def test_the_foxglove_helicopter_is_the_one_the_mp4_draws(run):
    """Part for part the model's drawn geoms: each ellipsoid a sphere, box a cube, cylinder a cylinder, capsule
    a cylinder with two end spheres, at the geom's place (body frame FLU, float32); the boom reaches aft to the
    tail rotor, so the shape is not fore-aft symmetric."""
    from slung_mj.config import from_dict
    from slung_mj.model.build import build_model

    meta = read_metadata(run.folder / "trajectory.mcap")
    model = build_model(from_dict(meta["config"]))
    heli = _helicopter_entity(run.folder / "trajectory.mcap")
    assert heli.frame_id == "helicopter" and heli.frame_locked
    centres = {(round(p.pose.position.x, 3), round(p.pose.position.y, 3), round(p.pose.position.z, 3))
               for p in [*heli.spheres, *heli.cubes, *heli.cylinders]}
    names = ("cabin", "canopy", "tail_boom", "fin", "tailplane", "mast", "main_rotor_disc", "tail_rotor_disc",
             "skid_left", "skid_right")
    for name in names:
        g = model.geom(name)
        assert tuple(round(float(v), 3) for v in g.pos) in centres, name
    assert (len(heli.spheres), len(heli.cubes), len(heli.cylinders)) == (2 + 2 * 3, 2, 3 + 3)
    tail = model.geom("tail_rotor_disc").pos
    xs = [p.pose.position.x for p in [*heli.spheres, *heli.cubes, *heli.cylinders]]
    assert min(xs) == pytest.approx(tail[0], abs=1e-5) and min(xs) < -0.5 * model.geom("main_rotor_disc").size[0]
    assert max(xs) < 0.5 * abs(min(xs))  # the nose is nearer the CG than the tail: the heading reads
    fin = [c for c in heli.cubes if c.size.z > c.size.y]  # the fin stands up, the tailplane lies flat
    assert len(fin) == 1 and fin[0].pose.position.x < -4.0


def test_the_rerun_recording_draws_the_same_parts(run):
    from rerun.chunk import RrdReader

    entities = set(RrdReader(run.folder / "trajectory.rrd").store().schema().entity_paths())
    for part in ("cabin", "canopy", "tail_boom", "fin", "tailplane", "tail_rotor_disc", "main_rotor_disc"):
        assert f"/world/helicopter/{part}" in entities, sorted(entities)[:30]


def test_the_layout_file_is_in_the_run_folder_and_refers_to_what_the_log_has(run):
    path = run.folder / "foxglove_layout.json"
    assert str(path) in run.summary["files"]
    layout = json.loads(path.read_text())
    config = layout["configById"]
    three_d = [v for k, v in config.items() if k.startswith("3D!")]
    assert len(three_d) == 1 and three_d[0]["followTf"] == "helicopter"
    assert three_d[0]["topics"]["/scene"]["visible"]

    def panels(node):
        return [node] if isinstance(node, str) else panels(node["first"]) + panels(node["second"])

    assert sorted(panels(layout["layout"])) == sorted(config)
    plotted = {p["value"] for k, v in config.items() if k.startswith("Plot!") for p in v["paths"]}
    assert {"/sling/state.cable_angle_long", "/sling/state.cable_angle_lat", "/sling/state.tension",
            "/controls/applied.theta_0", "/controls/applied.theta_1s", "/controls/applied.theta_1c",
            "/controls/applied.theta_0t"} <= plotted
    for value in plotted:  # every path a field of its topic's messages
        topic, field = value.split(".")
        assert field in TOPICS[topic], value


def test_a_log_whose_times_start_at_0_reads_the_same(run, tmp_path):
    """The earlier logs' log time was the sim time: read_record reads the sim time from the messages' t, so a
    copy of this log with its log times moved back to 0 reads to the same arrays."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    src = run.folder / "trajectory.mcap"
    start = int(read_metadata(src)["log_time_start_ns"])
    assert start > 1.5e18  # after 2017: a date, not 1970
    dst = tmp_path / "old.mcap"
    with open(src, "rb") as fh, open(dst, "wb") as out:
        reader = make_reader(fh)
        w = Writer(out)
        w.start()
        schemas, channels = {}, {}
        for schema, channel, msg in reader.iter_messages(log_time_order=False):
            if schema.id not in schemas:
                schemas[schema.id] = w.register_schema(schema.name, schema.encoding, schema.data)
            if channel.id not in channels:
                channels[channel.id] = w.register_channel(channel.topic, channel.message_encoding,
                                                          schemas[schema.id])
            w.add_message(channels[channel.id], msg.log_time - start, msg.data, msg.publish_time - start)
        for meta in reader.iter_metadata():
            w.add_metadata(meta.name, meta.metadata)
        w.finish()
    new, _ = read_record(src)
    old, _ = read_record(dst)
    assert new.keys() == old.keys()
    for k in new:
        assert np.array_equal(new[k], old[k], equal_nan=True), k
    assert new["t"][0] == 0.0 and new["t"][-1] == pytest.approx(1.0)
