"""Modelica.Mechanics.MultiBody.Joints: ideal joints between two frames.

Angles in rad, distances in m, torques in N.m, forces in N. A joint with Connections.branch
computes the orientation of one frame from the other; which one depends on the spanning tree
of the connection graph (``rooted(frame_a.R)``), so the same joint works whether the World is
on its frame_a side or on its frame_b side, and inside a kinematic loop.

Joints that drive an axis use the 1-D flanges of the Rotational (Revolute) and Translational
(Prismatic) libraries: with useAxisFlange=true, ``axis`` carries the joint coordinate and the
driving torque or force, and ``support`` is fixed in the world frame (support.phi = 0 or
support.s = 0; its reaction goes to the ground, as MSL's internal Fixed flange).

Additions kept for MSL 3.2 models: Revolute.phi_offset and Prismatic.s_offset (default 0,
MSL 4.0.0 behaviour): angle = phi_offset + phi and distance = s_offset + s are used in the
kinematics.

Loop-closing joints: SphericalSpherical and UniversalSpherical state one distance constraint
(rod length) and no orientation states; RevolutePlanarLoopConstraint states two position
constraints and no orientation relation (a cut joint of a planar loop). For SphericalSpherical
and UniversalSpherical the rod vector is frame_b.r_0 - frame_a.r_0 (MSL writes it as
transpose(T_b)*(T_b*r_0b) - transpose(T_a)*(T_a*r_0a), which is the same vector for
orthogonal T). computeRodLength=true makes rodLength an unknown of the initialisation (here a
variable with der(rodLength) = 0, computed from the initial equations).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from acausal import (Assert, ModelError, Parameter, ParameterError, Variable,
                     branch, connect, der, noEvent, rooted)
from acausal.lang.declarations import STATE_SELECT
from acausal.library.mechanics import rotational, translational

from . import frames
from .frames import Quaternions
from .interfaces import (AxisParameter, Frame_a, PartialElementaryJoint, PartialTwoFrames,
                         ZeroFolding, assert_connected, axis_value, frame_equations, unit_axis)
from .parts import CARDAN_SINGULARITY, _check_sequence, _given, _vec_norm, _visual

EPS = 2.2204460492503131e-16

#: Joint coordinates and velocities (name, unit, description) of Revolute, Prismatic,
#: Cylindrical and Planar.
_PHI = ("phi", "rad", "Relative rotation angle from frame_a to frame_b")
_W = ("w", "rad/s", "First derivative of angle phi (relative angular velocity)")
_S = ("s", "m", "Relative distance between frame_a and frame_b")
_V = ("v", "m/s", "First derivative of s (relative velocity)")


def _joint_coordinates(joint, *coordinates):
    """Declare the joint coordinates and velocities (name, unit, description) of `joint`:
    start value 0, state priority stateSelect."""
    for name, unit, description in coordinates:
        setattr(joint, name, Variable(0.0, unit=unit, state_select=joint.stateSelect,
                                      description=description))


class Revolute(ZeroFolding, PartialElementaryJoint):
    """Revolute joint: 1 rotational degree of freedom about the axis n (2 potential states).

    angle = phi_offset + phi;  w = der(phi) [rad/s];  a = der(w) [rad/s2];
    frame_b.r_0 = frame_a.r_0;  e = n/|n|. If frame_a is rooted:
    R_rel = planarRotation(e, angle, w), frame_b.R = absoluteRotation(frame_a.R, R_rel),
    frame_a.f = -resolve1(R_rel, frame_b.f), frame_a.t = -resolve1(R_rel, frame_b.t);
    else the same with -e from frame_b to frame_a. Driving torque tau = -frame_b.t*e [N.m].
    useAxisFlange: axis.phi = phi, axis.tau = tau, support.phi = 0; otherwise tau = 0.
    stateSelect (default prefer) is the state priority of phi and w.
    """
    useAxisFlange = Parameter(False, description="= true, if axis flange is enabled")
    animation = Parameter(True, description="= true, if animation shall be enabled (show axis "
                                            "as cylinder)")
    n = AxisParameter((0.0, 0.0, 1.0),
                      description="Axis of rotation resolved in frame_a (= same as in frame_b)")
    phi_offset = Parameter(0.0, unit="rad", description="Relative angle offset (angle = "
                                                        "phi_offset + phi), MSL 3.2")
    cylinderLength = _visual(None, "Length of cylinder representing the joint axis")
    cylinderDiameter = _visual(None, "Diameter of cylinder representing the joint axis")
    cylinderColor = _visual((255, 0, 0), "Color of cylinder representing the joint axis")
    specularCoefficient = _visual(None, "Reflection of ambient light")
    stateSelect = Parameter("prefer", choices=STATE_SELECT,
                            description="Priority to use joint angle phi and w=der(phi) as "
                                        "states")
    FOLD_ZEROS = ("phi_offset",)
    a = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi (relative "
                                                  "angular acceleration)")
    tau = Variable(unit="N.m", description="Driving torque in direction of axis of rotation")
    angle = Variable(unit="rad", description="= phi_offset + phi")

    def build(self):
        super().build()
        _joint_coordinates(self, _PHI, _W)
        self.e = ca.DM(unit_axis(self, "n"))   # unit vector along the axis (constant)
        if self.useAxisFlange:
            self.axis = rotational.Flange_a()
            self.support = rotational.Flange_b()

    def equations(self):
        fa, fb, e = self.frame_a, self.frame_b, self.e
        assert_connected(self, fa, fb)
        # the kinematics use phi_offset + phi (phi alone when phi_offset = 0, folded)
        angle = self.folded("phi_offset") + self.phi
        eqs = [self.angle == self.phi_offset + self.phi,
               self.w == der(self.phi),
               self.a == der(self.w),
               fb.r_0 == fa.r_0]
        if rooted(fa.R):
            R_rel = frames.planarRotation(e, angle, self.w)
            eqs += [frame_equations(fb, frames.absoluteRotation(fa.R, R_rel)),
                    fa.f == -frames.resolve1(R_rel, fb.f),
                    fa.t == -frames.resolve1(R_rel, fb.t)]
        else:
            R_rel = frames.planarRotation(-e, angle, self.w)
            eqs += [frame_equations(fa, frames.absoluteRotation(fb.R, R_rel)),
                    fb.f == -frames.resolve1(R_rel, fa.f),
                    fb.t == -frames.resolve1(R_rel, fa.t)]
        eqs.append(self.tau == -ca.dot(fb.t, e))
        if self.useAxisFlange:
            eqs += [self.axis.phi == self.phi, self.axis.tau == self.tau,
                    self.support.phi == 0]
        else:
            eqs.append(self.tau == 0)
        return super().equations() + eqs


class Prismatic(ZeroFolding, PartialElementaryJoint):
    """Prismatic joint: 1 translational degree of freedom along the axis n (2 potential
    states).

    v = der(s) [m/s];  a = der(v) [m/s2];  e = n/|n|;  distance = s_offset + s;
    frame_b.r_0 = frame_a.r_0 + resolve1(frame_a.R, e*distance);  frame_b.R = frame_a.R;
    0 = frame_a.f + frame_b.f;  0 = frame_a.t + frame_b.t + cross(e*distance, frame_b.f);
    f = -e*frame_b.f [N] (actuation force along the axis).
    useAxisFlange: axis.s = s, axis.f = f, support.s = 0; otherwise f = 0.
    """
    useAxisFlange = Parameter(False, description="= true, if axis flange is enabled")
    animation = Parameter(True, description="= true, if animation shall be enabled")
    n = AxisParameter((1.0, 0.0, 0.0),
                      description="Axis of translation resolved in frame_a (= same as in "
                                  "frame_b)")
    s_offset = Parameter(0.0, unit="m", description="Relative distance offset (distance = "
                                                    "s_offset + s), MSL 3.2")
    boxWidthDirection = _visual((0.0, 1.0, 0.0), "Vector in width direction of box")
    boxWidth = _visual(None, "Width of prismatic joint box")
    boxHeight = _visual(None, "Height of prismatic joint box")
    boxColor = _visual((255, 0, 0), "Color of prismatic joint box")
    specularCoefficient = _visual(None, "Reflection of ambient light")
    stateSelect = Parameter("prefer", choices=STATE_SELECT,
                            description="Priority to use distance s and v=der(s) as states")
    FOLD_ZEROS = ("s_offset",)
    a = Variable(0.0, unit="m/s2", description="Second derivative of s (relative acceleration)")
    f = Variable(unit="N", description="Actuation force in direction of joint axis")
    distance = Variable(unit="m", description="Relative distance between frame_a and frame_b "
                                              "along axis n = s_offset + s")

    def build(self):
        super().build()
        _joint_coordinates(self, _S, _V)
        self.e = ca.DM(unit_axis(self, "n"))   # unit vector along the axis (constant)
        if self.useAxisFlange:
            self.axis = translational.Flange_a()
            self.support = translational.Flange_b()

    def equations(self):
        fa, fb, e = self.frame_a, self.frame_b, self.e
        assert_connected(self, fa, fb)
        r_rel = e * (self.folded("s_offset") + self.s)
        eqs = [self.distance == self.s_offset + self.s,
               self.v == der(self.s),
               self.a == der(self.v),
               fb.r_0 == fa.r_0 + frames.resolve1(fa.R, r_rel),
               frame_equations(fb, fa.R),
               0 == fa.f + fb.f,
               0 == fa.t + fb.t + ca.cross(r_rel, fb.f),
               self.f == -ca.dot(e, fb.f)]
        if self.useAxisFlange:
            eqs += [self.axis.s == self.s, self.axis.f == self.f, self.support.s == 0]
        else:
            eqs.append(self.f == 0)
        return super().equations() + eqs


class _RelativeOrientationStates:
    """Quaternion or Cardan-angle states of a relative rotation (Spherical, FreeMotion): the
    start-value parameters (_REL_INIT_PARAMS), their checks and initial equations, and the
    orientation of the frame farther from the root from the other one."""

    def _declare_orientation(self, enforce, w_name, w_sel):
        R_start = self.R_rel_start()
        w_start = frames.resolve2(R_start, self.w_rel_a_start)
        self._w_rel_start = w_start   # w_rel_a_fixed: initial equation (initial_equations)
        self._w_rel_name = w_name
        setattr(self, w_name, Variable(w_start, shape=3, unit="rad/s", state_select=w_sel,
                                       description="Dummy or relative angular velocity of "
                                                   "frame_b with respect to frame_a, resolved "
                                                   "in frame_b"))
        q_sel = "prefer" if enforce and self.useQuaternions else "never"
        self.Q = Variable(frames.to_Q(R_start), shape=4, unit="1", state_select=q_sel,
                          description="Quaternion orientation object from frame_a to frame_b "
                                      "(dummy value, if quaternions are not used as states)")
        a_sel = "always" if enforce and not self.useQuaternions else "never"
        self.phi = Variable(self.phi_start(), shape=3, unit="rad", state_select=a_sel,
                            description="Dummy or 3 angles to rotate frame_a into frame_b")
        self.phi_d = Variable(np.zeros(3), shape=3, unit="rad/s", state_select=a_sel,
                              description="= der(phi)")
        self.phi_dd = Variable(np.zeros(3), shape=3, unit="rad/s2", description="= der(phi_d)")

    def R_rel_start(self):
        return frames.axesRotations(self.sequence_start, self.angles_start, ca.SX.zeros(3, 1))

    def phi_start(self):
        if tuple(self.sequence_start) == tuple(self.sequence_angleStates):
            return self.angles_start
        return frames.axesRotationsAngles(self.R_rel_start(), self.sequence_angleStates)

    def validate(self, value):
        super().validate(value)
        _check_sequence(self, "sequence_start", self.sequence_start)
        _check_sequence(self, "sequence_angleStates", self.sequence_angleStates)

    def _relative_frame_equation(self, R_rel):
        """frame_b.R = absoluteRotation(frame_a.R, R_rel) if frame_a is rooted, else
        frame_a.R = absoluteRotation(frame_b.R, inverseRotation(R_rel)) (R_rel: the rotation
        from frame_a to frame_b)."""
        fa, fb = self.frame_a, self.frame_b
        if rooted(fa.R):
            return frame_equations(fb, frames.absoluteRotation(fa.R, R_rel))
        return frame_equations(fa, frames.absoluteRotation(fb.R, frames.inverseRotation(R_rel)))

    def _relative_rotation(self, w_rel):
        """(R_rel, equations) of the states for enforceStates=true."""
        Q, phi, phi_d, phi_dd = self.Q, self.phi, self.phi_d, self.phi_dd
        if self.useQuaternions:
            Qn = Q / ca.sqrt(ca.dot(Q, Q))
            return frames.from_Q(Qn, w_rel), [
                der(Q) == 0.5 * ca.mtimes(Quaternions.B(Q).T, w_rel),
                phi == 0, phi_d == 0, phi_dd == 0]
        seq = self.sequence_angleStates
        R = frames.axesRotations(seq, phi, phi_d)
        A = ca.jacobian(R.w, phi_d)
        return R, [phi_d == der(phi), phi_dd == der(phi_d), w_rel == R.w,
                   Q == 0,
                   Assert(noEvent(ca.fabs(ca.det(A)) > CARDAN_SINGULARITY),
                          f"the Cardan angles {self.full_name('phi')} of "
                          f"'{self.full_name()}' reached their singular configuration; use "
                          f"useQuaternions=True or another sequence_angleStates")]

    def _dummies(self, w_rel, fa, fb):
        eqs = [self.Q == 0, self.phi == 0, self.phi_d == 0, self.phi_dd == 0]
        if self.w_rel_a_fixed or self.z_rel_a_fixed:
            eqs.append(w_rel == frames.angularVelocity2(fb.R) -
                       frames.resolve2(fb.R, frames.angularVelocity1(fa.R)))
        else:
            eqs.append(w_rel == 0)
        return eqs

    def initial_equations(self):
        w_rel, fa, fb = getattr(self, self._w_rel_name), self.frame_a, self.frame_b
        enforce = self.enforceStates
        eqs = []
        if self.angles_fixed:
            if not enforce:
                eqs.append(frames.equalityConstraint(
                    frames.absoluteRotation(fa.R, self.R_rel_start()), fb.R) == 0)
            elif self.useQuaternions:
                eqs.append(self.Q == frames.to_Q(self.R_rel_start()))
            else:
                eqs.append(self.phi == self.phi_start())
        if self.w_rel_a_fixed:
            eqs.append(w_rel == self._w_rel_start)
        if self.z_rel_a_fixed:
            eqs.append(der(w_rel) == frames.resolve2(self.R_rel_start(), self.z_rel_a_start))
        return super().initial_equations() + eqs


_REL_INIT_PARAMS = dict(
    angles_fixed=lambda: Parameter(False, description="= true, if angles_start are used as "
                                                      "initial values, else as guess values"),
    angles_start=lambda: Parameter([0.0, 0.0, 0.0], unit="rad",
                                   description="Initial values of angles to rotate frame_a "
                                               "around 'sequence_start' axes into frame_b"),
    sequence_start=lambda: Parameter((1, 2, 3), structural=True,
                                     description="Sequence of rotations to rotate frame_a "
                                                 "into frame_b at initial time"),
    w_rel_a_fixed=lambda: Parameter(False, description="= true, if w_rel_a_start are used as "
                                                       "initial values, else as guess values"),
    w_rel_a_start=lambda: Parameter([0.0, 0.0, 0.0], unit="rad/s",
                                    description="Initial values of angular velocity of frame_b "
                                                "with respect to frame_a, resolved in frame_a"),
    z_rel_a_fixed=lambda: Parameter(False, description="= true, if z_rel_a_start are used as "
                                                       "initial values, else as guess values"),
    z_rel_a_start=lambda: Parameter([0.0, 0.0, 0.0], unit="rad/s2",
                                    description="Initial values of angular acceleration "
                                                "z_rel_a = der(w_rel_a)"),
    useQuaternions=lambda: Parameter(True, description="= true, if quaternions shall be used "
                                                       "as states otherwise use 3 angles as "
                                                       "states"),
    sequence_angleStates=lambda: Parameter((1, 2, 3), structural=True,
                                           description="Sequence of rotations to rotate "
                                                       "frame_a into frame_b around the 3 "
                                                       "angles used as states"),
)


class Spherical(_RelativeOrientationStates, PartialTwoFrames):
    """Spherical joint: frame_b.r_0 = frame_a.r_0, no torques (frame_a.t = frame_b.t = 0).

    enforceStates=false (default): 3 constraints and no states; the orientations of frame_a
    and frame_b are independent, 0 = frame_a.f + resolveRelative(frame_b.f, frame_b.R,
    frame_a.R). enforceStates=true: Connections.branch and 3 relative orientation degrees of
    freedom as states (quaternion Q or angles phi, see Parts.Body), R_rel from frame_a to
    frame_b; 0 = frame_a.f + resolve1(R_rel, frame_b.f) (frame_a rooted).
    """
    animation = Parameter(True, description="= true, if animation shall be enabled")
    sphereDiameter = _visual(None, "Diameter of sphere representing the spherical joint")
    sphereColor = _visual((255, 0, 0), "Color of sphere representing the spherical joint")
    specularCoefficient = _visual(None, "Reflection of ambient light")
    enforceStates = Parameter(False, description="= true, if relative variables of spherical "
                                                 "joint shall be used as states "
                                                 "(StateSelect.always)")
    locals().update({k: f() for k, f in _REL_INIT_PARAMS.items()})

    def build(self):
        super().build()
        enforce = self.enforceStates
        self._declare_orientation(enforce, "w_rel", "always" if enforce and
                                  self.useQuaternions else "never")
        if enforce:
            branch(self.frame_a.R, self.frame_b.R)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        eqs = [fa.t == 0, fb.t == 0, fb.r_0 == fa.r_0]
        if self.enforceStates:
            R_rel, state_eqs = self._relative_rotation(self.w_rel)
            eqs += state_eqs + [self._relative_frame_equation(R_rel),
                                (0 == fa.f + frames.resolve1(R_rel, fb.f)) if rooted(fa.R)
                                else (0 == fb.f + frames.resolve2(R_rel, fa.f))]
        else:
            eqs += [0 == fa.f + frames.resolveRelative(fb.f, fb.R, fa.R)]
            eqs += self._dummies(self.w_rel, fa, fb)
        return super().equations() + eqs


class FreeMotion(_RelativeOrientationStates, PartialTwoFrames):
    """Free motion joint: 6 degrees of freedom between frame_a and frame_b (12 potential
    states), no forces or torques (frame_a.f = frame_b.f = frame_a.t = frame_b.t = 0).

    der(r_rel_a) = v_rel_a [m/s];  der(v_rel_a) = a_rel_a [m/s2];
    frame_b.r_0 = frame_a.r_0 + resolve1(frame_a.R, r_rel_a). enforceStates=true (default):
    Connections.branch, relative orientation states (quaternion or angles, see Parts.Body)
    with w_rel_b [rad/s] the relative angular velocity resolved in frame_b.
    """
    animation = Parameter(True, description="= true, if animation shall be enabled (show "
                                            "arrow from frame_a to frame_b)")
    arrowDiameter = _visual(None, "Diameter of arrow from frame_a to frame_b")
    arrowColor = _visual(None, "Color of arrow")
    specularCoefficient = _visual(None, "Reflection of ambient light")
    enforceStates = Parameter(True, description="= true, if relative variables between "
                                                "frame_a and frame_b shall be used as states")
    locals().update({k: f() for k, f in _REL_INIT_PARAMS.items()})

    def build(self):
        super().build()
        enforce = self.enforceStates
        sel = "always" if enforce else "prefer"
        self.r_rel_a = Variable(np.zeros(3), shape=3, unit="m", state_select=sel,
                                description="Position vector from origin of frame_a to origin "
                                            "of frame_b, resolved in frame_a")
        self.v_rel_a = Variable(np.zeros(3), shape=3, unit="m/s", state_select=sel,
                                description="= der(r_rel_a)")
        self.a_rel_a = Variable(np.zeros(3), shape=3, unit="m/s2", description="= der(v_rel_a)")
        w_sel = ("always" if self.useQuaternions else "avoid") if enforce else "prefer"
        self._declare_orientation(enforce, "w_rel_b", w_sel)
        if enforce:
            branch(self.frame_a.R, self.frame_b.R)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        eqs = [der(self.r_rel_a) == self.v_rel_a, der(self.v_rel_a) == self.a_rel_a,
               fb.r_0 == fa.r_0 + frames.resolve1(fa.R, self.r_rel_a),
               fa.f == 0, fa.t == 0, fb.f == 0, fb.t == 0]
        if self.enforceStates:
            R_rel, state_eqs = self._relative_rotation(self.w_rel_b)
            eqs += state_eqs + [self._relative_frame_equation(R_rel)]
        else:
            eqs += self._dummies(self.w_rel_b, fa, fb)
        return super().equations() + eqs


class Universal(PartialTwoFrames):
    """Universal joint: two revolute joints ``revolute_a`` (axis n_a in frame_a) and
    ``revolute_b`` (axis n_b in frame_b) in series (2 degrees of freedom, 4 potential states).

    phi_a = revolute_a.phi, phi_b = revolute_b.phi [rad]; w_a = der(phi_a), w_b = der(phi_b)
    [rad/s]; a_a = der(w_a), a_b = der(w_b) [rad/s2].
    """
    n_a = AxisParameter((1.0, 0.0, 0.0), description="Axis of revolute joint 1 resolved in "
                                                      "frame_a")
    n_b = AxisParameter((0.0, 1.0, 0.0), description="Axis of revolute joint 2 resolved in "
                                                      "frame_b")
    animation = Parameter(True, description="= true, if animation shall be enabled")
    cylinderLength = _visual(None)
    cylinderDiameter = _visual(None)
    cylinderColor = _visual((255, 0, 0))
    specularCoefficient = _visual(None)
    stateSelect = Parameter("prefer", choices=STATE_SELECT,
                            description="Priority to use joint coordinates (phi_a, phi_b, w_a, "
                                        "w_b) as states")
    a_a = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi_a")
    a_b = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi_b")

    def build(self):
        super().build()
        self.revolute_a = Revolute(n=self.n_a, stateSelect="never", animation=False)
        self.revolute_b = Revolute(n=self.n_b, stateSelect="never", animation=False)
        _joint_coordinates(
            self, ("phi_a", "rad", "Relative rotation angle from frame_a to intermediate frame"),
            ("phi_b", "rad", "Relative rotation angle from intermediate frame to frame_b"),
            ("w_a", "rad/s", "First derivative of angle phi_a"),
            ("w_b", "rad/s", "First derivative of angle phi_b"))
        connect(self.frame_a, self.revolute_a.frame_a)
        connect(self.revolute_b.frame_b, self.frame_b)
        connect(self.revolute_a.frame_b, self.revolute_b.frame_a)

    def equations(self):
        return super().equations() + [
            self.phi_a == self.revolute_a.phi, self.phi_b == self.revolute_b.phi,
            self.w_a == der(self.phi_a), self.w_b == der(self.phi_b),
            self.a_a == der(self.w_a), self.a_b == der(self.w_b)]


class Cylindrical(PartialTwoFrames):
    """Cylindrical joint: ``prismatic`` along n followed by ``revolute`` about n (2 degrees of
    freedom, 4 potential states).

    s = prismatic.s [m], v = der(s), a = der(v); phi = revolute.phi [rad], w = der(phi),
    wd = der(w).
    """
    n = AxisParameter((1.0, 0.0, 0.0),
                      description="Cylinder axis resolved in frame_a (= same as in frame_b)")
    animation = Parameter(True, description="= true, if animation shall be enabled")
    cylinderDiameter = _visual(None)
    cylinderColor = _visual((255, 0, 0))
    specularCoefficient = _visual(None)
    stateSelect = Parameter("prefer", choices=STATE_SELECT,
                            description="Priority to use joint coordinates (phi, s, w, v) as "
                                        "states")
    a = Variable(0.0, unit="m/s2", description="Second derivative of s (relative acceleration)")
    wd = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi")

    def build(self):
        super().build()
        self.prismatic = Prismatic(n=self.n, stateSelect="never", animation=False)
        self.revolute = Revolute(n=self.n, stateSelect="never", animation=False)
        _joint_coordinates(self, _S, _PHI, _V, _W)
        connect(self.frame_a, self.prismatic.frame_a)
        connect(self.prismatic.frame_b, self.revolute.frame_a)
        connect(self.revolute.frame_b, self.frame_b)

    def equations(self):
        return super().equations() + [
            self.phi == self.revolute.phi, self.w == der(self.phi), self.wd == der(self.w),
            self.s == self.prismatic.s, self.v == der(self.s), self.a == der(self.v)]


class Planar(PartialTwoFrames):
    """Planar joint: ``prismatic_x`` (along cross(cross(n, n_x), n)), ``prismatic_y`` (along
    cross(n, n_x)) and ``revolute`` (about n) in series (3 degrees of freedom, 6 potential
    states); n is orthogonal to the plane, n_x a direction in it.

    s_x, s_y [m], phi [rad] the joint coordinates; v_x, v_y, w their derivatives; a_x, a_y,
    wd the second derivatives.
    """
    n = AxisParameter((0.0, 0.0, 1.0),
                      description="Axis orthogonal to unconstrained plane, resolved in frame_a "
                                  "(= same as in frame_b)")
    n_x = AxisParameter((1.0, 0.0, 0.0),
                        description="Vector in direction of x-axis of plane, resolved in "
                                    "frame_a (n_x shall be orthogonal to n)")
    animation = Parameter(True, description="= true, if animation shall be enabled")
    cylinderLength = _visual(None)
    cylinderDiameter = _visual(None)
    cylinderColor = _visual((255, 0, 0))
    boxWidth = _visual(None)
    boxHeight = _visual(None)
    boxColor = _visual((0, 0, 255))
    specularCoefficient = _visual(None)
    stateSelect = Parameter("prefer", choices=STATE_SELECT,
                            description="Priority to use joint coordinates (s_x, s_y, phi, "
                                        "v_x, v_y, w) as states")
    a_x = Variable(0.0, unit="m/s2", description="Second derivative of s_x")
    a_y = Variable(0.0, unit="m/s2", description="Second derivative of s_y")
    wd = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi")

    def build(self):
        super().build()
        n, nx = unit_axis(self, "n"), axis_value(self, "n_x")
        if np.linalg.norm(np.cross(n, nx)) <= 1e-12:
            raise ParameterError(self, "n_x", "must not be parallel to n", nx)
        self.prismatic_x = Prismatic(n=tuple(np.cross(np.cross(n, nx), n)),
                                     stateSelect="never", animation=False)
        self.prismatic_y = Prismatic(n=tuple(np.cross(n, nx)), stateSelect="never",
                                     animation=False)
        self.revolute = Revolute(n=tuple(n), stateSelect="never", animation=False)
        _joint_coordinates(
            self, ("s_x", "m", "Relative distance along first prismatic joint starting at "
                               "frame_a"),
            ("s_y", "m", "Relative distance along second prismatic joint starting at first "
                         "prismatic joint"),
            _PHI, ("v_x", "m/s", "First derivative of s_x"),
            ("v_y", "m/s", "First derivative of s_y"),
            ("w", "rad/s", "First derivative of angle phi"))
        connect(self.frame_a, self.prismatic_x.frame_a)
        connect(self.prismatic_x.frame_b, self.prismatic_y.frame_a)
        connect(self.prismatic_y.frame_b, self.revolute.frame_a)
        connect(self.revolute.frame_b, self.frame_b)

    def equations(self):
        return super().equations() + [
            self.s_x == self.prismatic_x.s, self.s_y == self.prismatic_y.s,
            self.phi == self.revolute.phi,
            self.v_x == der(self.s_x), self.v_y == der(self.s_y), self.w == der(self.phi),
            self.a_x == der(self.v_x), self.a_y == der(self.v_y), self.wd == der(self.w)]


def _declare_residue(joint):
    """constraintResidue [1], the residue of the rod-length constraint (a modifier may bind
    it; then _rod_constraint states no equation of its own)."""
    joint._residue_given = "constraintResidue" in joint._modifiers
    joint.constraintResidue = Variable(unit="1", description="Constraint equation of joint in "
                                                             "residue form")


def _rod_constraint(joint):
    """constraintResidue = rRod_0*rRod_0 - rodLength^2 (unless bound by a modifier) and,
    with computeRodLength, der(rodLength) = 0."""
    L = joint.rodLength
    eqs = []
    if not joint._residue_given:
        eqs.append(joint.constraintResidue == ca.dot(joint.rRod_0, joint.rRod_0) - L * L)
    if joint.computeRodLength:
        eqs.append(der(L) == 0)
    return eqs


def _rod_length(component, default):
    """rodLength: a Real parameter, or (computeRodLength) a constant unknown of the
    initialisation (der(rodLength) = 0) whose start value is the given guess."""
    if not component.computeRodLength:
        return None
    guess = component._modifiers.pop("rodLength", default)
    return Variable(guess, unit="m", state_select="never",
                    description="Distance between the origins of frame_a and frame_b "
                                "(computed during initialization)")


class SphericalSpherical(PartialTwoFrames):
    """Spherical - spherical joint aggregation: a rod of length rodLength [m] between two
    spherical joints, optional point mass m [kg] in the middle (1 constraint, no potential
    states).

    rRod_0 = frame_b.r_0 - frame_a.r_0;  rRod_a = resolve2(frame_a.R, rRod_0);
    eRod_a = rRod_a/rodLength;  constraintResidue = rRod_0*rRod_0 - rodLength^2 = 0;
    frame_a.t = frame_b.t = 0. m = 0: frame_a.f = f_rod*eRod_a,
    frame_b.f = -resolveRelative(frame_a.f, frame_a.R, frame_b.R). m > 0 (structural):
    r_CM_0 = frame_a.r_0 + rRod_0/2, v_CM_0 = der(r_CM_0),
    f_CM_a = m*resolve2(frame_a.R, der(v_CM_0) - gravity(r_CM_0)), f_CM_e = (f_CM_a*eRod_a)*eRod_a,
    frame_a.f = (f_CM_a - f_CM_e)/2 + f_rod*eRod_a, f_b_a1 = (f_CM_a + f_CM_e)/2,
    frame_b.f = resolveRelative(f_b_a1 - f_rod*eRod_a, frame_a.R, frame_b.R).
    f_rod [N]: rod force (positive on frame_a when directed from frame_a to frame_b).
    """
    animation = Parameter(True, description="= true, if animation shall be enabled")
    showMass = Parameter(True, description="= true, if mass shall be shown")
    computeRodLength = Parameter(False, description="= true, if rodLength shall be computed "
                                                    "during initialization")
    m = Parameter(0.0, structural=True, description="Mass of rod (= point mass located in "
                                                    "middle of rod) [kg]")
    sphereDiameter = _visual(None)
    sphereColor = _visual((255, 0, 0))
    rodDiameter = _visual(None)
    rodColor = _visual((155, 155, 155))
    massDiameter = _visual(None)
    massColor = _visual((0, 128, 255))
    specularCoefficient = _visual(None)
    kinematicConstraint = Parameter(True, description="= false, if no constraint shall be "
                                                      "defined, due to analytically solving a "
                                                      "kinematic loop")
    checkTotalPower = Parameter(False, description="= true, if total power flowing into this "
                                                   "component shall be determined (must be "
                                                   "zero)")
    f_rod = Variable(unit="N", description="Constraint force in direction of the rod "
                                           "(positive on frame_a, when directed from frame_a "
                                           "to frame_b)")
    eRod_a = Variable(shape=3, unit="1", description="Unit vector in direction from frame_a to "
                                                     "frame_b, resolved in frame_a")
    r_CM_0 = Variable(shape=3, unit="m", description="Dummy if m==0, or position vector from "
                                                     "world frame to mid-point of rod")
    v_CM_0 = Variable(shape=3, unit="m/s", description="First derivative of r_CM_0")
    f_CM_a = Variable(shape=3, unit="N", description="Dummy if m==0, or inertial force acting "
                                                     "at mid-point of rod, resolved in frame_a")
    f_CM_e = Variable(shape=3, unit="N", description="Dummy if m==0, or projection of f_CM_a "
                                                     "onto eRod_a, resolved in frame_a")
    f_b_a1 = Variable(shape=3, unit="N", description="Force acting at frame_b, but without "
                                                     "force in rod, resolved in frame_a")
    totalPower = Variable(unit="W", description="Total power flowing into this element, if "
                                                "checkTotalPower=true (otherwise dummy)")

    def build(self):
        super().build()
        var = _rod_length(self, 1.0)
        if var is None:
            self.rodLength = Parameter(1.0, unit="m", min=EPS,
                                       description="Distance between the origins of frame_a "
                                                   "and frame_b")
        else:
            self.rodLength = var
        self.rRod_0 = Variable(shape=3, unit="m", description="Position vector from frame_a to "
                                                              "frame_b resolved in world "
                                                              "frame")
        self.rRod_a = Variable(shape=3, unit="m", description="Position vector from frame_a to "
                                                              "frame_b resolved in frame_a")
        _declare_residue(self)

    def validate(self, value):
        if self.m < 0:
            raise ParameterError(self, "m", "must be >= 0", self.m)
        if not self.computeRodLength and value("rodLength") <= EPS:
            raise ParameterError(self, "rodLength", "the rod length must be positive",
                                 value("rodLength"))

    def equations(self):
        fa, fb, L = self.frame_a, self.frame_b, self.rodLength
        world = self.world
        eqs = [self.rRod_0 == fb.r_0 - fa.r_0,
               self.rRod_a == frames.resolve2(fa.R, self.rRod_0),
               self.eRod_a == self.rRod_a / L,
               self.constraintResidue == 0,
               fa.t == 0, fb.t == 0] + _rod_constraint(self)
        if self.m > 0:
            m = self.m
            eqs += [self.r_CM_0 == fa.r_0 + self.rRod_0 / 2,
                    self.v_CM_0 == der(self.r_CM_0),
                    self.f_CM_a == m * frames.resolve2(fa.R, der(self.v_CM_0) -
                                                       world.gravityAcceleration(self.r_CM_0)),
                    self.f_CM_e == ca.dot(self.f_CM_a, self.eRod_a) * self.eRod_a,
                    fa.f == (self.f_CM_a - self.f_CM_e) / 2 + self.f_rod * self.eRod_a,
                    self.f_b_a1 == (self.f_CM_a + self.f_CM_e) / 2,
                    fb.f == frames.resolveRelative(self.f_b_a1 - self.f_rod * self.eRod_a,
                                                   fa.R, fb.R)]
        else:
            eqs += [self.r_CM_0 == 0, self.v_CM_0 == 0, self.f_CM_a == 0, self.f_CM_e == 0,
                    self.f_b_a1 == 0,
                    fa.f == self.f_rod * self.eRod_a,
                    fb.f == -frames.resolveRelative(fa.f, fa.R, fb.R)]
        if self.checkTotalPower:
            eqs.append(self.totalPower == ca.dot(fa.f, frames.resolve2(fa.R, der(fa.r_0))) +
                       ca.dot(fb.f, frames.resolve2(fb.R, der(fb.r_0))) +
                       (-self.m) * ca.dot(der(self.v_CM_0) -
                                          world.gravityAcceleration(self.r_CM_0), self.v_CM_0))
        else:
            eqs.append(self.totalPower == 0)
        return super().equations() + eqs


class UniversalSpherical(PartialTwoFrames):
    """Universal - spherical joint aggregation (1 constraint, no potential states).

    A rod from the universal joint at frame_a (axis 1 n1_a in frame_a, axis 2 orthogonal to
    axis 1 and to the rod) to the spherical joint at frame_b; frame_ia is fixed on the rod at
    the origin of frame_a (parallel to frame_a when the universal angles are zero).
    rRod_0 = frame_b.r_0 - frame_a.r_0, rRod_a = resolve2(frame_a.R, rRod_0),
    constraintResidue = rRod_0*rRod_0 - rodLength^2 = 0 (rodLength = |rRod_ia| [m]);
    eRod_a = rRod_a/rodLength, n2_a = cross(n1_a, eRod_a), e2_a = n2_a/|n2_a|,
    e3_a = cross(eRod_a, e2_a); frame_ia.R = absoluteRotation(frame_a.R, R_rel_ia) with the
    rotation from frame_a to frame_ia given by [eRod_ia, e2_ia, e3_ia]*[eRod_a, e2_a, e3_a]'
    and its angular velocity from der(rRod_0) (MSL's efficient form). Force balance:
    f_b_a1 = -e2_a*(n1_a*t_ia_a)/(rodLength*(n1_a*e3_a)) + e3_a*(e2_a*t_ia_a)/rodLength,
    f_b_a = -f_rod*eRod_a + f_b_a1, frame_b.f = resolveRelative(f_b_a, frame_a.R, frame_b.R),
    frame_b.t = 0, 0 = frame_a.f + f_b_a + f_ia_a, 0 = frame_a.t + t_ia_a + cross(rRod_a, f_b_a).
    """
    frame_ia = Frame_a()
    animation = Parameter(True, description="= true, if animation shall be enabled")
    showUniversalAxes = Parameter(True, description="= true, if universal joint shall be "
                                                    "visualized with two cylinders")
    computeRodLength = Parameter(False, description="= true, if distance between frame_a and "
                                                    "frame_b shall be computed during "
                                                    "initialization")
    n1_a = AxisParameter((0.0, 0.0, 1.0),
                         description="Axis 1 of universal joint resolved in frame_a (axis 2 "
                                     "is orthogonal to axis 1 and to rod)")
    rRod_ia = Parameter([1.0, 0.0, 0.0], unit="m",
                        description="Vector from origin of frame_a to origin of frame_b, "
                                    "resolved in frame_ia")
    sphereDiameter = _visual(None)
    sphereColor = _visual((255, 0, 0))
    rodShapeType = Parameter("cylinder", description="Shape type of rod")
    rodWidth = _visual(None)
    rodHeight = _visual(None)
    rodExtra = _visual(0.0)
    rodColor = _visual((155, 155, 155))
    cylinderLength = _visual(None)
    cylinderDiameter = _visual(None)
    cylinderColor = _visual((255, 0, 0))
    specularCoefficient = _visual(None)
    kinematicConstraint = SphericalSpherical.kinematicConstraint
    checkTotalPower = Parameter(False, description="= true, if total power flowing into this "
                                                   "component shall be determined")
    f_rod = Variable(unit="N", description="Constraint force in direction of the rod "
                                           "(positive, if rod is pressed)")
    totalPower = Variable(unit="W", description="Total power flowing into this element, if "
                                                "checkTotalPower=true (otherwise dummy)")
    f_b_a1 = Variable(shape=3, unit="N", description="frame_b.f without f_rod part, resolved "
                                                     "in frame_a")
    f_b_a = Variable(shape=3, unit="N", description="frame_b.f resolved in frame_a")
    f_ia_a = Variable(shape=3, unit="N", description="frame_ia.f resolved in frame_a")
    t_ia_a = Variable(shape=3, unit="N.m", description="frame_ia.t resolved in frame_a")
    der_rRod_a_L = Variable(shape=3, unit="1/s", description="= der(rRod_a)/rodLength")
    w_rel_ia1 = Variable(shape=3, unit="rad/s")

    def build(self):
        super().build()
        self._n1 = ca.DM(unit_axis(self, "n1_a") * np.linalg.norm(axis_value(self, "n1_a")))
        var = _rod_length(self, ca.norm_2(self.rRod_ia))
        self.rodLength = var if var is not None else Parameter(
            ca.norm_2(self.rRod_ia), unit="m", description="Length of rod (distance between "
                                                           "origin of frame_a and origin of "
                                                           "frame_b)")
        self.eRod_ia = Parameter(self.rRod_ia / ca.norm_2(self.rRod_ia), unit="1",
                                 description="Unit vector from origin of frame_a to origin of "
                                             "frame_b, resolved in frame_ia")
        self.e2_ia = Parameter(frames.normalize(ca.cross(self._n1, self.eRod_ia)), unit="1",
                               description="Unit vector in direction of axis 2 of universal "
                                           "joint, resolved in frame_ia")
        self.e3_ia = Parameter(ca.cross(self.eRod_ia, self.e2_ia), unit="1",
                               description="Unit vector perpendicular to eRod_ia and e2_ia, "
                                           "resolved in frame_ia")
        # start values (guesses) of the rod geometry at the configuration with frame_ia
        # parallel to frame_a, from the given rRod_ia (the compiler chooses the states and
        # starts Newton there)
        rod = _given(self, "rRod_ia")
        rod = np.array([1.0, 0.0, 0.0]) if rod is None or not np.linalg.norm(rod) else rod
        e_rod = rod / np.linalg.norm(rod)
        n2 = np.cross(axis_value(self, "n1_a"), e_rod)
        n2n = float(np.linalg.norm(n2)) or 1.0
        e2 = n2 / n2n
        self.eRod_a = Variable(e_rod, shape=3, unit="1",
                               description="Unit vector in direction of rRod_a, resolved in "
                                           "frame_a (needed for analytic loop handling)")
        self.n2_a = Variable(n2, shape=3, unit="1",
                             description="Vector in direction of axis 2 of the universal "
                                         "joint (e2_ia), resolved in frame_a")
        self.length2_n2_a = Variable(n2n ** 2, unit="1",
                                     description="Square of length of vector n2_a")
        self.length_n2_a = Variable(n2n, unit="1", description="Length of vector n2_a")
        self.e2_a = Variable(e2, shape=3, unit="1",
                             description="Unit vector in direction of axis 2 of the universal "
                                         "joint (e2_ia), resolved in frame_a")
        self.e3_a = Variable(np.cross(e_rod, e2), shape=3, unit="1",
                             description="Unit vector perpendicular to eRod_ia and e2_a, "
                                         "resolved in frame_a")
        self.rRod_0 = Variable(self.rRod_ia, shape=3, unit="m",
                               description="Position vector from origin of frame_a to origin "
                                           "of frame_b resolved in world frame")
        self.rRod_a = Variable(self.rRod_ia, shape=3, unit="m",
                               description="Position vector from origin of frame_a to origin "
                                           "of frame_b resolved in frame_a")
        _declare_residue(self)
        branch(self.frame_a.R, self.frame_ia.R)

    def validate(self, value):
        if _vec_norm(value("rRod_ia")) <= 1e-15:
            raise ParameterError(self, "rRod_ia", "the rod vector must not be the zero vector",
                                 value("rRod_ia"))
        if _vec_norm(np.cross(self.n1_a, value("rRod_ia"))) <= 1e-10:
            raise ParameterError(self, "n1_a", "axis 1 of the universal joint must not be "
                                               "parallel to rRod_ia (singular configuration)",
                                 value("n1_a"))

    def equations(self):
        fa, fb, fia, L = self.frame_a, self.frame_b, self.frame_ia, self.rodLength
        n1 = self._n1
        eRod, e2, e3 = self.eRod_a, self.e2_a, self.e3_a
        T_ia1 = ca.horzcat(eRod, e2, e3).T
        R_rel_ia1 = frames.from_T(T_ia1, self.w_rel_ia1)
        R_rel_ia2 = frames.from_T(ca.horzcat(self.eRod_ia, self.e2_ia, self.e3_ia), ca.SX.zeros(3))
        R_rel_ia = frames.absoluteRotation(R_rel_ia1, R_rel_ia2)
        eqs = [self.rRod_0 == fb.r_0 - fa.r_0,
               self.rRod_a == frames.resolve2(fa.R, self.rRod_0),
               self.constraintResidue == 0,
               eRod == self.rRod_a / L,
               self.n2_a == ca.cross(n1, eRod),
               self.length2_n2_a == ca.dot(self.n2_a, self.n2_a),
               Assert(noEvent(self.length2_n2_a > 1e-10),
                      f"UniversalSpherical '{self.full_name()}' is in the singular "
                      f"configuration of the universal joint (axis 1 n1_a parallel to the "
                      f"rod)"),
               self.length_n2_a == ca.sqrt(self.length2_n2_a),
               e2 == self.n2_a / self.length_n2_a,
               e3 == ca.cross(eRod, e2),
               self.der_rRod_a_L == (frames.resolve2(fa.R, der(self.rRod_0)) -
                                     ca.cross(fa.R.w, self.rRod_a)) / L,
               self.w_rel_ia1 == ca.vertcat(
                   ca.dot(e3, ca.cross(n1, self.der_rRod_a_L)) / self.length_n2_a,
                   -ca.dot(e3, self.der_rRod_a_L), ca.dot(e2, self.der_rRod_a_L)),
               fia.r_0 == fa.r_0,
               frame_equations(fia, frames.absoluteRotation(fa.R, R_rel_ia)),
               self.f_ia_a == frames.resolve1(R_rel_ia, fia.f),
               self.t_ia_a == frames.resolve1(R_rel_ia, fia.t),
               self.f_b_a1 == -e2 * (ca.dot(n1, self.t_ia_a) / (L * ca.dot(n1, e3))) +
               e3 * (ca.dot(e2, self.t_ia_a) / L),
               self.f_b_a == -self.f_rod * eRod + self.f_b_a1,
               fb.f == frames.resolveRelative(self.f_b_a, fa.R, fb.R),
               fb.t == 0,
               0 == fa.f + self.f_b_a + self.f_ia_a,
               0 == fa.t + self.t_ia_a + ca.cross(self.rRod_a, self.f_b_a)]
        eqs += _rod_constraint(self)
        if self.checkTotalPower:
            eqs.append(self.totalPower ==
                       ca.dot(fa.f, frames.resolve2(fa.R, der(fa.r_0))) +
                       ca.dot(fb.f, frames.resolve2(fb.R, der(fb.r_0))) +
                       ca.dot(fia.f, frames.resolve2(fia.R, der(fia.r_0))) +
                       ca.dot(fa.t, fa.R.w) + ca.dot(fb.t, fb.R.w) + ca.dot(fia.t, fia.R.w))
        else:
            eqs.append(self.totalPower == 0)
        if not rooted(fa.R):
            raise ModelError(f"UniversalSpherical '{self.full_name()}': frame_ia must be on the "
                             f"far side of the connection graph (frame_a closer to the root)")
        return super().equations() + eqs


class RevolutePlanarLoopConstraint(PartialTwoFrames):
    """Revolute joint as the cut joint of a planar loop: two position constraints, no
    orientation relation, no states.

    e = n/|n|; ex_a, ey_a: unit vectors orthogonal to e (fixed in frame_a);
    R_rel = relativeRotation(frame_a.R, frame_b.R);
    r_rel_a = resolve2(frame_a.R, frame_b.r_0 - frame_a.r_0);  0 = ex_a*r_rel_a;
    0 = ey_a*r_rel_a;  frame_a.t = frame_b.t = 0;  frame_a.f = [ex_a, ey_a]*f_c;
    frame_b.f = -resolve2(R_rel, frame_a.f) (f_c[2] [N]: constraint forces; the force along
    the axis and the torques, undetermined in a planar loop, are set to zero).
    """
    animation = Parameter(True, description="= true, if animation shall be enabled")
    n = AxisParameter((0.0, 0.0, 1.0),
                      description="Axis of rotation resolved in frame_a (= same as in frame_b)")
    cylinderLength = _visual(None)
    cylinderDiameter = _visual(None)
    cylinderColor = _visual((255, 0, 0))
    specularCoefficient = _visual(None)
    ey_b = Variable(shape=3, unit="1", description="ey_a, resolved in frame_b")
    ex_b = Variable(shape=3, unit="1", description="ex_a, resolved in frame_b")
    r_rel_a = Variable(shape=3, unit="m", description="Position vector from origin of frame_a "
                                                      "to origin of frame_b, resolved in "
                                                      "frame_a")
    f_c = Variable(shape=2, unit="N", description="Dummy or constraint forces in direction of "
                                                  "ex_a, ey_a")

    def build(self):
        super().build()
        # constant unit vectors (MSL's protected parameters e, nnx_a, ey_a, ex_a)
        e = unit_axis(self, "n")
        nnx = np.array([0.0, 1.0, 0.0]) if abs(e[0]) > 0.1 else (
            np.array([0.0, 0.0, 1.0]) if abs(e[1]) > 0.1 else np.array([1.0, 0.0, 0.0]))
        ey = np.cross(e, nnx)
        ey = ey / np.linalg.norm(ey)
        self.e, self.nnx_a = ca.DM(e), ca.DM(nnx)
        self.ey_a, self.ex_a = ca.DM(ey), ca.DM(np.cross(ey, e))

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        assert_connected(self, fa, fb)
        R_rel = frames.relativeRotation(fa.R, fb.R)
        ex, ey = self.ex_a, self.ey_a
        return super().equations() + [
            self.r_rel_a == frames.resolve2(fa.R, fb.r_0 - fa.r_0),
            0 == ca.dot(ex, self.r_rel_a),
            0 == ca.dot(ey, self.r_rel_a),
            fa.t == 0, fb.t == 0,
            fa.f == ca.mtimes(ca.horzcat(ex, ey), self.f_c),
            fb.f == -frames.resolve2(R_rel, fa.f),
            self.ex_b == frames.resolve2(R_rel, ex),
            self.ey_b == frames.resolve2(R_rel, ey),
            Assert(noEvent(ca.logic_and(ca.logic_and(
                ca.le(ca.fabs(ca.dot(self.e, self.r_rel_a)), 1e-10),
                ca.le(ca.fabs(ca.dot(self.e, self.ex_b)), 1e-10)),
                ca.le(ca.fabs(ca.dot(self.e, self.ey_b)), 1e-10))),
                f"RevolutePlanarLoopConstraint '{self.full_name()}' is not part of a planar "
                f"loop whose motion is orthogonal to its axis n; use Joints.Revolute or "
                f"correct the axes of the loop")]


__all__ = ["Revolute", "Prismatic", "Spherical", "Universal", "Cylindrical", "Planar",
           "FreeMotion", "SphericalSpherical", "UniversalSpherical",
           "RevolutePlanarLoopConstraint"]
