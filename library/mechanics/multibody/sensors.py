"""Modelica.Mechanics.MultiBody.Sensors: absolute and relative kinematics, cut forces.

Outputs are RealOutput signals (vectors of 3). resolveInFrame selects the frame the output is
resolved in; "frame_resolve" adds the connector ``frame_resolve`` (no force, no torque), which
must then be connected. Kinematic sensors take no force and no torque at their frames
(frame.f = frame.t = 0). Cut-force sensors are rigid connections of frame_a and frame_b
(frame_a.r_0 = frame_b.r_0, frame_a.R = frame_b.R, frame_a.f + frame_b.f = 0,
frame_a.t + frame_b.t = 0) that report frame_a.f/frame_a.t (positiveSign) or their negatives.
MSL builds them from Internal.Basic* sub-models and ZeroPosition; here the equations are
stated directly. Derivatives of resolved vectors use der(T) = -skew(w)*T, so that only
der(r_0) appears: d/dt(resolve2(R, r)) = resolve2(R, der(r)) - cross(R.w, resolve2(R, r)).
"""
from __future__ import annotations

import casadi as ca

from acausal import Parameter, RealOutput, Variable, der, noEvent, smooth

from . import frames
from .forces import RESOLVE_IN_FRAME_A, RESOLVE_IN_FRAME_AB
from .interfaces import (ConditionalFrameResolve, PartialCutForceBaseSensor, PartialOneFrame_a,
                         PartialTwoFrames, assert_connected)
from .parts import _visual


def _resolve_out(component, v_world):
    """The world-frame vector v_world resolved in the frame chosen by resolveInFrame."""
    how = component.resolveInFrame
    if how == "world":
        return v_world
    if how == "frame_a":
        return frames.resolve2(component.frame_a.R, v_world)
    if how == "frame_b":
        return frames.resolve2(component.frame_b.R, v_world)
    return frames.resolve2(component.frame_resolve.R, v_world)


class _AbsoluteSensor(ConditionalFrameResolve, PartialOneFrame_a):
    resolveInFrame = Parameter("frame_a", choices=RESOLVE_IN_FRAME_A,
                               description="Frame in which the output vector is resolved "
                                           "(world, frame_a, or frame_resolve)")

    def equations(self):
        assert_connected(self, self.frame_a)
        return super().equations() + [self.frame_a.f == 0, self.frame_a.t == 0]


class AbsolutePosition(_AbsoluteSensor):
    """Absolute position of the origin of frame_a: r = frame_a.r_0 [m], resolved in
    resolveInFrame (world, frame_a (default), frame_resolve)."""
    r = RealOutput(shape=3, unit="m", description="Absolute position vector resolved in frame "
                                                  "defined by resolveInFrame")

    def equations(self):
        return super().equations() + [self.r == _resolve_out(self, self.frame_a.r_0)]


class AbsoluteVelocity(_AbsoluteSensor):
    """Absolute velocity of the origin of frame_a: v = der(frame_a.r_0) [m/s], resolved in
    resolveInFrame (world, frame_a (default), frame_resolve)."""
    v = RealOutput(shape=3, unit="m/s", description="Absolute velocity vector resolved in "
                                                    "frame defined by resolveInFrame")

    def equations(self):
        return super().equations() + [self.v == _resolve_out(self, der(self.frame_a.r_0))]


class AbsoluteAngles(PartialOneFrame_a):
    """The 3 angles [rad] that rotate the world frame into frame_a about the axes
    `sequence` (default {1,2,3}): angles = axesRotationsAngles(frame_a.R, sequence,
    guessAngle1); frame_a.f = frame_a.t = 0."""
    sequence = Parameter((1, 2, 3), structural=True,
                         description="Angles are returned to rotate world frame around axes "
                                     "sequence[1], sequence[2] and finally sequence[3] into "
                                     "frame_a")
    guessAngle1 = Parameter(0.0, unit="rad", description="Select angles[1] such that "
                                                         "abs(angles[1] - guessAngle1) is a "
                                                         "minimum")
    angles = RealOutput(shape=3, unit="rad", description="Angles to rotate world frame into "
                                                         "frame_a via 'sequence'")

    def equations(self):
        fa = self.frame_a
        return super().equations() + [
            fa.f == 0, fa.t == 0,
            self.angles == frames.axesRotationsAngles(fa.R, self.sequence, self.guessAngle1)]


class _RelativeSensor(ConditionalFrameResolve, PartialTwoFrames):
    resolveInFrame = Parameter("frame_a", choices=RESOLVE_IN_FRAME_AB,
                               description="Frame in which the output vector is resolved "
                                           "(world, frame_a, frame_b, or frame_resolve)")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        assert_connected(self, fa, fb)
        return super().equations() + [fa.f == 0, fa.t == 0, fb.f == 0, fb.t == 0]


class RelativePosition(_RelativeSensor):
    """Relative position r_rel = frame_b.r_0 - frame_a.r_0 [m], resolved in resolveInFrame
    (world, frame_a (default), frame_b, frame_resolve)."""
    r_rel = RealOutput(shape=3, unit="m", description="Relative position vector resolved in "
                                                      "frame defined by resolveInFrame")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        return super().equations() + [self.r_rel == _resolve_out(self, fb.r_0 - fa.r_0)]


class RelativeVelocity(_RelativeSensor):
    """Relative velocity [m/s]: the derivative of the relative position resolved in frame_a,
    v_rel_a = der(resolve2(frame_a.R, frame_b.r_0 - frame_a.r_0)), transformed to
    resolveInFrame (world, frame_a (default), frame_b, frame_resolve) as MSL's
    TransformRelativeVector."""
    v_rel = RealOutput(shape=3, unit="m/s", description="Relative velocity vector resolved in "
                                                        "frame defined by resolveInFrame")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        r_rel_a = frames.resolve2(fa.R, fb.r_0 - fa.r_0)
        v_a = frames.resolve2(fa.R, der(fb.r_0) - der(fa.r_0)) - ca.cross(fa.R.w, r_rel_a)
        how = self.resolveInFrame
        if how == "frame_a":
            out = v_a
        elif how == "world":
            out = frames.resolve1(fa.R, v_a)
        elif how == "frame_b":
            out = frames.resolveRelative(v_a, fa.R, fb.R)
        else:
            out = frames.resolveRelative(v_a, fa.R, self.frame_resolve.R)
        return super().equations() + [self.v_rel == out]


class Distance(PartialTwoFrames):
    """Distance [m] between the origins of frame_a and frame_b, smoothed below s_small:
    L2 = r_rel_0*r_rel_0; distance = sqrt(L2) if L2 > s_small^2 else
    L2/(2*s_small)*(3 - L2/s_small^2); no forces or torques at the frames."""
    animation = Parameter(True, description="= true, if animation shall be enabled")
    arrowDiameter = _visual(None)
    arrowColor = _visual((0, 0, 255))
    specularCoefficient = _visual(None)
    s_small = Parameter(1e-10, unit="m", min=1e-60,
                        description="Prevent zero-division if distance between frame_a and "
                                    "frame_b is zero")
    distance = RealOutput(unit="m", description="Distance between the origin of frame_a and "
                                                "the origin of frame_b")
    r_rel_0 = Variable(shape=3, unit="m", description="Position vector from frame_a to frame_b "
                                                      "resolved in world frame")
    L2 = Variable(unit="m2", description="Square of the distance")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        s2 = self.s_small ** 2
        L2 = self.L2
        return super().equations() + [
            fa.f == 0, fb.f == 0, fa.t == 0, fb.t == 0,
            self.r_rel_0 == fb.r_0 - fa.r_0,
            L2 == ca.dot(self.r_rel_0, self.r_rel_0),
            self.distance == smooth(1, ca.if_else(noEvent(L2 > s2), ca.sqrt(L2),
                                                  L2 / (2 * self.s_small) * (3 - L2 / s2)))]


class _CutSensor(ConditionalFrameResolve, PartialCutForceBaseSensor):
    resolveInFrame = Parameter("frame_a", choices=RESOLVE_IN_FRAME_A,
                               description="Frame in which output vector(s) is/are resolved "
                                           "(world, frame_a, or frame_resolve)")
    positiveSign = Parameter(True, description="= true, if force/torque with positive sign is "
                                               "returned (= frame_a.f/t), otherwise with "
                                               "negative sign (= frame_b.f/t)")
    animation = Parameter(True, description="= true, if animation shall be enabled")
    specularCoefficient = _visual(None)

    def _out(self, v_a):
        fa = self.frame_a
        sign = 1 if self.positiveSign else -1
        how = self.resolveInFrame
        if how == "world":
            return frames.resolve1(fa.R, v_a) * sign
        if how == "frame_a":
            return v_a * sign
        return frames.resolveRelative(v_a, fa.R, self.frame_resolve.R) * sign

    def equations(self):
        assert_connected(self, self.frame_a, self.frame_b)
        return super().equations()


class CutForce(_CutSensor):
    """Cut force [N] between frame_a and frame_b: force = +-frame_a.f resolved in
    resolveInFrame (world, frame_a (default), frame_resolve)."""
    N_to_m = _visual(None)
    forceDiameter = _visual(None)
    forceColor = _visual((0, 128, 0))
    force = RealOutput(shape=3, unit="N", description="Cut force resolved in frame defined by "
                                                      "resolveInFrame")

    def equations(self):
        return super().equations() + [self.force == self._out(self.frame_a.f)]


class CutTorque(_CutSensor):
    """Cut torque [N.m] between frame_a and frame_b: torque = +-frame_a.t resolved in
    resolveInFrame (world, frame_a (default), frame_resolve)."""
    Nm_to_m = _visual(None)
    torqueDiameter = _visual(None)
    torqueColor = _visual((0, 128, 0))
    torque = RealOutput(shape=3, unit="N.m", description="Cut torque resolved in frame defined "
                                                         "by resolveInFrame")

    def equations(self):
        return super().equations() + [self.torque == self._out(self.frame_a.t)]


class CutForceAndTorque(_CutSensor):
    """Cut force [N] and cut torque [N.m] between frame_a and frame_b (as CutForce and
    CutTorque)."""
    N_to_m = _visual(None)
    Nm_to_m = _visual(None)
    forceDiameter = _visual(None)
    torqueDiameter = _visual(None)
    forceColor = _visual((0, 128, 0))
    torqueColor = _visual((0, 128, 0))
    force = RealOutput(shape=3, unit="N", description="Cut force resolved in frame defined by "
                                                      "resolveInFrame")
    torque = RealOutput(shape=3, unit="N.m", description="Cut torque resolved in frame defined "
                                                         "by resolveInFrame")

    def equations(self):
        return super().equations() + [self.force == self._out(self.frame_a.f),
                                      self.torque == self._out(self.frame_a.t)]


__all__ = ["AbsolutePosition", "AbsoluteVelocity", "AbsoluteAngles", "RelativePosition",
           "RelativeVelocity", "Distance", "CutForce", "CutTorque", "CutForceAndTorque"]
