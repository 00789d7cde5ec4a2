"""The model: the physics, one module per physical part.

* :mod:`~slung_mj.model.names`: every MJCF element name, actuator slot and contact bit;
* :mod:`~slung_mj.model.state`: the control names and the flight, sling and rotor state types;
* :mod:`~slung_mj.model.helicopter`: the airframe's MJCF sizing and its rotor and airframe wrench;
* :mod:`~slung_mj.model.sling`: the :class:`~slung_mj.model.sling.SlingModel` interface, one class per kind;
* :mod:`~slung_mj.model.load`: the point and box loads;
* :mod:`~slung_mj.model.aero`: pure aerodynamics (rotor, tail rotor, fuselage and surfaces);
* :mod:`~slung_mj.model.build` and :mod:`~slung_mj.model.sim`: composition into an MjModel and a
  :class:`~slung_mj.model.sim.Simulator`.
"""
