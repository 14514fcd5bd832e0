"""The SP7 validation study: the 41 test trajectories simulated, compared, tested, reported.

For every trajectory (sp7.trajectories.TEST_TRAJECTORIES, or a chosen subset):

1. the Cartesian trajectory and its joint table are written to ``OUT/trajectories``;
2. models/sp7.py simulates it (trajectoryFile = the table); the result (default output
   filter) goes to ``OUT/results/<name>.csv``;
3. the simulated joint angles are compared with the reference: the set-points of the table
   (times the gains), or, with ``recorded``, a recorded log ``<recorded>/<name>.csv`` (a
   header line, then time and the 7 joint angles [s, rad], as a robot's logger writes them).
   A recorded log is put on the model's clock by the flags (acausal.analysis.find_flags on
   the heave signal, the mean of g_i q_i of the legs, then align_to_flags);
4. both are resampled to 60 Hz on their common time span; joint errors in degrees; the seat
   pose of the simulation (the plate frame's r_0 and R with q7) is compared with the desired
   Cartesian pose (position error in mm, orientation error in degrees: the angle of
   R_desired^T R_simulated).

The pooled joint errors of all trajectories give the statistics table (RMSE, median, 95th and
99.7th percentiles, mean, variance, max), the average error test (H0: mean <= 0.5 deg) and the
maximum permissible error test (H0: max <= 2 deg), as in the published protocol. The report
``OUT/report.md`` holds them with one line per trajectory; ``OUT/plots`` the per-joint error
plots of each trajectory and a box plot of the pooled errors per joint.

Runs go in parallel over ``jobs`` processes (default: the available cores); each run is
deterministic, so the report does not depend on ``jobs``.
"""
from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from acausal.analysis import (align_to_flags, average_error_test, common_grid,
                              error_statistics, find_flags, maximum_error_test,
                              plot_error_boxplot, plot_errors, resample)

from . import kinematics as kin
from . import trajectories as tr
from .geometry import SP7Geometry

MODEL_FILE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                          "sp7.py")
JOINT_LABELS = [f"q{i}" for i in range(1, 8)]
RATE = 60.0
MEAN_LIMIT, MAX_LIMIT = 0.5, 2.0      # deg, the published AET and MPET thresholds


@dataclass
class TrajectoryOutcome:
    """What one run gives: the 60 Hz grid [s], joint errors (N, 7) [deg], seat position
    errors (N,) [mm] and orientation errors (N,) [deg], the run's status and wall time."""
    name: str
    grid: np.ndarray
    joint_errors: np.ndarray
    position_errors: np.ndarray
    orientation_errors: np.ndarray
    status: str
    wall_time: float


def read_recorded_log(path) -> tuple[np.ndarray, np.ndarray]:
    """(time (N,), joints (N, 7)) of a recorded log: comma- or blank-separated, lines
    starting with '#' ignored, an optional header line (the first other line, when it is not
    numeric), then time and q1..q7 [s, rad] per line."""
    rows, header_seen = [], False
    with open(path) as f:
        for number, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            fields = [v for v in (text.split(",") if "," in text else text.split()) if v.strip()]
            try:
                values = [float(v) for v in fields]
            except ValueError:
                if rows or header_seen:
                    raise ValueError(f"{path}:{number}: expected 8 numbers (time and 7 joint "
                                     f"angles), got {text!r}") from None
                header_seen = True
                continue
            if len(values) != 8:
                raise ValueError(f"{path}:{number}: expected 8 numbers (time and 7 joint "
                                 f"angles), got {len(values)}")
            rows.append(values)
    data = np.array(rows)
    if len(data) < 2:
        raise ValueError(f"{path}: fewer than two samples")
    return data[:, 0], data[:, 1:]


def flag_prominence(table) -> float:
    """Half the depth of the shallower flag of a joint table (the head flag dips to the
    lower heave bound, the tail flag rises to the upper one) in the heave signal [rad]: a
    prominence both flags reach and noise does not."""
    heave, t = tr.heave_signal(table), np.asarray(table)[:, 0]
    head = -heave[t <= 2 * tr.FLAG_RAMP].min()
    tail = heave[t >= t[-1] - 2 * tr.FLAG_RAMP].max()
    return 0.5 * min(head, tail)


def flags_of(t, q, geometry: SP7Geometry, prominence: float):
    """Head and tail flag of joint samples q (N, 7) at times t (any, increasing): the heave
    signal (mean of g_i q_i of the legs) resampled to RATE, then acausal.analysis.find_flags."""
    grid = common_grid(t, rate=RATE)
    heave = resample(t, (np.asarray(q)[:, :6] * geometry.gain).mean(axis=1), grid)
    return find_flags(grid, heave, prominence)


def _last_per_instant(t):
    """Mask of the rows to keep so that time increases: of repeated times (an event in a
    result, a logger writing twice) the last row."""
    t = np.asarray(t, dtype=float)
    keep = np.append(np.diff(t) > 0, True)
    if np.any(np.diff(t[keep]) <= 0):
        raise ValueError("the times of a recording must not decrease")
    return keep


def _simulated(result):
    """(time, joints (N, 7), plate r_0 (N, 3), plate T (N, 3, 3)) of a result, one row per
    instant (of the rows an event repeats, the last: the value after the event)."""
    keep = _last_per_instant(result.time)
    joints = np.column_stack([result[f"mechanics.legs.leg[{i}].revolute.phi"]
                              for i in range(1, 7)] +
                             [result["mechanics.platform.j_vertical.phi"]])
    frame = "mechanics.platform.frame_plate"
    r0 = np.column_stack([result[f"{frame}.r_0[{k}]"] for k in (1, 2, 3)])
    T = np.moveaxis(np.stack([[result[f"{frame}.R.T[{i},{j}]"] for j in (1, 2, 3)]
                              for i in (1, 2, 3)]), -1, 0)
    return result.time[keep], joints[keep], r0[keep], T[keep]


def run_trajectory(name: str, out: str, recorded: str | None = None,
                   stop_time: float | None = None) -> TrajectoryOutcome:
    """Steps 1-4 of the module docstring for one trajectory."""
    from acausal.cli import load_module
    from acausal.compiler.pipeline import compile_model
    from acausal.simulate import SimulationError, simulate

    geometry = SP7Geometry()
    folder = os.path.join(out, "trajectories")
    os.makedirs(folder, exist_ok=True)
    trajectory = tr.make_test_trajectory(name, geometry)
    tr.write_cartesian(os.path.join(folder, f"{name}.txt"), trajectory)
    table_file = os.path.join(folder, f"{name}.joints.txt")
    table = tr.write_joint_table(table_file, trajectory, geometry)

    module = load_module(MODEL_FILE)
    compiled = compile_model(module.SP7(trajectoryFile=table_file))
    try:
        result = simulate(compiled, stop_time=stop_time,
                          variable_filter=module.OUTPUT_FILTER)
    except SimulationError as err:           # keep what was computed, report the failure
        result = err.result
    os.makedirs(os.path.join(out, "results"), exist_ok=True)
    result.write(os.path.join(out, "results", f"{name}.csv"))
    t_model, q_model, r0, T = _simulated(result)

    gains = np.append(geometry.gain, 1.0)
    if recorded is None:
        t_ref, q_ref = table[:, 0], table[:, 1:8] * gains
    else:
        t_ref, q_ref = read_recorded_log(os.path.join(recorded, f"{name}.csv"))
        keep = _last_per_instant(t_ref)
        t_ref, q_ref = t_ref[keep], q_ref[keep]
        depth = flag_prominence(table)
        t_ref = align_to_flags(t_ref, flags_of(t_ref, q_ref, geometry, depth),
                               flags_of(t_model, q_model, geometry, depth))
    grid = common_grid(t_model, t_ref, rate=RATE)
    joint_err = np.degrees(np.abs(resample(t_model, q_model, grid) -
                                  resample(t_ref, q_ref, grid)))

    # seat pose: the plate frame (v_plate = T v_world, so R_plate = T^T) turned by q7
    pose_des = resample(trajectory.time - trajectory.time[0], trajectory.pose, grid)
    R_des = kin.rotation_matrix(pose_des[:, 3], pose_des[:, 4], pose_des[:, 5])
    q7 = resample(t_model, q_model[:, 6], grid)
    T_grid = resample(t_model, T.reshape(len(t_model), 9), grid).reshape(-1, 3, 3)
    R_sim = np.transpose(T_grid, (0, 2, 1)) @ kin.rotation_matrix(0 * q7, 0 * q7, q7)
    position_err = 1e3 * np.linalg.norm(resample(t_model, r0, grid) - pose_des[:, :3],
                                        axis=1)
    cos = (np.einsum("nji,nji->n", R_des, R_sim) - 1.0) / 2.0
    orientation_err = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    return TrajectoryOutcome(name, grid, joint_err, position_err, orientation_err,
                             result.status, float(getattr(result, "wall_time", np.nan)))


def available_cores() -> int:
    """The cores this process may use (all of the machine's where that is not known)."""
    affinity = getattr(os, "sched_getaffinity", None)
    return len(affinity(0)) if affinity else (os.cpu_count() or 1)


def _run(args):
    return run_trajectory(*args)


def run_study(out: str, names=None, jobs: int | None = None, recorded: str | None = None,
              stop_time: float | None = None) -> dict:
    """Run the study (module docstring) into the folder ``out``; returns a summary dict
    (statistics, tests, per-trajectory outcomes) and writes report.md and the plots."""
    names = list(names or tr.TEST_TRAJECTORIES)
    for name in names:                           # bad input fails before any run
        tr.make_test_trajectory(name)
        if recorded is not None:
            read_recorded_log(os.path.join(recorded, f"{name}.csv"))
    os.makedirs(out, exist_ok=True)
    jobs = jobs or available_cores()
    args = [(name, out, recorded, stop_time) for name in names]
    if jobs == 1 or len(names) == 1:
        outcomes = [_run(a) for a in args]
    else:
        with ProcessPoolExecutor(max_workers=min(jobs, len(names))) as pool:
            outcomes = list(pool.map(_run, args))
    pooled = np.vstack([o.joint_errors for o in outcomes])
    stats = error_statistics(pooled)
    aet = average_error_test(stats.mean, stats.variance, stats.n, limit=MEAN_LIMIT)
    mpet = maximum_error_test(stats.max, stats.min, limit=MAX_LIMIT)
    plots = os.path.join(out, "plots")
    os.makedirs(plots, exist_ok=True)
    for o in outcomes:
        plot_errors(o.grid, o.joint_errors, JOINT_LABELS, os.path.join(plots, f"{o.name}.png"),
                    title=f"{o.name}: |joint error|")
    plot_error_boxplot(pooled, JOINT_LABELS, os.path.join(plots, "boxplot.png"),
                       title=f"joint errors of {len(outcomes)} trajectories")
    summary = dict(statistics=stats, aet=aet, mpet=mpet, outcomes=outcomes,
                   reference="recorded logs" if recorded else "set-points")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(format_report(summary))
    return summary


def format_report(summary: dict) -> str:
    """The study report (Markdown)."""
    s, aet, mpet = summary["statistics"], summary["aet"], summary["mpet"]
    lines = [f"# SP7 study: model against {summary['reference']}", "",
             f"{len(summary['outcomes'])} trajectories, joint errors in degrees, "
             f"resampled to {RATE:g} Hz (N = {s.n}).", "",
             "| statistic | value [deg] |", "|---|---|"]
    for key, label in (("rmse", "RMSE"), ("median", "median"), ("p95", "95th percentile"),
                       ("p997", "99.7th percentile"), ("mean", "mean"),
                       ("variance", "variance [deg^2]"), ("max", "max")):
        lines.append(f"| {label} | {getattr(s, key):.4f} |")
    lines += ["", "| test | statistic | critical | H0 |", "|---|---|---|---|"]
    for t in (aet, mpet):
        lines.append(f"| {t.name} | {t.statistic:.4f} | {t.critical:.4f} | "
                     f"{'accepted' if t.accepted else 'rejected'} |")
    lines += ["", "| trajectory | status | joint RMSE [deg] | joint max [deg] | "
              "position max [mm] | orientation max [deg] | wall [s] |",
              "|---|---|---|---|---|---|---|"]
    for o in summary["outcomes"]:
        lines.append(f"| {o.name} | {o.status} | {np.sqrt(np.mean(o.joint_errors ** 2)):.4f}"
                     f" | {o.joint_errors.max():.4f} | {o.position_errors.max():.3f} | "
                     f"{o.orientation_errors.max():.4f} | {o.wall_time:.1f} |")
    lines += ["", "Plots: plots/<trajectory>.png (per joint), plots/boxplot.png.", ""]
    return "\n".join(lines)
