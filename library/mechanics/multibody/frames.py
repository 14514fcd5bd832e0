"""Modelica.Mechanics.MultiBody.Frames: orientation objects and the functions on them.

An orientation object R describes the rotation of a frame 1 into a frame 2:

- ``R.T`` [3x3, 1]: transformation matrix, a vector resolved in frame 1 is resolved in frame 2
  by ``v2 = R.T*v1``;
- ``R.w`` [3, rad/s]: angular velocity of frame 2 with respect to frame 1, resolved in frame 2,
  ``skew(R.w) = R.T*der(transpose(R.T))``.

Two kinds of objects have ``.T`` and ``.w``: the record :class:`Orientation` (variables of a
connector, e.g. ``frame_a.R``) and :class:`OrientationValue` (an expression, what the
functions below return). Every function accepts both and returns CasADi SX expressions or an
:class:`OrientationValue`; none of them declares variables or generates events (comparisons
inside them are literal, as in a Modelica function).

:class:`Orientation` is over-determined (Modelica's ``equalityConstraint``): T has 9 entries
but only 3 degrees of freedom. A connection that closes a kinematic loop does not equate the
two records; it states the 3 residues of :func:`equalityConstraint` (small rotation angles
of frame 2 relative to frame 1, computed with atan2 so that the mirrored solution is
excluded).

Sub-namespaces as in MSL: :class:`TransformationMatrices` (functions on T only) and
:class:`Quaternions` (Q = {p1, p2, p3, p0}, p0 the real part).
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from acausal import Record, Variable

SX = ca.SX

__all__ = ["Orientation", "OrientationValue", "orientation", "equalityConstraint",
           "nullRotation", "absoluteRotation", "relativeRotation", "inverseRotation",
           "planarRotation", "planarRotationAngle", "axisRotation", "axesRotations",
           "axesRotationsAngles", "axis", "resolve1", "resolve2", "resolveRelative",
           "resolveDyade1", "resolveDyade2", "angularVelocity1", "angularVelocity2",
           "from_nxy", "from_nxz", "from_T", "from_T_inv", "to_T", "to_Q", "from_Q", "skew",
           "outerProduct", "normalize", "length", "TransformationMatrices", "Quaternions"]


# --- small vector helpers ---------------------------------------------------------------------
def _v(x) -> SX:
    """x as an SX column vector (lists, numpy arrays and DM accepted)."""
    if isinstance(x, SX):
        return x if x.shape[1] == 1 or x.shape[0] != 1 else x.T
    if isinstance(x, ca.DM):
        return SX(x) if x.shape[1] == 1 or x.shape[0] != 1 else SX(x).T
    if isinstance(x, (list, tuple)) and any(isinstance(e, SX) for e in x):
        return ca.vertcat(*[SX(e) for e in x])
    return SX(np.asarray(x, dtype=float).reshape(-1, 1))


def _m(x) -> SX:
    if isinstance(x, SX):
        return x
    if isinstance(x, (list, tuple)) and any(isinstance(e, SX) for e in np.ravel(
            np.asarray(x, dtype=object))):
        rows = [ca.horzcat(*[SX(e) for e in row]) for row in x]
        return ca.vertcat(*rows)
    return SX(ca.DM(np.asarray(x, dtype=float)))


def skew(v) -> SX:
    """Skew-symmetric matrix of v: skew(v)*x = cross(v, x)."""
    v = _v(v)
    return ca.vertcat(ca.horzcat(0, -v[2], v[1]),
                      ca.horzcat(v[2], 0, -v[0]),
                      ca.horzcat(-v[1], v[0], 0))


def outerProduct(a, b) -> SX:
    """a*transpose(b) (3x3)."""
    return ca.mtimes(_v(a), _v(b).T)


def length(v) -> SX:
    """Euclidean length of v (Modelica.Math.Vectors.length)."""
    v = _v(v)
    return ca.sqrt(ca.dot(v, v))


def normalize(v, eps: float = 100 * 2.2204460492503131e-16) -> SX:
    """Modelica.Math.Vectors.normalize: v/|v|, smoothly blended to v/eps for |v| < eps."""
    v = _v(v)
    n = length(v)
    return ca.if_else(ca.ge(n, eps), v / ca.fmax(n, eps), v / eps)


def _axis_vector(i: int) -> SX:
    e = np.zeros(3)
    e[int(i) - 1] = 1.0
    return SX(e.reshape(3, 1))


def axis(i: int) -> SX:
    """Unit vector along axis i (1, 2 or 3)."""
    if int(i) not in (1, 2, 3):
        raise ValueError(f"axis must be 1, 2 or 3, got {i}")
    return _axis_vector(i)


# --- orientation objects ----------------------------------------------------------------------
class Orientation(Record):
    """Frames.Orientation: rotation of the world frame into a local frame (over-determined).

    T[3,3] [1]: transformation matrix from world frame to local frame; w[3] [rad/s]:
    absolute angular velocity of the local frame, resolved in the local frame. A connection
    on the spanning tree equates T and w; a connection that closes a loop states the three
    residues of :func:`equalityConstraint` instead.
    """
    overdetermined = True
    T = Variable(np.eye(3), shape=(3, 3), unit="1",
                 description="Transformation matrix from world frame to local frame")
    w = Variable(np.zeros(3), shape=3, unit="rad/s",
                 description="Absolute angular velocity of local frame, resolved in local "
                             "frame")

    @staticmethod
    def equality_constraint(a, b):
        return equalityConstraint(a, b)


@dataclass(frozen=True)
class OrientationValue:
    """An orientation object as expressions: T (3x3 SX) and w (3x1 SX)."""
    T: SX
    w: SX

    def __iter__(self):
        yield self.T
        yield self.w


def orientation(T, w=None) -> OrientationValue:
    """Orientation(T=T, w=w) (w defaults to zeros)."""
    return OrientationValue(_m(T), SX.zeros(3, 1) if w is None else _v(w))


def _T(R) -> SX:
    return R.T if isinstance(R.T, SX) else _m(R.T)


def _w(R) -> SX:
    return R.w if isinstance(R.w, SX) else _v(R.w)


def equalityConstraint(R1, R2) -> SX:
    """Residue[3] that is zero when R1 and R2 describe the same orientation.

    The three small rotation angles about the x-, y- and z-axes of frame 1 that rotate frame 1
    into frame 2; atan2 makes the residue non-zero for the mirrored (180 degree) solution.
    """
    T1, T2 = _T(R1), _T(R2)
    r1, r2, r3 = T1[0, :].T, T1[1, :].T, T1[2, :].T
    s1, s2, s3 = T2[0, :].T, T2[1, :].T, T2[2, :].T
    c = ca.cross(r1, r2)
    return ca.vertcat(ca.atan2(ca.dot(c, s2), ca.dot(r1, s1)),
                      ca.atan2(-ca.dot(c, s1), ca.dot(r2, s2)),
                      ca.atan2(ca.dot(r2, s1), ca.dot(r3, s3)))


def nullRotation() -> OrientationValue:
    """Orientation object that does not rotate: T = identity, w = 0."""
    return OrientationValue(SX.eye(3), SX.zeros(3, 1))


def resolve1(R, v2) -> SX:
    """Vector v2 resolved in frame 2 -> resolved in frame 1: transpose(R.T)*v2."""
    return ca.mtimes(_T(R).T, _v(v2))


def resolve2(R, v1) -> SX:
    """Vector v1 resolved in frame 1 -> resolved in frame 2: R.T*v1."""
    return ca.mtimes(_T(R), _v(v1))


def resolveRelative(v1, R1, R2) -> SX:
    """v1 resolved in frame 1 -> frame 2, given the absolute orientations R1 and R2."""
    return resolve2(R2, resolve1(R1, v1))


def resolveDyade1(R, D2) -> SX:
    """Second-order tensor from frame 2 to frame 1: transpose(R.T)*D2*R.T."""
    T = _T(R)
    return ca.mtimes(ca.mtimes(T.T, _m(D2)), T)


def resolveDyade2(R, D1) -> SX:
    """Second-order tensor from frame 1 to frame 2: R.T*D1*transpose(R.T)."""
    T = _T(R)
    return ca.mtimes(ca.mtimes(T, _m(D1)), T.T)


def angularVelocity1(R) -> SX:
    """Angular velocity of frame 2 relative to frame 1, resolved in frame 1."""
    return resolve1(R, _w(R))


def angularVelocity2(R) -> SX:
    """Angular velocity of frame 2 relative to frame 1, resolved in frame 2 (= R.w)."""
    return _w(R)


def absoluteRotation(R1, R_rel) -> OrientationValue:
    """R2 from R1 (frame 0 -> 1) and R_rel (frame 1 -> 2):
    T2 = T_rel*T1, w2 = resolve2(R_rel, w1) + w_rel."""
    return OrientationValue(ca.mtimes(_T(R_rel), _T(R1)),
                            resolve2(R_rel, _w(R1)) + _w(R_rel))


def relativeRotation(R1, R2) -> OrientationValue:
    """R_rel (frame 1 -> 2) from R1 (0 -> 1) and R2 (0 -> 2):
    T_rel = T2*transpose(T1), w_rel = w2 - resolve2(R2, resolve1(R1, w1))."""
    return OrientationValue(ca.mtimes(_T(R2), _T(R1).T),
                            _w(R2) - resolve2(R2, resolve1(R1, _w(R1))))


def inverseRotation(R) -> OrientationValue:
    """R_inv (frame 2 -> 1): T_inv = transpose(T), w_inv = -resolve1(R, w)."""
    return OrientationValue(_T(R).T, -resolve1(R, _w(R)))


def planarRotation(e, angle, der_angle) -> OrientationValue:
    """Rotation by `angle` [rad] about the unit axis e (|e| = 1), der_angle = der(angle):
    T = e*e' + (I - e*e')*cos(angle) - skew(e)*sin(angle), w = e*der_angle."""
    e = _v(e)
    return OrientationValue(TransformationMatrices.planarRotation(e, angle),
                            e * der_angle)


def planarRotationAngle(e, v1, v2) -> SX:
    """Angle [rad, -pi..pi] of a planar rotation about e that maps v1 (frame 1) to v2
    (frame 2): atan2(-cross(e, v1)*v2, v1*v2 - (e*v1)*(e*v2)); v1 not parallel to e."""
    e, v1, v2 = _v(e), _v(v1), _v(v2)
    return ca.atan2(-ca.dot(ca.cross(e, v1), v2), ca.dot(v1, v2) - ca.dot(e, v1) * ca.dot(e, v2))


def axisRotation(axis_: int, angle, der_angle) -> OrientationValue:
    """Rotation by `angle` about frame axis `axis_` (1, 2 or 3); w = axis*der_angle."""
    return OrientationValue(TransformationMatrices.axisRotation(axis_, angle),
                            axis(axis_) * der_angle)


def axesRotations(sequence, angles, der_angles) -> OrientationValue:
    """Rotation about the axes sequence[1], sequence[2], sequence[3] (each about the rotated
    frame) by angles[1..3] [rad], der_angles = der(angles):
    T = T3*T2*T1, w = e3*da3 + T3*(e2*da2) + T3*T2*(e1*da1)."""
    seq = [int(s) for s in sequence]
    a, da = _v(angles), _v(der_angles)
    T1 = TransformationMatrices.axisRotation(seq[0], a[0])
    T2 = TransformationMatrices.axisRotation(seq[1], a[1])
    T3 = TransformationMatrices.axisRotation(seq[2], a[2])
    T32 = ca.mtimes(T3, T2)
    w = axis(seq[2]) * da[2] + ca.mtimes(T3, axis(seq[1]) * da[1]) + \
        ca.mtimes(T32, axis(seq[0]) * da[0])
    return OrientationValue(ca.mtimes(T32, T1), w)


def axesRotationsAngles(R, sequence=(1, 2, 3), guessAngle1=0.0) -> SX:
    """The 3 angles [rad, -pi < angle <= pi] with R.T = axesRotations(sequence, angles).T.

    Of the two solutions, the one whose angles[1] is closer to guessAngle1 is returned; in
    the singular configuration (axes 1 and 3 aligned) angles[1] = guessAngle1.
    """
    seq = [int(s) for s in sequence]
    if seq[0] == seq[1] or seq[1] == seq[2]:
        raise ValueError(f"rotation sequence {seq} is not valid (consecutive axes equal)")
    T = _T(R)
    e1_1, e2_1a, e3_2 = axis(seq[0]), axis(seq[1]), axis(seq[2])
    e3_1 = T[seq[2] - 1, :].T
    A = ca.dot(e2_1a, e3_1)
    B = ca.dot(ca.cross(e1_1, e2_1a), e3_1)
    a1a = ca.atan2(A, -B)
    a1b = ca.atan2(-A, B)
    g = SX(guessAngle1)
    a1 = ca.if_else(ca.le(ca.fabs(a1a - g), ca.fabs(a1b - g)), a1a, a1b)
    a1 = ca.if_else(ca.logic_and(ca.le(ca.fabs(A), 1e-12), ca.le(ca.fabs(B), 1e-12)), g, a1)
    T_1a = TransformationMatrices.planarRotation(e1_1, a1)
    a2 = planarRotationAngle(e2_1a, ca.mtimes(T_1a, e3_1), e3_2)
    a3 = planarRotationAngle(e3_2, e2_1a, ca.mtimes(T, ca.mtimes(T_1a.T, e2_1a)))
    return ca.vertcat(a1, a2, a3)


def from_nxy(n_x, n_y) -> OrientationValue:
    """Fixed orientation whose x-axis is along n_x and whose y-axis is in the plane of n_x
    and n_y (both resolved in frame 1); w = 0."""
    return OrientationValue(TransformationMatrices.from_nxy(n_x, n_y), SX.zeros(3, 1))


def from_nxz(n_x, n_z) -> OrientationValue:
    """Fixed orientation whose x-axis is along n_x and whose z-axis is in the plane of n_x
    and n_z; w = 0."""
    return OrientationValue(TransformationMatrices.from_nxz(n_x, n_z), SX.zeros(3, 1))


def from_T(T, w) -> OrientationValue:
    """Orientation(T=T, w=w)."""
    return OrientationValue(_m(T), _v(w))


def from_T_inv(T_inv, w) -> OrientationValue:
    """Orientation(T=transpose(T_inv), w=w)."""
    return OrientationValue(_m(T_inv).T, _v(w))


def to_T(R) -> SX:
    """The transformation matrix R.T."""
    return _T(R)


def from_Q(Q, w) -> OrientationValue:
    """Orientation object from a quaternion Q = {p1, p2, p3, p0} (|Q| = 1) and w [rad/s]."""
    return OrientationValue(Quaternions.to_T(Q), _v(w))


def to_Q(R, Q_guess=None) -> SX:
    """Quaternion of R (of the two solutions Q and -Q the one closer to Q_guess)."""
    return Quaternions.from_T(_T(R), Q_guess)


# --- namespaces of MSL's sub-packages ---------------------------------------------------------
class TransformationMatrices:
    """Frames.TransformationMatrices: the same functions on T (3x3) only."""

    @staticmethod
    def nullRotation() -> SX:
        return SX.eye(3)

    @staticmethod
    def planarRotation(e, angle) -> SX:
        e = _v(e)
        ee = ca.mtimes(e, e.T)
        return ee + (SX.eye(3) - ee) * ca.cos(angle) - skew(e) * ca.sin(angle)

    @staticmethod
    def axisRotation(axis_: int, angle) -> SX:
        c, s = ca.cos(angle), ca.sin(angle)
        i = int(axis_)
        if i == 1:
            rows = [[1, 0, 0], [0, c, s], [0, -s, c]]
        elif i == 2:
            rows = [[c, 0, -s], [0, 1, 0], [s, 0, c]]
        elif i == 3:
            rows = [[c, s, 0], [-s, c, 0], [0, 0, 1]]
        else:
            raise ValueError(f"axis must be 1, 2 or 3, got {axis_}")
        return ca.vertcat(*[ca.horzcat(*[SX(x) for x in r]) for r in rows])

    @staticmethod
    def from_nxy(n_x, n_y) -> SX:
        n_x, n_y = _v(n_x), _v(n_y)
        ex = ca.if_else(ca.lt(length(n_x), 1e-10), axis(1), normalize(n_x))
        ey = ca.if_else(ca.lt(length(n_y), 1e-10), axis(2), normalize(n_y))
        nz = ca.cross(ex, ey)
        ny_aux = ca.if_else(ca.gt(ca.dot(nz, nz), 1e-6), ey,
                            ca.if_else(ca.gt(ca.fabs(ex[0]), 1e-6), axis(2), axis(1)))
        ez = normalize(ca.cross(ex, ny_aux))
        return ca.vertcat(ex.T, ca.cross(ez, ex).T, ez.T)

    @staticmethod
    def from_nxz(n_x, n_z) -> SX:
        n_x, n_z = _v(n_x), _v(n_z)
        ex = ca.if_else(ca.lt(length(n_x), 1e-10), axis(1), normalize(n_x))
        ez = ca.if_else(ca.lt(length(n_z), 1e-10), axis(3), normalize(n_z))
        ny = ca.cross(ez, ex)
        nz_aux = ca.if_else(ca.gt(ca.dot(ny, ny), 1e-6), ez,
                            ca.if_else(ca.gt(ca.fabs(ex[0]), 1e-6), axis(3), axis(1)))
        ey = normalize(ca.cross(nz_aux, ex))
        return ca.vertcat(ex.T, ey.T, ca.cross(ex, ey).T)

    @staticmethod
    def resolve1(T, v2) -> SX:
        return ca.mtimes(_m(T).T, _v(v2))

    @staticmethod
    def resolve2(T, v1) -> SX:
        return ca.mtimes(_m(T), _v(v1))

    @staticmethod
    def equalityConstraint(T1, T2) -> SX:
        """Residue without atan2 (valid for small differences)."""
        T1, T2 = _m(T1), _m(T2)
        c = ca.cross(T1[0, :].T, T1[1, :].T)
        return ca.vertcat(ca.dot(c, T2[1, :].T), -ca.dot(c, T2[0, :].T),
                          ca.dot(T1[1, :].T, T2[0, :].T))


class Quaternions:
    """Frames.Quaternions: orientation as Q = {p1, p2, p3, p0} with Q*Q = 1."""

    @staticmethod
    def nullRotation() -> SX:
        return SX(np.array([[0.0], [0.0], [0.0], [1.0]]))

    @staticmethod
    def orientationConstraint(Q) -> SX:
        """Residue Q*Q - 1 (shall be zero)."""
        Q = _v(Q)
        return ca.dot(Q, Q) - 1

    @staticmethod
    def angularVelocity2(Q, der_Q) -> SX:
        """w [rad/s] resolved in frame 2 from Q and der(Q): 2*B(Q)*der_Q."""
        return 2 * ca.mtimes(Quaternions.B(Q), _v(der_Q))

    @staticmethod
    def B(Q) -> SX:
        """The 3x4 matrix of angularVelocity2; B*B' = I and B*Q = 0 for |Q| = 1, so
        der(Q) = B'*w/2 is the kinematic differential equation of the quaternion."""
        Q = _v(Q)
        return ca.vertcat(ca.horzcat(Q[3], Q[2], -Q[1], -Q[0]),
                          ca.horzcat(-Q[2], Q[3], Q[0], -Q[1]),
                          ca.horzcat(Q[1], -Q[0], Q[3], -Q[2]))

    @staticmethod
    def to_T(Q) -> SX:
        """Transformation matrix of the quaternion Q (|Q| = 1)."""
        Q = _v(Q)
        q1, q2, q3, q4 = Q[0], Q[1], Q[2], Q[3]
        return ca.vertcat(
            ca.horzcat(2 * (q1 * q1 + q4 * q4) - 1, 2 * (q1 * q2 + q3 * q4),
                       2 * (q1 * q3 - q2 * q4)),
            ca.horzcat(2 * (q2 * q1 - q3 * q4), 2 * (q2 * q2 + q4 * q4) - 1,
                       2 * (q2 * q3 + q1 * q4)),
            ca.horzcat(2 * (q3 * q1 + q2 * q4), 2 * (q3 * q2 - q1 * q4),
                       2 * (q3 * q3 + q4 * q4) - 1))

    @staticmethod
    def from_T(T, Q_guess=None) -> SX:
        """Quaternion of T; sqrt taken of the largest of the four candidates (never near 0);
        sign chosen so that Q*Q_guess >= 0."""
        T = _m(T)
        c1 = 1 + T[0, 0] - T[1, 1] - T[2, 2]
        c2 = 1 + T[1, 1] - T[0, 0] - T[2, 2]
        c3 = 1 + T[2, 2] - T[0, 0] - T[1, 1]
        c4 = 1 + T[0, 0] + T[1, 1] + T[2, 2]
        c4limit = 4 * 0.1 * 0.1

        def q(c, which):
            p = ca.sqrt(ca.fmax(c, 1e-300)) / 2
            p4 = 4 * p
            if which == 4:
                return ca.vertcat((T[1, 2] - T[2, 1]) / p4, (T[2, 0] - T[0, 2]) / p4,
                                  (T[0, 1] - T[1, 0]) / p4, p)
            if which == 1:
                return ca.vertcat(p, (T[0, 1] + T[1, 0]) / p4, (T[0, 2] + T[2, 0]) / p4,
                                  (T[1, 2] - T[2, 1]) / p4)
            if which == 2:
                return ca.vertcat((T[0, 1] + T[1, 0]) / p4, p, (T[1, 2] + T[2, 1]) / p4,
                                  (T[2, 0] - T[0, 2]) / p4)
            return ca.vertcat((T[0, 2] + T[2, 0]) / p4, (T[1, 2] + T[2, 1]) / p4, p,
                              (T[0, 1] - T[1, 0]) / p4)

        land = ca.logic_and
        use4 = ca.logic_or(ca.gt(c4, c4limit),
                           land(land(ca.gt(c4, c1), ca.gt(c4, c2)), ca.gt(c4, c3)))
        use1 = land(land(ca.gt(c1, c2), ca.gt(c1, c3)), ca.gt(c1, c4))
        use2 = land(land(ca.gt(c2, c1), ca.gt(c2, c3)), ca.gt(c2, c4))
        Q = ca.if_else(use4, q(c4, 4), ca.if_else(use1, q(c1, 1),
                                                 ca.if_else(use2, q(c2, 2), q(c3, 3))))
        guess = Quaternions.nullRotation() if Q_guess is None else _v(Q_guess)
        return ca.if_else(ca.lt(ca.dot(Q, guess), 0), -Q, Q)

    @staticmethod
    def equalityConstraint(Q1, Q2) -> SX:
        """Residue[3] that is zero when Q1 and Q2 describe the same orientation."""
        Q1, Q2 = _v(Q1), _v(Q2)
        d = ca.dot(Q1, Q2)
        r1 = ca.vertcat(Q1[3], Q1[2], -Q1[1], -Q1[0])
        r2 = ca.vertcat(-Q1[2], Q1[3], Q1[0], -Q1[1])
        r3 = ca.vertcat(Q1[1], -Q1[0], Q1[3], -Q1[2])
        return ca.vertcat(ca.atan2(ca.dot(r1, Q2), d), ca.atan2(ca.dot(r2, Q2), d),
                          ca.atan2(ca.dot(r3, Q2), d))
