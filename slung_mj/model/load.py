"""The slung loads: a point mass (HALAS) and a rigid box (Heli-Dyn+), one class each.

Compiled twin: ``slung_mj/model/_hotpath.c`` repeats LoadModel.apply and drag_coefficient and BoxLoad's
expression by expression, in Python's order of evaluation (its apply_forces, REST_DRAG, REST_BOX_DRAG and
REST_SWIVEL (the yaw link: eq. 14 or the swivel's friction); the classes' ``compiled`` attribute names
the kernel). A change here is made there too, in the same order, or ``tests/model/test_hotpath.py`` fails; a
parameter it reads is a field of ``_hotpath_fields.h``. A change that moves the numbers on purpose: re-record
the golden runs with ``python tests/golden/golden.py --write`` and say so in the commit.

A load owns its geometry, inertia and contact in the MJCF, where the sling's attachment site sits on it,
its aerodynamic drag (HALAS eq. 10; Heli-Dyn+ eqs. 8-9) and, for the box, the swivel hook's yaw
coupling (Heli-Dyn+ eq. 14).  The sling decides how the load's body is jointed (a tendon: free in
space; a chain: a ball joint under the last link) and tells the load its velocity.

A new load kind is one class here with the :class:`LoadModel` interface, and a choice in
``config.Load.kind``.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, ClassVar

import mujoco
import numpy as np

from ..config import Config
from . import names

if TYPE_CHECKING:
    from collections.abc import Sequence

    from .sling.base import SlingModel

_FRICTION = [0.8, 0.01, 0.001]

#: the yaw rate of the load relative to the helicopter [rad/s] over which a swivel's Coulomb friction builds up
#: (tanh smoothing: a discontinuous friction would chatter at the physics step)
SWIVEL_SLIP_RATE = 0.01


class LoadModel:
    """Interface and shared parts of the load kinds.

    Attributes:
        kind: the ``load.kind`` it implements.
        has_attitude: its attitude is a state of its own (trim and hanging set it).
        mass: [kg].
        attach_height: height of the attachment site above the load's CG [m].
        depth: attachment site to the load's lowest point [m] (ground clearance).
    """

    kind = ""
    has_attitude = False
    #: the kernel of the compiled force callback that reproduces this class's drag_coefficient and apply
    #: (slung_mj.model.hotpath.LOAD_KERNELS), or None: the callback calls them in Python.  Read from each
    #: class's own body, not inherited: a subclass declares it again once it is sure its methods are still
    #: the kernel's
    compiled: ClassVar[str | None] = None
    #: a yaw moment goes through the hook to the helicopter (a box's rope torsion or swivel friction)
    _yaw_link = False

    def __init__(self, config: Config):
        ld = config.load
        self.config = ld
        self.mass = ld.mass
        #: 1/2 rho S_L [kg/m], the drag's dynamic-pressure factor
        self._drag = 0.5 * config.environment.air_density * ld.reference_area
        self._cd0 = ld.cd0
        self.bid = -1
        #: the name prefixes of its own elements (``load``) and of the helicopter a swivel ties it to, set by
        #: slung_mj.model.rig before the load is added; all empty in the default rig
        self.prefixes = names.Prefixes()

    @property
    def suspended_mass(self) -> float:
        """What the sling holding it carries [kg]: the load's mass (a spreader bar's: its own and its load's)."""
        return self.mass

    def lug_offset(self, lug: int | None) -> np.ndarray:
        """Where a sling holds it, from its attachment site, body frame [m], shape (3,): every sling at the
        attachment site (a spreader bar has a lug at each end)."""
        return np.zeros(3)

    @property
    def has_drag(self) -> bool:
        """The load has a drag area (the force callback then needs its airspeed)."""
        return self._drag > 0.0

    @property
    def callback_force(self) -> bool:
        """The force callback writes a load on this body (:meth:`apply` does something)."""
        return self.has_drag

    # ------------------------------------------------------------------ MJCF

    def add_geoms(self, body: mujoco.MjsBody) -> None:  # pragma: no cover - interface
        """Geom, inertia and the attachment site on ``body`` (origin at the load CG)."""
        raise NotImplementedError

    def add_free_joints(self, body: mujoco.MjsBody) -> None:  # pragma: no cover - interface
        """The joints of the load hung on a tendon (no parent but the world)."""
        raise NotImplementedError

    def add_swing_joint(self, parent: mujoco.MjsBody, link_length: float) -> mujoco.MjsBody:
        """The load body under the last chain link, on a ball joint at the attachment."""
        p = self.prefixes.load
        body = parent.add_body(name=p + names.LOAD, pos=[0, 0, -link_length - self.attach_height])
        body.add_joint(name=p + names.LOAD_SWING, type=mujoco.mjtJoint.mjJNT_BALL, pos=[0, 0, self.attach_height])
        return body

    def bind(self, model: mujoco.MjModel) -> None:
        """Look up the compiled model's ids."""
        self.bid = model.body(self.prefixes.load + names.LOAD).id

    # ------------------------------------------------------------------ physics

    def drag_coefficient(self, data: mujoco.MjData, r0: float, r1: float, r2: float) -> float:
        """C_D for the airspeed (r0, r1, r2) of the load, world frame."""
        return self._cd0

    def apply(self, data: mujoco.MjData, air_velocity: Sequence[float] | None, heli_xmat: Sequence[float],
              heli_omega: Sequence[float], sling: SlingModel) -> None:
        """Write the load's aerodynamic (and swivel) loads into ``xfrc_applied``.

        Args:
            air_velocity: the load CG's velocity relative to the air, world frame [m/s] (3 floats); None
                when the load has no drag (:attr:`has_drag`).
            heli_xmat: the helicopter's rotation matrix, row-major (9 floats).
            heli_omega: the helicopter's angular velocity, body FLU [rad/s] (3 floats).
            sling: the sling carrying the load; its ``load_yaw_rate`` gives the load's world yaw rate [rad/s].
        """
        # drag (HALAS eq. 10; Heli-Dyn+ eqs. 8-9) on the load's airspeed, world frame
        if air_velocity is not None:
            lb = self.bid
            r0, r1, r2 = air_velocity
            sp = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
            if sp > 1e-6:
                k = -self._drag * self.drag_coefficient(data, r0, r1, r2) * sp
                data.xfrc_applied[lb, 0:3] = (k * r0, k * r1, k * r2)
            else:
                data.xfrc_applied[lb, 0:3] = 0.0


class PointLoad(LoadModel):
    """HALAS point mass: 3 translational DOF on a tendon; a sphere of diameter ``size[0] / 2`` for contact."""

    kind = "point"
    compiled = "point"  # LoadModel's drag_coefficient and apply

    def __init__(self, config: Config):
        super().__init__(config)
        self.radius = config.load.size[0] / 4
        self.attach_height = 0.0
        self.depth = self.radius

    def add_geoms(self, body: mujoco.MjsBody) -> None:
        r, m = self.radius, self.mass
        body.add_geom(name=self.prefixes.load + names.LOAD, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0],
                      material=names.MATERIAL_LOAD, group=names.GROUP_SLUNG, contype=names.CONTACT_LOAD,
                      conaffinity=names.CONTACT_GROUND | names.CONTACT_HELICOPTER, density=0, friction=_FRICTION,
                      solref=[0.01, 1])
        body.mass = m
        # a uniform sphere; on a chain it turns on a ball joint at its centre, so its rotational
        # inertia stays out of the swing (it behaves as a point mass) but it rolls properly on the ground
        body.inertia = [0.4 * m * r * r] * 3
        body.ipos = [0, 0, 0]
        body.explicitinertial = True
        body.add_site(name=self.prefixes.load + names.LOAD_ATTACH, pos=[0, 0, 0], size=[0.06, 0, 0])

    def add_free_joints(self, body: mujoco.MjsBody) -> None:
        # a point mass has three translational DOF and nothing else (HALAS appendix)
        for axis, a in (((1, 0, 0), "x"), ((0, 1, 0), "y"), ((0, 0, 1), "z")):
            body.add_joint(name=self.prefixes.load + names.LOAD_SLIDE.format(axis=a),
                           type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))


class BoxLoad(LoadModel):
    """Heli-Dyn+'s rigid box (default an 8 x 6 x 6 ft container), hung at its top-face centre.

    ``C_D = C_D0 + C_Dalpha alpha^2`` (Heli-Dyn+ eqs. 8-9).  Its yaw about the line: on a swivel hook
    (``load.swivel``) free but for the bearing's Coulomb friction, ``-F tanh(dr / r_s)`` of the yaw rate of the
    load relative to the helicopter (:data:`SWIVEL_SLIP_RATE` = r_s); without one, tied to the helicopter's by
    the rope's torsion, the spring-damper of Heli-Dyn+ eq. 14.  Either moment acts about world z on the load and,
    opposite, on the helicopter (the hook's yaw moment).
    """

    kind = "box"
    has_attitude = True
    compiled = "box"

    def __init__(self, config: Config):
        super().__init__(config)
        ld = config.load
        self.size = tuple(ld.size)
        self.attach_height = ld.size[2] / 2
        self.depth = ld.size[2]
        self._cda = ld.cd_alpha
        # the yaw link through the hook: the rope's torsion (Heli-Dyn+ eq. 14) or a swivel's friction.  A bridle
        # (sling.legs > 1) has neither: its legs meet at points, and its yaw stiffness is its geometry's alone
        # (slung_mj.model.sling.bridle)
        bridle = config.sling.legs > 1
        swivel = ld.swivel or bridle
        self._kyaw, self._cyaw = (0.0, 0.0) if swivel else (ld.yaw_stiffness, ld.yaw_damping)
        self._fswivel = ld.swivel_friction if swivel and not bridle else 0.0
        self._wswivel = SWIVEL_SLIP_RATE
        self._yaw_link = (not swivel) or self._fswivel > 0.0
        self.heli_bid = -1

    @property
    def callback_force(self) -> bool:
        return self.has_drag or self._yaw_link

    def add_geoms(self, body: mujoco.MjsBody) -> None:
        lx, ly, lz = self.size
        m = self.mass
        body.add_geom(name=self.prefixes.load + names.LOAD, type=mujoco.mjtGeom.mjGEOM_BOX,
                      size=[lx / 2, ly / 2, lz / 2], material=names.MATERIAL_LOAD, group=names.GROUP_SLUNG,
                      contype=names.CONTACT_LOAD, conaffinity=names.CONTACT_GROUND | names.CONTACT_HELICOPTER,
                      density=0, friction=_FRICTION, solref=[0.01, 1])
        body.mass = m
        body.inertia = [m / 12 * (ly**2 + lz**2), m / 12 * (lx**2 + lz**2), m / 12 * (lx**2 + ly**2)]
        body.ipos = [0, 0, 0]
        body.explicitinertial = True
        body.add_site(name=self.prefixes.load + names.LOAD_ATTACH, pos=[0, 0, lz / 2], size=[0.06, 0, 0])

    def add_free_joints(self, body: mujoco.MjsBody) -> None:
        body.add_freejoint(name=self.prefixes.load + names.LOAD)

    def bind(self, model: mujoco.MjModel) -> None:
        super().bind(model)
        self.heli_bid = model.body(self.prefixes.helicopter + names.HELICOPTER).id

    def drag_coefficient(self, data: mujoco.MjData, r0: float, r1: float, r2: float) -> float:
        cd = self._cd0
        if self._cda != 0.0:
            lm = data.xmat[self.bid].tolist()
            bx = lm[0] * r0 + lm[3] * r1 + lm[6] * r2
            bz = lm[2] * r0 + lm[5] * r1 + lm[8] * r2
            # angle of attack of the box's airflow folded into [-pi/2, pi/2]: the box is symmetric fore-aft
            alpha = math.atan2(-bz, abs(bx))
            cd += self._cda * alpha * alpha
        return cd

    def apply(self, data: mujoco.MjData, air_velocity: Sequence[float] | None, heli_xmat: Sequence[float],
              heli_omega: Sequence[float], sling: SlingModel) -> None:
        super().apply(data, air_velocity, heli_xmat, heli_omega, sling)
        if self._yaw_link:
            xm, (o0, o1, o2) = heli_xmat, heli_omega
            lm = data.xmat[self.bid].tolist()
            yaw_h = math.atan2(xm[3], xm[0])
            yaw_l = math.atan2(lm[3], lm[0])
            dpsi = (yaw_h - yaw_l + math.pi) % (2.0 * math.pi) - math.pi
            # world-frame yaw rates: z component of R omega_local
            wz_h = xm[6] * o0 + xm[7] * o1 + xm[8] * o2
            wz_l = sling.load_yaw_rate(data, lm)
            # Heli-Dyn+ eq. 14: yaw spring-damper between helicopter and load headings (about world z); zero
            # on a swivel, which has its bearing's friction instead
            tau = self._kyaw * dpsi + self._cyaw * (wz_h - wz_l)
            if self._fswivel != 0.0:
                tau += self._fswivel * math.tanh((wz_h - wz_l) / self._wswivel)
            data.xfrc_applied[self.bid, 5] = tau
            data.xfrc_applied[self.heli_bid, 5] = -tau


#: ``load.kind`` -> its class (``none``: no load, no sling)
LOAD_KINDS: dict[str, type[LoadModel]] = {"point": PointLoad, "box": BoxLoad}


def make_load(config: Config) -> LoadModel | None:
    """The load model of ``config``, or None for ``load.kind = none``."""
    cls = LOAD_KINDS.get(config.load.kind)
    return cls(config) if cls is not None else None
