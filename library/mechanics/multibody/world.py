"""Modelica.Mechanics.MultiBody.World: the inertial frame and the gravity field.

Every multi-body model holds one World (MSL declares it ``inner``; here components find it
with :func:`~.interfaces.find_world`, the nearest World up the instance tree). Its frame_b is
the world frame: frame_b.r_0 = 0, frame_b.R = nullRotation(), and frame_b.R is a definite
root of the connection graph (Connections.root).

Gravity (:meth:`World.gravityAcceleration`, resolved in the world frame, [m/s2]):
- gravityType "UniformGravity": g*n/|n| (g = Modelica.Constants.g_n = 9.80665 m/s2 by
  default, n = {0,-1,0});
- "PointGravity": -mu/|r|^2 * r/|r| (mu [m3/s2], default the earth's 3.986004418e14);
- "NoGravity": zero.
"""
from __future__ import annotations

import casadi as ca

from acausal import Component, Parameter, ParameterError, root

from . import frames
from .interfaces import AxisParameter, Frame_b, frame_equations, unit_axis

GRAVITY_TYPES = ("UniformGravity", "PointGravity", "NoGravity")

#: Modelica.Constants.g_n: standard acceleration of gravity on earth [m/s2].
g_n = 9.80665


class World(Component):
    """World coordinate system, gravity field and the animation defaults of MSL.

    Equations: frame_b.r_0 = {0,0,0};  frame_b.R = nullRotation();  root(frame_b.R).
    Parameters: gravityType (UniformGravity, PointGravity, NoGravity), g [m/s2] (>= 0),
    n [1] (gravity direction, not the zero vector), mu [m3/s2] (>= 0),
    driveTrainMechanics3D (3-D reaction of Mounting1D). The animation and default-size
    parameters of MSL (enableAnimation, nominalLength, defaultWidthFraction, ...) are kept as
    structural parameters: sizes of visual shapes, and defaults of BodyBox/BodyCylinder
    widths (length/defaultWidthFraction).
    """
    frame_b = Frame_b()

    enableAnimation = Parameter(True, description="= true, if animation of all components "
                                                  "is enabled")
    animateWorld = Parameter(True, description="= true, if world coordinate system shall be "
                                               "visualized")
    animateGravity = Parameter(True, description="= true, if gravity field shall be "
                                                 "visualized")
    animateGround = Parameter(False, description="= true, if ground plane shall be "
                                                 "visualized")
    label1 = Parameter("x", description="Label of horizontal axis in icon")
    label2 = Parameter("y", description="Label of vertical axis in icon")
    gravityType = Parameter("UniformGravity", choices=GRAVITY_TYPES,
                            description="Type of gravity field")
    g = Parameter(g_n, unit="m/s2", description="Constant gravity acceleration")
    n = AxisParameter((0.0, -1.0, 0.0),
                      description="Direction of gravity resolved in world frame (gravity = "
                                  "g*n/length(n))")
    mu = Parameter(3.986004418e14, unit="m3/s2", min=0,
                   description="Gravity field constant (default = field constant of earth)")
    driveTrainMechanics3D = Parameter(True, description="= true, if 3-dim. mechanical effects "
                                                        "of Parts.Mounting1D shall be taken "
                                                        "into account")
    nominalLength = Parameter(1.0, structural=True, description="Nominal length of "
                                                                "multi-body system [m]")
    defaultWidthFraction = Parameter(20.0, structural=True,
                                     description="Default for shape width as a fraction of "
                                                 "shape length")
    defaultFrameDiameterFraction = Parameter(40.0, structural=True,
                                             description="Default for arrow diameter of a "
                                                         "coordinate system as a fraction of "
                                                         "axis length")
    defaultSpecularCoefficient = Parameter(0.7, structural=True,
                                           description="Default reflection of ambient light")
    defaultN_to_m = Parameter(1000.0, structural=True,
                              description="Default scaling of force arrows [N/m]")
    defaultNm_to_m = Parameter(1000.0, structural=True,
                               description="Default scaling of torque arrows [N.m/m]")
    # sizes derived from nominalLength in MSL (None: MSL's default expression)
    axisLength = Parameter(None, structural=True, description="Length of world axes arrows")
    axisDiameter = Parameter(None, structural=True, description="Diameter of world axes arrows")
    axisShowLabels = Parameter(True, description="= true, if labels shall be shown")
    defaultAxisLength = Parameter(None, structural=True)
    defaultJointLength = Parameter(None, structural=True)
    defaultJointWidth = Parameter(None, structural=True)
    defaultForceLength = Parameter(None, structural=True)
    defaultForceWidth = Parameter(None, structural=True)
    defaultBodyDiameter = Parameter(None, structural=True)
    defaultArrowDiameter = Parameter(None, structural=True)

    _DERIVED = {"axisLength": 0.5, "defaultAxisLength": 0.2, "defaultJointLength": 0.1,
                "defaultJointWidth": 0.05, "defaultForceLength": 0.1,
                "defaultForceWidth": 0.05, "defaultBodyDiameter": 1 / 9,
                "defaultArrowDiameter": 1 / 40}

    def build(self):
        super().build()
        for name, fraction in self._DERIVED.items():
            if getattr(self, name) is None:
                self._set_structural(name, fraction * self.nominalLength)
        if self.axisDiameter is None:
            self._set_structural("axisDiameter",
                                 self.axisLength / self.defaultFrameDiameterFraction)
        self._e_gravity = unit_axis(self, "n")
        root(self.frame_b.R)

    def _set_structural(self, name, value):
        self._structural[name] = value
        object.__setattr__(self, name, value)

    def validate(self, value):
        if value("g") < 0:
            raise ParameterError(self, "g", "must be >= 0", value("g"))

    def equations(self):
        return super().equations() + [self.frame_b.r_0 == 0,
                                      frame_equations(self.frame_b, frames.nullRotation())]

    def gravityAcceleration(self, r):
        """Gravity acceleration [m/s2] at position r [m] (resolved in the world frame)."""
        if self.gravityType == "UniformGravity":
            return self.g * ca.DM(self._e_gravity)
        if self.gravityType == "PointGravity":
            r = frames._v(r)
            d = ca.norm_2(r)
            return -(self.mu / ca.dot(r, r)) * (r / d)
        return ca.SX.zeros(3, 1)


__all__ = ["World", "GRAVITY_TYPES", "g_n"]
