"""acausal.library.mechanics.multibody.frames: rotation algebra against numpy.

Every function is evaluated numerically (CasADi evalf) and compared with the same quantity
computed independently with numpy (rotation matrices built from Rodrigues' formula, angular
velocities from finite differences of T).
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from acausal.library.mechanics.multibody import frames as fr
from acausal.library.mechanics.multibody.frames import Quaternions, TransformationMatrices

RNG = np.random.default_rng(20240501)


def num(x):
    return np.array(ca.evalf(ca.SX(x)), dtype=float)


def vec(x):
    return num(x).ravel()


def rodrigues(e, angle):
    """Matrix that rotates *vectors* by angle about e; the frame transformation is its
    transpose."""
    e = np.asarray(e, float) / np.linalg.norm(e)
    K = np.array([[0, -e[2], e[1]], [e[2], 0, -e[0]], [-e[1], e[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def random_rotation():
    e = RNG.normal(size=3)
    return fr.planarRotation(e / np.linalg.norm(e), RNG.uniform(-3, 3), RNG.normal())


def t_of(R):
    return num(R.T)


@pytest.mark.parametrize("k", range(5))
def test_planar_rotation_is_the_transposed_rodrigues_matrix(k):
    e = RNG.normal(size=3)
    e /= np.linalg.norm(e)
    a = RNG.uniform(-3, 3)
    R = fr.planarRotation(e, a, 0.7)
    assert np.allclose(t_of(R), rodrigues(e, a).T, atol=1e-14)
    assert np.allclose(vec(R.w), 0.7 * e)


def test_axis_rotation_matches_planar_rotation_about_the_frame_axes():
    for i in (1, 2, 3):
        a = 0.37 * i
        assert np.allclose(t_of(fr.axisRotation(i, a, 0)), rodrigues(np.eye(3)[i - 1], a).T)


@pytest.mark.parametrize("k", range(5))
def test_orthogonality_and_inverse(k):
    R = random_rotation()
    T = t_of(R)
    assert np.allclose(T @ T.T, np.eye(3), atol=1e-14)
    assert abs(np.linalg.det(T) - 1) < 1e-14
    Ri = fr.inverseRotation(R)
    assert np.allclose(t_of(Ri), T.T)
    # R followed by its inverse is the null rotation (angular velocities cancel too)
    R0 = fr.absoluteRotation(R, Ri)
    assert np.allclose(t_of(R0), np.eye(3), atol=1e-14)
    assert np.allclose(vec(R0.w), 0, atol=1e-14)


@pytest.mark.parametrize("k", range(5))
def test_absolute_and_relative_rotation_are_inverse(k):
    R1, Rrel = random_rotation(), random_rotation()
    R2 = fr.absoluteRotation(R1, Rrel)
    assert np.allclose(t_of(R2), t_of(Rrel) @ t_of(R1))
    back = fr.relativeRotation(R1, R2)
    assert np.allclose(t_of(back), t_of(Rrel), atol=1e-13)
    assert np.allclose(vec(back.w), vec(Rrel.w), atol=1e-13)


def test_resolve_functions():
    R1, R2 = random_rotation(), random_rotation()
    v = RNG.normal(size=3)
    T1, T2 = t_of(R1), t_of(R2)
    assert np.allclose(vec(fr.resolve2(R1, v)), T1 @ v)
    assert np.allclose(vec(fr.resolve1(R1, v)), T1.T @ v)
    assert np.allclose(vec(fr.resolveRelative(v, R1, R2)), T2 @ T1.T @ v)
    D = RNG.normal(size=(3, 3))
    assert np.allclose(num(fr.resolveDyade1(R1, D)), T1.T @ D @ T1)
    assert np.allclose(num(fr.resolveDyade2(R1, D)), T1 @ D @ T1.T)
    assert np.allclose(vec(fr.angularVelocity1(R1)), T1.T @ vec(R1.w))
    assert np.allclose(vec(fr.angularVelocity2(R1)), vec(R1.w))


def test_angular_velocity_of_axes_rotations_matches_finite_differences():
    """skew(w) = T*der(transpose(T)) along a trajectory angles(t)."""
    a0, da = np.array([0.3, -0.7, 1.1]), np.array([0.5, -0.2, 0.9])
    h = 1e-6
    R = fr.axesRotations((1, 2, 3), a0, da)
    Tp = t_of(fr.axesRotations((1, 2, 3), a0 + h * da, da))
    Tm = t_of(fr.axesRotations((1, 2, 3), a0 - h * da, da))
    W = t_of(R) @ ((Tp - Tm) / (2 * h)).T
    w_fd = np.array([W[2, 1], W[0, 2], W[1, 0]])
    assert np.allclose(vec(R.w), w_fd, atol=1e-8)
    assert np.allclose(W, -W.T, atol=1e-8)


@pytest.mark.parametrize("seq", [(1, 2, 3), (3, 1, 3), (2, 3, 1), (3, 2, 1)])
def test_axes_rotations_angles_inverts_axes_rotations(seq):
    for _ in range(5):
        a = RNG.uniform(-2.5, 2.5, size=3)
        a[1] = RNG.uniform(0.2, 1.3) * np.sign(a[1])   # away from the singular angle
        R = fr.axesRotations(seq, a, np.zeros(3))
        back = vec(fr.axesRotationsAngles(R, seq, a[0]))
        assert np.allclose(t_of(fr.axesRotations(seq, back, np.zeros(3))), t_of(R), atol=1e-12)
        assert abs(back[0] - a[0]) < 1e-10


def test_axes_rotations_is_product_of_axis_rotations():
    a = np.array([0.4, -1.0, 2.0])
    T = rodrigues([0, 0, 1], a[2]).T @ rodrigues([0, 1, 0], a[1]).T @ rodrigues([1, 0, 0], a[0]).T
    assert np.allclose(t_of(fr.axesRotations((1, 2, 3), a, np.zeros(3))), T)


def test_quaternions_round_trip_and_sign_choice():
    for _ in range(20):
        R = random_rotation()
        T = t_of(R)
        Q = vec(fr.to_Q(R))
        assert abs(Q @ Q - 1) < 1e-13
        assert np.allclose(num(Quaternions.to_T(Q)), T, atol=1e-13)
        assert Q[3] >= 0 or abs(Q[3]) < 1e-12        # closest to the null rotation {0,0,0,1}
        Qm = vec(fr.to_Q(R, -Q))
        assert np.allclose(Qm, -Q)
        assert np.allclose(num(fr.from_Q(Q, [1, 2, 3]).T), T, atol=1e-13)
    # the 180 degree rotations take the other branches of from_T
    for e in np.eye(3):
        R = fr.planarRotation(e, math.pi, 0)
        Q = vec(fr.to_Q(R))
        assert np.allclose(num(Quaternions.to_T(Q)), t_of(R), atol=1e-12)


def test_quaternion_kinematics():
    """angularVelocity2(Q, der(Q)) = w and der(Q) = B(Q)'*w/2 invert each other."""
    Q = RNG.normal(size=4)
    Q /= np.linalg.norm(Q)
    w = RNG.normal(size=3)
    B = num(Quaternions.B(Q))
    assert np.allclose(B @ B.T, np.eye(3)) and np.allclose(B @ Q, 0)
    dQ = 0.5 * B.T @ w
    assert abs(Q @ dQ) < 1e-15
    assert np.allclose(vec(Quaternions.angularVelocity2(Q, dQ)), w)
    h = 1e-6
    T = num(Quaternions.to_T(Q))
    Tp, Tm = num(Quaternions.to_T(Q + h * dQ)), num(Quaternions.to_T(Q - h * dQ))
    W = T @ ((Tp - Tm) / (2 * h)).T
    assert np.allclose([W[2, 1], W[0, 2], W[1, 0]], w, atol=1e-7)
    assert abs(vec(Quaternions.orientationConstraint(Q))[0]) < 1e-14


def test_equality_constraint_is_small_rotation_angle_and_rejects_mirror():
    R = random_rotation()
    assert np.allclose(vec(fr.equalityConstraint(R, R)), 0, atol=1e-14)
    for i, e in enumerate(np.eye(3)):
        d = 1e-4
        R2 = fr.absoluteRotation(R, fr.planarRotation(e, d, 0))
        res = vec(fr.equalityConstraint(R, R2))
        assert abs(res[i] - d) < 1e-10 and np.allclose(np.delete(res, i), 0, atol=1e-10)
    # a rotation by pi about x flips two axes: the atan2 form does not vanish there
    R3 = fr.absoluteRotation(R, fr.planarRotation([1, 0, 0], math.pi, 0))
    assert np.max(np.abs(vec(fr.equalityConstraint(R, R3)))) > 3
    assert np.allclose(vec(Quaternions.equalityConstraint(vec(fr.to_Q(R)), vec(fr.to_Q(R)))),
                       0, atol=1e-14)
    T1, T2 = t_of(R), t_of(fr.absoluteRotation(R, fr.planarRotation([0, 0, 1], 1e-5, 0)))
    assert np.allclose(vec(TransformationMatrices.equalityConstraint(T1, T2)), [0, 0, 1e-5],
                       atol=1e-12)


def test_planar_rotation_angle():
    for _ in range(10):
        e = RNG.normal(size=3)
        e /= np.linalg.norm(e)
        a = RNG.uniform(-3.1, 3.1)
        v1 = RNG.normal(size=3)
        v2 = vec(fr.resolve2(fr.planarRotation(e, a, 0), v1))
        assert abs(vec(fr.planarRotationAngle(e, v1, v2))[0] - a) < 1e-12


def test_from_nxy_and_from_nxz():
    T = t_of(fr.from_nxy([2, 0, 0], [1, 3, 0]))
    assert np.allclose(T, np.eye(3))
    nx, ny = RNG.normal(size=3), RNG.normal(size=3)
    T = t_of(fr.from_nxy(nx, ny))
    assert np.allclose(T @ T.T, np.eye(3)) and abs(np.linalg.det(T) - 1) < 1e-14
    assert np.allclose(T[0], nx / np.linalg.norm(nx))
    assert abs(T[2] @ ny) < 1e-14 and T[1] @ ny > 0
    # n_y parallel to n_x: an orthogonal axis is chosen (still a rotation)
    T = t_of(fr.from_nxy([1, 0, 0], [2, 0, 0]))
    assert np.allclose(T @ T.T, np.eye(3)) and np.allclose(T[0], [1, 0, 0])
    T = t_of(fr.from_nxz(nx, ny))
    assert np.allclose(T[0], nx / np.linalg.norm(nx)) and abs(T[1] @ ny) < 1e-14
    assert abs(np.linalg.det(T) - 1) < 1e-14


def test_null_rotation_and_from_T():
    R = fr.nullRotation()
    assert np.allclose(t_of(R), np.eye(3)) and np.allclose(vec(R.w), 0)
    T = t_of(random_rotation())
    R = fr.from_T(T, [1, 2, 3])
    assert np.allclose(t_of(R), T) and np.allclose(vec(R.w), [1, 2, 3])
    assert np.allclose(t_of(fr.from_T_inv(T.T, [0, 0, 0])), T)
    assert np.allclose(num(fr.to_T(R)), T)


def test_skew_and_helpers():
    a, b = RNG.normal(size=3), RNG.normal(size=3)
    assert np.allclose(num(fr.skew(a)) @ b, np.cross(a, b))
    assert np.allclose(num(fr.outerProduct(a, b)), np.outer(a, b))
    assert np.allclose(vec(fr.normalize(a)), a / np.linalg.norm(a))
    assert np.allclose(vec(fr.normalize([0, 0, 0])), 0)
    with pytest.raises(ValueError):
        fr.axis(4)
    with pytest.raises(ValueError):
        fr.axesRotationsAngles(fr.nullRotation(), (1, 1, 2))


def test_functions_accept_symbols_and_stay_symbolic():
    """The functions build SX expressions of symbolic inputs (no evaluation, no events)."""
    phi = ca.SX.sym("phi", 3)
    dphi = ca.SX.sym("dphi", 3)
    R = fr.axesRotations((1, 2, 3), phi, dphi)
    assert isinstance(R.T, ca.SX) and R.T.shape == (3, 3) and R.w.shape == (3, 1)
    f = ca.Function("f", [phi, dphi], [fr.axesRotationsAngles(R)])
    assert np.allclose(np.array(f([0.1, 0.2, 0.3], [0, 0, 0])).ravel(), [0.1, 0.2, 0.3])
