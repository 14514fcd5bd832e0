"""SP7 mechanics: the base, the six RSS legs, the platform with j_vertical and the seat.

Built from library components only (acausal.library.mechanics.multibody), with the structure
of the published OpenModelica model:

* :class:`Base`: six ``Fixed`` housings at B_i (base frame = world frame, z up).
* :class:`Rss_leg`: the actuated ``Revolute`` (axis n_i, driven through its axis flange),
  the crank (``BodyShape`` from the joint to the crank tip C_i) and the
  ``SphericalSpherical`` rod (length L, one distance constraint, no orientation states).
* :class:`Six_rss_legs`: the six legs side by side.
* :class:`Platform`: the plate (``BodyShape``, frame_a = O_p), six ``FixedTranslation``
  housings from O_p to P_i, the ``Revolute`` ``j_vertical`` (axis z of the plate, axis flange)
  and the seat (``BodyShape`` on j_vertical's frame_b).
* :class:`Six_rss_closedloop`: base, legs and platform connected: six kinematic loops, closed
  at the rods.

The rods pass no orientation, so the plate's frame is a second tree of the connection graph:
its ``Body`` is the potential root and carries the free-motion variables (r_0, Cardan angles
{1,2,3} = roll, pitch, yaw of the plate). Index reduction keeps the six leg angles and speeds
as states (Revolute stateSelect = prefer, the body's absolute variables avoid) and computes
the plate pose from the six rod constraints, as Modelica tools do.

Geometry (m, rad) from :class:`sp7.geometry.SP7Geometry`: the crank at the zero pose
(joint angle 0) points along cos(a_0) m_i + sin(a_0) z, a_0 = zero_crank_elevation, so the
revolute angles are the q_i of :mod:`sp7.kinematics` (0 at the zero pose).
"""
from __future__ import annotations

import numpy as np

from acausal import Component, Parameter, connect
from acausal.library.mechanics import multibody as mb
from acausal.library.mechanics.rotational.interfaces import Flange_a

from .geometry import SP7Geometry
from .parameters import CRANK_MASS, PLATE, SEAT


def rod_inertia(mass: float, vector) -> np.ndarray:
    """Inertia tensor [kg.m2] about the centre of a thin rod of ``mass`` [kg] along ``vector``
    [m]: m L^2/12 (E - e e^T), e = vector/L."""
    v = np.asarray(vector, dtype=float)
    length = float(np.linalg.norm(v))
    e = v / length
    return mass * length * length / 12.0 * (np.eye(3) - np.outer(e, e))


def _inertia_modifiers(inertia) -> dict:
    I = np.asarray(inertia, dtype=float)
    return dict(I_11=I[0, 0], I_22=I[1, 1], I_33=I[2, 2], I_21=I[1, 0], I_31=I[2, 0],
                I_32=I[2, 1])


class Base(Component):
    """The fixed base: six housings ``housing[i]`` (``Fixed``, r = B_i [m] in the world
    frame), each exposed as ``frame_b[i]`` (the frame_a of leg i's revolute joint)."""

    def __init__(self, geometry: SP7Geometry = SP7Geometry(), **modifiers):
        super().__init__(**modifiers)
        self.geometry = geometry

    def build(self):
        B = self.geometry.base_housings
        self.housing = [mb.Fixed(r=B[i].tolist(), animation=False) for i in range(6)]
        self.frame_b = [mb.Frame_b() for _ in range(6)]
        for i in range(6):
            connect(self.housing[i].frame_b, self.frame_b[i])


class Rss_leg(Component):
    """One revolute-spherical-spherical leg.

    ``revolute`` (axis n [1] resolved in the base frame, useAxisFlange: ``axis`` takes the
    drive torque), ``crank`` (BodyShape, r = crank tip from the joint [m], mass m_crank [kg]
    at its middle, thin-rod inertia), ``rod`` (SphericalSpherical, rodLength [m], massless:
    one constraint |r_P - r_C|^2 = L^2). frame_a: the base housing; frame_b: the rod's upper
    spherical joint (the platform housing).
    """
    m_crank = Parameter(CRANK_MASS, unit="kg", min=0, description="Mass of the crank")
    rodLength = Parameter(0.45, unit="m", description="Length of the spherical-spherical rod")

    def __init__(self, axis, crank, **modifiers):
        super().__init__(**modifiers)
        self.axis_n = [float(v) for v in axis]
        self.crank_r = [float(v) for v in crank]

    def build(self):
        self.frame_a = mb.Frame_a()
        self.frame_b = mb.Frame_b()
        self.axis = Flange_a()
        self.revolute = mb.Revolute(n=self.axis_n, useAxisFlange=True, animation=False)
        inertia = _inertia_modifiers(rod_inertia(1.0, self.crank_r))
        self.crank = mb.BodyShape(r=self.crank_r, r_CM=(np.asarray(self.crank_r) / 2).tolist(),
                                  m=self.m_crank, animation=False,
                                  **{k: v * self.m_crank for k, v in inertia.items()})
        self.rod = mb.SphericalSpherical(rodLength=self.rodLength, animation=False)
        connect(self.frame_a, self.revolute.frame_a)
        connect(self.revolute.frame_b, self.crank.frame_a)
        connect(self.crank.frame_b, self.rod.frame_a)
        connect(self.rod.frame_b, self.frame_b)
        connect(self.revolute.axis, self.axis)


class Six_rss_legs(Component):
    """The six legs ``leg[i]`` with the axes n_i and the zero-pose crank vectors
    c (cos a_0 m_i + sin a_0 z) of the geometry; connectors frame_a[i], frame_b[i], axis[i]."""
    m_crank = Parameter(CRANK_MASS, unit="kg", min=0, description="Mass of each crank")

    def __init__(self, geometry: SP7Geometry = SP7Geometry(), **modifiers):
        super().__init__(**modifiers)
        self.geometry = geometry

    def build(self):
        g = self.geometry
        a0 = g.zero_crank_elevation
        crank = g.crank_length * (np.cos(a0) * g.crank_directions +
                                  np.sin(a0) * np.array([0.0, 0.0, 1.0]))
        self.leg = [Rss_leg(g.joint_axes[i], crank[i], m_crank=self.m_crank,
                            rodLength=g.rod_length) for i in range(6)]
        self.frame_a = [mb.Frame_a() for _ in range(6)]
        self.frame_b = [mb.Frame_b() for _ in range(6)]
        self.axis = [Flange_a() for _ in range(6)]
        for i in range(6):
            connect(self.frame_a[i], self.leg[i].frame_a)
            connect(self.leg[i].frame_b, self.frame_b[i])
            connect(self.leg[i].axis, self.axis[i])


class Platform(Component):
    """The moving platform: ``plate`` (BodyShape, frame_a = O_p, mass m_plate [kg] at O_p +
    r_CM_plate [m], principal inertia I_plate [kg.m2] about its centre of mass, in the plate
    frame), ``housing[i]`` (FixedTranslation O_p -> P_i), ``j_vertical`` (Revolute about the
    plate's z axis with axis flange ``axis``) and ``seat`` (BodyShape on j_vertical.frame_b:
    m_seat [kg] at r_CM_seat [m], principal inertia I_seat [kg.m2]). Connectors frame_a[i]
    (the rods' upper joints) and ``frame_plate`` (O_p). The plate's r_0 starts at the zero
    pose [0, 0, zero_height], the guess of the initial assembly. Defaults: sp7.parameters.
    """
    m_plate = Parameter(PLATE["m"], unit="kg", min=0, description="Mass of the plate")
    r_CM_plate = Parameter(list(PLATE["r_CM"]), unit="m",
                           description="Centre of mass of the plate from O_p, plate frame")
    I_plate = Parameter(list(PLATE["I"]), unit="kg.m2",
                        description="Principal inertia (xx, yy, zz) of the plate about its "
                                    "centre of mass, plate frame")
    m_seat = Parameter(SEAT["m"], unit="kg", min=0,
                       description="Mass of seat, seat plate and occupant")
    r_CM_seat = Parameter(list(SEAT["r_CM"]), unit="m",
                          description="Centre of mass of the seat from O_p, seat frame")
    I_seat = Parameter(list(SEAT["I"]), unit="kg.m2",
                       description="Principal inertia (xx, yy, zz) of the seat about its "
                                   "centre of mass, seat frame")

    def __init__(self, geometry: SP7Geometry = SP7Geometry(), **modifiers):
        super().__init__(**modifiers)
        self.geometry = geometry

    def build(self):
        g = self.geometry
        P = g.platform_housings
        Ip, Is = self.I_plate, self.I_seat
        self.plate = mb.BodyShape(r=[0.0, 0.0, 0.0], r_CM=self.r_CM_plate, m=self.m_plate,
                                  I_11=Ip[0], I_22=Ip[1], I_33=Ip[2], useQuaternions=False,
                                  animation=False, r_0={"start": [0.0, 0.0, g.zero_height]})
        self.housing = [mb.FixedTranslation(r=P[i].tolist(), animation=False)
                        for i in range(6)]
        self.j_vertical = mb.Revolute(n=[0.0, 0.0, 1.0], useAxisFlange=True, animation=False)
        self.seat = mb.BodyShape(r=[0.0, 0.0, 0.0], r_CM=self.r_CM_seat, m=self.m_seat,
                                 I_11=Is[0], I_22=Is[1], I_33=Is[2], animation=False)
        self.frame_a = [mb.Frame_a() for _ in range(6)]
        self.frame_plate = mb.Frame_b()
        self.axis = Flange_a()
        for i in range(6):
            connect(self.plate.frame_a, self.housing[i].frame_a)
            connect(self.housing[i].frame_b, self.frame_a[i])
        connect(self.plate.frame_a, self.frame_plate)
        connect(self.plate.frame_a, self.j_vertical.frame_a)
        connect(self.j_vertical.frame_b, self.seat.frame_a)
        connect(self.j_vertical.axis, self.axis)


class Six_rss_closedloop(Component):
    """Base, six legs and platform, connected: the six closed loops of SP7. Connectors
    ``axis[1..6]`` (leg joints) and ``axis_vertical`` (j_vertical); the platform's frame is
    ``platform.frame_plate``."""

    def __init__(self, geometry: SP7Geometry = SP7Geometry(), **modifiers):
        super().__init__(**modifiers)
        self.geometry = geometry

    def build(self):
        g = self.geometry
        self.base = Base(g)
        self.legs = Six_rss_legs(g)
        self.platform = Platform(g)
        self.axis = [Flange_a() for _ in range(6)]
        self.axis_vertical = Flange_a()
        for i in range(6):
            connect(self.base.frame_b[i], self.legs.frame_a[i])
            connect(self.legs.frame_b[i], self.platform.frame_a[i])
            connect(self.legs.axis[i], self.axis[i])
        connect(self.platform.axis, self.axis_vertical)
