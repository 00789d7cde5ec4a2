"""Two Bo105s abreast, 20 m apart, carrying 1,500 kg under a 20 m, 120 kg spreader bar: each helicopter's 20 m
elastic rope holds one end of the bar, plumb, and the load hangs on an 8 m line from the bar's middle (the
CH-54 twin-lift demonstrations' rigging).  The track is twin-lift-transport's: from the hover to 40 kt over the
ground (5-30 s), a 90 deg right turn at 3 deg/s (45-75 s), a stop (90-115 s), then hover.  With the ropes plumb
neither helicopter banks against the other's pull, as the V of two ropes to one load makes them do; the bar
adds its weight and, broadside to the flight, its cross-flow drag."""
from slung_mj.runs.scenario import Scenario, Script, Start

from .twin_lift_transport import DURATION, HEADING, PATH

SCENARIO = Scenario(
    name="twin-lift-spreader",
    description="two Bo105s abreast, 1,500 kg under a 20 m spreader bar: to 40 kt, a 90 deg right turn, a stop; "
                "130 s",
    duration=DURATION,
    overrides=("airframe=bo105", "rig.helicopters=2", "rig.formation=side", "rig.separation=20m",
               "rig.min_separation=15m",
               "rig.spreader_bar.length=20m", "rig.spreader_bar.mass=120kg", "rig.spreader_bar.line_length=8m",
               "sling.kind=elastic", "sling.length=20m", "load.kind=point", "load.mass=1500kg"),
    start=Start(altitude=50.0),
    script=Script(path=PATH, heading=HEADING),
)
