"""SP7 geometry: the published dimensions, the choices the data leave open, the workspaces.

SP7 is a 6-RSS parallel manipulator (six revolute-spherical-spherical legs between a fixed base
and a moving platform plate) plus the revolute ``j_vertical`` on the plate, about the plate's
vertical axis, which carries the seat. Units: m and rad throughout (published degrees and
millimetres are converted here, once).

Frames
------
* Base frame O_b: z up, legs numbered 1..6 counter-clockwise from the +x axis.
* Platform frame O_p (the plate): at the zero pose it is the base frame moved up by
  ``zero_height`` = 0.401 m, unrotated.
* Seat frame: origin O_p, turned by the ``j_vertical`` angle q7 about the plate's z axis.

Legs (i = 1..6, theta_i = [beta, alpha-beta, alpha+beta, 2alpha-beta, 2alpha+beta, -beta])::

    B_i = (R cos theta_i, R sin theta_i, base_housing_z)          base housing, base frame
    P_i = (R cos theta_i, R sin theta_i, platform_housing_z)      platform housing, plate frame
    n_i = (cos theta_i, sin theta_i, 0)                           revolute axis (radial, outward)
    t_i = (-sin theta_i, cos theta_i, 0) = z x n_i                tangent, counter-clockwise
    m_i = g_i t_i                                                 crank direction when horizontal
    C_i = B_i + c (cos a_i m_i + sin a_i z)                       crank tip
    |P_i(pose) - C_i| = L                                         the rod (spherical-spherical)

a_i is the crank *elevation* (angle of the crank above the horizontal, positive lifts the crank
tip). A revolute angle q_i about the outward axis n_i turns the crank in the (m_i, z) plane by
g_i q_i (because n_i x m_i = g_i z), so with the joint angle zero at the zero pose::

    a_i = a_0 + g_i q_i,        g = [+1, -1, +1, -1, +1, -1]

Open points of the published data, and the choices made here
------------------------------------------------------------
* **0.401 m vs 0.4079 m.** With both housing planes at z = 0 and horizontal cranks the rod
  closes at sqrt(L^2 - c^2) = 0.4079 m, not at the published zero height 0.401 m. Chosen: the
  published numbers are all kept (housings at z = 0 in their frames, zero pose at 0.401 m) and
  the cranks are *not* horizontal at the zero pose; their elevation there is
  ``zero_crank_elevation`` = asin((h^2 + c^2 - L^2) / (2 c h)) = -2.106 deg (below the
  horizontal), h = 0.401 m. Reason: the zero-pose crank angle is one of the quantities the
  publication lists as not published, while the housing heights z = 0 are stated; the other
  reading (housing plane 6.9 mm above O_p) would contradict a stated value. The other reading
  is one field away: ``platform_housing_z = sqrt(L^2 - c^2) - zero_height`` (6.93 mm) makes
  ``zero_crank_elevation`` zero.
* **Crank directions.** The +1/-1 gains mean that the two cranks of a motor pair mirror each
  other. Chosen: m_i = g_i t_i, i.e. every crank points *away* from its pair's axis (legs 1, 3, 5
  counter-clockwise, legs 2, 4, 6 clockwise). Pointing towards each other the two 0.19 m cranks
  of a pair, whose joints are only 2 R sin(beta) = 0.127 m apart, would cross. With this choice
  the table value g_i q_i is the change of crank elevation, the same for all six legs in pure
  heave.
* **Zero of the joint angles.** q_i = 0 at the zero pose (crank elevation a_0), q7 = 0 with the
  seat aligned with the plate: the table holds zeros at the zero pose, where every test
  trajectory starts and ends.
* **beta** = asin(60/540) is kept as published although R = 573.5 mm (the 60 mm offset would
  belong to a 540 mm radius).
* **Yaw redundancy.** The seat yaw is q7 plus the plate's yaw; the plate takes the part of the
  yaw within +-``leg_yaw_limit`` and j_vertical the rest (see
  :func:`kinematics.split_yaw`). Default 0: the plate never yaws. The legs alone reach only
  about +-50 deg of yaw while the prescribed workspace asks for +-180 deg, so j_vertical must
  carry the yaw anyway; a non-yawing plate keeps the legs' full reach and conditioning for the
  other five axes and keeps every joint trajectory as smooth as the pose trajectory.

Workspaces: :data:`PRESCRIBED_WORKSPACE` (all test trajectories) and :data:`ENTIRE_WORKSPACE`,
bounds of the seat pose [x y z roll pitch yaw] (z absolute, in the base frame). The entire
workspace is not reachable at its edges (below about 0.26 m the legs fold).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["SP7Geometry", "Workspace", "PRESCRIBED_WORKSPACE", "ENTIRE_WORKSPACE",
           "POSE_AXES"]

#: names of the six pose coordinates, in pose order (m, m, m, rad, rad, rad)
POSE_AXES = ("x", "y", "z", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class SP7Geometry:
    """The SP7 dimensions (m, rad) and the documented choices of the module docstring.

    Derived quantities are properties; every array is in the frame named in the docstring of
    the module (B_i, n_i, m_i in the base frame, P_i in the plate frame).
    """

    #: alpha, angle between motor pairs [rad] (published 120 deg)
    alpha: float = math.radians(120.0)
    #: beta, offset of each leg from its pair's axis [rad] (published asin(60/540) = 6.3794 deg)
    beta: float = math.asin(60.0 / 540.0)
    #: R, radius of the housings on base and platform [m]
    radius: float = 0.5735
    #: c, crank length, revolute joint to first spherical joint [m]
    crank_length: float = 0.19
    #: L, spherical-spherical rod length [m]
    rod_length: float = 0.45
    #: z of O_p in O_b at the zero pose [m] (the zero pose is [0 0 zero_height 0 0 0])
    zero_height: float = 0.401
    #: z of the base housings B_i in the base frame [m] (published 0)
    base_housing_z: float = 0.0
    #: z of the platform housings P_i in the plate frame [m] (published 0)
    platform_housing_z: float = 0.0
    #: set-point gains of legs 1..6; g_i also gives the crank direction m_i = g_i t_i
    gains: tuple = (1.0, -1.0, 1.0, -1.0, 1.0, -1.0)
    #: largest |yaw| the plate takes; j_vertical takes the rest [rad]
    leg_yaw_limit: float = 0.0

    def __post_init__(self):
        if len(self.gains) != 6 or any(g not in (1.0, -1.0) for g in self.gains):
            raise ValueError(f"gains must be six values +1 or -1, got {self.gains!r}")
        for name in ("radius", "crank_length", "rod_length", "zero_height"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        if not self.leg_yaw_limit >= 0.0:
            raise ValueError(f"leg_yaw_limit must be >= 0, got {self.leg_yaw_limit!r}")
        h, c, rod = self.zero_housing_distance, self.crank_length, self.rod_length
        if not abs(h - c) <= rod <= h + c:
            raise ValueError(f"the legs cannot close at the zero pose: housing distance {h} m, "
                             f"crank {c} m, rod {rod} m")

    @property
    def theta(self) -> np.ndarray:
        """Angles theta_i of the housings of legs 1..6 about the z axis [rad], shape (6,)."""
        a, b = self.alpha, self.beta
        return np.array([b, a - b, a + b, 2 * a - b, 2 * a + b, -b])

    @property
    def gain(self) -> np.ndarray:
        """The gains g_i as an array, shape (6,)."""
        return np.array(self.gains, dtype=float)

    @property
    def base_housings(self) -> np.ndarray:
        """B_i in the base frame [m], shape (6, 3): the revolute joints."""
        th = self.theta
        return np.column_stack([self.radius * np.cos(th), self.radius * np.sin(th),
                                np.full(6, self.base_housing_z)])

    @property
    def platform_housings(self) -> np.ndarray:
        """P_i in the plate frame [m], shape (6, 3): the rods' upper spherical joints."""
        th = self.theta
        return np.column_stack([self.radius * np.cos(th), self.radius * np.sin(th),
                                np.full(6, self.platform_housing_z)])

    @property
    def joint_axes(self) -> np.ndarray:
        """n_i, unit axes of the revolute joints (horizontal, radial, outward), shape (6, 3)."""
        th = self.theta
        return np.column_stack([np.cos(th), np.sin(th), np.zeros(6)])

    @property
    def crank_directions(self) -> np.ndarray:
        """m_i = g_i t_i, unit direction of a horizontal crank, shape (6, 3)."""
        th, g = self.theta, self.gain
        return np.column_stack([-g * np.sin(th), g * np.cos(th), np.zeros(6)])

    @property
    def zero_housing_distance(self) -> float:
        """h = zero_height + platform_housing_z - base_housing_z [m]: height of P_i over B_i
        at the zero pose (P_i is straight above B_i there)."""
        return self.zero_height + self.platform_housing_z - self.base_housing_z

    @property
    def zero_crank_elevation(self) -> float:
        """a_0 = asin((h^2 + c^2 - L^2) / (2 c h)) [rad]: crank elevation at the zero pose.

        From |h z - c (cos a m + sin a z)|^2 = L^2; the branch with |a| < 90 deg (the crank
        pointing away from its pair axis). -2.106 deg with the published values.
        """
        h, c, rod = self.zero_housing_distance, self.crank_length, self.rod_length
        return math.asin((h * h + c * c - rod * rod) / (2.0 * c * h))

    @property
    def zero_pose(self) -> np.ndarray:
        """[0, 0, zero_height, 0, 0, 0] (m, rad)."""
        return np.array([0.0, 0.0, self.zero_height, 0.0, 0.0, 0.0])


@dataclass(frozen=True)
class Workspace:
    """Bounds of the seat pose [x y z roll pitch yaw] (m, rad; z absolute in the base frame)."""

    name: str
    lower: tuple
    upper: tuple

    def __post_init__(self):
        if len(self.lower) != 6 or len(self.upper) != 6:
            raise ValueError("a workspace needs six lower and six upper bounds")
        for axis, lo, hi in zip(POSE_AXES, self.lower, self.upper):
            if not lo <= hi:
                raise ValueError(f"workspace {self.name}: {axis} lower bound {lo} > upper {hi}")

    def bounds(self, axis: str) -> tuple:
        """(lower, upper) of one axis, by name (``"x"`` ... ``"yaw"``)."""
        k = POSE_AXES.index(axis)
        return self.lower[k], self.upper[k]


_deg = math.radians

#: the prescribed workspace, used for all test trajectories (reachable everywhere)
PRESCRIBED_WORKSPACE = Workspace(
    "prescribed",
    lower=(-0.050, -0.055, 0.396, _deg(-5.0), _deg(-7.0), _deg(-180.0)),
    upper=(0.050, 0.055, 0.451, _deg(5.0), _deg(7.0), _deg(180.0)))

#: the entire workspace as published (not reachable at its edges with this geometry)
ENTIRE_WORKSPACE = Workspace(
    "entire",
    lower=(-0.120, -0.120, 0.150, _deg(-15.0), _deg(-13.0), _deg(-180.0)),
    upper=(0.200, 0.120, 0.500, _deg(15.0), _deg(20.0), _deg(180.0)))
