"""Modelica.Mechanics.MultiBody.Parts: rigid parts (fixed frames, rods, bodies).

Units: positions [m], masses [kg], inertias [kg.m2] (about the centre of mass, resolved in
frame_a), angles [rad] (FixedRotation takes degrees, as MSL), velocities [m/s], angular
velocities [rad/s]. Visual data (shapeType, length, width, height, colors, ...) are
structural parameters without effect on the equations, except where MSL derives mass
properties from them (BodyBox, BodyCylinder).

Free bodies. A body declares Connections.potentialRoot(frame_a.R). When no joint tree
connects it to the World, the connection graph selects it as root and the body carries the
free-motion states: position r_0 and velocity v_0 of frame_a, and the orientation either as
a quaternion Q (useQuaternions=true, MSL's default) or as three Cardan angles phi (sequence
sequence_angleStates, default {1,2,3}) with their derivatives phi_d. The quaternion is
integrated with the kinematic differential equation der(Q) = B(Q)'*w_a/2 (the inverse of
Frames.Quaternions.angularVelocity2), which keeps |Q| constant, so that no orientation
constraint and no index reduction is needed; T is built from Q/|Q|. Cardan angles are
singular when their Jacobian det(dw/dphi_d) vanishes (|cos(phi[2])| = 0 for {1,2,3}); an
Assert reports it.

Geometry and mass data (r, r_CM, m, I_ij) whose value is exactly zero are folded into the
equations as constants (see interfaces.ZeroFolding): changing such an element later needs a
recompilation (a ParameterError says so); non-zero elements stay changeable parameters.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from acausal import (Assert, Component, ModelError, Parameter, ParameterError, Variable,
                     branch, der, is_root, noEvent, potential_root, root, rooted)
from acausal.lang.declarations import STATE_SELECT
from acausal.library.mechanics import rotational

from . import frames
from .frames import Quaternions
from .interfaces import (AxisParameter, Frame_a, Frame_b, PartialTwoFrames, ZeroFolding,
                         axis_value, cardinality, find_world, frame_equations, unit_axis)

ROTATION_TYPES = ("RotationAxis", "TwoAxesVectors", "PlanarRotationSequence")

#: Cardan angles closer to their singularity than this (|det(dw/dphi_d)|) stop the run.
CARDAN_SINGULARITY = 1e-6


def _vec_norm(value) -> float:
    return float(np.linalg.norm(np.asarray(value, dtype=float)))


def _check_sequence(component, name, seq, allow_euler=True):
    s = tuple(int(x) for x in seq)
    if len(s) != 3 or any(x not in (1, 2, 3) for x in s) or s[0] == s[1] or s[1] == s[2]:
        raise ParameterError(component, name, "must be 3 axis numbers in 1..3 with no two "
                                              "consecutive axes equal, e.g. (1, 2, 3)", None)
    return s


def _visual(default=None, description=""):
    """A visual-only (structural) parameter; None stands for MSL's default expression."""
    return Parameter(default, structural=True, description=description)


def _given(component, name):
    """The numeric value of parameter `name` as given (modifier or default), or None when it
    is an expression of other parameters (checked later, in validate)."""
    for p in component._parameters:
        if p.name.rsplit(".", 1)[-1] == name and not isinstance(p.value, ca.SX):
            return np.asarray(p.value, dtype=float)
    return None


def _check_inner(component, inner, outer):
    """inner <= outer (box hole, cylinder bore) as soon as both numbers are known: before the
    mass of the hole makes the body's mass negative."""
    vi, vo = _given(component, inner), _given(component, outer)
    if vi is not None and vo is not None and float(vi) > float(vo):
        raise ParameterError(component, inner, f"must not be greater than {outer} "
                                               f"({float(vo):g})", float(vi))


def _absolute_kinematics(component, state_select, r_description="Position vector from origin "
                         "of world frame to origin of frame_a"):
    """Declare r_0 [m] (frame_a.r_0), v_0 = der(r_0) [m/s] and a_0 = der(v_0) [m/s2], resolved
    in the world frame; r_0 and v_0 with the state priority state_select."""
    component.r_0 = Variable(np.zeros(3), shape=3, unit="m", state_select=state_select,
                             description=r_description)
    component.v_0 = Variable(np.zeros(3), shape=3, unit="m/s", state_select=state_select,
                             description="Absolute velocity of frame_a, resolved in world "
                                         "frame (= der(r_0))")
    component.a_0 = Variable(np.zeros(3), shape=3, unit="m/s2",
                             description="Absolute acceleration of frame_a resolved in world "
                                         "frame (= der(v_0))")


def _world_width_fraction(component) -> float:
    w = find_world(component, required=False)
    return w.defaultWidthFraction if w is not None else 20.0


class Fixed(Component):
    """Frame fixed in the world frame at position r [m]:
    frame_b.r_0 = r;  frame_b.R = nullRotation();  Connections.root(frame_b.R)."""
    frame_b = Frame_b()
    animation = Parameter(True, description="= true, if animation shall be enabled")
    r = Parameter([0.0, 0.0, 0.0], unit="m", description="Position vector from world frame "
                                                          "to frame_b, resolved in world frame")
    shapeType = Parameter("cylinder", description="Type of shape")
    r_shape = _visual((0.0, 0.0, 0.0), "Vector from world frame to shape origin")
    lengthDirection = _visual(None, "Vector in length direction of shape")
    widthDirection = _visual((0.0, 1.0, 0.0), "Vector in width direction of shape")
    length = _visual(None, "Length of shape")
    width = _visual(None, "Width of shape")
    height = _visual(None, "Height of shape")
    extra = _visual(0.0, "Additional parameter for cone, pipe etc.")
    color = _visual((155, 155, 155), "Color of shape")
    specularCoefficient = _visual(None, "Reflection of ambient light")

    def build(self):
        super().build()
        root(self.frame_b.R)

    def equations(self):
        return super().equations() + [self.frame_b.r_0 == self.r,
                                      frame_equations(self.frame_b, frames.nullRotation())]


class FixedTranslation(ZeroFolding, PartialTwoFrames):
    """Fixed translation of frame_b with respect to frame_a (a massless rod).

    frame_b.r_0 = frame_a.r_0 + resolve1(frame_a.R, r);  frame_b.R = frame_a.R;
    0 = frame_a.f + frame_b.f;  0 = frame_a.t + frame_b.t + cross(r, frame_b.f)
    (r [m]: vector from frame_a to frame_b resolved in frame_a). Connections.branch from
    frame_a.R to frame_b.R.
    """
    animation = Parameter(True, description="= true, if animation shall be enabled")
    r = Parameter([0.0, 0.0, 0.0], unit="m",
                  description="Vector from frame_a to frame_b resolved in frame_a")
    shapeType = Parameter("cylinder", description="Type of shape")
    r_shape = _visual((0.0, 0.0, 0.0), "Vector from frame_a to shape origin, resolved in "
                                       "frame_a")
    lengthDirection = _visual(None, "Vector in length direction of shape")
    widthDirection = _visual((0.0, 1.0, 0.0), "Vector in width direction of shape")
    length = _visual(None, "Length of shape")
    width = _visual(None, "Width of shape")
    height = _visual(None, "Height of shape")
    extra = _visual(0.0, "Additional parameter depending on shapeType")
    color = _visual((155, 155, 155), "Color of shape")
    specularCoefficient = _visual(None, "Reflection of ambient light")

    def build(self):
        super().build()
        branch(self.frame_a.R, self.frame_b.R)

    FOLD_ZEROS = ("r",)

    def equations(self):
        fa, fb, r = self.frame_a, self.frame_b, self.folded("r")
        if cardinality(fa) == 0 and cardinality(fb) == 0:
            raise ModelError(f"neither frame_a nor frame_b of FixedTranslation "
                             f"'{self.full_name()}' is connected")
        return super().equations() + [
            fb.r_0 == fa.r_0 + frames.resolve1(fa.R, r),
            frame_equations(fb, fa.R),
            0 == fa.f + fb.f,
            0 == fa.t + fb.t + ca.cross(r, fb.f)]


class FixedRotation(ZeroFolding, PartialTwoFrames):
    """Fixed translation r [m] followed by a fixed rotation R_rel of frame_b relative to
    frame_a.

    R_rel: rotationType "RotationAxis": planarRotation(n/|n|, angle [deg]); "TwoAxesVectors":
    from_nxy(n_x, n_y); "PlanarRotationSequence": axesRotations(sequence, angles [deg]).
    frame_b.r_0 = frame_a.r_0 + resolve1(frame_a.R, r). If frame_a is rooted:
    frame_b.R = absoluteRotation(frame_a.R, R_rel), 0 = frame_a.f + resolve1(R_rel, frame_b.f),
    0 = frame_a.t + resolve1(R_rel, frame_b.t) - cross(r, frame_a.f); otherwise the inverse
    relations from frame_b.
    """
    animation = Parameter(True, description="= true, if animation shall be enabled")
    r = Parameter([0.0, 0.0, 0.0], unit="m",
                  description="Vector from frame_a to frame_b resolved in frame_a")
    rotationType = Parameter("RotationAxis", choices=ROTATION_TYPES,
                             description="Type of rotation description")
    n = AxisParameter((1.0, 0.0, 0.0),
                      description="Axis of rotation in frame_a (= same as in frame_b)")
    angle = Parameter(0.0, unit="deg",
                      description="Angle to rotate frame_a around axis n into frame_b")
    n_x = AxisParameter((1.0, 0.0, 0.0),
                        description="Vector along x-axis of frame_b resolved in frame_a")
    n_y = AxisParameter((0.0, 1.0, 0.0),
                        description="Vector along y-axis of frame_b resolved in frame_a")
    sequence = Parameter((1, 2, 3), structural=True, description="Sequence of rotations")
    angles = Parameter([0.0, 0.0, 0.0], unit="deg",
                       description="Rotation angles around the axes defined in 'sequence'")
    shapeType = Parameter("cylinder", description="Type of shape")
    r_shape = _visual((0.0, 0.0, 0.0), "Vector from frame_a to shape origin")
    lengthDirection = _visual(None)
    widthDirection = _visual((0.0, 1.0, 0.0))
    length = _visual(None)
    width = _visual(None)
    height = _visual(None)
    extra = _visual(0.0)
    color = _visual((155, 155, 155))
    specularCoefficient = _visual(None)

    def build(self):
        super().build()
        if self.rotationType == "RotationAxis":
            self._e = unit_axis(self, "n")
        elif self.rotationType == "TwoAxesVectors":
            nx, ny = axis_value(self, "n_x"), axis_value(self, "n_y")
            if np.linalg.norm(nx) <= 1e-10 or np.linalg.norm(np.cross(nx, ny)) <= 1e-10:
                raise ParameterError(self, "n_y", "n_x must be non-zero and n_y not "
                                                  "parallel to it", ny)
        else:
            _check_sequence(self, "sequence", self.sequence)
        branch(self.frame_a.R, self.frame_b.R)

    def R_rel(self):
        """The fixed rotation object from frame_a to frame_b."""
        deg = math.pi / 180
        if self.rotationType == "RotationAxis":
            return frames.planarRotation(self._e, self.angle * deg, 0)
        if self.rotationType == "TwoAxesVectors":
            return frames.from_nxy(self.n_x, self.n_y)
        return frames.axesRotations(self.sequence, self.angles * deg, ca.SX.zeros(3, 1))

    FOLD_ZEROS = ("r",)

    def equations(self):
        fa, fb, r = self.frame_a, self.frame_b, self.folded("r")
        R_rel = self.R_rel()
        eqs = [fb.r_0 == fa.r_0 + frames.resolve1(fa.R, r)]
        if rooted(fa.R):
            eqs += [frame_equations(fb, frames.absoluteRotation(fa.R, R_rel)),
                    0 == fa.f + frames.resolve1(R_rel, fb.f),
                    0 == fa.t + frames.resolve1(R_rel, fb.t) - ca.cross(r, fa.f)]
        else:
            R_inv = frames.orientation(R_rel.T.T)
            eqs += [frame_equations(fa, frames.absoluteRotation(fb.R, R_inv)),
                    0 == fb.f + frames.resolve1(R_inv, fa.f),
                    0 == fb.t + frames.resolve1(R_inv, fa.t) +
                    ca.cross(frames.resolve1(R_inv, r), fb.f)]
        return super().equations() + eqs


class Body(ZeroFolding, Component):
    """Rigid body with mass, inertia tensor and one frame connector (12 potential states).

    Newton-Euler equations about the centre of mass, resolved in frame_a:
      frame_a.f = m*(resolve2(frame_a.R, a_0 - g_0) + cross(z_a, r_CM)
                     + cross(w_a, cross(w_a, r_CM)))
      frame_a.t = I*z_a + cross(w_a, I*w_a) + cross(r_CM, frame_a.f)
    with r_0 = frame_a.r_0 [m], v_0 = der(r_0) [m/s], a_0 = der(v_0) [m/s2],
    w_a = angularVelocity2(frame_a.R) [rad/s], z_a = der(w_a) [rad/s2],
    g_0 = world.gravityAcceleration(frame_a.r_0 + resolve1(frame_a.R, r_CM)) [m/s2],
    I = [I_11, I_21, I_31; I_21, I_22, I_32; I_31, I_32, I_33] [kg.m2] (about the centre of
    mass, resolved in frame_a), m [kg] >= 0, r_CM [m] from frame_a to the centre of mass.

    Connections.potentialRoot(frame_a.R) (root if enforceStates). When the body is the root
    (a free body), the orientation is computed from Q (useQuaternions) or from the angles phi
    (see the module documentation), and the Newton equation is stated solved for the
    acceleration, a_0 = g_0 + resolve1(frame_a.R, frame_a.f/m - cross(z_a, r_CM)
    - cross(w_a, cross(w_a, r_CM))) (m > 0 required); otherwise Q = {0,0,0,1} and
    phi = phi_d = phi_dd = 0. Zero elements of m, r_CM and I are folded (ZeroFolding).
    Initial values: angles_fixed fixes the orientation to
    R_start = axesRotations(sequence_start, angles_start); w_0_fixed fixes
    w_a = resolve2(R_start, w_0_start); z_0_fixed fixes z_a = resolve2(R_start, z_0_start).
    """
    frame_a = Frame_a()
    animation = Parameter(True, description="= true, if animation shall be enabled")
    r_CM = Parameter([0.0, 0.0, 0.0], unit="m",
                     description="Vector from frame_a to center of mass, resolved in frame_a")
    m = Parameter(1.0, unit="kg", min=0, description="Mass of rigid body")
    I_11 = Parameter(0.001, unit="kg.m2", min=0, description="Element (1,1) of inertia tensor")
    I_22 = Parameter(0.001, unit="kg.m2", min=0, description="Element (2,2) of inertia tensor")
    I_33 = Parameter(0.001, unit="kg.m2", min=0, description="Element (3,3) of inertia tensor")
    I_21 = Parameter(0.0, unit="kg.m2", description="Element (2,1) of inertia tensor")
    I_31 = Parameter(0.0, unit="kg.m2", description="Element (3,1) of inertia tensor")
    I_32 = Parameter(0.0, unit="kg.m2", description="Element (3,2) of inertia tensor")
    angles_fixed = Parameter(False, description="= true, if angles_start are used as initial "
                                                "values, else as guess values")
    angles_start = Parameter([0.0, 0.0, 0.0], unit="rad",
                             description="Initial values of angles to rotate world frame "
                                         "around 'sequence_start' axes into frame_a")
    sequence_start = Parameter((1, 2, 3), structural=True,
                               description="Sequence of rotations to rotate world frame into "
                                           "frame_a at initial time")
    w_0_fixed = Parameter(False, description="= true, if w_0_start are used as initial values, "
                                             "else as guess values")
    w_0_start = Parameter([0.0, 0.0, 0.0], unit="rad/s",
                          description="Initial or guess values of angular velocity of frame_a "
                                      "resolved in world frame")
    z_0_fixed = Parameter(False, description="= true, if z_0_start are used as initial values, "
                                             "else as guess values")
    z_0_start = Parameter([0.0, 0.0, 0.0], unit="rad/s2",
                          description="Initial values of angular acceleration z_0 = der(w_0)")
    sphereDiameter = _visual(None, "Diameter of sphere")
    sphereColor = _visual((0, 128, 255), "Color of sphere")
    cylinderDiameter = _visual(None, "Diameter of cylinder")
    cylinderColor = _visual(None, "Color of cylinder")
    specularCoefficient = _visual(None, "Reflection of ambient light")
    enforceStates = Parameter(False, description="= true, if absolute variables of body "
                                                 "object shall be used as states "
                                                 "(StateSelect.always)")
    useQuaternions = Parameter(True, description="= true, if quaternions shall be used as "
                                                 "potential states otherwise use 3 angles as "
                                                 "potential states")
    sequence_angleStates = Parameter((1, 2, 3), structural=True,
                                     description="Sequence of rotations to rotate world frame "
                                                 "into frame_a around the 3 angles used as "
                                                 "potential states")

    def build(self):
        super().build()
        _check_sequence(self, "sequence_start", self.sequence_start)
        _check_sequence(self, "sequence_angleStates", self.sequence_angleStates)
        enforce = self.enforceStates
        _absolute_kinematics(self, "always" if enforce else "avoid")
        R_start = self.R_start()
        # w_0_fixed/z_0_fixed are stated as initial equations (see initial_equations)
        self.w_a = Variable(frames.resolve2(R_start, self.w_0_start), shape=3, unit="rad/s",
                            state_select=("always" if self.useQuaternions else "never")
                            if enforce else "avoid",
                            description="Absolute angular velocity of frame_a resolved in "
                                        "frame_a")
        self.z_a = Variable(frames.resolve2(R_start, self.z_0_start), shape=3, unit="rad/s2",
                            description="Absolute angular acceleration of frame_a resolved in "
                                        "frame_a")
        self.g_0 = Variable(shape=3, unit="m/s2",
                            description="Gravity acceleration resolved in world frame")
        self.Q = Variable(self.Q_start(), shape=4, unit="1",
                          state_select="prefer" if enforce and self.useQuaternions else
                          "default",
                          description="Quaternion orientation object from world frame to "
                                      "frame_a (dummy value, if quaternions are not used as "
                                      "states)")
        sel = ("always" if not self.useQuaternions else "never") if enforce else "default"
        self.phi = Variable(self.phi_start(), shape=3, unit="rad", state_select=sel,
                            description="Dummy or 3 angles to rotate world frame into frame_a "
                                        "of body")
        self.phi_d = Variable(np.zeros(3), shape=3, unit="rad/s", state_select=sel,
                              description="= der(phi)")
        self.phi_dd = Variable(np.zeros(3), shape=3, unit="rad/s2", description="= der(phi_d)")
        if enforce:
            root(self.frame_a.R)
        else:
            potential_root(self.frame_a.R)

    # --- start values ---------------------------------------------------------------------
    def R_start(self):
        """Orientation object from world frame to frame_a at the initial time."""
        return frames.axesRotations(self.sequence_start, self.angles_start,
                                    ca.SX.zeros(3, 1))

    def Q_start(self):
        return frames.to_Q(self.R_start())

    def phi_start(self):
        if tuple(self.sequence_start) == tuple(self.sequence_angleStates):
            return self.angles_start
        return frames.axesRotationsAngles(self.R_start(), self.sequence_angleStates)

    FOLD_ZEROS = ("m", "r_CM", "I_11", "I_22", "I_33", "I_21", "I_31", "I_32")

    @property
    def I(self):
        """Inertia tensor [kg.m2] about the centre of mass, resolved in frame_a (zero elements
        folded, see ZeroFolding)."""
        f = self.folded
        return ca.vertcat(ca.horzcat(f("I_11"), f("I_21"), f("I_31")),
                          ca.horzcat(f("I_21"), f("I_22"), f("I_32")),
                          ca.horzcat(f("I_31"), f("I_32"), f("I_33")))

    def validate(self, value):
        super().validate(value)
        if self.__dict__.get("_free") and value("m") <= 0:
            raise ParameterError(self, "m", "a free body (the root of its part of the "
                                            "connection graph) needs a positive mass",
                                 value("m"))
        I = np.array([[value("I_11"), value("I_21"), value("I_31")],
                      [value("I_21"), value("I_22"), value("I_32")],
                      [value("I_31"), value("I_32"), value("I_33")]])
        if np.min(np.linalg.eigvalsh(I)) < -1e-12 * max(1.0, np.max(np.abs(I))):
            raise ParameterError(self, "I_11", "the inertia tensor [I_11, I_21, I_31; I_21, "
                                               "I_22, I_32; I_31, I_32, I_33] must be positive "
                                               "semi-definite", np.diag(I))

    # --- equations ------------------------------------------------------------------------
    def orientation_equations(self, frame):
        """Equations of the orientation states (root) or of the dummies (not root)."""
        Q, phi, phi_d, phi_dd = self.Q, self.phi, self.phi_d, self.phi_dd
        zero3 = [phi == 0, phi_d == 0, phi_dd == 0]
        if not is_root(frame.R):
            return [Q == Quaternions.nullRotation()] + zero3
        if self.useQuaternions:
            Qn = Q / ca.sqrt(ca.dot(Q, Q))
            # frame.R.w is the angular velocity state; T follows from the quaternion
            return [frame.R.T == Quaternions.to_T(Qn),
                    der(Q) == 0.5 * ca.mtimes(Quaternions.B(Q).T, frame.R.w)] + zero3
        seq = self.sequence_angleStates
        R = frames.axesRotations(seq, phi, phi_d)
        A = ca.jacobian(R.w, phi_d)
        return [phi_d == der(phi), phi_dd == der(phi_d), frame_equations(frame, R),
                Q == Quaternions.nullRotation(),
                Assert(noEvent(ca.fabs(ca.det(A)) > CARDAN_SINGULARITY),
                       f"the Cardan angles {self.full_name('phi')} (sequence {tuple(seq)}) "
                       f"of the free body '{self.full_name()}' reached their singular "
                       f"configuration; use useQuaternions=True or another "
                       f"sequence_angleStates")]

    def initial_equations(self):
        fr = self.frame_a
        eqs = []
        if self.angles_fixed:
            if not is_root(fr.R):
                eqs.append(frames.equalityConstraint(fr.R, self.R_start()) == 0)
            elif self.useQuaternions:
                eqs.append(self.Q == self.Q_start())
            else:
                eqs.append(self.phi == self.phi_start())
        # MSL: w_a(fixed=w_0_fixed, start=...), z_a(fixed=z_0_fixed, start=...); written as
        # initial equations (a start value that is an expression of parameters)
        R_start = self.R_start()
        if self.w_0_fixed:
            eqs.append(self.w_a == frames.resolve2(R_start, self.w_0_start))
        if self.z_0_fixed:
            eqs.append(self.z_a == frames.resolve2(R_start, self.z_0_start))
        return super().initial_equations() + eqs

    def equations(self):
        fr = self.frame_a
        world = find_world(self)
        w_a, z_a, r_CM, m = self.w_a, self.z_a, self.folded("r_CM"), self.folded("m")
        centripetal = ca.cross(w_a, ca.cross(w_a, r_CM))
        free = is_root(fr.R) and not (isinstance(m, ca.SX) and m.is_zero())
        object.__setattr__(self, "_free", free)
        if free:
            # A free body: its acceleration follows from the cut force. The same Newton
            # equation, solved for a_0 (so that a_0 has the coefficient 1 and the compiler's
            # tearing does not divide by an entry of T, which may be zero).
            newton = self.a_0 == self.g_0 + frames.resolve1(
                fr.R, fr.f / m - ca.cross(z_a, r_CM) - centripetal)
        else:
            newton = fr.f == m * (frames.resolve2(fr.R, self.a_0 - self.g_0) +
                                  ca.cross(z_a, r_CM) + centripetal)
        return super().equations() + self.orientation_equations(fr) + [
            self.r_0 == fr.r_0,
            self.g_0 == world.gravityAcceleration(fr.r_0 + frames.resolve1(fr.R, r_CM)),
            self.v_0 == der(fr.r_0),
            self.a_0 == der(self.v_0),
            w_a == frames.angularVelocity2(fr.R),
            z_a == der(w_a),
            newton,
            fr.t == ca.mtimes(self.I, z_a) + ca.cross(w_a, ca.mtimes(self.I, w_a)) +
            ca.cross(r_CM, fr.f)]


# --- bodies with two frames ---------------------------------------------------------------------
_INERTIA = ("I_11", "I_22", "I_33", "I_21", "I_31", "I_32")
_BODY_PASS = ("sequence_start", "angles_fixed", "angles_start", "w_0_fixed", "w_0_start",
              "z_0_fixed", "z_0_start", "useQuaternions", "sequence_angleStates")


class _BodyWithTwoFrames(PartialTwoFrames):
    """Shared part of BodyShape, BodyBox, BodyCylinder: a FixedTranslation
    (``frameTranslation``) from frame_a to frame_b, a Body (``body``) at frame_a, and the
    kinematic variables r_0 = frame_a.r_0, v_0 = der(r_0), a_0 = der(v_0)."""
    animation = Parameter(True, description="= true, if animation shall be enabled")
    angles_fixed = Body.angles_fixed
    angles_start = Body.angles_start
    sequence_start = Body.sequence_start
    w_0_fixed = Body.w_0_fixed
    w_0_start = Body.w_0_start
    z_0_fixed = Body.z_0_fixed
    z_0_start = Body.z_0_start
    enforceStates = Body.enforceStates
    useQuaternions = Body.useQuaternions
    sequence_angleStates = Body.sequence_angleStates

    def _kinematic_variables(self):
        _absolute_kinematics(self, "always" if self.enforceStates else "avoid")

    def _length_direction(self, rel):
        """lengthDirection (structural; the zero vector stands for MSL's default r - r_shape)
        as a constant or as the expression r - r_shape."""
        ld = axis_value(self, "lengthDirection")
        self._ld_default = not np.any(ld)
        return rel if self._ld_default else ca.DM(ld)

    def _check_length_direction(self, value):
        ld = (np.asarray(value("r"), dtype=float) - np.asarray(value("r_shape"), dtype=float)
              if self._ld_default else np.asarray(self.lengthDirection, dtype=float))
        if np.linalg.norm(ld) <= 1e-15:
            raise ParameterError(self, "r" if self._ld_default else "lengthDirection",
                                 "the length direction r - r_shape must not be the zero "
                                 "vector (a body of zero length)", value("r"))

    def _body(self, **inertia):
        """The Body ``body`` at frame_a: m, r_CM and the inertia elements I_11..I_32 given,
        the start values of this body passed on (_BODY_PASS), no animation, no enforced
        states."""
        return Body(r_CM=self.r_CM, m=self.m, **inertia, animation=False, enforceStates=False,
                    **{k: getattr(self, k) for k in _BODY_PASS})

    def _shape_length(self, description):
        """BodyBox, BodyCylinder: the kinematic variables and length = |r - r_shape| [m];
        returns the length direction (see _length_direction)."""
        self._kinematic_variables()
        rel = self.r - self.r_shape
        ld = self._length_direction(rel)
        self.length = Parameter(ca.norm_2(rel), unit="m", description=description)
        return ld

    def _shape_parts(self, ld, R_shape, inertia, shapeType, r_CM_description, I_description):
        """BodyBox, BodyCylinder: r_CM = r_shape + normalize(ld)*length/2 [m] and
        I = resolveDyade1(R_shape, diag(inertia)) [kg.m2] (inertia: the principal inertias
        about the centre of mass, in the shape's frame R_shape), then ``body`` (Body with m,
        r_CM, I) and ``frameTranslation`` (FixedTranslation r, drawn as shapeType)."""
        self.r_CM = Parameter(self.r_shape + frames.normalize(ld) * self.length / 2,
                              unit="m", description=r_CM_description)
        self.I = Parameter(frames.resolveDyade1(R_shape, ca.diag(inertia)), unit="kg.m2",
                           description=I_description)
        I = self.I
        self.body = self._body(I_11=I[0, 0], I_22=I[1, 1], I_33=I[2, 2], I_21=I[1, 0],
                               I_31=I[2, 0], I_32=I[2, 1])
        self.frameTranslation = FixedTranslation(r=self.r, animation=self.animation,
                                                 shapeType=shapeType)
        self._connect_parts()

    def _connect_parts(self):
        from acausal import connect
        connect(self.frame_a, self.frameTranslation.frame_a)
        connect(self.frame_b, self.frameTranslation.frame_b)
        connect(self.frame_a, self.body.frame_a)

    def equations(self):
        return super().equations() + [self.r_0 == self.frame_a.r_0,
                                      self.v_0 == der(self.r_0),
                                      self.a_0 == der(self.v_0)]


class BodyShape(_BodyWithTwoFrames):
    """Rigid body with mass, inertia tensor, a shape and two frames (12 potential states).

    A FixedTranslation ``frameTranslation`` (r [m] from frame_a to frame_b) and a Body
    ``body`` at frame_a (m [kg], r_CM [m], I_11..I_32 [kg.m2]); see Body for the equations.
    """
    r = Parameter([0.0, 0.0, 0.0], unit="m",
                  description="Vector from frame_a to frame_b resolved in frame_a")
    r_CM = Parameter([0.0, 0.0, 0.0], unit="m",
                     description="Vector from frame_a to center of mass, resolved in frame_a")
    m = Parameter(1.0, unit="kg", min=0, description="Mass of rigid body")
    I_11 = Body.I_11
    I_22 = Body.I_22
    I_33 = Body.I_33
    I_21 = Body.I_21
    I_31 = Body.I_31
    I_32 = Body.I_32
    animateSphere = Parameter(True, description="= true, if mass shall be animated as sphere "
                                                "provided animation=true")
    shapeType = Parameter("cylinder", description="Type of shape")
    r_shape = _visual((0.0, 0.0, 0.0), "Vector from frame_a to shape origin")
    lengthDirection = _visual(None, "Vector in length direction of shape")
    widthDirection = _visual((0.0, 1.0, 0.0), "Vector in width direction of shape")
    length = _visual(None, "Length of shape")
    width = _visual(None, "Width of shape")
    height = _visual(None, "Height of shape")
    extra = _visual(0.0, "Additional parameter depending on shapeType")
    color = _visual((0, 128, 255), "Color of shape")
    sphereDiameter = _visual(None, "Diameter of sphere")
    sphereColor = _visual(None, "Color of sphere of mass")
    specularCoefficient = _visual(None, "Reflection of ambient light")

    def build(self):
        super().build()
        self._kinematic_variables()
        self.frameTranslation = FixedTranslation(r=self.r, animation=False)
        self.body = self._body(**{k: getattr(self, k) for k in _INERTIA})
        self._connect_parts()


class BodyBox(_BodyWithTwoFrames):
    """Rigid body with box shape; mass and inertia from the box data and the density.

    Box from frame_a along lengthDirection (default r - r_shape), length (default
    |r - r_shape|) [m], width (default length/world.defaultWidthFraction) [m] in
    widthDirection, height (default width) [m], optional inner hole innerWidth x innerHeight
    [m], density [kg/m3] (default 7700, steel):
      mo = density*length*width*height, mi = density*length*innerWidth*innerHeight,
      m = mo - mi, r_CM = r_shape + normalize(lengthDirection)*length/2,
      I = resolveDyade1(from_nxy(r, widthDirection), diag({mo*(width^2 + height^2)
          - mi*(innerWidth^2 + innerHeight^2), mo*(length^2 + height^2)
          - mi*(length^2 + innerHeight^2), mo*(length^2 + width^2)
          - mi*(length^2 + innerWidth^2)}/12)).
    Sub-components as MSL: ``body`` (Body) and ``frameTranslation`` (FixedTranslation r).
    """
    r = Parameter([0.1, 0.0, 0.0], unit="m",
                  description="Vector from frame_a to frame_b resolved in frame_a")
    r_shape = Parameter([0.0, 0.0, 0.0], unit="m",
                        description="Vector from frame_a to box origin, resolved in frame_a")
    lengthDirection = AxisParameter((0.0, 0.0, 0.0),
                                    description="Vector in length direction of box, resolved "
                                                "in frame_a (default: r - r_shape)")
    widthDirection = AxisParameter((0.0, 1.0, 0.0),
                                   description="Vector in width direction of box, resolved in "
                                               "frame_a")
    innerWidth = Parameter(0.0, unit="m", min=0,
                           description="Width of inner box surface (0 <= innerWidth <= width)")
    density = Parameter(7700.0, unit="kg/m3", min=0,
                        description="Density of cylinder (e.g., steel: 7700 .. 7900, wood : "
                                    "400 .. 800)")
    color = _visual((0, 128, 255), "Color of box")
    specularCoefficient = _visual(None, "Reflection of ambient light")

    def build(self):
        super().build()
        ld = self._shape_length("Length of box")
        self.width = Parameter(self.length / _world_width_fraction(self), unit="m",
                               description="Width of box")
        self.height = Parameter(self.width, unit="m", description="Height of box")
        self.innerHeight = Parameter(self.innerWidth, unit="m",
                                     description="Height of inner box surface (0 <= "
                                                 "innerHeight <= height)")
        _check_inner(self, "innerWidth", "width")
        _check_inner(self, "innerHeight", "height")
        L, W, H, iW, iH, rho = (self.length, self.width, self.height, self.innerWidth,
                                self.innerHeight, self.density)
        self.mo = Parameter(rho * L * W * H, unit="kg", description="Mass of box without hole")
        self.mi = Parameter(rho * L * iW * iH, unit="kg", description="Mass of hole of box")
        self.m = Parameter(self.mo - self.mi, unit="kg", description="Mass of box")
        mo, mi = self.mo, self.mi
        diag = ca.vertcat(mo * (W * W + H * H) - mi * (iW * iW + iH * iH),
                          mo * (L * L + H * H) - mi * (L * L + iH * iH),
                          mo * (L * L + W * W) - mi * (L * L + iW * iW)) / 12
        self._shape_parts(ld, frames.from_nxy(self.r, axis_value(self, "widthDirection")),
                          diag, shapeType="box",
                          r_CM_description="Position vector from origin of frame_a to center "
                                           "of mass, resolved in frame_a",
                          I_description="Inertia tensor of body box with respect to center "
                                        "of mass, parallel to frame_a")

    def validate(self, value):
        self._check_length_direction(value)
        if value("innerWidth") > value("width"):
            raise ParameterError(self, "innerWidth", "must not be greater than width "
                                 f"({value('width'):g})", value("innerWidth"))
        if value("innerHeight") > value("height"):
            raise ParameterError(self, "innerHeight", "must not be greater than height "
                                 f"({value('height'):g})", value("innerHeight"))
        for k in ("length", "width", "height"):
            if value(k) < 0:
                raise ParameterError(self, k, "must be >= 0", value(k))


class BodyCylinder(_BodyWithTwoFrames):
    """Rigid body with cylinder shape; mass and inertia from the cylinder data and density.

    Cylinder from frame_a along lengthDirection (default r - r_shape), length (default
    |r - r_shape|) [m], diameter (default length/world.defaultWidthFraction) [m],
    innerDiameter [m] (< diameter), density [kg/m3] (default 7700):
      mo = density*pi*length*radius^2, mi = density*pi*length*innerRadius^2, m = mo - mi,
      I22 = (mo*(length^2 + 3*radius^2) - mi*(length^2 + 3*innerRadius^2))/12,
      r_CM = r_shape + normalize(lengthDirection)*length/2,
      I = resolveDyade1(from_nxy(r, {0,1,0}),
          diag({(mo*radius^2 - mi*innerRadius^2)/2, I22, I22})).
    """
    r = Parameter([0.1, 0.0, 0.0], unit="m",
                  description="Vector from frame_a to frame_b, resolved in frame_a")
    r_shape = Parameter([0.0, 0.0, 0.0], unit="m",
                        description="Vector from frame_a to cylinder origin, resolved in "
                                    "frame_a")
    lengthDirection = AxisParameter((0.0, 0.0, 0.0),
                                    description="Vector in length direction of cylinder, "
                                                "resolved in frame_a (default: r - r_shape)")
    innerDiameter = Parameter(0.0, unit="m", min=0,
                              description="Inner diameter of cylinder (0 <= innerDiameter <= "
                                          "Diameter)")
    density = Parameter(7700.0, unit="kg/m3", min=0,
                        description="Density of cylinder (e.g., steel: 7700 .. 7900, wood : "
                                    "400 .. 800)")
    color = _visual((0, 128, 255), "Color of cylinder")
    specularCoefficient = _visual(None, "Reflection of ambient light")

    def build(self):
        super().build()
        ld = self._shape_length("Length of cylinder")
        self.diameter = Parameter(self.length / _world_width_fraction(self), unit="m",
                                  description="Diameter of cylinder")
        _check_inner(self, "innerDiameter", "diameter")
        L, rho = self.length, self.density
        self.radius = Parameter(self.diameter / 2, unit="m", description="Radius of cylinder")
        self.innerRadius = Parameter(self.innerDiameter / 2, unit="m",
                                     description="Inner-Radius of cylinder")
        ro, ri = self.radius, self.innerRadius
        self.mo = Parameter(rho * math.pi * L * ro * ro, unit="kg",
                            description="Mass of cylinder without hole")
        self.mi = Parameter(rho * math.pi * L * ri * ri, unit="kg",
                            description="Mass of hole of cylinder")
        mo, mi = self.mo, self.mi
        self.I22 = Parameter((mo * (L * L + 3 * ro * ro) - mi * (L * L + 3 * ri * ri)) / 12,
                             unit="kg.m2", description="Inertia with respect to axis through "
                                                       "center of mass, perpendicular to "
                                                       "cylinder axis")
        self.m = Parameter(mo - mi, unit="kg", description="Mass of cylinder")
        diag = ca.vertcat((mo * ro * ro - mi * ri * ri) / 2, self.I22, self.I22)
        self._shape_parts(ld, frames.from_nxy(self.r, [0.0, 1.0, 0.0]), diag,
                          shapeType="pipecylinder",
                          r_CM_description="Position vector from frame_a to center of mass, "
                                           "resolved in frame_a",
                          I_description="Inertia tensor of cylinder with respect to center "
                                        "of mass, resolved in frame parallel to frame_a")

    def validate(self, value):
        self._check_length_direction(value)
        if value("innerDiameter") >= value("diameter") and value("diameter") > 0:
            raise ParameterError(self, "innerDiameter", "must be smaller than diameter "
                                 f"({value('diameter'):g})", value("innerDiameter"))
        if value("diameter") < 0:
            raise ParameterError(self, "diameter", "must be >= 0", value("diameter"))


class PointMass(Component):
    """Rigid body whose rotation and inertia are neglected (6 potential states).

    r_0 = frame_a.r_0 [m];  v_0 = der(r_0) [m/s];  a_0 = der(v_0) [m/s2];
    frame_a.f = m*resolve2(frame_a.R, a_0 - world.gravityAcceleration(r_0))  (m [kg] >= 0).
    Connections.potentialRoot(frame_a.R, 10000): if the point mass is the root (nothing else
    defines its orientation), frame_a.R = nullRotation() (allowed only when frame_a is not
    connected); otherwise frame_a.t = 0.
    """
    frame_a = Frame_a()
    animation = Parameter(True, description="= true, if animation shall be enabled")
    m = Parameter(1.0, unit="kg", min=0, description="Mass of mass point")
    sphereDiameter = _visual(None, "Diameter of sphere")
    sphereColor = _visual((0, 128, 255), "Color of sphere")
    specularCoefficient = _visual(None, "Reflection of ambient light")
    stateSelect = Parameter("avoid", choices=STATE_SELECT,
                            description="Priority to use frame_a.r_0, v_0 (= der(frame_a.r_0)) "
                                        "as states")

    def build(self):
        super().build()
        _absolute_kinematics(self, self.stateSelect,
                             "Position vector from origin of world frame to origin of frame_a, "
                             "resolved in world frame")
        potential_root(self.frame_a.R, 10000)

    def equations(self):
        fr = self.frame_a
        world = find_world(self)
        eqs = []
        if is_root(fr.R):
            if cardinality(fr) > 0:
                raise ModelError(f"PointMass '{self.full_name()}' is connected so that no "
                                 f"equations compute frame_a.R (its orientation); connect it "
                                 f"through a joint that defines the orientation, e.g. "
                                 f"Joints.FreeMotion")
            eqs.append(frame_equations(fr, frames.nullRotation()))
        else:
            eqs.append(fr.t == 0)
        return super().equations() + eqs + [
            self.r_0 == fr.r_0,
            self.v_0 == der(self.r_0),
            self.a_0 == der(self.v_0),
            fr.f == self.m * frames.resolve2(fr.R, self.a_0 -
                                             world.gravityAcceleration(self.r_0))]


class Mounting1D(Component):
    """Propagates the 1-D support torque of a drive train to the 3-D frame it is mounted on.

    flange_b.phi = phi0 [rad];  frame_a.f = 0;  frame_a.t = -n*flange_b.tau [N.m] when
    world.driveTrainMechanics3D, else frame_a.t = 0 (MSL removes frame_a then; here the
    connector stays and carries no torque). n [1]: axis of the support torque in frame_a.
    """
    phi0 = Parameter(0.0, unit="rad", description="Fixed offset angle of housing")
    n = AxisParameter((1.0, 0.0, 0.0),
                      description="Axis of rotation = axis of support torque (resolved in "
                                  "frame_a)")
    flange_b = rotational.Flange_b()
    frame_a = Frame_a()

    def build(self):
        super().build()
        self._n = ca.DM(axis_value(self, "n"))
        unit_axis(self, "n")

    def equations(self):
        world = find_world(self)
        t = -self._n * self.flange_b.tau if world.driveTrainMechanics3D else ca.SX.zeros(3, 1)
        return super().equations() + [self.flange_b.phi == self.phi0,
                                      self.frame_a.f == 0,
                                      self.frame_a.t == t]


__all__ = ["Fixed", "FixedTranslation", "FixedRotation", "Body", "BodyShape", "BodyBox",
           "BodyCylinder", "PointMass", "Mounting1D", "ROTATION_TYPES"]
