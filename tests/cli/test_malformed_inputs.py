"""Malformed input, across the commands: exit 2, one line naming the field or option, no traceback, and no
output folder left behind.  Run in-process through ``slung_mj.cli.main``."""
from __future__ import annotations

import pytest

from slung_mj.cli import main
from slung_mj.config import ConfigError

#: (arguments, a word the message must contain)
CASES = [
    (["run", "--set", "seed=inf"], "seed"),
    (["run", "--set", "seed=1.5"], "seed"),
    (["run", "--set", "load.mass=-5kg"], "load.mass"),
    (["run", "--set", "load.mass=900ft"], "load.mass"),
    (["run", "--set", "load.kind=brick"], "load.kind"),
    (["run", "--set", "sling.kind=chain", "--set", "sling.segments=1"], "sling.segments"),
    (["run", "--set", "sling.length=nan"], "sling.length"),
    (["run", "--set", "load.swivel=maybe"], "load.swivel"),
    (["run", "--set", "airframe.mass=1e308"], "airframe.mass"),
    (["run", "--set", "airframe.main_rotor.blades=1e6"], "blades"),
    (["run", "--set", "airframe.main_rotor.blades=3.5"], "blades"),
    (["run", "--set", "airframe.Izz=1e4"], "Izz"),
    (["run", "--set", "airframe.Ixz=5000"], "Ixz"),
    (["run", "--set", "envelope.max_roll=-5deg"], "envelope.max_roll"),
    (["run", "--set", "nosuchsection.x=1"], "nosuchsection"),
    (["run", "--set", "load.nosuchfield=1"], "nosuchfield"),
    (["run", "--set", "load.mass"], "load.mass"),
    (["run", "--set", "sling.kind=chain", "--set", "sling.axial_stiffness=1e12"], "sling.axial_stiffness"),
    (["run", "--duration", "-1s"], "--duration"),
    (["run", "--duration", "1e308"], "duration"),
    (["run", "--duration", "5kg"], "--duration"),
    (["run", "--out", ""], "--out"),
    (["run", "--out", "/sys/slung-mj-cannot-write-here"], "cannot create a run folder"),  # a read-only file system
    (["run", "--out", "/etc/hostname/runs"], "cannot create a run folder"),  # below a file
    (["run", "--airframe", ""], "--airframe"),
    (["run", "--airframe", "concorde"], "concorde"),
    (["run", "nosuchscenario"], "nosuchscenario"),
    (["run", "--log-rate", "7"], "log_rate"),
    (["run", "--control-rate", "0"], "rate"),
    (["run", "--size", "641x360", "--mp4"], "size"),
    (["trim", "--speed", "400kt"], "airspeed"),
    (["trim", "--speed", "60kg"], "--speed"),
    (["trim", "--turn-rate", "1e308deg/s"], "turn_rate"),
    (["trim", "--climb", "1e308ft/min"], "climb_rate"),
    (["trim", "--sideslip", "80deg"], "sideslip"),
    (["linearize", "--model", "slung"], "slung"),
    (["linearize", "--model", "magic"], "--model"),
    (["stability", "--sweep", "load.mass=200:2000ft:3"], "2000ft"),
    (["stability", "--sweep", "load.mass=200:2000:1"], "count"),
    (["stability", "--sweep", "load.mass"], "--sweep"),
    (["stability", "nosuchstudy"], "nosuchstudy"),
    (["replay", "/nonexistent/run"], "/nonexistent/run"),
    (["render", "/nonexistent/run", "-o", "x.mp4"], "/nonexistent/run"),
    (["render", "/nonexistent/run", "-o", "x.avi"], "x.avi"),
]


@pytest.mark.parametrize(("args", "word"), CASES, ids=[" ".join(a) for a, _ in CASES])
def test_bad_input_exits_2_naming_it(args, word, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    extra = ["--out", str(tmp_path / "out")] if args[0] in ("run", "stability") and "--out" not in args else []
    try:
        code = main([*args, *extra])
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert word in err, err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_airframe_file_with_a_string_for_a_boolean(tmp_path, capsys):
    """A TOML "false" (a string, which Python takes as true) is refused, not read as on."""
    from slung_mj.config import AIRFRAME_DIR

    text = (AIRFRAME_DIR / "bo105.toml").read_text()
    assert "shaft_rate_coupling" not in text
    bad = tmp_path / "heli.toml"
    bad.write_text(text.replace("[main_rotor]", '[main_rotor]\nshaft_rate_coupling = "false"', 1))
    code = main(["trim", "--airframe", str(bad)])
    err = capsys.readouterr().err
    assert code == 2 and "shaft_rate_coupling" in err, err


def test_long_chain_trim_failure_says_why(capsys):
    """A 32-link chain does not trim in hover: the failure says so and what to use instead (exit 1)."""
    code = main(["trim", "--set", "sling.kind=chain", "--set", "load.kind=point", "--set", "sling.segments=32"])
    err = capsys.readouterr().err
    assert code == 1 and "sling.segments <= 24" in err, err


@pytest.mark.parametrize(("kind", "word"), [("fifo", "regular file"), ("dev_zero", "regular file"),
                                            ("binary", "UTF-8"), ("not_toml", "TOML"), ("missing", "description"),
                                            ("wrong_type", "airframe.mass")])
def test_bad_airframe_files_name_the_file_and_field(kind, word, tmp_path, capsys):
    import os

    from slung_mj.config import AIRFRAME_DIR

    path = tmp_path / "heli.toml"
    good = (AIRFRAME_DIR / "bo105.toml").read_text()
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "dev_zero":
        path.symlink_to("/dev/zero")
    elif kind == "binary":
        path.write_bytes(b"\xff\xfe\x00\x01")
    elif kind == "not_toml":
        path.write_text("mass = [1,\n")
    elif kind == "missing":
        path.write_text('name = "x"\n')
    else:
        lines = [ln for ln in good.splitlines() if not ln.startswith("mass ")]
        i = next(k for k, ln in enumerate(lines) if ln.startswith("["))
        path.write_text("\n".join([*lines[:i], 'mass = "heavy"', *lines[i:]]))
    code = main(["trim", "--airframe", str(path)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert word in err and str(path) in err, err
    if kind == "wrong_type":  # the line that sets the field
        assert f"line {i + 1}:" in err, err


def test_a_wrong_type_in_a_table_of_an_airframe_file_names_its_line(tmp_path, capsys):
    from slung_mj.config import AIRFRAME_DIR

    lines = (AIRFRAME_DIR / "bo105.toml").read_text().splitlines()
    start = lines.index("[tail_rotor]")
    k = next(j for j in range(start, len(lines)) if lines[j].startswith("omega "))
    lines[k] = 'omega = "fast"'
    path = tmp_path / "heli.toml"
    path.write_text("\n".join(lines))
    assert main(["trim", "--airframe", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"line {k + 1}: airframe.tail_rotor.omega" in err, err


def test_unknown_keys_suggest_the_closest(capsys):
    assert main(["trim", "--set", "load.mas=5"]) == 2
    assert "did you mean 'mass'" in capsys.readouterr().err
    assert main(["trim", "--set", "lod.mass=5"]) == 2
    assert "did you mean 'load'" in capsys.readouterr().err


def test_api_raises_a_typed_config_error():
    from slung_mj import Simulator, make_config
    from slung_mj.analysis.trim import trim

    sim = Simulator(make_config("bo105"))
    with pytest.raises(ConfigError, match="airspeed"):
        trim(sim, airspeed=500.0)
