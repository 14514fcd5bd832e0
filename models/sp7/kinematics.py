"""SP7 kinematics without simulation: inverse and forward kinematics, Jacobians, statics, checks.

Units: m, rad, N, N.m. Geometry and frames: :mod:`geometry` (its docstring defines B_i, P_i,
n_i, m_i, the crank elevation a_i and the joint angles q_i).

Poses
-----
A *pose* is the seat pose ``[x, y, z, roll, pitch, yaw]``: the position of O_p in the base frame
and the orientation of the seat frame,

    R = Rx(roll) Ry(pitch) Rz(yaw)          (r_base = p + R r_seat)

i.e. roll about the base x axis, then pitch about the rotated y axis, then yaw about the
rotated (seat) z axis: MSL's Cardan sequence {1, 2, 3} (``Frames.axesRotations({1,2,3}, ...)``
is the transformation R^T). Yaw is innermost because j_vertical turns about the plate's own z
axis: with this convention the seat orientation is exactly plate(roll, pitch, yaw_p) followed
by Rz(q7), so yaw = yaw_p + q7 for any roll and pitch. Euler-angle singularity at pitch = +-90
deg, far outside every workspace. The *plate pose* is the same six numbers for the plate (yaw
``yaw_p``); :func:`split_yaw` divides the yaw between the plate and j_vertical.

Joints ``q = [q1..q6, q7]``: q1..q6 the revolute angles of the legs about their outward axes
n_i (right hand, zero at the zero pose), q7 the j_vertical angle about the plate's z axis.
The joint-space table holds ``g_i q_i`` for the legs (see :mod:`trajectories`).

Leg constraints (one per rod), with C_i the crank tip and P_i the platform housing in the base
frame::

    Phi_i(q, X) = (|P_i(X) - C_i(q_i)|^2 - L^2) / (2 L)        [m]

and their derivatives with respect to the platform twist (v of O_p, omega; base frame)::

    dPhi_i = u_i . v + (r_i x u_i) . omega + (dPhi_i/dq_i) dq_i
    u_i = (P_i - C_i) / L,  r_i = R p_i,
    dPhi_i/dq_i = -g_i c u_i . (-sin a_i m_i + cos a_i z)

(the rows [u_i, r_i x u_i] are the Pluecker coordinates of the rods). With respect to the
Euler angles, omega = E(roll, pitch) d[roll, pitch, yaw]/dt (:func:`euler_rate_matrix`).
"""
from __future__ import annotations

import numpy as np

from .geometry import POSE_AXES, PRESCRIBED_WORKSPACE, SP7Geometry, Workspace

__all__ = [
    "DEFAULT_GEOMETRY", "ASSEMBLY_BRANCH", "SINGULARITY_THRESHOLD", "WorkspaceError",
    "UnreachablePoseError", "SingularityError", "ForwardKinematicsError", "rotation_matrix",
    "euler_rate_matrix", "split_yaw", "platform_points", "crank_tips", "leg_elevations",
    "inverse_kinematics", "constraints", "constraint_jacobians", "forward_kinematics",
    "forward_kinematics_trajectory", "jacobian", "joint_torques", "condition_number",
    "check_workspace", "check_singularity",
]

DEFAULT_GEOMETRY = SP7Geometry()

#: the IK branch of the assembly: a_i = atan2(b, a) - acos(K / rho), the crank along m_i
ASSEMBLY_BRANCH = -1

#: largest accepted condition number of the normalised constraint Jacobian (see
#: :func:`condition_number`). It is 3.04 at the zero pose, at most 4.4 in the prescribed
#: workspace and 12.9 at roll +-15 deg (the worst reachable edge of the entire workspace),
#: all accepted; 25 trips within about 1 mm of the folded legs (pure heave 0.2610 m, the fold
#: is at L - c = 0.26 m) and 2.4 mm of the stretched legs (0.6376 m, stretched at 0.64 m).
#: With all cranks turned the same way the zero pose itself is singular (5e16).
SINGULARITY_THRESHOLD = 25.0


class WorkspaceError(ValueError):
    """A pose lies outside a workspace.

    Attributes: ``sample`` (0-based index in the trajectory), ``axis`` (``"x"`` ... ``"yaw"``),
    ``bound`` (``"lower"`` or ``"upper"``), ``limit`` (the bound's value), ``value``,
    ``workspace`` (its name), ``time`` (s, or None).
    """

    def __init__(self, sample, axis, bound, limit, value, workspace, time=None):
        self.sample, self.axis, self.bound = int(sample), axis, bound
        self.limit, self.value, self.workspace = float(limit), float(value), workspace
        self.time = None if time is None else float(time)
        when = "" if time is None else f" (t = {time:.6g} s)"
        rel = "below the lower" if bound == "lower" else "above the upper"
        super().__init__(
            f"sample {sample}{when} leaves the {workspace} workspace: {axis} = {value:.6g} is "
            f"{rel} bound {limit:.6g} ({'m' if axis in ('x', 'y', 'z') else 'rad'})")


class UnreachablePoseError(ValueError):
    """A leg cannot close: no crank angle puts the crank tip at rod length from P_i.

    Attributes: ``sample`` (0-based), ``leg`` (1..6), ``ratio`` = K / rho (|ratio| > 1: beyond
    the stretched leg for ratio > 1, beyond the folded leg for ratio < -1).
    """

    def __init__(self, sample, leg, ratio):
        self.sample, self.leg, self.ratio = int(sample), int(leg), float(ratio)
        how = "stretched" if ratio > 1 else "folded"
        super().__init__(f"sample {sample}: leg {leg} cannot reach its platform housing "
                         f"(K/rho = {ratio:.6g}, beyond the {how} leg)")


class SingularityError(ValueError):
    """A pose is (near) singular: :func:`condition_number` above the threshold.

    Attributes: ``sample`` (0-based), ``condition``, ``threshold``.
    """

    def __init__(self, sample, condition, threshold):
        self.sample, self.condition, self.threshold = int(sample), float(condition), threshold
        super().__init__(f"sample {sample}: the pose is near a singularity, condition number "
                         f"of the constraint Jacobian {condition:.6g} > threshold {threshold:g}")


class ForwardKinematicsError(RuntimeError):
    """Newton's method on the rod constraints did not converge (attributes ``residual``,
    ``iterations``)."""

    def __init__(self, residual, iterations, sample=None):
        self.residual, self.iterations, self.sample = float(residual), int(iterations), sample
        where = "" if sample is None else f"sample {sample}: "
        super().__init__(f"{where}forward kinematics did not converge in {iterations} Newton "
                         f"iterations (largest rod residual {residual:.3g} m); start from a "
                         "closer pose")


# ---------------------------------------------------------------------------------------------
# rotations


def rotation_matrix(roll, pitch, yaw) -> np.ndarray:
    """R = Rx(roll) Ry(pitch) Rz(yaw) [rad]; array arguments broadcast, shape (..., 3, 3)."""
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    cr, sr, cp, sp, cy, sy = np.broadcast_arrays(cr, sr, cp, sp, cy, sy)
    return np.stack([
        np.stack([cp * cy, -cp * sy, sp], axis=-1),
        np.stack([cr * sy + sr * sp * cy, cr * cy - sr * sp * sy, -sr * cp], axis=-1),
        np.stack([sr * sy - cr * sp * cy, sr * cy + cr * sp * sy, cr * cp], axis=-1),
    ], axis=-2)


def euler_rate_matrix(roll, pitch) -> np.ndarray:
    """E with omega = E d[roll, pitch, yaw]/dt (omega in the base frame), for R = Rx Ry Rz.

    omega = droll e_x + dpitch Rx e_y + dyaw Rx Ry e_z, so::

        E = [[1, 0,          sin(pitch)],
             [0, cos(roll), -sin(roll) cos(pitch)],
             [0, sin(roll),  cos(roll) cos(pitch)]]        det E = cos(pitch)

    Shape (..., 3, 3).
    """
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cr, sr, cp, sp = np.broadcast_arrays(cr, sr, cp, sp)
    one, zero = np.ones_like(cr), np.zeros_like(cr)
    return np.stack([
        np.stack([one, zero, sp], axis=-1),
        np.stack([zero, cr, -sr * cp], axis=-1),
        np.stack([zero, sr, cr * cp], axis=-1),
    ], axis=-2)


def split_yaw(yaw, limit: float):
    """Divide the seat yaw between the plate and j_vertical: ``(yaw_p, q7)``.

    yaw_p = clip(yaw, -limit, limit) (the legs' share), q7 = yaw - yaw_p (j_vertical takes
    the yaw beyond what the legs take). ``limit`` = ``SP7Geometry.leg_yaw_limit`` [rad]; with
    the default 0 the plate never yaws and q7 = yaw. A limit > 0 makes q7's rate jump where
    |yaw| crosses the limit.
    """
    yaw = np.asarray(yaw, dtype=float)
    yaw_p = np.clip(yaw, -limit, limit)
    return yaw_p, yaw - yaw_p


def _plate_pose(pose, geometry: SP7Geometry):
    """(plate pose, q7) of seat poses (..., 6)."""
    pose = np.asarray(pose, dtype=float)
    yaw_p, q7 = split_yaw(pose[..., 5], geometry.leg_yaw_limit)
    plate = pose.copy()
    plate[..., 5] = yaw_p
    return plate, q7


# ---------------------------------------------------------------------------------------------
# legs


def platform_points(plate_pose, geometry: SP7Geometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """P_i in the base frame [m] for plate poses (..., 6): p + R p_i, shape (..., 6, 3)."""
    plate_pose = np.asarray(plate_pose, dtype=float)
    rot = rotation_matrix(plate_pose[..., 3], plate_pose[..., 4], plate_pose[..., 5])
    local = geometry.platform_housings                             # (6, 3)
    return plate_pose[..., None, :3] + np.einsum("...jk,ik->...ij", rot, local)


def _elevation(q_legs, geometry: SP7Geometry):
    return geometry.zero_crank_elevation + geometry.gain * np.asarray(q_legs, dtype=float)


def crank_tips(q_legs, geometry: SP7Geometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """C_i = B_i + c (cos a_i m_i + sin a_i z), a_i = a_0 + g_i q_i [m]; q_legs (..., 6) ->
    shape (..., 6, 3)."""
    a = _elevation(q_legs, geometry)[..., None]
    ez = np.array([0.0, 0.0, 1.0])
    return geometry.base_housings + geometry.crank_length * (
        np.cos(a) * geometry.crank_directions + np.sin(a) * ez)


def leg_elevations(points, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                   branch: int = ASSEMBLY_BRANCH) -> np.ndarray:
    """Crank elevations a_i [rad] that put each crank tip at rod length from P_i (analytic).

    ``points``: P_i in the base frame, shape (..., 6, 3). With D = P_i - B_i, a = D.m_i,
    b = D.z, rho = hypot(a, b) and K = (|D|^2 + c^2 - L^2) / (2 c), the rod condition
    |D - c (cos a_i m_i + sin a_i z)| = L reads a cos a_i + b sin a_i = K, so::

        a_i = atan2(b, a) + branch * acos(K / rho)

    ``branch`` -1 (:data:`ASSEMBLY_BRANCH`): the crank points along m_i, away from its pair's
    axis (a_0 = -2.1 deg at the zero pose); +1: the other solution, mirrored about the line
    from B_i towards P_i (the crank folded back over its partner leg, about 184 deg away).
    |K| > rho raises :class:`UnreachablePoseError` naming the first sample and leg. Shape
    (..., 6).
    """
    if branch not in (-1, 1):
        raise ValueError(f"branch must be -1 or +1, got {branch!r}")
    d = np.asarray(points, dtype=float) - geometry.base_housings
    c, rod = geometry.crank_length, geometry.rod_length
    a = np.einsum("...ik,ik->...i", d, geometry.crank_directions)
    b = d[..., 2]
    ratio = (np.einsum("...ik,...ik->...i", d, d) + c * c - rod * rod) / (2.0 * c * np.hypot(a, b))
    bad = ~(np.abs(ratio) <= 1.0)
    if bad.any():
        flat = np.argwhere(bad.reshape(-1, 6))[0]
        raise UnreachablePoseError(flat[0], flat[1] + 1, ratio.reshape(-1, 6)[tuple(flat)])
    return np.arctan2(b, a) + branch * np.arccos(ratio)


def inverse_kinematics(pose, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                       branch: int = ASSEMBLY_BRANCH) -> np.ndarray:
    """Joint angles q = [q1..q6, q7] [rad] of seat poses (..., 6) -> shape (..., 7).

    The yaw is split by :func:`split_yaw` (q7 = the yaw beyond the plate's share); each leg by
    :func:`leg_elevations` on the plate's P_i, q_i = g_i (a_i - a_0). Raises
    :class:`UnreachablePoseError` where a leg cannot close (no workspace check: see
    :func:`check_workspace`).
    """
    plate, q7 = _plate_pose(pose, geometry)
    a = leg_elevations(platform_points(plate, geometry), geometry, branch)
    q_legs = geometry.gain * (a - geometry.zero_crank_elevation)
    return np.concatenate([q_legs, q7[..., None]], axis=-1)


# ---------------------------------------------------------------------------------------------
# constraints and Jacobians


def constraints(q_legs, plate_pose, geometry: SP7Geometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """Phi_i = (|P_i - C_i|^2 - L^2) / (2 L) [m], i = 1..6; zero when the legs close."""
    diff = platform_points(plate_pose, geometry) - crank_tips(q_legs, geometry)
    rod = geometry.rod_length
    return (np.einsum("...ik,...ik->...i", diff, diff) - rod * rod) / (2.0 * rod)


def _leg_derivatives(q_legs, plate_pose, geometry: SP7Geometry):
    """(dPhi_i/dq_i (..., 6), dPhi/d(v, omega) (..., 6, 6)) for batches of configurations."""
    points = platform_points(plate_pose, geometry)
    u = (points - crank_tips(q_legs, geometry)) / geometry.rod_length
    arm = points - np.asarray(plate_pose, dtype=float)[..., None, :3]      # r_i = R p_i
    a = _elevation(q_legs, geometry)[..., None]
    ez = np.array([0.0, 0.0, 1.0])
    dtip = geometry.crank_length * (-np.sin(a) * geometry.crank_directions + np.cos(a) * ez)
    dphi_dq = -geometry.gain * np.einsum("...ik,...ik->...i", u, dtip)
    return dphi_dq, np.concatenate([u, np.cross(arm, u)], axis=-1)


def constraint_jacobians(q_legs, plate_pose, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                         wrt: str = "euler"):
    """(J_q, J_X): derivatives of :func:`constraints` at configurations (..., 6), (..., 6).

    J_q (..., 6, 6) = dPhi/dq, diagonal (leg i depends on q_i only) [m/rad]. J_X (..., 6, 6)
    with ``wrt="euler"``: dPhi/d[x y z roll pitch yaw] of the plate pose, rows
    [u_i, (r_i x u_i) E]; with ``wrt="twist"``: dPhi/d(v, omega), rows [u_i, r_i x u_i]
    (see the module docstring).
    """
    if wrt not in ("euler", "twist"):
        raise ValueError(f"wrt must be 'euler' or 'twist', got {wrt!r}")
    plate_pose = np.asarray(plate_pose, dtype=float)
    dphi_dq, j_x = _leg_derivatives(q_legs, plate_pose, geometry)
    if wrt == "euler":
        rates = euler_rate_matrix(plate_pose[..., 3], plate_pose[..., 4])
        j_x = np.concatenate([j_x[..., :3], j_x[..., 3:] @ rates], axis=-1)
    return dphi_dq[..., None] * np.eye(6), j_x


def forward_kinematics(q, geometry: SP7Geometry = DEFAULT_GEOMETRY, initial=None,
                       tol: float = 1e-13, max_iter: int = 50) -> np.ndarray:
    """Seat pose [x y z roll pitch yaw] of joint angles q = [q1..q7] (Newton on the rods).

    Newton's method on the six rod constraints Phi(q, X) = 0 for the plate pose X:
    X <- X - J_X(X)^-1 Phi(X), from ``initial`` (a seat pose, e.g. the previous sample's;
    default the zero pose), until the step is below ``tol`` (m, rad). The plate pose starts
    from ``initial`` with the plate's share of its yaw. Then yaw = yaw_p + q7. Which of the
    assembly modes is found depends on the start; from a nearby pose it is the nearby one.
    Raises :class:`ForwardKinematicsError` if the step does not fall below ``tol``.
    """
    q = np.asarray(q, dtype=float)
    if q.shape != (7,):
        raise ValueError(f"q must hold 7 joint angles, got shape {q.shape}")
    start = geometry.zero_pose if initial is None else np.asarray(initial, dtype=float)
    x, _ = _plate_pose(start, geometry)
    residual = np.inf
    for _ in range(max_iter):
        phi = constraints(q[:6], x, geometry)
        residual = np.abs(phi).max()
        _, j_x = constraint_jacobians(q[:6], x, geometry)
        step = np.linalg.solve(j_x, phi)
        x = x - step
        if np.abs(step).max() < tol:
            pose = x.copy()
            pose[5] += q[6]
            return pose
    raise ForwardKinematicsError(residual, max_iter)


def forward_kinematics_trajectory(qs, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                                  initial=None, tol: float = 1e-13,
                                  max_iter: int = 50) -> np.ndarray:
    """Seat poses (N, 6) of joint samples (N, 7) by :func:`forward_kinematics`, each Newton
    started from the previous pose (the first from ``initial``, default the zero pose).
    Errors name the sample."""
    qs = np.asarray(qs, dtype=float)
    poses = np.empty((len(qs), 6))
    previous = initial
    for k, q in enumerate(qs):
        try:
            previous = poses[k] = forward_kinematics(q, geometry, previous, tol, max_iter)
        except ForwardKinematicsError as err:
            raise ForwardKinematicsError(err.residual, err.iterations, sample=k) from None
    return poses


def jacobian(pose, geometry: SP7Geometry = DEFAULT_GEOMETRY, branch: int = ASSEMBLY_BRANCH):
    """J (6, 7): seat twist (v of O_p [m/s], omega [rad/s], base frame) = J dq/dt.

    Columns 1..6: the plate twist -J_X^-1 J_q (``wrt="twist"``) per leg rate (the seat moves
    with the plate); column 7: j_vertical turns the seat about the plate's z axis through
    O_p, [0, 0, 0, R_p e_z].
    """
    q = inverse_kinematics(pose, geometry, branch)
    plate, _ = _plate_pose(pose, geometry)
    dphi_dq, j_x = _leg_derivatives(q[:6], plate, geometry)
    axis = rotation_matrix(plate[3], plate[4], plate[5])[:, 2]
    return np.hstack([-np.linalg.solve(j_x, np.diag(dphi_dq)),
                      np.concatenate([np.zeros(3), axis])[:, None]])


def joint_torques(pose, wrench, geometry: SP7Geometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """Joint torques tau = J^T F [N.m] (7,) that hold the seat at ``pose`` (massless legs).

    ``wrench`` F = [fx, fy, fz, mx, my, mz] (N, N.m, base frame) is what the joints exert on
    the seat through the mechanism: the force at O_p and the moment about O_p; to hold a
    payload of weight W at O_p, F = [0, 0, W, 0, 0, 0]. tau_i is the torque the drive of
    joint i applies in the sense of q_i. Virtual power: tau . dq/dt = F . (v, omega).
    """
    return jacobian(pose, geometry).T @ np.asarray(wrench, dtype=float)


def condition_number(pose, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                     branch: int = ASSEMBLY_BRANCH):
    """Condition number of the normalised constraint Jacobian at seat poses (..., 6).

    The matrix is J_q^-1 J_X(twist) S, S = diag(1, 1, 1, 1/R, 1/R, 1/R): each rod's
    constraint row [u_i, r_i x u_i] divided by its own dPhi_i/dq_i (so the rows are, up to
    sign, the joint rates per unit platform rate), rotations scaled by the housing radius R
    to compare them with translations (omega R in m/s). It grows without bound at both kinds
    of singularity: rods whose lines lose independence (J_X singular, the platform moves with
    locked joints) and legs fully stretched or folded (dPhi_i/dq_i = 0). 2-norm condition
    number.
    """
    poses = np.asarray(pose, dtype=float)
    q = inverse_kinematics(poses, geometry, branch)
    plate, _ = _plate_pose(poses, geometry)
    dphi_dq, j_x = _leg_derivatives(q[..., :6], plate, geometry)
    scale = np.array([1.0, 1.0, 1.0] + [1.0 / geometry.radius] * 3)
    return np.linalg.cond(j_x * scale / dphi_dq[..., None])


# ---------------------------------------------------------------------------------------------
# checks


def check_workspace(poses, workspace: Workspace = PRESCRIBED_WORKSPACE, time=None,
                    tol: float = 1e-9) -> None:
    """Raise :class:`WorkspaceError` for the first sample (then the first axis) of ``poses``
    (N, 6) outside ``workspace`` by more than ``tol`` (m or rad, absorbs rounding of samples
    placed exactly on a bound). ``time`` (N,) [s], if given, is quoted in the error."""
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    lower = np.asarray(workspace.lower) - tol
    upper = np.asarray(workspace.upper) + tol
    bad = (poses < lower) | (poses > upper) | ~np.isfinite(poses)
    if not bad.any():
        return
    k, j = np.argwhere(bad)[0]
    value = poses[k, j]
    below = value < lower[j] or not np.isfinite(value)
    bound, limit = ("lower", workspace.lower[j]) if below else ("upper", workspace.upper[j])
    raise WorkspaceError(k, POSE_AXES[j], bound, limit, value, workspace.name,
                         None if time is None else time[k])


def check_singularity(poses, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                      threshold: float = SINGULARITY_THRESHOLD) -> np.ndarray:
    """Condition numbers (N,) of seat poses (N, 6) (:func:`condition_number`); raises
    :class:`SingularityError` for the first sample above ``threshold``."""
    cond = condition_number(np.atleast_2d(poses), geometry)
    bad = np.nonzero(~(cond <= threshold))[0]
    if bad.size:
        raise SingularityError(bad[0], cond[bad[0]], threshold)
    return cond
