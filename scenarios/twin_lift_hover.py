"""Two Bo105s abreast, 20 m apart, holding a 1,500 kg point load on two 30 m elastic ropes over a point: a load
that one Bo105 cannot hover with its installed power (its trim needs about 782 kW against 626 kW) and two can
(about 564 kW each).  The coordinated autopilot holds the formation; a lateral-cyclic doublet on helicopter_1 at
5 s disturbs it, and at 20 s the whole formation repositions 20 m north over 20 s."""
import math

from slung_mj.runs.scenario import Scenario, Script, Start, doublet, move

SCENARIO = Scenario(
    name="twin-lift-hover",
    description="two Bo105s abreast, 1,500 kg on two 30 m ropes, 60 s hover: doublet at 5 s, 20 m move at 20 s",
    duration=60.0,
    overrides=("airframe=bo105", "rig.helicopters=2", "rig.formation=side", "rig.separation=20m",
               "rig.min_separation=15m",
               "sling.kind=elastic", "sling.length=30m", "load.kind=point", "load.mass=1500kg"),
    start=Start(altitude=50.0),
    script=Script(pilot=doublet("theta_1c", start=5.0, width=1.0, amplitude=math.radians(1.0)),
                  path=move(20.0, 20.0, (20.0, 0.0, 0.0))),
    disturbances=(5.0,),
)
