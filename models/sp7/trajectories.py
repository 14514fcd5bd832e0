"""SP7 trajectories: the Cartesian file format, the joint-space table, the 41 test trajectories.

Cartesian trajectories
----------------------
The platform's controller takes one row per sample at 120 Hz::

    timestamp x y z roll pitch yaw vx vy vz wx wy wz        (s, m, rad, m/s, rad/s)

x y z roll pitch yaw is the seat pose of :mod:`kinematics` (R = Rx(roll) Ry(pitch) Rz(yaw)).
Velocities are forward differences of the sampled pose, v[k] = (p[k+1] - p[k]) /
(t[k+1] - t[k]); the last sample repeats the last difference. Chosen: **wx wy wz are
Euler-angle rates** d(roll, pitch, yaw)/dt, because that is exactly what forward differences of
the pose columns give; the angular velocity follows as omega = E(roll, pitch) (wx, wy, wz)
(:func:`kinematics.euler_rate_matrix`).

File layout written by :func:`write_cartesian` and read by :func:`read_cartesian`: UTF-8
text, an optional header line holding exactly the 13 column names, then one sample per line,
13 numbers separated by blanks, tabs or commas; empty lines and lines starting with ``#`` are
ignored. Written numbers are the shortest strings that read back bit-identical. Timestamps
must increase.

Joint-space table
-----------------
:func:`joint_table` turns a Cartesian trajectory into the CombiTimeTable matrix of the model:
8 columns ``time, g_1 q_1 .. g_6 q_6, q_7`` (s, rad) with q from
:func:`kinematics.inverse_kinematics` and the gains g = [+1, -1, +1, -1, +1, -1]: the model
multiplies columns 2..7 by the same gains (g_i^2 = 1) to get the revolute set-points, so the
table holds each crank's elevation change (equal for all legs in pure heave) and zeros at the
zero pose. Time is the timestamp minus the first timestamp (the experiment starts at 0 and
stops at the table's last time). :func:`write_joint_table` writes it with
``write_modelica_text_table`` under :data:`JOINT_TABLE_NAME`.

Test trajectories
-----------------
41 trajectories, one for every set of 1, 2 or 3 of the six axes, named by joining the axes in
the order of :data:`AXES` with ``-`` (``TranslationX-RotationX-RotationZ``). All start and end
at the zero pose, sampled at 120 Hz, 38 s:

* head flag, 0..4 s: pure heave from the zero height z0 down to the workspace's lower heave
  bound in 1 s and back in 1 s, hold 2 s;
* harmonic motion, 4..34 s, on each chosen axis j (rest value r_j of the zero pose, bounds
  lo_j <= r_j <= hi_j of the workspace), s = sin(2 pi f (t - 4 s)), f = 0.1 Hz::

      p_j = r_j + (hi_j - r_j) s^2     if s >= 0
      p_j = r_j - (r_j - lo_j) s^2     if s < 0

  three cycles, each an excursion from the rest value to the upper bound and back (5 s) and one
  to the lower bound and back (5 s), all chosen axes in phase (so the corners of the workspace
  are visited);
* tail flag, 34..38 s: hold 2 s, pure heave up to the upper heave bound in 1 s, back in 1 s.

Chosen (not published): the harmonic formula above, because it reaches exactly min and max on
every axis although heave rests at 0.401 m, 5 mm above its lower bound and 50 mm below its
upper one (a plain sine about the middle could not start at the rest value at rest), joins the
holds with continuous velocity (every excursion starts and ends at rest), and is a raised
cosine, s^2 = (1 - cos(4 pi f t)) / 2. f = 0.1 Hz keeps the fastest axis, yaw +-180 deg, at
pi * 2 pi f = 1.97 rad/s, inside j_vertical's 2.64 rad/s (3000 rpm / 119). Flag ramps: half
cosines, z = z0 + (bound - z0) (1 - cos(pi tau / 1 s)) / 2 down and the mirror image back,
the same shape as the harmonic (a raised-cosine bump of 2 s with its extremum at 1 s).
"""
from __future__ import annotations

import itertools
import math
import os
from dataclasses import dataclass

import numpy as np

from acausal.library.blocks.tables.table_data import write_modelica_text_table

from .geometry import PRESCRIBED_WORKSPACE, SP7Geometry, Workspace
from .kinematics import (DEFAULT_GEOMETRY, SINGULARITY_THRESHOLD, check_singularity,
                         check_workspace, inverse_kinematics)

__all__ = [
    "SAMPLE_RATE", "CARTESIAN_COLUMNS", "AXES", "JOINT_TABLE_NAME", "HARMONIC_FREQUENCY",
    "HARMONIC_DURATION", "FLAG_RAMP", "FLAG_HOLD", "TrajectoryFileError", "CartesianTrajectory",
    "read_cartesian", "write_cartesian", "joint_table", "write_joint_table", "heave_signal",
    "TEST_TRAJECTORIES", "make_test_trajectory", "write_test_trajectories",
]

#: samples per second of the platform's Cartesian trajectories [Hz]
SAMPLE_RATE = 120.0
CARTESIAN_COLUMNS = ("timestamp", "x", "y", "z", "roll", "pitch", "yaw",
                     "vx", "vy", "vz", "wx", "wy", "wz")
#: the six axes of the test trajectories, in pose order (x y z roll pitch yaw)
AXES = ("TranslationX", "TranslationY", "TranslationZ", "RotationX", "RotationY", "RotationZ")
#: name of the matrix in the joint-space table file (CombiTimeTable ``tableName``)
JOINT_TABLE_NAME = "joints"
HARMONIC_FREQUENCY = 0.1        # Hz
HARMONIC_DURATION = 30.0        # s
FLAG_RAMP = 1.0                 # s, each ramp of a flag
FLAG_HOLD = 2.0                 # s, the hold between a flag and the harmonic motion
#: the 41 test trajectory names: every set of 1, 2 or 3 of :data:`AXES`, in combination order
TEST_TRAJECTORIES = tuple("-".join(combo) for n in (1, 2, 3)
                          for combo in itertools.combinations(AXES, n))


class TrajectoryFileError(ValueError):
    """A Cartesian trajectory file could not be read: ``path``, ``line`` (1-based or None),
    ``reason``."""

    def __init__(self, reason, path, line=None):
        self.reason, self.path, self.line = reason, os.fspath(path), line
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {reason}")


@dataclass
class CartesianTrajectory:
    """Samples of the seat pose: ``time`` (N,) [s], ``pose`` (N, 6) [m, rad] and ``velocity``
    (N, 6) [m/s, rad/s; Euler-angle rates], the columns of the file format."""

    time: np.ndarray
    pose: np.ndarray
    velocity: np.ndarray

    def __post_init__(self):
        self.time = np.asarray(self.time, dtype=float)
        self.pose = np.asarray(self.pose, dtype=float)
        self.velocity = np.asarray(self.velocity, dtype=float)
        n = len(self.time)
        if self.time.ndim != 1 or n < 2:
            raise ValueError("a trajectory needs a 1-D time array of at least 2 samples")
        if self.pose.shape != (n, 6) or self.velocity.shape != (n, 6):
            raise ValueError(f"pose and velocity must have shape ({n}, 6), got "
                             f"{self.pose.shape} and {self.velocity.shape}")
        _check_increasing(self.time)

    @classmethod
    def from_poses(cls, time, pose) -> "CartesianTrajectory":
        """The trajectory with forward-difference velocities v[k] = (p[k+1] - p[k]) /
        (t[k+1] - t[k]), the last sample repeating the last difference."""
        time = np.asarray(time, dtype=float)
        pose = np.asarray(pose, dtype=float)
        if time.ndim != 1 or len(time) < 2 or pose.shape != (len(time), 6):
            raise ValueError(f"need time (N,) with N >= 2 and pose (N, 6), got {time.shape} "
                             f"and {pose.shape}")
        _check_increasing(time)
        velocity = np.diff(pose, axis=0) / np.diff(time)[:, None]
        return cls(time, pose, np.vstack([velocity, velocity[-1:]]))

    def as_array(self) -> np.ndarray:
        """The (N, 13) matrix of :data:`CARTESIAN_COLUMNS`."""
        return np.column_stack([self.time, self.pose, self.velocity])


def _check_increasing(time) -> None:
    step = np.diff(time)
    if not np.all(step > 0):
        k = int(np.nonzero(~(step > 0))[0][0])
        raise ValueError(f"time must increase: sample {k + 1} (t = {float(time[k + 1])!r}) "
                         f"does not follow sample {k} (t = {float(time[k])!r})")


def write_cartesian(path, trajectory: CartesianTrajectory) -> None:
    """Write ``trajectory`` in the Cartesian file format (header line, one sample per line)."""
    lines = [" ".join(CARTESIAN_COLUMNS)]
    lines += [" ".join(repr(float(v)) for v in row) for row in trajectory.as_array()]
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write("\n".join(lines) + "\n")


def read_cartesian(path) -> CartesianTrajectory:
    """Read a Cartesian trajectory file (see the module docstring).

    Raises :class:`TrajectoryFileError` naming the line for a header that is not the 13 column
    names, a row without 13 fields, a field that is not a finite number, a timestamp that does
    not increase, or a file with fewer than 2 samples.
    """
    try:
        with open(path, encoding="utf-8-sig") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise TrajectoryFileError(f"cannot read the file: {exc}", path) from exc
    rows, lines, header_seen = [], [], False
    for lineno, raw in enumerate(text.splitlines(), start=1):
        fields = raw.replace(",", " ").split()
        if not fields or fields[0].startswith("#"):
            continue
        if not rows and not header_seen and not _is_number(fields[0]):
            if tuple(fields) != CARTESIAN_COLUMNS:
                raise TrajectoryFileError(
                    f"header must be '{' '.join(CARTESIAN_COLUMNS)}', found '{raw.strip()}'",
                    path, lineno)
            header_seen = True
            continue
        if len(fields) != len(CARTESIAN_COLUMNS):
            raise TrajectoryFileError(f"{len(fields)} fields, expected "
                                      f"{len(CARTESIAN_COLUMNS)} ({' '.join(CARTESIAN_COLUMNS)})",
                                      path, lineno)
        bad = [(c, f) for c, f in zip(CARTESIAN_COLUMNS, fields) if not _is_number(f)]
        if bad:
            raise TrajectoryFileError(f"column {bad[0][0]}: '{bad[0][1]}' is not a finite "
                                      "number", path, lineno)
        rows.append([float(f) for f in fields])
        lines.append(lineno)
    data = np.array(rows, dtype=float).reshape(-1, len(CARTESIAN_COLUMNS))
    if len(data) < 2:
        raise TrajectoryFileError(f"{len(data)} samples, a trajectory needs at least 2", path)
    step = np.diff(data[:, 0])
    if not np.all(step > 0):
        k = int(np.nonzero(~(step > 0))[0][0]) + 1
        raise TrajectoryFileError(f"timestamp {float(data[k, 0])!r} does not increase "
                                  f"(previous {float(data[k - 1, 0])!r})", path, lines[k])
    return CartesianTrajectory(data[:, 0], data[:, 1:7], data[:, 7:13])


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def joint_table(trajectory: CartesianTrajectory, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                workspace: Workspace = PRESCRIBED_WORKSPACE,
                singularity_threshold: float = SINGULARITY_THRESHOLD) -> np.ndarray:
    """The joint-space table (N, 8): ``time - time[0], g_1 q_1 .. g_6 q_6, q_7`` [s, rad].

    Every sample is first checked against ``workspace`` (:class:`kinematics.WorkspaceError`
    naming sample, time, axis and bound) and for singularity
    (:class:`kinematics.SingularityError`, condition number above ``singularity_threshold``).
    """
    check_workspace(trajectory.pose, workspace, time=trajectory.time)
    check_singularity(trajectory.pose, geometry, singularity_threshold)
    q = inverse_kinematics(trajectory.pose, geometry)
    return np.column_stack([trajectory.time - trajectory.time[0], q[:, :6] * geometry.gain,
                            q[:, 6]])


def write_joint_table(path, trajectory: CartesianTrajectory,
                      geometry: SP7Geometry = DEFAULT_GEOMETRY,
                      workspace: Workspace = PRESCRIBED_WORKSPACE,
                      table_name: str = JOINT_TABLE_NAME) -> np.ndarray:
    """Write :func:`joint_table` as a Modelica text table file (matrix ``table_name``);
    returns the table."""
    table = joint_table(trajectory, geometry, workspace)
    write_modelica_text_table(path, {table_name: table}, comment=(
        "SP7 joint-space trajectory: time [s], g_i*q_i of legs 1..6 [rad] "
        f"(gains {list(geometry.gains)}), q_7 of j_vertical [rad]"))
    return table


def heave_signal(table) -> np.ndarray:
    """Mean of the six leg columns of a joint table (N, 8) [rad]: the flag signal in joint
    space (pure heave moves all six g_i q_i alike; the other axes nearly cancel in the mean)."""
    return np.asarray(table, dtype=float)[:, 1:7].mean(axis=1)


# ---------------------------------------------------------------------------------------------
# test trajectories


def _parse_name(name: str) -> list:
    parts = name.split("-")
    unknown = [p for p in parts if p not in AXES]
    if unknown or len(set(parts)) != len(parts) or not 1 <= len(parts) <= 3:
        raise ValueError(f"{name!r} is not a test trajectory: give 1 to 3 different axes of "
                         f"{', '.join(AXES)} joined by '-' (e.g. "
                         "'TranslationX-RotationX-RotationZ')")
    return [AXES.index(p) for p in parts]


def _bump(tau, extent):
    """Raised-cosine excursion of ``extent`` over tau in [0, 2] (s): extremum at tau = 1."""
    return extent * np.sin(0.5 * np.pi * tau) ** 2


def make_test_trajectory(name: str, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                    workspace: Workspace = PRESCRIBED_WORKSPACE) -> CartesianTrajectory:
    """The test trajectory ``name`` (module docstring: flags, harmonic, 120 Hz, 38 s)."""
    axes = _parse_name(name)
    rest = geometry.zero_pose
    lower, upper = np.asarray(workspace.lower), np.asarray(workspace.upper)
    if np.any(rest < lower) or np.any(rest > upper):
        raise ValueError(f"the zero pose {rest.tolist()} lies outside the {workspace.name} "
                         "workspace")
    head = 2 * FLAG_RAMP + FLAG_HOLD
    duration = head + HARMONIC_DURATION + FLAG_HOLD + 2 * FLAG_RAMP
    t = np.arange(round(duration * SAMPLE_RATE) + 1) / SAMPLE_RATE
    pose = np.tile(rest, (len(t), 1))

    in_head = t <= 2 * FLAG_RAMP
    pose[in_head, 2] += _bump(t[in_head] / FLAG_RAMP, lower[2] - rest[2])
    tail_start = head + HARMONIC_DURATION + FLAG_HOLD
    in_tail = t >= tail_start
    pose[in_tail, 2] += _bump((t[in_tail] - tail_start) / FLAG_RAMP, upper[2] - rest[2])

    in_harmonic = (t >= head) & (t <= head + HARMONIC_DURATION)
    s = np.sin(2 * np.pi * HARMONIC_FREQUENCY * (t[in_harmonic] - head))
    for j in axes:
        reach = np.where(s >= 0, upper[j] - rest[j], rest[j] - lower[j])
        pose[in_harmonic, j] = rest[j] + np.sign(s) * reach * s * s
    return CartesianTrajectory.from_poses(t, pose)


def write_test_trajectories(folder, geometry: SP7Geometry = DEFAULT_GEOMETRY,
                            workspace: Workspace = PRESCRIBED_WORKSPACE) -> dict:
    """Write the 41 test trajectories into ``folder``: ``<name>.txt`` (Cartesian) and
    ``<name>.joints.txt`` (joint table). Returns ``{name: (cartesian path, table path)}``."""
    os.makedirs(folder, exist_ok=True)
    paths = {}
    for name in TEST_TRAJECTORIES:
        trajectory = make_test_trajectory(name, geometry, workspace)
        cartesian = os.path.join(folder, f"{name}.txt")
        table = os.path.join(folder, f"{name}.joints.txt")
        write_cartesian(cartesian, trajectory)
        write_joint_table(table, trajectory, geometry, workspace)
        paths[name] = (cartesian, table)
    return paths
