"""SP7 geometry and kinematics (models/sp7): the geometry choices, inverse and forward
kinematics, Jacobians against finite differences, statics by virtual work, and the workspace
and singularity checks."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.spatial.transform import Rotation

from sp7.geometry import ENTIRE_WORKSPACE, PRESCRIBED_WORKSPACE, SP7Geometry, Workspace
from sp7 import kinematics as kin

GEOM = SP7Geometry()
LOWER = np.array(PRESCRIBED_WORKSPACE.lower)
UPPER = np.array(PRESCRIBED_WORKSPACE.upper)


def prescribed_grid(points_per_axis=4):
    axes = [np.linspace(lo, hi, points_per_axis) for lo, hi in zip(LOWER, UPPER)]
    return np.array(list(itertools.product(*axes)))


# --------------------------------------------------------------------------------------------
# geometry


def test_published_values_and_derived_geometry():
    assert math.degrees(GEOM.beta) == pytest.approx(6.3794, abs=1e-4)
    assert np.degrees(GEOM.theta) == pytest.approx(
        [6.3794, 113.6206, 126.3794, 233.6206, 246.3794, -6.3794], abs=1e-4)
    assert np.linalg.norm(GEOM.base_housings[:, :2], axis=1) == pytest.approx([0.5735] * 6)
    assert np.all(GEOM.base_housings[:, 2] == 0) and np.all(GEOM.platform_housings[:, 2] == 0)
    assert GEOM.zero_pose == pytest.approx([0, 0, 0.401, 0, 0, 0])
    # the 0.401 vs 0.4079 m contradiction: cranks 2.106 deg below horizontal at the zero pose
    assert math.sqrt(0.45 ** 2 - 0.19 ** 2) == pytest.approx(0.4079, abs=1e-4)
    assert math.degrees(GEOM.zero_crank_elevation) == pytest.approx(-2.1057, abs=1e-4)
    # the other reading is one field away: housings 6.9 mm above O_p, horizontal cranks
    other = SP7Geometry(platform_housing_z=math.sqrt(0.45 ** 2 - 0.19 ** 2) - 0.401)
    assert other.platform_housing_z == pytest.approx(0.0069, abs=1e-4)
    assert other.zero_crank_elevation == pytest.approx(0.0, abs=1e-12)


def test_cranks_point_away_from_their_pair_axis():
    pair_axes = np.radians([0, 120, 120, 240, 240, 0])
    for i in range(6):
        # moving along m_i increases the angular distance from the pair's axis
        tip = GEOM.base_housings[i] + 0.19 * GEOM.crank_directions[i]
        angle = lambda p: abs((math.atan2(p[1], p[0]) - pair_axes[i] + np.pi) % (2 * np.pi)
                              - np.pi)
        assert angle(tip) > angle(GEOM.base_housings[i])
        assert GEOM.crank_directions[i] @ GEOM.joint_axes[i] == pytest.approx(0.0, abs=1e-15)
    # the revolute about the outward axis turns the crank by g_i q_i in elevation
    q = np.array([0.1, 0.1, 0.1, 0.1, 0.1, 0.1])
    tips = kin.crank_tips(q * GEOM.gain)
    assert np.all(tips[:, 2] == pytest.approx(tips[0, 2]))
    assert tips[0, 2] == pytest.approx(0.19 * math.sin(GEOM.zero_crank_elevation + 0.1))


def test_legs_close_at_the_zero_pose_with_zero_joint_angles():
    assert kin.constraints(np.zeros(6), GEOM.zero_pose) == pytest.approx(np.zeros(6), abs=1e-15)
    assert kin.inverse_kinematics(GEOM.zero_pose) == pytest.approx(np.zeros(7), abs=1e-15)


def test_same_sense_cranks_make_pure_heave_singular():
    same = SP7Geometry(gains=(1.0,) * 6)
    assert kin.condition_number(same.zero_pose, same) > 1e12
    with pytest.raises(kin.SingularityError, match="sample 0"):
        kin.check_singularity(same.zero_pose, same)
    assert kin.condition_number(GEOM.zero_pose) == pytest.approx(3.04, abs=0.01)


@pytest.mark.parametrize("kwargs", [dict(gains=(1, 1, 1, 1, 1, 0)), dict(radius=-1.0),
                                    dict(rod_length=0.1), dict(leg_yaw_limit=-0.1)])
def test_invalid_geometry_is_refused(kwargs):
    with pytest.raises(ValueError):
        SP7Geometry(**kwargs)


def test_workspace_definition():
    assert PRESCRIBED_WORKSPACE.bounds("z") == (0.396, 0.451)
    assert ENTIRE_WORKSPACE.bounds("pitch") == pytest.approx((math.radians(-13),
                                                              math.radians(20)))
    with pytest.raises(ValueError, match="roll lower bound"):
        Workspace("bad", (0, 0, 0, 1, 0, 0), (0, 0, 0, 0, 0, 0))


# --------------------------------------------------------------------------------------------
# rotations


def test_rotation_convention_and_euler_rates():
    roll, pitch, yaw = 0.3, -0.2, 1.1
    rx = Rotation.from_euler("x", roll).as_matrix()
    ry = Rotation.from_euler("y", pitch).as_matrix()
    rz = Rotation.from_euler("z", yaw).as_matrix()
    assert kin.rotation_matrix(roll, pitch, yaw) == pytest.approx(rx @ ry @ rz, abs=1e-15)
    # intrinsic x-y-z (MSL sequence {1,2,3})
    assert kin.rotation_matrix(roll, pitch, yaw) == pytest.approx(
        Rotation.from_euler("XYZ", [roll, pitch, yaw]).as_matrix(), abs=1e-15)
    rates = np.array([0.7, -0.4, 0.9])
    h = 1e-6
    angles = np.array([roll, pitch, yaw])
    r_dot = (kin.rotation_matrix(*(angles + h * rates))
             - kin.rotation_matrix(*(angles - h * rates))) / (2 * h)
    skew = r_dot @ kin.rotation_matrix(*angles).T
    omega = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    assert kin.euler_rate_matrix(roll, pitch) @ rates == pytest.approx(omega, abs=1e-9)


def test_split_yaw():
    yaw_p, q7 = kin.split_yaw([-2.0, -0.1, 0.0, 0.3, 3.0], 0.2)
    assert yaw_p == pytest.approx([-0.2, -0.1, 0.0, 0.2, 0.2])
    assert q7 == pytest.approx([-1.8, 0.0, 0.0, 0.1, 2.8])
    assert kin.inverse_kinematics([0, 0, 0.42, 0.02, 0.03, 2.5])[6] == 2.5


# --------------------------------------------------------------------------------------------
# inverse and forward kinematics


def test_ik_closes_every_rod_on_both_branches():
    poses = prescribed_grid(3)
    for branch in (-1, 1):
        q = kin.inverse_kinematics(poses, branch=branch)
        plate = poses.copy()
        plate[:, 5] = 0.0                                    # leg_yaw_limit = 0
        assert np.abs(kin.constraints(q[:, :6], plate)).max() < 1e-15
    other = kin.inverse_kinematics(GEOM.zero_pose, branch=1)
    # the other branch: the crank folded back over its partner, 184.2 deg away at the zero pose
    assert np.degrees(np.abs(other[:6])) == pytest.approx([180 - 2 * -2.1057] * 6, abs=1e-3)
    with pytest.raises(ValueError, match="branch"):
        kin.leg_elevations(kin.platform_points(GEOM.zero_pose), branch=0)


def test_fk_of_ik_over_a_grid_of_the_prescribed_workspace():
    # 4^5 poses over x..pitch, corners included; yaw cycles through 7 values of its range
    axes = [np.linspace(lo, hi, 4) for lo, hi in zip(LOWER[:5], UPPER[:5])]
    poses = np.array([(*p, 0.0) for p in itertools.product(*axes)])
    poses[:, 5] = np.resize(np.linspace(LOWER[5], UPPER[5], 7), len(poses))
    qs = kin.inverse_kinematics(poses)
    worst = max(np.abs(kin.forward_kinematics(q) - p).max() for q, p in zip(qs, poses))
    assert worst < 1e-10


@settings(max_examples=200, deadline=None)
@given(st.tuples(*[st.floats(lo, hi) for lo, hi in zip(LOWER, UPPER)]),
       st.floats(0.0, 0.6))
def test_fk_of_ik_on_random_poses(pose, leg_yaw_limit):
    geometry = SP7Geometry(leg_yaw_limit=leg_yaw_limit)
    pose = np.array(pose)
    q = kin.inverse_kinematics(pose, geometry)
    assert np.abs(kin.forward_kinematics(q, geometry) - pose).max() < 1e-10
    assert kin.inverse_kinematics(kin.forward_kinematics(q, geometry), geometry) == \
        pytest.approx(q, abs=1e-10)


def test_fk_on_random_poses_beyond_the_prescribed_workspace():
    rng = np.random.default_rng(7)
    lower = np.array([-0.12, -0.12, 0.33, *np.radians([-12, -11, -180])])
    upper = np.array([0.15, 0.12, 0.50, *np.radians([12, 15, 180])])
    geometry = SP7Geometry(leg_yaw_limit=math.radians(20))
    tested = 0
    for pose in rng.uniform(lower, upper, size=(400, 6)):
        try:
            q = kin.inverse_kinematics(pose, geometry)
        except kin.UnreachablePoseError:
            continue                                     # the corners are not all reachable
        tested += 1
        start = pose + rng.normal(0, [0.01, 0.01, 0.01, 0.02, 0.02, 0.02])
        assert np.abs(kin.forward_kinematics(q, geometry, initial=start) - pose).max() < 1e-10
    assert tested > 200


def test_fk_trajectory_starts_each_sample_from_the_previous_pose():
    t = np.linspace(0, 2, 241)
    poses = np.column_stack([0.04 * np.sin(t), 0.03 * np.cos(t) - 0.03, 0.42 + 0.02 * t / 2,
                             0.05 * np.sin(2 * t), -0.1 * np.sin(t), 3.0 * np.sin(t)])
    qs = kin.inverse_kinematics(poses)
    assert np.abs(kin.forward_kinematics_trajectory(qs) - poses).max() < 1e-10


def test_fk_reports_non_convergence():
    q = kin.inverse_kinematics([0.05, 0.05, 0.45, 0.08, 0.1, 0])
    with pytest.raises(kin.ForwardKinematicsError, match="did not converge in 1 Newton"):
        kin.forward_kinematics(q, max_iter=1)
    with pytest.raises(kin.ForwardKinematicsError, match="sample 1: ") as err:
        kin.forward_kinematics_trajectory([np.zeros(7), q], max_iter=1)
    assert err.value.sample == 1 and err.value.residual > 1e-3
    with pytest.raises(ValueError, match="7 joint angles"):
        kin.forward_kinematics(np.zeros(6))


def test_unreachable_pose_names_sample_and_leg():
    poses = np.tile(GEOM.zero_pose, (5, 1))
    poses[3, 2] = 0.2                                    # below the folded legs (0.26 m)
    with pytest.raises(kin.UnreachablePoseError, match="sample 3: leg 1 .*folded") as err:
        kin.inverse_kinematics(poses)
    assert (err.value.sample, err.value.leg) == (3, 1) and err.value.ratio < -1
    poses[3, 2] = 0.65                                   # beyond the stretched legs (0.64 m)
    with pytest.raises(kin.UnreachablePoseError, match="stretched"):
        kin.inverse_kinematics(poses)
    poses[3] = [0, 0, 0.401, 0, 0, math.radians(60)]     # legs alone: about +-50 deg of yaw
    with pytest.raises(kin.UnreachablePoseError):
        kin.inverse_kinematics(poses, SP7Geometry(leg_yaw_limit=math.pi))
    assert kin.inverse_kinematics(poses)[3, 6] == pytest.approx(math.radians(60))


# --------------------------------------------------------------------------------------------
# Jacobians and statics


POSES = [GEOM.zero_pose, np.array([0.03, -0.04, 0.43, 0.05, -0.08, 1.0]),
         np.array([-0.05, 0.055, 0.396, -0.087, 0.122, -3.0])]


@pytest.mark.parametrize("pose", POSES)
def test_constraint_jacobians_against_finite_differences(pose):
    q = kin.inverse_kinematics(pose)[:6] + 0.01          # off the solution: Phi != 0
    plate = pose.copy()
    plate[5] = 0.2
    j_q, j_x = kin.constraint_jacobians(q, plate)
    h = 1e-6
    fd_q = np.column_stack([(kin.constraints(q + h * e, plate) - kin.constraints(q - h * e, plate))
                            / (2 * h) for e in np.eye(6)])
    fd_x = np.column_stack([(kin.constraints(q, plate + h * e) - kin.constraints(q, plate - h * e))
                            / (2 * h) for e in np.eye(6)])
    assert j_q == pytest.approx(fd_q, abs=1e-9)
    assert np.count_nonzero(j_q - np.diag(np.diag(j_q))) == 0
    assert j_x == pytest.approx(fd_x, abs=1e-9)
    # twist form: J_X(euler) = J_X(twist) blockdiag(I, E)
    _, j_t = kin.constraint_jacobians(q, plate, wrt="twist")
    rates = kin.euler_rate_matrix(plate[3], plate[4])
    assert j_t[:, 3:] @ rates == pytest.approx(j_x[:, 3:], abs=1e-14)
    with pytest.raises(ValueError, match="wrt"):
        kin.constraint_jacobians(q, plate, wrt="quaternion")


def seat_twist_by_fk(q, k, h=1e-6):
    """Central-difference seat twist (v, omega) per unit rate of joint k, from FK."""
    e = np.zeros(7)
    e[k] = h
    p_plus, p_minus = kin.forward_kinematics(q + e), kin.forward_kinematics(q - e)
    r_plus = kin.rotation_matrix(*p_plus[3:])
    r_minus = kin.rotation_matrix(*p_minus[3:])
    omega = Rotation.from_matrix(r_plus @ r_minus.T).as_rotvec() / (2 * h)
    return np.concatenate([(p_plus[:3] - p_minus[:3]) / (2 * h), omega])


@pytest.mark.parametrize("pose", POSES)
def test_jacobian_against_finite_differences_of_fk(pose):
    q = kin.inverse_kinematics(pose)
    j = kin.jacobian(pose)
    fd = np.column_stack([seat_twist_by_fk(q, k) for k in range(7)])
    assert j == pytest.approx(fd, abs=1e-8)


@pytest.mark.parametrize("pose", POSES)
def test_joint_torques_by_virtual_work(pose):
    rng = np.random.default_rng(3)
    wrench = rng.normal(0, [300, 300, 1000, 100, 100, 50])
    tau = kin.joint_torques(pose, wrench)
    q = kin.inverse_kinematics(pose)
    h = 1e-6
    for k in range(7):
        # work of the wrench on the seat's displacement when joint k alone moves by +-h
        e = np.zeros(7)
        e[k] = h
        p_plus, p_minus = kin.forward_kinematics(q + e), kin.forward_kinematics(q - e)
        rotation = Rotation.from_matrix(kin.rotation_matrix(*p_plus[3:])
                                        @ kin.rotation_matrix(*p_minus[3:]).T).as_rotvec()
        work = wrench[:3] @ (p_plus[:3] - p_minus[:3]) + wrench[3:] @ rotation
        assert tau[k] == pytest.approx(work / (2 * h), rel=1e-7, abs=1e-6)


def test_joint_torques_holding_a_weight_at_the_zero_pose():
    tau = kin.joint_torques(GEOM.zero_pose, [0, 0, 1000.0, 0, 0, 0])
    # six equal legs; each crank lifts; the gains give the revolute signs
    assert tau[:6] == pytest.approx(GEOM.gain * abs(tau[0]))
    assert 1000 / 6 * 0.19 * 0.97 < abs(tau[0]) < 1000 / 6 * 0.19
    assert tau[6] == pytest.approx(0.0, abs=1e-12)
    tau_yaw = kin.joint_torques(GEOM.zero_pose, [0, 0, 0, 0, 0, 5.0])
    assert tau_yaw[6] == pytest.approx(5.0)              # j_vertical carries the yaw moment


# --------------------------------------------------------------------------------------------
# workspace and singularity checks


def test_workspace_error_names_sample_axis_and_bound():
    poses = np.tile(GEOM.zero_pose, (10, 1))
    poses[7, 3] = math.radians(6)
    with pytest.raises(kin.WorkspaceError) as err:
        kin.check_workspace(poses, time=np.arange(10) / 120)
    e = err.value
    assert (e.sample, e.axis, e.bound, e.workspace) == (7, "roll", "upper", "prescribed")
    assert e.limit == pytest.approx(math.radians(5)) and e.time == pytest.approx(7 / 120)
    assert "sample 7 (t = 0.0583333 s)" in str(e) and "roll = 0.10472" in str(e)
    assert "above the upper bound 0.0872665 (rad)" in str(e)
    kin.check_workspace(poses, ENTIRE_WORKSPACE)        # inside the entire workspace
    poses[2, 2] = 0.14
    with pytest.raises(kin.WorkspaceError, match=r"sample 2 leaves the entire workspace: z = "
                       r"0.14 is below the lower bound 0.15 \(m\)"):
        kin.check_workspace(poses, ENTIRE_WORKSPACE)
    poses[2, 2] = np.nan
    with pytest.raises(kin.WorkspaceError, match="sample 2 .* z = nan"):
        kin.check_workspace(poses, ENTIRE_WORKSPACE)


def test_workspace_bounds_are_inclusive_up_to_rounding():
    corners = np.array(list(itertools.product(*zip(LOWER, UPPER))))
    kin.check_workspace(corners)
    kin.check_workspace(corners + 1e-10)
    with pytest.raises(kin.WorkspaceError, match="sample 1 .*: yaw = 3.14159 is above"):
        kin.check_workspace(corners + 1e-8)


def test_prescribed_workspace_is_well_conditioned_everywhere():
    cond = kin.check_singularity(prescribed_grid(5))
    assert cond.max() < 5.0


def test_singularity_error_near_folded_legs():
    poses = np.tile(GEOM.zero_pose, (6, 1))
    poses[:, 2] = [0.401, 0.35, 0.30, 0.27, 0.2605, 0.2601]
    with pytest.raises(kin.SingularityError, match=r"sample 4: .*condition number of the "
                       r"constraint Jacobian 35.1\d* > threshold 25") as err:
        kin.check_singularity(poses)
    assert err.value.sample == 4 and err.value.threshold == kin.SINGULARITY_THRESHOLD
    assert kin.check_singularity(poses[:4]).max() < 10
    assert kin.check_singularity(poses, threshold=1e3)[-1] > 75
