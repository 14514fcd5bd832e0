"""Modelica.Mechanics.MultiBody.Forces: forces and torques between frames, line forces.

Forces [N], torques [N.m], lengths [m]. resolveInFrame selects the frame in which input
vectors are resolved ("world", "frame_a", "frame_b", "frame_resolve"); with "frame_resolve"
the connector ``frame_resolve`` exists (it carries no force or torque) and must be connected.
MSL builds these components from Internal.Basic* sub-models and a ZeroPosition; here the
same equations are stated directly.

Line forces act along the line between the origins of frame_a and frame_b:
length = |frame_b.r_0 - frame_a.r_0|, s = max(length, s_small) (no event), e_rel_0 = r_rel_0/s.
A frame with fixedRotationAtFrame_x=true is a root with nullRotation (for line forces
connected directly to each other); otherwise its torque is zero and its orientation comes from
what it is connected to.
"""
from __future__ import annotations

import casadi as ca

from acausal import (Assert, Parameter, ParameterError, RealInput, Variable, connect, der,
                     noEvent, root)
from acausal.library.mechanics import translational

from . import frames
from .interfaces import (ConditionalFrameResolve, PartialOneFrame_b, PartialTwoFrames,
                         cardinality, frame_equations)
from .parts import _visual

RESOLVE_IN_FRAME_A = ("world", "frame_a", "frame_resolve")
RESOLVE_IN_FRAME_B = ("world", "frame_b", "frame_resolve")
RESOLVE_IN_FRAME_AB = ("world", "frame_a", "frame_b", "frame_resolve")


class _WorldLoad(ConditionalFrameResolve, PartialOneFrame_b):
    """Base of WorldForce/WorldTorque/WorldForceAndTorque: input vectors resolved in
    resolveInFrame (world (default), frame_b or frame_resolve) and applied at frame_b."""
    resolveInFrame = Parameter("world", choices=RESOLVE_IN_FRAME_B,
                               description="Frame in which the input vectors are resolved "
                                           "(world, frame_b, or frame_resolve)")
    animation = Parameter(True, description="= true, if animation shall be enabled")
    specularCoefficient = _visual(None)

    def _vector(self, v):
        """-(v resolved in frame_b): the cut force/torque of frame_b for an input v."""
        fb = self.frame_b
        if self.resolveInFrame == "world":
            return -frames.resolve2(fb.R, v)
        if self.resolveInFrame == "frame_b":
            return -v
        return -frames.resolveRelative(v, self.frame_resolve.R, fb.R)


class WorldForce(_WorldLoad):
    """External force at frame_b from the input force[3] [N], resolved in resolveInFrame
    (world (default), frame_b or frame_resolve):
    frame_b.f = -resolve2(frame_b.R, force) (world), -force (frame_b),
    -resolveRelative(force, frame_resolve.R, frame_b.R) (frame_resolve);  frame_b.t = 0."""
    N_to_m = _visual(None, "Force arrow scaling (length = force/N_to_m)")
    diameter = _visual(None, "Diameter of force arrow")
    color = _visual((0, 128, 0), "Color of arrow")
    force = RealInput(shape=3, unit="N", description="x-, y-, z-coordinates of force resolved "
                                                     "in frame defined by resolveInFrame")

    def equations(self):
        return super().equations() + [self.frame_b.f == self._vector(self.force),
                                      self.frame_b.t == 0]


class WorldTorque(_WorldLoad):
    """External torque at frame_b from the input torque[3] [N.m], resolved in resolveInFrame
    (world (default), frame_b or frame_resolve), as WorldForce;  frame_b.f = 0."""
    Nm_to_m = _visual(None, "Torque arrow scaling (length = torque/Nm_to_m)")
    diameter = _visual(None, "Diameter of torque arrow")
    color = _visual((0, 128, 0), "Color of arrow")
    torque = RealInput(shape=3, unit="N.m", description="x-, y-, z-coordinates of torque "
                                                        "resolved in frame defined by "
                                                        "resolveInFrame")

    def equations(self):
        return super().equations() + [self.frame_b.t == self._vector(self.torque),
                                      self.frame_b.f == 0]


class WorldForceAndTorque(_WorldLoad):
    """External force[3] [N] and torque[3] [N.m] at frame_b, resolved in resolveInFrame
    (world (default), frame_b or frame_resolve), as WorldForce and WorldTorque."""
    N_to_m = _visual(None)
    Nm_to_m = _visual(None)
    forceDiameter = _visual(None)
    torqueDiameter = _visual(None)
    forceColor = _visual((0, 128, 0))
    torqueColor = _visual((0, 128, 0))
    force = WorldForce.force
    torque = WorldTorque.torque

    def equations(self):
        return super().equations() + [
            self.frame_b.f == self._vector(self.force),
            self.frame_b.t == self._vector(self.torque)]


class _ForceBetweenFrames(ConditionalFrameResolve, PartialTwoFrames):
    """Force/torque between frame_a and frame_b defined by input vectors (ResolveInFrameAB,
    default frame_b)."""
    resolveInFrame = Parameter("frame_b", choices=RESOLVE_IN_FRAME_AB,
                               description="Frame in which input force/torque is resolved")
    animation = Parameter(True, description="= true, if animation shall be enabled")
    specularCoefficient = _visual(None)

    def _in_world(self, v):
        """-(input vector resolved in the world frame) and the frame_b value."""
        fa, fb, how = self.frame_a, self.frame_b, self.resolveInFrame
        if how == "frame_a":
            v0 = -frames.resolve1(fa.R, v)
            return v0, frames.resolve2(fb.R, v0)
        if how == "frame_b":
            return -frames.resolve1(fb.R, v), -v
        if how == "world":
            return -v, frames.resolve2(fb.R, -v)
        v0 = -frames.resolve1(self.frame_resolve.R, v)
        return v0, frames.resolve2(fb.R, v0)


class Force(_ForceBetweenFrames):
    """Force between frame_a and frame_b from the input force[3] [N] (resolveInFrame
    world, frame_a, frame_b (default) or frame_resolve), acting at the origin of frame_b:
    f_b_0 = -force resolved in world; frame_b.f = resolve2(frame_b.R, f_b_0); frame_b.t = 0;
    r_0 = frame_b.r_0 - frame_a.r_0;  0 = frame_a.f + resolve2(frame_a.R, f_b_0);
    0 = frame_a.t + resolve2(frame_a.R, cross(r_0, f_b_0))."""
    N_to_m = _visual(None)
    forceDiameter = _visual(None)
    connectionLineDiameter = _visual(None)
    forceColor = _visual((0, 128, 0))
    connectionLineColor = _visual((155, 155, 155))
    force = WorldForce.force
    r_0 = Variable(shape=3, unit="m", description="Position vector from origin of frame_a to "
                                                  "origin of frame_b resolved in world frame")
    f_b_0 = Variable(shape=3, unit="N", description="frame_b.f resolved in world frame")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        f0, fbv = self._in_world(self.force)
        return super().equations() + [
            self.f_b_0 == f0, fb.f == fbv, fb.t == 0,
            self.r_0 == fb.r_0 - fa.r_0,
            0 == fa.f + frames.resolve2(fa.R, self.f_b_0),
            0 == fa.t + frames.resolve2(fa.R, ca.cross(self.r_0, self.f_b_0))]


class Torque(_ForceBetweenFrames):
    """Torque between frame_a and frame_b from the input torque[3] [N.m] (resolveInFrame as
    Force): t_b_0 = -torque resolved in world; frame_b.t = resolve2(frame_b.R, t_b_0);
    frame_a.f = frame_b.f = 0;  0 = frame_a.t + resolve2(frame_a.R, t_b_0)."""
    Nm_to_m = _visual(None)
    torqueDiameter = _visual(None)
    connectionLineDiameter = _visual(None)
    torqueColor = _visual((0, 128, 0))
    connectionLineColor = _visual((155, 155, 155))
    torque = WorldTorque.torque
    r_0 = Force.r_0
    t_b_0 = Variable(shape=3, unit="N.m", description="frame_b.t resolved in world frame")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        t0, tbv = self._in_world(self.torque)
        return super().equations() + [
            self.r_0 == fb.r_0 - fa.r_0, fa.f == 0, fb.f == 0,
            self.t_b_0 == t0, fb.t == tbv,
            0 == fa.t + frames.resolve2(fa.R, self.t_b_0)]


class ForceAndTorque(_ForceBetweenFrames):
    """Force[3] [N] and torque[3] [N.m] between frame_a and frame_b (the equations of Force
    and Torque added; MSL's basicForce and basicTorque in one)."""
    N_to_m = _visual(None)
    Nm_to_m = _visual(None)
    forceDiameter = _visual(None)
    torqueDiameter = _visual(None)
    connectionLineDiameter = _visual(None)
    forceColor = _visual((0, 128, 0))
    torqueColor = _visual((0, 128, 0))
    connectionLineColor = _visual((155, 155, 155))
    force = Force.force
    torque = Torque.torque
    r_0 = Force.r_0
    f_b_0 = Force.f_b_0
    t_b_0 = Torque.t_b_0

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        f0, fbv = self._in_world(self.force)
        t0, tbv = self._in_world(self.torque)
        return super().equations() + [
            self.f_b_0 == f0, fb.f == fbv, self.t_b_0 == t0, fb.t == tbv,
            self.r_0 == fb.r_0 - fa.r_0,
            0 == fa.f + frames.resolve2(fa.R, self.f_b_0),
            0 == fa.t + frames.resolve2(fa.R, self.t_b_0 + ca.cross(self.r_0, self.f_b_0))]


# --- line forces -------------------------------------------------------------------------------
class LineForceBase(PartialTwoFrames):
    """Base of line force elements: r_rel_0 = frame_b.r_0 - frame_a.r_0 [m],
    length = |r_rel_0| [m], s = max(length, s_small) (noEvent) [m], e_rel_0 = r_rel_0/s.
    fixedRotationAtFrame_a: root(frame_a.R) and frame_a.R = nullRotation(); else
    frame_a.t = 0 (same for frame_b)."""
    s_small = Parameter(1e-10, unit="m", min=0,
                        description="Prevent zero-division if distance between frame_a and "
                                    "frame_b is zero")
    fixedRotationAtFrame_a = Parameter(False, description="= true, if rotation frame_a.R is "
                                                          "fixed (to directly connect line "
                                                          "forces)")
    fixedRotationAtFrame_b = Parameter(False, description="= true, if rotation frame_b.R is "
                                                          "fixed (to directly connect line "
                                                          "forces)")
    length = Variable(unit="m", description="Distance between the origin of frame_a and the "
                                            "origin of frame_b")
    s = Variable(unit="m", description="(Guarded) distance between the origin of frame_a and "
                                       "the origin of frame_b (>= s_small))")
    r_rel_0 = Variable(shape=3, unit="m", description="Position vector from frame_a to frame_b "
                                                      "resolved in world frame")
    e_rel_0 = Variable(shape=3, unit="1", description="Unit vector in direction from frame_a "
                                                      "to frame_b, resolved in world frame")

    def build(self):
        super().build()
        if self.fixedRotationAtFrame_a:
            root(self.frame_a.R)
        if self.fixedRotationAtFrame_b:
            root(self.frame_b.R)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        eqs = [Assert(noEvent(self.length > self.s_small),
                      f"the distance between frame_a and frame_b of line force "
                      f"'{self.full_name()}' became smaller than s_small"),
               self.r_rel_0 == fb.r_0 - fa.r_0,
               self.length == ca.norm_2(self.r_rel_0),
               self.s == ca.fmax(self.length, self.s_small),
               self.e_rel_0 == self.r_rel_0 / self.s]
        for frame, fixed in ((fa, self.fixedRotationAtFrame_a),
                             (fb, self.fixedRotationAtFrame_b)):
            eqs.append(frame_equations(frame, frames.nullRotation()) if fixed
                       else frame.t == 0)
        return super().equations() + eqs


class PartialLineForce(LineForceBase):
    """Massless line force: r_rel_a = resolve2(frame_a.R, r_rel_0), e_a = r_rel_a/s,
    frame_a.f = -e_a*f, frame_b.f = -resolve2(relativeRotation(frame_a.R, frame_b.R),
    frame_a.f) (f [N]: positive when it pushes frame_b away from frame_a)."""
    r_rel_a = Variable(shape=3, unit="m", description="Position vector from origin of frame_a "
                                                      "to origin of frame_b, resolved in "
                                                      "frame_a")
    e_a = Variable(shape=3, unit="1", description="Unit vector on the line connecting the "
                                                  "origin of frame_a with the origin of "
                                                  "frame_b resolved in frame_a")
    f = Variable(unit="N", description="Line force acting on frame_a and on frame_b (positive, "
                                       "if acting on frame_b and directed from frame_a to "
                                       "frame_b)")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        return super().equations() + [
            self.r_rel_a == frames.resolve2(fa.R, self.r_rel_0),
            self.e_a == self.r_rel_a / self.s,
            fa.f == -self.e_a * self.f,
            fb.f == -frames.resolve2(frames.relativeRotation(fa.R, fb.R), fa.f)]


class LineForceWithMass(LineForceBase):
    """General line force with an optional point mass m [kg] on the line at lengthFraction.

    The 1-D force is defined by Translational components between flange_a and flange_b:
    flange_a.s = 0, flange_b.s = length; fa = flange_a.f, fb = flange_b.f (an unconnected
    flange takes minus the other one's force, MSL's cardinality rule). m = 0:
    frame_a.f = -resolve2(frame_a.R, e_rel_0*fa), frame_b.f = -resolve2(frame_b.R, e_rel_0*fb).
    m > 0 (structural): r_CM_0 = frame_a.r_0 + r_rel_0*lengthFraction, v_CM_0 = der(r_CM_0),
    ag_CM_0 = der(v_CM_0) - gravity(r_CM_0),
    frame_a.f = resolve2(frame_a.R, m*(1 - lengthFraction)*ag_CM_0 - e_rel_0*fa),
    frame_b.f = resolve2(frame_b.R, m*lengthFraction*ag_CM_0 - e_rel_0*fb).
    """
    flange_b = translational.Flange_a()
    flange_a = translational.Flange_b()
    animateLine = Parameter(True, description="= true, if a line shape between frame_a and "
                                              "frame_b shall be visualized")
    animateMass = Parameter(True, description="= true, if point mass shall be visualized as "
                                              "sphere provided m > 0")
    m = Parameter(0.0, structural=True, description="Mass of point mass on the connection line "
                                                    "between the origin of frame_a and the "
                                                    "origin of frame_b [kg]")
    lengthFraction = Parameter(0.5, unit="1", min=0, max=1,
                               description="Location of point mass with respect to frame_a as "
                                           "a fraction of the distance from frame_a to frame_b")
    lineShapeType = Parameter("cylinder", description="Type of shape visualizing the line from "
                                                      "frame_a to frame_b")
    lineShapeWidth = _visual(None)
    lineShapeHeight = _visual(None)
    lineShapeExtra = _visual(0.0)
    lineShapeColor = _visual((255, 0, 0))
    massDiameter = _visual(None)
    massColor = _visual((0, 128, 255))
    specularCoefficient = _visual(None)
    fa = Variable(unit="N", description="Force from flange_a")
    fb = Variable(unit="N", description="Force from flange_b")
    ag_CM_0 = Variable(shape=3, unit="m/s2", description="der(v_CM_0) - gravityAcceleration")

    def build(self):
        super().build()
        self.r_CM_0 = Variable(shape=3, unit="m", state_select="avoid",
                               description="Position vector from world frame to point mass, "
                                           "resolved in world frame")
        self.v_CM_0 = Variable(shape=3, unit="m/s", state_select="avoid",
                               description="First derivative of r_CM_0")

    def validate(self, value):
        if self.m < 0:
            raise ParameterError(self, "m", "must be >= 0", self.m)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        ca_, cb_ = cardinality(self.flange_a) > 0, cardinality(self.flange_b) > 0
        if ca_ and cb_:
            forces = [self.fa == self.flange_a.f, self.fb == self.flange_b.f]
        elif ca_:
            forces = [self.fa == self.flange_a.f, self.fb == -self.fa]
        elif cb_:
            forces = [self.fa == -self.fb, self.fb == self.flange_b.f]
        else:
            forces = [self.fa == 0, self.fb == 0]
        eqs = [self.flange_a.s == 0, self.flange_b.s == self.length] + forces
        if self.m > 0:
            m, h = self.m, self.lengthFraction
            world = self.world
            eqs += [self.r_CM_0 == fa.r_0 + self.r_rel_0 * h,
                    self.v_CM_0 == der(self.r_CM_0),
                    self.ag_CM_0 == der(self.v_CM_0) - world.gravityAcceleration(self.r_CM_0),
                    fa.f == frames.resolve2(fa.R, (m * (1 - h)) * self.ag_CM_0 -
                                            self.e_rel_0 * self.fa),
                    fb.f == frames.resolve2(fb.R, (m * h) * self.ag_CM_0 -
                                            self.e_rel_0 * self.fb)]
        else:
            eqs += [self.r_CM_0 == 0, self.v_CM_0 == 0, self.ag_CM_0 == 0,
                    fa.f == -frames.resolve2(fa.R, self.e_rel_0 * self.fa),
                    fb.f == -frames.resolve2(fb.R, self.e_rel_0 * self.fb)]
        return super().equations() + eqs


class Spring(PartialTwoFrames):
    """Linear translational spring between the origins of frame_a and frame_b, optional mass.

    f = c*(s - s_unstretched) [N] with s the distance of the frames (c [N/m] >= 0), built as
    MSL from ``lineForce`` (LineForceWithMass with mass m [kg] at lengthFraction) and the 1-D
    ``spring`` (Translational.Components.Spring); r_rel_a, e_a, f, length, s, r_rel_0, e_rel_0
    as in PartialLineForce.
    """
    animation = Parameter(True, description="= true, if animation shall be enabled")
    showMass = Parameter(True, description="= true, if point mass shall be visualized")
    c = Parameter(1.0, unit="N/m", min=0, description="Spring constant")
    s_unstretched = Parameter(0.0, unit="m", description="Unstretched spring length")
    m = Parameter(0.0, structural=True, description="Spring mass located on the connection "
                                                    "line [kg]")
    lengthFraction = Parameter(0.5, unit="1", min=0, max=1,
                               description="Location of spring mass with respect to frame_a "
                                           "as a fraction of the distance from frame_a to "
                                           "frame_b")
    width = _visual(None, "Width of spring")
    coilWidth = _visual(None, "Width of spring coil")
    numberOfWindings = Parameter(5, structural=True, description="Number of spring windings")
    color = _visual((0, 0, 255), "Color of spring")
    specularCoefficient = _visual(None)
    massDiameter = _visual(None)
    massColor = _visual((0, 128, 255))
    s_small = LineForceBase.s_small
    fixedRotationAtFrame_a = LineForceBase.fixedRotationAtFrame_a
    fixedRotationAtFrame_b = LineForceBase.fixedRotationAtFrame_b
    r_rel_a = PartialLineForce.r_rel_a
    e_a = PartialLineForce.e_a
    f = PartialLineForce.f
    length = LineForceBase.length
    s = LineForceBase.s
    r_rel_0 = LineForceBase.r_rel_0
    e_rel_0 = LineForceBase.e_rel_0

    def build(self):
        super().build()
        self.lineForce = LineForceWithMass(
            animateLine=self.animation, animateMass=self.showMass, m=self.m,
            lengthFraction=self.lengthFraction, lineShapeType="spring", s_small=self.s_small,
            fixedRotationAtFrame_a=self.fixedRotationAtFrame_a,
            fixedRotationAtFrame_b=self.fixedRotationAtFrame_b)
        self.spring = translational.Spring(s_rel0=self.s_unstretched, c=self.c)
        connect(self.lineForce.frame_a, self.frame_a)
        connect(self.lineForce.frame_b, self.frame_b)
        connect(self.spring.flange_b, self.lineForce.flange_b)
        connect(self.spring.flange_a, self.lineForce.flange_a)

    def validate(self, value):
        if self.m < 0:
            raise ParameterError(self, "m", "must be >= 0", self.m)

    def equations(self):
        lf = self.lineForce
        return super().equations() + [
            self.r_rel_a == frames.resolve2(self.frame_a.R, self.r_rel_0),
            self.e_a == self.r_rel_a / self.s,
            self.f == self.spring.f,
            self.length == lf.length, self.s == lf.s, self.r_rel_0 == lf.r_rel_0,
            self.e_rel_0 == lf.e_rel_0]


class Damper(PartialLineForce):
    """Linear damper between the origins of frame_a and frame_b: f = d*der(s) [N]
    (d [N.s/m] >= 0);  lossPower = f*der(s) [W] (MSL's heat port is not available)."""
    animation = Parameter(True, description="= true, if animation shall be enabled")
    d = Parameter(0.0, unit="N.s/m", min=0, description="Damping constant")
    length_a = _visual(None, "Length of cylinder at frame_a side")
    diameter_a = _visual(None, "Diameter of cylinder at frame_a side")
    diameter_b = _visual(None, "Diameter of cylinder at frame_b side")
    color_a = _visual((100, 100, 100))
    color_b = _visual((155, 155, 155))
    specularCoefficient = _visual(None)
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort")

    def equations(self):
        return super().equations() + [self.f == self.d * der(self.s),
                                      self.lossPower == self.f * der(self.s)]


class SpringDamperParallel(PartialLineForce):
    """Linear spring and linear damper in parallel:
    f_d = d*der(s), f = c*(s - s_unstretched) + f_d [N]; lossPower = f_d*der(s) [W]."""
    animation = Parameter(True, description="= true, if animation shall be enabled")
    c = Parameter(1.0, unit="N/m", min=0, description="Spring constant")
    s_unstretched = Parameter(0.0, unit="m", description="Unstretched spring length")
    d = Parameter(0.0, unit="N.s/m", min=0, description="Damping constant")
    length_a = _visual(None)
    diameter_a = _visual(None)
    diameter_b = _visual(None)
    color_a = _visual((100, 100, 100))
    color_b = _visual((155, 155, 155))
    width = _visual(None)
    coilWidth = _visual(None)
    numberOfWindings = Parameter(5, structural=True, description="Number of spring windings")
    color = _visual((0, 0, 255))
    specularCoefficient = _visual(None)
    f_d = Variable(unit="N", description="Damping force")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort")

    def equations(self):
        return super().equations() + [
            self.f_d == self.d * der(self.s),
            self.f == self.c * (self.s - self.s_unstretched) + self.f_d,
            self.lossPower == self.f_d * der(self.s)]


__all__ = ["WorldForce", "WorldTorque", "WorldForceAndTorque", "Force", "Torque",
           "ForceAndTorque", "LineForceBase", "PartialLineForce", "LineForceWithMass", "Spring",
           "Damper", "SpringDamperParallel", "RESOLVE_IN_FRAME_A", "RESOLVE_IN_FRAME_B",
           "RESOLVE_IN_FRAME_AB"]
