"""SP7 trajectories (models/sp7/trajectories.py): the 41 test trajectories, their axes, bounds
and flags (found by acausal.analysis), the Cartesian file format and the joint table file."""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from acausal.analysis import find_flags
from acausal.library.blocks.tables.table_data import read_modelica_text_table
from sp7 import kinematics as kin
from sp7 import trajectories as tr
from sp7.geometry import ENTIRE_WORKSPACE, PRESCRIBED_WORKSPACE, SP7Geometry, Workspace

GEOM = SP7Geometry()
LOWER = np.array(PRESCRIBED_WORKSPACE.lower)
UPPER = np.array(PRESCRIBED_WORKSPACE.upper)
REST = GEOM.zero_pose


@functools.lru_cache(maxsize=None)
def trajectory(name):
    return tr.make_test_trajectory(name)


@functools.lru_cache(maxsize=None)
def table(name):
    return tr.joint_table(trajectory(name))


def test_the_41_names():
    names = tr.TEST_TRAJECTORIES
    assert len(names) == 41 == len(set(names))
    sizes = [name.count("-") + 1 for name in names]
    assert [sizes.count(n) for n in (1, 2, 3)] == [6, 15, 20]
    assert names[:6] == tr.AXES
    assert "TranslationX-RotationX-RotationZ" in names
    for bad in ("TranslationW", "RotationX-RotationX", "RotationX-RotationY-RotationZ-"
                "TranslationX", ""):
        with pytest.raises(ValueError, match="not a test trajectory"):
            tr.make_test_trajectory(bad)


@pytest.mark.parametrize("name", tr.TEST_TRAJECTORIES)
def test_test_trajectory_axes_bounds_and_timing(name):
    traj = trajectory(name)
    t, pose = traj.time, traj.pose
    assert len(t) == 38 * 120 + 1 and t[-1] == 38.0
    assert np.diff(t) == pytest.approx(np.full(len(t) - 1, 1 / 120), abs=1e-12)
    assert pose[0] == pytest.approx(REST) and pose[-1] == pytest.approx(REST, abs=1e-12)
    kin.check_workspace(pose)
    harmonic = (t >= 4.0) & (t <= 34.0)
    chosen = [tr.AXES.index(axis) for axis in name.split("-")]
    for j in range(6):
        values = pose[harmonic, j]
        if j in chosen:                                  # min and max of the workspace, reached
            assert values.min() == pytest.approx(LOWER[j], abs=1e-12)
            assert values.max() == pytest.approx(UPPER[j], abs=1e-12)
        else:
            assert values == pytest.approx(np.full(values.size, REST[j]), abs=1e-15)
    # the flags are pure heave: every other axis rests outside the harmonic part
    assert pose[~harmonic][:, [0, 1, 3, 4, 5]] == pytest.approx(0.0, abs=1e-15)
    z = pose[:, 2]
    assert z[t == 1.0] == pytest.approx(0.396) and z[t == 37.0] == pytest.approx(0.451)
    holds = ((t >= 2.0) & (t <= 4.0)) | ((t >= 34.0) & (t <= 36.0))
    assert z[holds] == pytest.approx(0.401)
    # forward differences
    assert traj.velocity[:-1] == pytest.approx(np.diff(pose, axis=0) * 120, rel=1e-9, abs=1e-9)
    assert traj.velocity[-1] == pytest.approx(traj.velocity[-2])
    # continuous velocity: per sample it changes by at most the largest acceleration (yaw:
    # 2 pi (2 pi f)^2 = 2.5 rad/s^2) times 1/120 s; a velocity jump would be 100 times more
    largest_step = 1.01 * 2 * np.pi * (0.2 * np.pi) ** 2 / 120
    assert np.abs(np.diff(traj.velocity, axis=0)).max() < largest_step


def test_harmonic_formula():
    traj = trajectory("TranslationZ-RotationZ")
    t, z, yaw = traj.time, traj.pose[:, 2], traj.pose[:, 5]
    k = (t > 4.0) & (t < 34.0)
    s = np.sin(2 * np.pi * 0.1 * (t[k] - 4.0))
    assert z[k] == pytest.approx(np.where(s >= 0, 0.401 + 0.050 * s * s, 0.401 - 0.005 * s * s))
    assert yaw[k] == pytest.approx(np.pi * np.sign(s) * s * s)
    assert yaw[t == 6.5] == pytest.approx(np.pi) and yaw[t == 11.5] == pytest.approx(-np.pi)
    # fastest axis: yaw at pi * 2 pi f = 1.97 rad/s, below j_vertical's 3000 rpm / 119
    assert np.abs(traj.velocity[:, 5]).max() == pytest.approx(2 * np.pi ** 2 * 0.1, rel=1e-3)
    assert np.abs(traj.velocity[:, 5]).max() < 3000 * 2 * np.pi / 60 / 119
    # flag ramps: half cosines
    head = t <= 2.0
    assert z[head] == pytest.approx(0.401 - 0.005 * np.sin(np.pi * t[head] / 2) ** 2)


@pytest.mark.parametrize("name", tr.TEST_TRAJECTORIES)
def test_flags_are_found_at_their_times(name):
    """The validation tools find the head flag at 1 s and the tail flag at 37 s, in the
    Cartesian heave and in joint space (mean of the six leg columns of the table)."""
    traj = trajectory(name)
    cartesian = find_flags(traj.time, traj.pose[:, 2], prominence=0.002)
    assert cartesian.head == pytest.approx(1.0, abs=2e-3)
    assert cartesian.tail == pytest.approx(37.0, abs=2e-3)
    joints = table(name)
    joint = find_flags(joints[:, 0], tr.heave_signal(joints), prominence=math.radians(0.5))
    assert joint.head == pytest.approx(1.0, abs=2e-3)
    assert joint.tail == pytest.approx(37.0, abs=2e-3)


def test_cartesian_file_round_trip(tmp_path):
    traj = trajectory("TranslationX-RotationX-RotationZ")
    path = tmp_path / "traj.txt"
    tr.write_cartesian(path, traj)
    lines = path.read_text().splitlines()
    assert lines[0] == "timestamp x y z roll pitch yaw vx vy vz wx wy wz"
    assert len(lines) == 1 + len(traj.time) and len(lines[1].split()) == 13
    back = tr.read_cartesian(path)
    assert np.array_equal(back.as_array(), traj.as_array())    # bit-identical
    # without header, comma separated, comments and blank lines
    rows = traj.as_array()[:5]
    text = "\n".join(", ".join(repr(float(v)) for v in row) for row in rows)
    path.write_text("# SP7\n\n" + text + "\n")
    assert np.array_equal(tr.read_cartesian(path).as_array(), rows)


@pytest.mark.parametrize("text, message", [
    ("timestamp x y z roll pitch yaw vx vy vz wx wy\n0 " + "0 " * 12, r":1: header must be"),
    ("0 " + "0 " * 12 + "\n0.1 0 0\n", r":2: 3 fields, expected 13"),
    ("0 " + "0 " * 12 + "\n0.1 " + "0 " * 5 + "nan " + "0 " * 6 + "\n",
     r":2: column yaw: 'nan' is not a finite number"),
    ("# c\n0 " + "0 " * 12 + "\n0.1 " + "0 " * 12 + "\n0.1 " + "0 " * 12 + "\n",
     r":4: timestamp 0.1 does not increase"),
    ("0 " + "0 " * 12 + "\n", r"1 samples, a trajectory needs at least 2"),
])
def test_cartesian_file_errors(tmp_path, text, message):
    path = tmp_path / "bad.txt"
    path.write_text(text)
    with pytest.raises(tr.TrajectoryFileError, match=message):
        tr.read_cartesian(path)


def test_cartesian_trajectory_checks():
    with pytest.raises(ValueError, match="time must increase"):
        tr.CartesianTrajectory.from_poses([0.0, 0.0, 1.0], np.zeros((3, 6)))
    with pytest.raises(ValueError, match="pose"):
        tr.CartesianTrajectory.from_poses([0.0, 1.0], np.zeros((2, 5)))


def test_joint_table_file_is_readable_by_the_table_reader(tmp_path):
    name = "TranslationX-RotationX-RotationZ"
    path = tmp_path / f"{name}.joints.txt"
    written = tr.write_joint_table(path, trajectory(name))
    assert path.read_text().startswith("#1\n# SP7 joint-space trajectory")
    back = read_modelica_text_table(path, tr.JOINT_TABLE_NAME)
    assert np.array_equal(back, written) and back.shape == (4561, 8)
    assert back[0, 0] == 0.0 and back[-1, 0] == 38.0
    assert back[0, 1:] == pytest.approx(0.0, abs=1e-15)      # zeros at the zero pose
    assert back[:, 7] == pytest.approx(trajectory(name).pose[:, 5])   # q7 takes the yaw
    # the table holds g_i q_i; FK of the joint angles gives the poses back
    q = np.column_stack([back[:, 1:7] * GEOM.gain, back[:, 7]])
    assert np.abs(kin.forward_kinematics_trajectory(q[::40]) - trajectory(name).pose[::40]
                  ).max() < 1e-10


def test_pure_heave_moves_all_six_table_columns_alike():
    joints = table("TranslationZ")
    assert np.ptp(joints[:, 1:7], axis=1) == pytest.approx(0.0, abs=1e-14)
    assert joints[:, 1].min() == pytest.approx(math.radians(-1.55), abs=1e-3)
    assert joints[:, 1].max() == pytest.approx(math.radians(14.57), abs=1e-3)


def test_joint_table_time_starts_at_zero_and_checks_the_trajectory():
    traj = trajectory("RotationX")
    shifted = tr.CartesianTrajectory(traj.time + 100.0, traj.pose, traj.velocity)
    assert tr.joint_table(shifted)[:, 0] == pytest.approx(traj.time)
    wider = Workspace("wider", lower=(-0.1, -0.1, 0.30, -0.21, -0.2, -3.2),
                      upper=(0.1, 0.1, 0.50, 0.21, 0.2, 3.2))
    wide = tr.make_test_trajectory("RotationX", workspace=wider)
    with pytest.raises(kin.WorkspaceError, match=r"sample 18 \(t = 0.15 s\) leaves the "
                       r"prescribed workspace: z = 0.395\d* is below the lower bound 0.396"):
        tr.joint_table(wide)
    assert np.degrees(tr.joint_table(wide, workspace=wider)[:, 1:7]).max() > 30
    with pytest.raises(kin.SingularityError, match="> threshold 5"):    # 5.85 at roll 12 deg
        tr.joint_table(wide, workspace=wider, singularity_threshold=5.0)
    # the entire workspace is not reachable at its edges: the head flag to 0.15 m folds the legs
    entire = tr.make_test_trajectory("RotationX", workspace=ENTIRE_WORKSPACE)
    with pytest.raises(kin.UnreachablePoseError, match="folded"):
        tr.joint_table(entire, workspace=ENTIRE_WORKSPACE)


def test_write_test_trajectories(tmp_path):
    paths = tr.write_test_trajectories(tmp_path)
    assert sorted(paths) == sorted(tr.TEST_TRAJECTORIES)
    cartesian, joints = paths["TranslationX-RotationX-RotationZ"]
    assert np.array_equal(tr.read_cartesian(cartesian).as_array(),
                          trajectory("TranslationX-RotationX-RotationZ").as_array())
    assert np.array_equal(read_modelica_text_table(joints, tr.JOINT_TABLE_NAME),
                          table("TranslationX-RotationX-RotationZ"))
