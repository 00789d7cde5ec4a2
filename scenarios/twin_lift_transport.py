"""Two Bo105s abreast, 20 m apart, carrying 1,500 kg on two 30 m elastic ropes: from the hover they accelerate
north to 40 kt over the ground (5-30 s), cruise, turn right through 90 deg at a steady 3 deg/s (45-75 s,
about 6 deg of bank at 40 kt), cruise east and slow to a stop (90-115 s), then hover.  The coordinated
autopilot flies the whole formation along the track; its gain is the hover's, turned with the formation's
heading."""
import math

from slung_mj.runs.scenario import Scenario, Script, Start, ground_track, ramp
from slung_mj.units import KNOT

#: the track's times [s]: the acceleration's start and length, the turn's start and length, the stop's start
ACCELERATE, RAMP, TURN, TURN_LENGTH, STOP = 5.0, 25.0, 45.0, 30.0, 90.0
DURATION = 130.0
SPEED = 40 * KNOT


def _speed(t: float) -> float:
    """The ground speed [m/s]: up to 40 kt from ACCELERATE, down to 0 from STOP."""
    return ramp(ACCELERATE, RAMP, 0.0, SPEED)(t) if t < STOP else ramp(STOP, RAMP, SPEED, 0.0)(t)


PATH, HEADING = ground_track(_speed, ramp(TURN, TURN_LENGTH, 0.0, math.radians(90.0)), DURATION)

SCENARIO = Scenario(
    name="twin-lift-transport",
    description="two Bo105s abreast, 1,500 kg on two 30 m ropes: to 40 kt, a 90 deg right turn, a stop; 130 s",
    duration=DURATION,
    overrides=("airframe=bo105", "rig.helicopters=2", "rig.formation=side", "rig.separation=20m",
               "rig.min_separation=15m",
               "sling.kind=elastic", "sling.length=30m", "load.kind=point", "load.mass=1500kg"),
    start=Start(altitude=50.0),
    script=Script(path=PATH, heading=HEADING),
)
