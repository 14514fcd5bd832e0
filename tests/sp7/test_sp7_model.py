"""The SP7 simulation model (models/sp7.py): structure, statics against tau = J^T F, loop
closure and forward kinematics over the default trajectory, tracking of the set-points,
determinism, and the main job through the CLI."""
from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from acausal.cli import load_module
from acausal.compiler.pipeline import compile_model
from acausal.library.blocks.tables.table_data import read_modelica_text_table
from acausal.library.mechanics.multibody.world import g_n
from acausal.simulate import simulate
from sp7 import kinematics as kin
from sp7 import trajectories as tr
from sp7.geometry import SP7Geometry
from sp7.parameters import CRANK_MASS, PLATE, SEAT

ROOT = Path(__file__).resolve().parents[2]
MODEL_FILE = ROOT / "models" / "sp7.py"
GEOM = SP7Geometry()
SP7_MODULE = load_module(str(MODEL_FILE))
SP7 = SP7_MODULE.SP7
LEGS = [f"mechanics.legs.leg[{i}].revolute" for i in range(1, 7)]
JOINTS = [f"{leg}.phi" for leg in LEGS] + ["mechanics.platform.j_vertical.phi"]
FRAME = "mechanics.platform.frame_plate"


def _write_table(path, table):
    from acausal.library.blocks.tables.table_data import write_modelica_text_table
    write_modelica_text_table(str(path), {tr.JOINT_TABLE_NAME: np.asarray(table, dtype=float)})
    return str(path)


@pytest.fixture(scope="module")
def compiled():
    return compile_model(SP7)


@pytest.fixture(scope="module")
def default_run(compiled):
    """The default trajectory (TranslationX-RotationX-RotationZ), the whole 38 s."""
    return simulate(compiled, variable_filter=SP7_MODULE.OUTPUT_FILTER)


def _joints(res):
    return np.column_stack([res[n] for n in JOINTS])


def _plate_frames(res):
    r0 = np.column_stack([res[f"{FRAME}.r_0[{k}]"] for k in (1, 2, 3)])
    T = np.stack([[res[f"{FRAME}.R.T[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
    return r0, np.moveaxis(T, -1, 0)          # (N, 3), (N, 3, 3): v_plate = T v_world


def test_structure_as_published(compiled):
    """Six leg angles and speeds, j_vertical, and per axis the controller and motor states;
    the plate is the root of its own tree (the rods pass no orientation)."""
    names = compiled.emitted.x_names
    for leg in LEGS:
        assert f"{leg}.phi" in names and f"{leg}.w" in names
    assert "mechanics.platform.j_vertical.phi" in names
    assert sum(n.endswith("dcpm.la.i") for n in names) == 7
    assert sum(n.endswith("positionController.I.y") for n in names) == 7
    assert "mechanics.platform.plate.body.frame_a.R" in compiled.flat.graph.roots
    assert compiled.experiment.tolerance == 1e-6
    assert compiled.experiment.interval == pytest.approx(0.011104617182934, abs=0)


def test_default_table_file_is_the_generated_test_trajectory():
    """models/sp7/data holds exactly what sp7.trajectories writes for the default name."""
    stored = read_modelica_text_table(SP7_MODULE.DEFAULT_TRAJECTORY, tr.JOINT_TABLE_NAME)
    fresh = tr.joint_table(tr.make_test_trajectory("TranslationX-RotationX-RotationZ"))
    assert np.array_equal(np.asarray(stored), fresh)


def test_holding_torques_match_jacobian_transpose_statics(tmp_path):
    """At the zero pose, settled (the model starts in steady state and the table holds
    zeros), the joint torques equal J^T F for the weight of plate and seat plus the weight
    of each crank about its joint, to 1e-4 relative."""
    table = np.zeros((2, 8))
    table[1, 0] = 2.0
    model = SP7(trajectoryFile=_write_table(tmp_path / "zero.txt", table))
    res = simulate(model, stop_time=1.0, variable_filter=r"revolute\.tau$|j_vertical\.tau$")
    weight = (PLATE["m"] + SEAT["m"]) * g_n
    tau = kin.joint_torques(GEOM.zero_pose, [0.0, 0.0, weight, 0.0, 0.0, 0.0], GEOM)
    a0 = GEOM.zero_crank_elevation
    crank = GEOM.crank_length * (math.cos(a0) * GEOM.crank_directions +
                                 math.sin(a0) * np.array([0.0, 0.0, 1.0]))
    gravity = np.array([0.0, 0.0, -CRANK_MASS * g_n])
    tau[:6] -= np.einsum("ij,ij->i", GEOM.joint_axes, np.cross(crank / 2, gravity))
    simulated = np.array([res[f"{leg}.tau"][-1] for leg in LEGS] +
                         [res["mechanics.platform.j_vertical.tau"][-1]])
    assert np.allclose(simulated[:6], tau[:6], rtol=1e-4, atol=0)
    assert abs(simulated[6]) < 1e-9              # the seat's weight is on the yaw axis
    # settled: the same at the start and after 1 s
    start = np.array([res[f"{leg}.tau"][0] for leg in LEGS])
    assert np.allclose(start, simulated[:6], rtol=1e-9)


def test_default_run_ends_at_the_end_of_the_table(default_run):
    assert default_run.status == "terminated"
    assert default_run.time[-1] == pytest.approx(38.0, abs=1e-9)


def test_loop_closure_residual_over_the_whole_run(default_run):
    """|P_i - C_i| = L from the simulated plate frame and joint angles (the kinematics
    module's formulation, independent of the model's equations), below 1e-9 m."""
    q = _joints(default_run)
    r0, T = _plate_frames(default_run)
    P = r0[:, None, :] + np.einsum("nji,kj->nki", T, GEOM.platform_housings)
    C = kin.crank_tips(q[:, :6], GEOM)
    residual = np.linalg.norm(P - C, axis=2) - GEOM.rod_length
    assert np.max(np.abs(residual)) < 1e-9


def test_forward_kinematics_of_simulated_joints_is_the_simulated_plate(default_run):
    """FK (Newton on the rods) of the simulated leg angles = the plate frame's r_0 and R of
    the simulation, to 1e-8."""
    q = _joints(default_run)
    q[:, 6] = 0.0                                  # the plate pose (no j_vertical)
    poses = kin.forward_kinematics_trajectory(q[::20], GEOM)
    r0, T = _plate_frames(default_run)
    R_fk = kin.rotation_matrix(poses[:, 3], poses[:, 4], poses[:, 5])
    assert np.max(np.abs(poses[:, :3] - r0[::20])) < 1e-8
    assert np.max(np.abs(R_fk - np.transpose(T[::20], (0, 2, 1)))) < 1e-8


def test_joints_track_their_set_points(default_run):
    """Model against set-point (the table, with the gains): leg errors below 1 deg, the
    yaw joint below 2 deg; RMS of the legs below 0.25 deg (the published accuracy of the
    model against the robot is RMSE 0.25 deg, max 1.64 deg)."""
    stored = np.asarray(read_modelica_text_table(SP7_MODULE.DEFAULT_TRAJECTORY,
                                                 tr.JOINT_TABLE_NAME))
    g = np.append(GEOM.gain, 1.0)
    t = default_run.time
    ref = np.column_stack([np.interp(t, stored[:, 0], stored[:, k + 1]) for k in range(7)]) * g
    err = np.degrees(_joints(default_run) - ref)
    assert np.max(np.abs(err[:, :6])) < 1.0
    assert np.max(np.abs(err[:, 6])) < 2.0
    assert np.sqrt(np.mean(err[:, :6] ** 2)) < 0.25


def test_motors_at_rest_and_in_motion(default_run):
    """At the start the platform rests in steady state: no back-EMF, so the armature voltage
    is Ra*i (0.12 Ohm for the legs, 1.4 Ohm for the vertical motor) and the electrical power
    Ra*i^2; during the run the currents stay inside the controllers' limits."""
    from sp7.parameters import LEG_MOTOR, VERTICAL_MOTOR
    for i in range(1, 8):
        a = f"controlUnit.axis[{i}]"
        Ra = (LEG_MOTOR if i < 7 else VERTICAL_MOTOR)["Ra"]
        v, cur, p = (default_run[f"{a}.{n}"] for n in ("voltage", "current", "power"))
        assert v[0] == pytest.approx(Ra * cur[0], rel=1e-9, abs=1e-12)
        assert p[0] == pytest.approx(Ra * cur[0] ** 2, rel=1e-9, abs=1e-12)
        assert np.max(np.abs(cur)) < (39.8 if i < 7 else 17.0)


def test_an_independent_integrator_gives_the_same_motion(compiled, default_run):
    """The first 4 s integrated by Radau IIA (acausal.solver.radau) instead of IDAS: the
    joint angles agree to 1e-5 rad and the motor currents to 1e-3 of their range (both
    integrators at the model's rtol 1e-6)."""
    res = simulate(compiled, solver="radau", stop_time=4.0,
                   variable_filter=SP7_MODULE.OUTPUT_FILTER)
    assert res.status == "ok"
    ref = default_run
    k = len(res.time) - 1                     # (the last row is the stop time, off the grid)
    assert np.array_equal(res.time[:k], ref.time[:k])
    res = {n: res[n][:k] for n in res.names}
    assert np.max(np.abs(_joints(res) - _joints(ref)[:k])) < 1e-5
    for i in range(1, 8):
        name = f"controlUnit.axis[{i}].current"
        span = np.ptp(ref[name][:k]) + 1e-3
        assert np.max(np.abs(res[name] - ref[name][:k])) < 1e-3 * span, name


def test_thirty_runs_are_bit_identical(compiled):
    first = simulate(compiled, stop_time=0.5, variable_filter=SP7_MODULE.OUTPUT_FILTER)
    for _ in range(29):
        again = simulate(compiled, stop_time=0.5, variable_filter=SP7_MODULE.OUTPUT_FILTER)
        assert again.names == first.names
        assert np.array_equal(again.time, first.time)
        assert np.array_equal(again.data, first.data)


def test_main_job_through_the_cli_writes_the_default_outputs(tmp_path):
    """`acausal simulate models/sp7.py` (here stopped at 0.5 s) writes the default filter's
    columns: 7 joint angles, R and r_0 of the plate frame, 4 quantities per axis."""
    out = tmp_path / "sp7.csv"
    proc = subprocess.run([sys.executable, "-m", "acausal.cli", "simulate", str(MODEL_FILE),
                           "--stop-time", "0.5", "--output", str(out), "--quiet"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert proc.returncode == 0, proc.stderr
    with open(out) as f:
        header = next(csv.reader(f))
    assert header[0] == "time"
    assert set(JOINTS) <= set(header)
    assert sum(h.startswith(f"{FRAME}.R.T[") for h in header) == 9
    assert sum(h.startswith(f"{FRAME}.r_0[") for h in header) == 3
    assert sum(h.startswith("controlUnit.axis[") for h in header) == 28
    assert len(header) == 1 + 7 + 12 + 28


def test_a_missing_trajectory_file_names_the_model_parameter(tmp_path):
    """The table file is the model's trajectoryFile: the error says so (the table's own
    fileName cannot be set from the command line) and there is no traceback."""
    proc = subprocess.run([sys.executable, "-m", "acausal.cli", "simulate", str(MODEL_FILE),
                           "--param", 'trajectoryFile="nope.txt"', "--stop-time", "0.1",
                           "--output", str(tmp_path / "x.csv")],
                          capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert proc.returncode == 2
    assert "nope.txt: cannot open table file" in proc.stderr
    assert "--param trajectoryFile=VALUE" in proc.stderr and "Traceback" not in proc.stderr
