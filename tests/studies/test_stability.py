"""Trim, linearisation and eigen-analysis against independent results and Padfield's published models.

Tolerances (stability issue): roll and pitch subsidence 15 %, heave 20 %, hover oscillations: right
stability and frequency within 25 %; linear vs nonlinear doublet response: RMS error under 5 % of the peak.
"""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.linalg import expm

from slung_mj import Simulator, make_config, override
from slung_mj.analysis.linearize import linearize
from slung_mj.analysis.trim import TrimError, trim
from slung_mj.model import names
from slung_mj.units import G0, KNOT

G = G0  # standard gravity, the configuration's default


def _bo105(*sets):
    return Simulator(override(make_config("bo105"), ["load.kind=none", *sets]), altitude=400.0)


def test_power_bucket_and_attitudes_over_speed():
    """Level-flight power has its minimum between 40 and 100 kt, below hover and 140 kt power (a bucket)."""
    sim = _bo105()
    speeds = [0, 20, 40, 60, 80, 100, 120, 140]
    power = [trim(sim, airspeed=v * KNOT).power for v in speeds]
    i = int(np.argmin(power))
    assert 40 <= speeds[i] <= 100, list(zip(speeds, power, strict=True))
    assert power[i] < 0.7 * power[0] and power[i] < 0.8 * power[-1]
    # nose down and forward cyclic as speed grows
    tp = trim(sim, airspeed=120 * KNOT)
    assert tp.theta < 0 and tp.controls.theta_1s < 0


def test_climb_power_rises_by_weight_times_climb_rate():
    """In forward flight, climbing at Vc adds about W Vc of power (energy), within 15 %."""
    sim = _bo105()
    level = trim(sim, airspeed=70 * KNOT)
    climb = trim(sim, airspeed=70 * KNOT, climb_rate=4.0)
    extra = climb.power + climb.tail_power - level.power - level.tail_power
    assert abs(extra / (2200 * G * 4.0) - 1) < 0.15, extra


def test_coordinated_turn_bank_angle():
    """tan(phi) = Omega V / g for a coordinated turn (about the hover trim's own small roll offset)."""
    sim = _bo105()
    straight = trim(sim, airspeed=60 * KNOT)
    for omega in (0.1, 0.2):
        tp = trim(sim, airspeed=60 * KNOT, turn_rate=omega)
        expect = math.atan(omega * 60 * KNOT / G)
        assert abs((tp.phi - straight.phi) - expect) < math.radians(1.5), (tp.phi, expect)
        assert np.allclose(tp.rates, (0.0 * 0 - omega * math.sin(tp.theta),
                                      omega * math.sin(tp.phi) * math.cos(tp.theta),
                                      omega * math.cos(tp.phi) * math.cos(tp.theta)))


def test_load_trails_at_its_drag_equilibrium():
    """Point load on a rigid sling: tan(theta_C) = -D / (m g), D = rho/2 S C_D V^2 (HALAS eq. 10)."""
    cfg = override(make_config("bo105"), ["sling.kind=rigid", "load.kind=point", "load.mass=400", "load.cd0=1.0",
                                          "load.drag_area=2.0"])
    sim = Simulator(cfg, altitude=400.0)
    v = 80 * KNOT
    tp = trim(sim, airspeed=v, position=(0, 0, -400.0))
    drag = 0.5 * 1.225 * 2.0 * 1.0 * v * v
    assert abs(math.tan(tp.cable_angle_long) / (-drag / (400 * G)) - 1) < 0.01
    assert abs(tp.tension / math.hypot(drag, 400 * G) - 1) < 0.01
    assert abs(tp.cable_angle_lat) < 1e-3


def test_no_trim_names_the_limit():
    sim = _bo105("airframe.installed_power=5000kW")
    with pytest.raises(TrimError, match="theta_0 .* control limit"):
        trim(sim, airspeed=60 * KNOT, climb_rate=30.0)
    with pytest.raises(TrimError, match="power limit"):  # about 560 kW of engine power needed
        trim(_bo105("airframe.installed_power=500kW"), airspeed=60 * KNOT, climb_rate=15.0)
    sim = _bo105("airframe.installed_power=200kW")
    with pytest.raises(TrimError, match="power limit"):
        trim(sim, airspeed=0.0)


@pytest.fixture(scope="module")
def bo105_hover_modes():
    sim = _bo105()
    lm = linearize(sim, trim(sim, position=(0, 0, -400.0)))
    return {m.name: m for m in lm.modes()}, lm


def _padfield_modes(padfield_reference, airframe):
    """Padfield's hover modes, named by the same eigenvector rules from his A matrix."""
    from slung_mj.analysis.linearize import LinearModel

    A = np.array(padfield_reference[airframe]["A"])
    lm = LinearModel(A, np.array(padfield_reference[airframe]["B"]), ("u", "w", "q", "theta", "v", "p", "phi", "r"))
    return {m.name: m for m in lm.modes()}


def test_bo105_hover_modes_match_padfield(bo105_hover_modes, padfield_reference):
    ours, _ = bo105_hover_modes
    ref = _padfield_modes(padfield_reference, "bo105")
    for name, tol in (("roll subsidence", 0.15), ("pitch subsidence", 0.15)):
        assert abs(ours[name].eigenvalue.real / ref[name].eigenvalue.real - 1) < tol, name
    # Padfield's heave and yaw poles form a nearly real pair (-0.325 +- 0.005j); compare the real parts
    assert ref["heave"].eigenvalue.real == pytest.approx(-0.3246, abs=1e-3)
    assert abs(ours["heave"].eigenvalue.real / ref["heave"].eigenvalue.real - 1) < 0.20
    for name in ("phugoid", "dutch roll"):
        assert np.sign(ours[name].eigenvalue.real) == np.sign(ref[name].eigenvalue.real), name
        assert abs(ours[name].frequency / ref[name].frequency - 1) < 0.25, name
    assert ours["phugoid"].eigenvalue.real > 0  # the unstable hover oscillation


def test_linear_model_predicts_a_small_doublet(bo105_hover_modes):
    """Open-loop lateral-cyclic doublet (0.2 deg, 0.5 s each way) from hover: linear vs nonlinear, 5 s."""
    _, lm = bo105_hover_modes
    sim = _bo105()
    tp = trim(sim, position=(0, 0, -400.0))
    u0 = np.array(tp.controls.as_tuple())
    amp = math.radians(0.2)
    dt = sim.timestep
    n = int(round(5.0 / dt))
    ad = expm(np.block([[lm.A, lm.B], [np.zeros((4, lm.A.shape[0] + 4))]]) * dt)
    phi_d, gam_d = ad[:lm.A.shape[0], :lm.A.shape[0]], ad[:lm.A.shape[0], lm.A.shape[0]:]
    x = np.zeros(lm.A.shape[0])
    lin, non = [], []
    for k in range(n):
        t = k * dt
        du = np.zeros(4)
        du[2] = amp if t < 0.5 else (-amp if t < 1.0 else 0.0)
        sim.set_controls(u0 + du, check=False)
        fs = sim.flight_state()
        non.append([fs.rates[0], fs.euler[0] - tp.phi, fs.rates[1], fs.velocity_body[1]])
        lin.append([x[5], x[6], x[2], x[4]])
        sim.step(1)
        x = phi_d @ x + gam_d @ du
    lin, non = np.array(lin), np.array(non)
    for j, name in enumerate(("p", "phi", "q", "v")):
        rms = math.sqrt(np.mean((lin[:, j] - non[:, j]) ** 2))
        peak = np.max(np.abs(non[:, j]))
        assert rms < 0.05 * peak, (name, rms, peak)


def test_pendulum_modes_are_named_from_the_eigenvectors():
    """Hook at the CG and the rotor loads frozen: the helicopter translates freely and the named pendulum
    modes are the coupled pendulum, omega^2 = g / L (1 + m_L / m_H), within 1 %, for L = 10 and 40 m."""
    for length in (10.0, 40.0):
        cfg = override(make_config("bo105"), ["sling.kind=rigid", "load.kind=point", "load.mass=300",
                                              "load.drag_area=0", f"sling.length={length}", "hook.position=0,0,0"])
        sim = Simulator(cfg, altitude=400.0)
        lm = linearize(sim, trim(sim, position=(0, 0, -400.0)), model="slung", freeze_rotor=True)
        expect = math.sqrt(G / (length - 0.002) * (1 + 300.0 / 2200.0))  # the rigid sling's 2 mm margin
        for name in ("longitudinal pendulum", "lateral pendulum"):
            pend = [m for m in lm.modes() if m.name == name]
            assert len(pend) == 1, [(m.name, m.eigenvalue) for m in lm.modes()]
            assert abs(pend[0].frequency / expect - 1) < 0.01, (name, length, pend[0].eigenvalue, expect)


def test_slung_and_full_models_agree_for_a_stiff_elastic_sling():
    """The 13-state rigid-sling model and the full state of a stiff elastic sling give the same slow modes."""
    base = ["load.kind=point", "load.mass=500", "sling.length=15"]
    a = Simulator(override(make_config("bo105"), ["sling.kind=rigid", *base]), altitude=400.0)
    b = Simulator(override(make_config("bo105"), ["sling.kind=elastic", "sling.axial_stiffness=5e8", *base]),
                  altitude=400.0)
    ma = linearize(a, trim(a, airspeed=60 * KNOT, position=(0, 0, -400.0)), model="slung").modes()
    mb = linearize(b, trim(b, airspeed=60 * KNOT, position=(0, 0, -400.0)), model="full").modes()
    for name in ("phugoid", "longitudinal pendulum", "lateral pendulum", "dutch roll", "roll subsidence"):
        la = sorted(m.eigenvalue for m in ma if m.name == name)[0]
        lb = sorted(m.eigenvalue for m in mb if m.name == name)[0]
        assert abs(la - lb) < 0.02 * max(1.0, abs(la)), (name, la, lb)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "slung_mj.cli", *args], capture_output=True, text=True, timeout=300)


def test_cli_trim_linearize_stability(tmp_path):
    res = _cli("trim", "--airframe", "bo105", "--speed", "60kt", "--json")
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    for k in ("theta_0", "theta_1s", "theta_1c", "theta_0t", "phi", "theta", "power", "airspeed"):
        assert k in d
    assert abs(d["airspeed"] - 60 * KNOT) < 1e-9
    res = _cli("linearize", "--airframe", "bo105", "--speed", "80kt", "--json", "--save", str(tmp_path / "m.npz"))
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["states"] == ["u", "w", "q", "theta", "v", "p", "phi", "r", "psi"]
    assert np.array(d["A"]).shape == (9, 9) and np.array(d["B"]).shape == (9, 4)
    assert all(len(e) == 2 for e in d["eigenvalues"])
    assert {"name", "eigenvalue", "damping", "frequency"} <= set(d["modes"][0])
    z = np.load(tmp_path / "m.npz")
    assert np.allclose(z["A"], d["A"])
    res = _cli("stability", "--sweep", "load.mass=200:800:3", "--out", str(tmp_path), "--json")
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert "conclusion" in d and any(f.endswith("root_locus.png") for f in d["files"])
    res = _cli("trim", "--speed", "300kt")
    assert res.returncode == 2 and "Traceback" not in res.stderr
    res = _cli("stability", "nosuchstudy", "--out", str(tmp_path))
    assert res.returncode == 2 and "thanapalan-mass" in res.stderr


def test_export_npz_json_and_statespace(tmp_path):
    sim = _bo105()
    lm = linearize(sim, trim(sim, position=(0, 0, -400.0)))
    lm.save(tmp_path / "m.npz")
    lm.save(tmp_path / "m.json")
    z = np.load(tmp_path / "m.npz")
    assert np.array_equal(z["A"], lm.A) and list(z["states"]) == list(lm.states)
    d = json.loads((tmp_path / "m.json").read_text())
    assert np.allclose(d["A"], lm.A) and d["states"] == list(lm.states)
    with pytest.raises(FileExistsError):
        lm.save(tmp_path / "m.npz")
    control = pytest.importorskip("control")  # the optional 'control' extra
    ss = lm.to_statespace()
    assert isinstance(ss, control.StateSpace) and np.allclose(ss.A, lm.A)


def test_box_drag_is_symmetric_fore_and_aft():
    """C_D = C_D0 + C_Dalpha alpha^2 with alpha from the box's own airflow: the same drag flying forwards
    or backwards along the box's axis (a box is symmetric)."""
    cfg = override(make_config("bo105"), ["sling.kind=rigid", "load.kind=box", "load.cd_alpha=1.0"])
    sim = Simulator(cfg, mount="fixed", aero=False, altitude=40.0)
    sim.set_state(position=(0, 0, -40.0))
    forces = []
    for vx in (10.0, -10.0):
        sim.named.qvel[names.LOAD][0:3] = (vx, 0.0, 0.0)
        sim.forward()
        forces.append(float(sim.data.xfrc_applied[sim.load_bid, 0]))
    assert forces[0] == pytest.approx(-forces[1], rel=1e-9) and forces[0] < 0


def test_hover_in_wind_holds_position_with_the_load_blown_downwind():
    """Ground-fixed hover in a 20 kt wind: the trim flies through the air at 20 kt and the load trails
    downwind at tan(theta_C) = D / (m g) (HALAS eq. 10, 1 %)."""
    cfg = override(make_config("bo105"), ["sling.kind=rigid", "load.kind=point", "load.mass=300",
                                          "load.drag_area=2.0", "wind.velocity=20kt,0,0"])
    sim = Simulator(cfg, altitude=400.0)
    tp = trim(sim, ground_velocity=(0.0, 0.0, 0.0), position=(0, 0, -400.0))
    assert tp.airspeed == pytest.approx(20 * KNOT)
    assert np.allclose(sim.flight_state().velocity_earth, 0.0, atol=1e-9)
    drag = 0.5 * 1.225 * 2.0 * (20 * KNOT) ** 2
    assert abs(math.tan(tp.cable_angle_long) / (drag / (300 * G)) - 1) < 0.01  # downwind = forward here


def test_scenario_hover_in_wind_holds_its_ground_position(tmp_path):
    from slung_mj.runs.runner import run_scenario
    from slung_mj.runs.scenario import get

    res = run_scenario(get("hover"), duration=4.0, out=None, progress=False, assignments=["wind.velocity=10kt,0,0"])
    a = res.arrays
    assert np.max(np.abs(a["x"])) < 0.05 and np.min(a["airspeed"]) > 5.0


@pytest.mark.parametrize(("re0", "re1", "says"), [
    (+0.2450, +0.2409, "stays unstable"),  # the hover phugoid with load mass: no claim of movement
    (-0.0345, -0.1221, "moves away from"),
    (-0.1221, -0.0345, "moves towards"),
    (-0.0300, -0.0310, "stays stable"),
    (-0.0100, +0.0050, "crosses into"),
    (+0.0050, -0.0100, "crosses out of"),
])
def test_pole_movement_sentences_only_when_true(re0, re1, says):
    from slung_mj.studies.stability import MOVE_THRESHOLD, describe_move

    text = describe_move(re0, re1)
    assert text.startswith(says), text
    if says.startswith(("moves", "stays")):  # no sign change: movement claimed only beyond the threshold
        assert (abs(re1 - re0) > MOVE_THRESHOLD) == says.startswith("moves")


def test_study_files_and_table_carry_units_and_numbers(tmp_path):
    """poles.csv holds plain numbers; the table gives the swept value with its unit (and lb for a mass)."""
    import csv

    from slung_mj.studies import stability

    base = override(make_config("bo105"), ["sling.kind=rigid", "load.kind=point"])
    study = stability.run_adhoc(base, "load.mass=500lb:1000lb:2")
    files = stability.write(study, tmp_path)
    with open(next(f for f in files if f.name == "poles.csv")) as fh:
        rows = list(csv.DictReader(fh))
    assert rows and all(float(r["re [1/s]"]) == float(r["re [1/s]"]) for r in rows)  # parses as a number
    assert not any("np." in v for r in rows for v in r.values())
    table = stability.table(study)
    assert "226.8 kg (500 lb)" in table and "longitudinal pendulum" in table
