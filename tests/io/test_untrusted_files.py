"""Files and environment variables that are not what they claim: a FIFO or a folder named as a log, an .rrd of
random bytes, an MCAP from another tool or with metadata that do not match its rows, TOML with a byte-order
mark or nested without end, bad environment variables, and configuration values that are allowed but mean
nothing.  Each is exit 2 with one line naming the file, field or variable and what is wrong (the BOM simply
works), never a hang or a traceback.  Run in-process through ``slung_mj.cli.main``, under a watchdog: a
regression that blocks on a FIFO fails the test instead of hanging the suite."""
from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from slung_mj.cli import main
from slung_mj.config import AIRFRAME_DIR, ConfigError, load_airframe
from slung_mj.runs.runner import run_scenario
from slung_mj.runs.scenario import get


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    res = run_scenario(get("hover"), duration=1.0, out=tmp_path_factory.mktemp("runs"), progress=False)
    assert res.status == "ok"
    return res.folder


@pytest.fixture(autouse=True)
def watchdog():
    """Fail (TimeoutError) instead of hanging: a blocked open() of a FIFO returns to Python for the handler."""

    def expired(signum, frame):
        raise TimeoutError("blocked for 60 s (a FIFO opened for reading?)")

    old = signal.signal(signal.SIGALRM, expired)
    signal.alarm(60)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


def _refused(args: list[str], capsys, *words: str) -> str:
    """Run the command line; assert exit 2, one error line holding ``words``, no traceback; return it."""
    try:
        code = main(args)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and "failed:" not in err, err
    for w in words:
        assert w in err, (w, err)
    return err


def _rewrite_mcap(src: Path, dst: Path, edit=None, drop_topics: tuple[str, ...] = ()) -> Path:
    """Copy MCAP ``src`` to ``dst`` record by record, with ``edit(meta)`` applied to the decoded ``slung_mj``
    metadata (which it changes in place) and the channels of ``drop_topics`` left out."""
    from mcap.records import Channel, Message, Metadata, Schema
    from mcap.stream_reader import StreamReader
    from mcap.writer import Writer

    schemas, channels = {}, {}
    with open(src, "rb") as fi, open(dst, "wb") as fo:
        w = Writer(fo)
        w.start(profile="", library="test")
        for rec in StreamReader(fi).records:
            if isinstance(rec, Schema):
                schemas[rec.id] = w.register_schema(rec.name, rec.encoding, rec.data)
            elif isinstance(rec, Channel) and rec.topic not in drop_topics:
                channels[rec.id] = w.register_channel(rec.topic, rec.message_encoding, schemas.get(rec.schema_id, 0),
                                                      rec.metadata)
            elif isinstance(rec, Message) and rec.channel_id in channels:
                w.add_message(channels[rec.channel_id], rec.log_time, rec.data, rec.publish_time, rec.sequence)
            elif isinstance(rec, Metadata):
                data = dict(rec.metadata)
                if rec.name == "slung_mj" and edit is not None:
                    meta = {k: _json_or_text(v) for k, v in data.items()}
                    edit(meta)
                    data = {k: v if isinstance(v, str) and k in data and data[k] == v else json.dumps(v)
                            for k, v in meta.items()}
                w.add_metadata(rec.name, data)
        w.finish()
    return dst


def _json_or_text(v: str):
    try:
        return json.loads(v)
    except ValueError:
        return v


def _airframe_text_with(table: str, replacement: str) -> str:
    """The Bo105's TOML with its ``[table]`` (or every ``[[table]]``) replaced by the line ``replacement`` at the
    top level."""
    lines = (AIRFRAME_DIR / "bo105.toml").read_text().splitlines()
    out, skipping = [], False
    for ln in lines:
        if ln.startswith("["):
            skipping = ln.strip("[] ") == table
        if not skipping:
            out.append(ln)
    first = next(i for i, ln in enumerate(out) if ln.startswith("["))
    return "\n".join([*out[:first], replacement, *out[first:]]) + "\n"


# ----------------------------------------------------------------------------- logs: FIFOs, folders, devices


@pytest.mark.parametrize(("command", "name"), [
    ("replay", "trajectory.mcap"), ("render", "trajectory.mcap"), ("replay", "trajectory.rrd"),
    ("render", "trajectory.npz")])
def test_a_fifo_named_as_a_log_is_refused_without_opening_it(command, name, tmp_path, capsys):
    fifo = tmp_path / name
    os.mkfifo(fifo)
    out = ["-o", str(tmp_path / "v.mp4")] if command == "render" else []
    _refused([command, str(fifo), *out], capsys, str(fifo), "FIFO", "not a regular file")
    assert not (tmp_path / "v.mp4").exists()


@pytest.mark.parametrize("command", ["replay", "render"])
def test_a_fifo_in_a_run_folder_is_refused_not_opened(command, tmp_path, capsys):
    folder = tmp_path / "run"
    folder.mkdir()
    os.mkfifo(folder / "trajectory.mcap")
    out = ["-o", str(tmp_path / "v.mp4")] if command == "render" else ["--save", str(tmp_path / "o.rrd")]
    _refused([command, str(folder), *out], capsys, str(folder / "trajectory.mcap"), "FIFO")
    assert not (tmp_path / "v.mp4").exists() and not (tmp_path / "o.rrd").exists()


def test_a_device_named_as_a_log_is_refused(tmp_path, capsys):
    link = tmp_path / "trajectory.mcap"
    link.symlink_to("/dev/zero")  # never ends: read it and memory fills
    _refused(["replay", str(link), "--save", str(tmp_path / "o.rrd")], capsys, str(link), "character device")


def test_a_folder_where_a_log_should_be_names_it(tmp_path, capsys):
    (tmp_path / "x.mcap").mkdir()
    _refused(["replay", str(tmp_path / "x.mcap")], capsys, "x.mcap", "a folder, not a .mcap file")
    run = tmp_path / "run"
    (run / "trajectory.rrd").mkdir(parents=True)
    _refused(["replay", str(run)], capsys, str(run / "trajectory.rrd"), "a folder, not a regular file")


def test_the_mcap_reader_itself_refuses_a_fifo(tmp_path):
    """The API as well as the command line: read_record never opens a FIFO."""
    from slung_mj.io.mcap_log import McapError, read_record

    os.mkfifo(tmp_path / "a.mcap")
    with pytest.raises(McapError, match="FIFO"):
        read_record(tmp_path / "a.mcap")


# ----------------------------------------------------------------------------- .rrd that is not a recording


@pytest.mark.parametrize(("content", "word"), [
    (bytes(range(256)) * 20, "not a Rerun recording"),
    (b"RRF2\x00", "shorter than a Rerun recording"),
    (b"", "0 bytes"),
    (b"RRF2\x00\x29\x00\x00\x07\x09\x00\x00" + b"\x00" * 64, "unknown encoding options"),
])
def test_an_rrd_of_other_bytes_is_not_saved(content, word, tmp_path, capsys):
    src, out = tmp_path / "trajectory.rrd", tmp_path / "copy.rrd"
    src.write_bytes(content)
    _refused(["replay", str(src), "--save", str(out)], capsys, str(src), word)
    assert not out.exists()


def test_a_real_rrd_is_saved(run_folder, tmp_path, capsys):
    out = tmp_path / "copy.rrd"
    assert main(["replay", str(run_folder / "trajectory.rrd"), "--save", str(out)]) == 0
    assert out.read_bytes() == (run_folder / "trajectory.rrd").read_bytes()
    assert f"saved {out}" in capsys.readouterr().out


# ----------------------------------------------------------------------------- MCAPs that are not ours


def test_an_mcap_from_another_tool_is_named_as_such(tmp_path, capsys):
    from mcap.writer import Writer

    path = tmp_path / "other.mcap"
    with open(path, "wb") as fh:
        w = Writer(fh)
        w.start(profile="", library="another tool")
        ch = w.register_channel("/foo", "json", 0)
        w.add_message(ch, 0, b"[1, 2]", 0)  # JSON, but not an object: slung-mj's channels carry objects
        w.finish()
    out = tmp_path / "o.rrd"
    _refused(["replay", str(path), "--save", str(out)], capsys, str(path), "another tool")
    _refused(["render", str(path), "-o", str(tmp_path / "v.mp4")], capsys, str(path), "another tool")
    assert not out.exists() and not (tmp_path / "v.mp4").exists()


def test_metadata_with_an_invalid_configuration_names_the_file_and_field(run_folder, tmp_path, capsys):
    def edit(meta):
        meta["config"]["load"]["mass"] = -1.0

    path = _rewrite_mcap(run_folder / "trajectory.mcap", tmp_path / "edited.mcap", edit)
    _refused(["replay", str(path), "--save", str(tmp_path / "o.rrd")], capsys, str(path), "load.mass")


def test_metadata_without_an_airframe_is_malformed(run_folder, tmp_path, capsys):
    path = _rewrite_mcap(run_folder / "trajectory.mcap", tmp_path / "edited.mcap",
                         lambda meta: meta["config"].pop("airframe"))
    _refused(["replay", str(path), "--save", str(tmp_path / "o.rrd")], capsys, str(path), "malformed", "airframe")


def test_metadata_that_do_not_match_the_recorded_state_are_refused(run_folder, tmp_path, capsys):
    """The metadata say chain sling (more joints) but the rows hold the elastic sling's state."""

    def edit(meta):
        meta["config"]["sling"]["kind"] = "chain"

    path = _rewrite_mcap(run_folder / "trajectory.mcap", tmp_path / "edited.mcap", edit)
    _refused(["render", str(path), "-o", str(tmp_path / "v.mp4")], capsys, str(path), "qpos", "does not match")
    assert not (tmp_path / "v.mp4").exists()


def test_an_mcap_without_the_load_channels_its_metadata_promise_is_refused(run_folder, tmp_path, capsys):
    path = _rewrite_mcap(run_folder / "trajectory.mcap", tmp_path / "edited.mcap",
                         drop_topics=("/load/state", "/sling/state"))
    _refused(["replay", str(path), "--save", str(tmp_path / "o.rrd")], capsys, str(path), "load_quat",
             "load.kind = point")


def test_metadata_with_a_bad_mount_or_altitude_are_refused(run_folder, tmp_path, capsys):
    path = _rewrite_mcap(run_folder / "trajectory.mcap", tmp_path / "edited.mcap",
                         lambda meta: meta.update(altitude="high"))
    _refused(["render", str(path), "-o", str(tmp_path / "v.mp4")], capsys, str(path), "altitude = 'high'")


@pytest.mark.parametrize("damage", ["magic_only", "garbage_after_header", "chunk_bytes"])
def test_a_damaged_mcap_is_named_by_the_reader_s_error(damage, run_folder, tmp_path, capsys):
    good = (run_folder / "trajectory.mcap").read_bytes()
    path = tmp_path / "damaged.mcap"
    if damage == "magic_only":
        data = good[:8]
    elif damage == "garbage_after_header":  # a record length of 2^64 - 1: no longer than the file, or refused
        data = good[:8] + b"\x01" + b"\xff" * 8 + b"\x00" * 100
    else:  # flip bytes inside the compressed chunk
        data = bytearray(good)
        i = good.index(b"zstd") + 40
        data[i:i + 64] = bytes(64)
        data = bytes(data)
    path.write_bytes(data)
    err = _refused(["replay", str(path), "--save", str(tmp_path / "o.rrd")], capsys, str(path))
    assert any(w in err for w in ("not an MCAP", "damaged MCAP", "does not decode")), err


# ----------------------------------------------------------------------------- NPZ that are not ours


def test_an_npz_that_is_not_a_zip_or_holds_objects_is_refused(tmp_path, capsys):
    path = tmp_path / "trajectory.npz"
    path.write_bytes(b"\x80\x04K\x01." * 10)  # a pickle: numpy would unpickle it if asked to
    _refused(["render", str(path), "-o", str(tmp_path / "v.mp4")], capsys, str(path), "not a zip archive")
    buf = io.BytesIO()
    np.savez(buf, __meta__=np.array(json.dumps({"config": {}})), t=np.array([object()], dtype=object))
    path.write_bytes(buf.getvalue())
    _refused(["render", str(path), "-o", str(tmp_path / "v.mp4")], capsys, str(path), "Python objects")
    with zipfile.ZipFile(path, "w") as z:  # a zip, but no arrays and no metadata
        z.writestr("readme.txt", "hello")
    _refused(["render", str(path), "-o", str(tmp_path / "v.mp4")], capsys, str(path), "not an NPZ trajectory")


# ----------------------------------------------------------------------------- replay's viewer


def test_replay_s_viewer_listens_on_loopback_unless_told(run_folder, monkeypatch, capsys):
    """``rerun FILE`` listens on 0.0.0.0:9876 by default: replay passes --bind 127.0.0.1, or --bind's address."""
    calls = []

    class _Proc:
        returncode = None

        def wait(self, timeout=None):
            raise subprocess.TimeoutExpired("rerun", timeout)  # the viewer is up

    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr(subprocess, "Popen", lambda args, **kw: calls.append(args) or _Proc())
    assert main(["replay", str(run_folder)]) == 0
    assert main(["replay", str(run_folder), "--bind", "0.0.0.0"]) == 0
    assert main(["replay", str(run_folder), "--bind", "::"]) == 0
    binds = [a[a.index("--bind") + 1] for a in calls]
    assert binds == ["127.0.0.1", "0.0.0.0", "::"], calls
    _refused(["replay", str(run_folder), "--bind", "everywhere"], capsys, "--bind", "not an IP address")
    _refused(["replay", str(run_folder), "--bind", "0.0.0.0", "--save", "x.rrd"], capsys, "--bind with --save")
    assert len(calls) == 3


# ----------------------------------------------------------------------------- TOML


def test_an_airframe_file_with_a_byte_order_mark_reads_as_without(tmp_path):
    text = (AIRFRAME_DIR / "bo105.toml").read_text()
    path = tmp_path / "heli.toml"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    assert load_airframe(path) == load_airframe("bo105")


@pytest.mark.parametrize(("text", "words"), [
    ("x = " + "[" * 5000 + "]" * 5000 + "\n", ["nested too deeply"]),
    ("x = " + "{a = " * 3000 + "1" + "}" * 3000 + "\n", ["nested too deeply"]),
    (_airframe_text_with("main_rotor", "main_rotor = 5"), ["airframe.main_rotor = 5", "expected a table"]),
    (_airframe_text_with("surfaces", "surfaces = [1, 2]"), ["airframe.surfaces[0] = 1:", "expected a table"]),
], ids=["arrays", "inline_tables", "number_for_table", "numbers_for_tables"])
def test_a_toml_nested_without_end_or_of_the_wrong_shape_is_refused(text, words, tmp_path, capsys):
    path = tmp_path / "heli.toml"
    path.write_text(text)
    _refused(["trim", "--airframe", str(path)], capsys, str(path), *words)


def test_a_folder_named_as_an_airframe_file_is_refused(tmp_path, capsys):
    (tmp_path / "heli.toml").mkdir()
    _refused(["trim", "--airframe", str(tmp_path / "heli.toml")], capsys, "heli.toml", "regular file")


# ----------------------------------------------------------------------------- environment variables


@pytest.mark.parametrize("value", ["soon", "0", "-5", "nan", "inf", "1e9"])
def test_a_bad_rrd_flush_timeout_stops_the_run_before_it_starts(value, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SLUNG_MJ_RRD_FLUSH_TIMEOUT", value)
    _refused(["run", "--duration", "1s", "--out", str(tmp_path / "out")], capsys, "SLUNG_MJ_RRD_FLUSH_TIMEOUT",
             repr(value), "above 0 and at most 3600")
    assert not (tmp_path / "out").exists()


def test_the_rrd_flush_timeout_takes_seconds_and_the_rerun_sink_checks_it(tmp_path, monkeypatch):
    from slung_mj.env import rrd_flush_timeout
    from slung_mj.io.rerun_log import RerunSink

    monkeypatch.setenv("SLUNG_MJ_RRD_FLUSH_TIMEOUT", "")
    assert rrd_flush_timeout() == 30.0
    monkeypatch.setenv("SLUNG_MJ_RRD_FLUSH_TIMEOUT", " 45s ")
    assert rrd_flush_timeout() == 45.0
    monkeypatch.setenv("SLUNG_MJ_RRD_FLUSH_TIMEOUT", "later")
    with pytest.raises(ConfigError, match="SLUNG_MJ_RRD_FLUSH_TIMEOUT"):
        RerunSink(tmp_path / "a.rrd")
    assert not (tmp_path / "a.rrd.part").exists() and not (tmp_path / "a.rrd").exists()


@pytest.mark.parametrize(("value", "command", "word"), [
    ("vulkan", ["list"], "unknown; allowed: osmesa, egl"),
    ("disable", ["render", "RUN", "-o", "v.mp4"], "turns MuJoCo's rendering off"),
    ("off", ["run", "--mp4", "--duration", "1s"], "turns MuJoCo's rendering off"),
])
def test_a_bad_mujoco_gl_names_the_variable(value, command, word, run_folder, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("MUJOCO_GL", value)
    monkeypatch.chdir(tmp_path)
    args = [str(run_folder) if a == "RUN" else a for a in command]
    _refused([*args, *(["--out", str(tmp_path / "out")] if command[0] == "run" else [])], capsys,
             f"MUJOCO_GL = {value!r}", word)
    assert not (tmp_path / "v.mp4").exists() and not (tmp_path / "out").exists()


def test_mujoco_gl_is_normalised_and_gl_overrides_it(monkeypatch, capsys):
    from slung_mj.cli import _set_gl, build_parser

    monkeypatch.setenv("MUJOCO_GL", " EGL ")
    assert main(["list"]) == 0
    assert os.environ["MUJOCO_GL"] == "egl"
    monkeypatch.setenv("MUJOCO_GL", "disable")  # --gl is the user's explicit choice over the environment's
    _set_gl(build_parser().parse_args(["render", "x.mcap", "-o", "v.mp4", "--gl", "osmesa"]), render=True)
    assert os.environ["MUJOCO_GL"] == "osmesa"


@pytest.mark.parametrize(("value", "word"), [("cache", "a relative path"), ("FILE", "a file, not a folder"),
                                             ("FILE/below", "which is a file")])
def test_a_bad_cache_folder_names_the_variable(value, word, tmp_path, monkeypatch, capsys):
    from slung_mj.control.autopilot.schedule import cache_dir

    (tmp_path / "FILE").write_text("x")
    value = str(tmp_path / value) if value.startswith("FILE") else value
    monkeypatch.setenv("SLUNG_MJ_CACHE", value)
    with pytest.raises(ConfigError, match="SLUNG_MJ_CACHE") as exc:
        cache_dir()
    assert word in str(exc.value) and "absolute path of a folder" in str(exc.value)
    # the autopilot design refuses it before it designs (minutes), not when it caches the result
    _refused(["autopilot", "design", "--out", str(tmp_path / "out")], capsys, "SLUNG_MJ_CACHE", word)
    assert not (tmp_path / "out").exists()


def test_a_good_cache_folder_is_used_made_or_not(tmp_path, monkeypatch):
    from slung_mj.control.autopilot.schedule import cache_dir

    monkeypatch.setenv("SLUNG_MJ_CACHE", str(tmp_path / "new" / "cache"))
    assert cache_dir() == tmp_path / "new" / "cache"
    monkeypatch.setenv("SLUNG_MJ_CACHE", "")
    assert cache_dir() == Path.home() / ".cache" / "slung-mj"


# ----------------------------------------------------------------------------- allowed but meaningless


@pytest.mark.parametrize(("assignment", "words"), [
    ("airframe.name=../../etc", ["airframe.name", "'../../etc'", "file name"]),
    ("airframe.name=a/b", ["airframe.name", "file name"]),
    ("airframe.name=", ["airframe.name", "1 to 64"]),
    ("airframe.name=-rf", ["airframe.name", "beginning with a letter or digit"]),
    ("airframe.name=my heli", ["airframe.name", "spaces"]),
    ("autopilot.schedule_speeds=0,10,10", ["autopilot.schedule_speeds", "each speed once"]),
])
def test_values_allowed_by_their_range_but_meaningless_are_refused(assignment, words, capsys):
    _refused(["trim", "--set", assignment], capsys, *words)


def test_a_gust_needs_a_direction_and_no_gust_needs_none(capsys):
    """A gust (amplitude > 0) along a zero vector is refused; with gust_amplitude = 0, which the message
    offers for no gust, the direction is not used and may be anything."""
    _refused(["trim", "--set", "wind.gust_amplitude=5", "--set", "wind.gust_direction=0,0,0"], capsys,
             "wind.gust_direction", "zero vector", "length > 0")
    from slung_mj import make_config, override

    cfg = override(make_config("bo105"), ["wind.gust_amplitude=0", "wind.gust_direction=0,0,0"])
    assert cfg.wind.gust_direction == (0.0, 0.0, 0.0)


def test_an_airframe_file_with_a_path_in_its_name_names_the_file_and_line(tmp_path, capsys):
    lines = (AIRFRAME_DIR / "bo105.toml").read_text().splitlines()
    k = lines.index('name = "bo105"')
    lines[k] = 'name = "../escape"'
    path = tmp_path / "heli.toml"
    path.write_text("\n".join(lines))
    _refused(["trim", "--airframe", str(path)], capsys, str(path), f"line {k + 1}", "airframe.name")
