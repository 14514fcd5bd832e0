"""The SP7 study (models/sp7/study.py, models/sp7_study.py): the report against set-points,
and a recorded log on another clock put back on the model's by the flags."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sp7 import study

ROOT = Path(__file__).resolve().parents[2]
NAME = "TranslationZ"


@pytest.fixture(scope="module")
def against_set_points(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    return out, study.run_study(str(out), [NAME], jobs=1)


def test_report_against_set_points(against_set_points):
    out, summary = against_set_points
    (outcome,) = summary["outcomes"]
    s = summary["statistics"]
    assert outcome.status == "terminated"
    # pooled statistics are those of the single trajectory's errors (7 joints, 60 Hz)
    assert s.n == outcome.joint_errors.size == 7 * len(outcome.grid)
    assert s.max == pytest.approx(outcome.joint_errors.max())
    assert np.diff(outcome.grid) == pytest.approx(1 / 60.0)
    # pure heave: the legs lag their set-points by a fraction of a degree, all alike, so the
    # seat stays level and lags by millimetres (0.19 m crank x 1 deg = 3.3 mm)
    assert 0.0 < s.rmse < 0.25 and s.max < 1.0
    assert summary["aet"].accepted and summary["mpet"].accepted
    assert outcome.orientation_errors.max() < 0.01
    assert 0.5 < outcome.position_errors.max() < 5.0          # mm
    report = (out / "report.md").read_text()
    assert "| AET |" in report and "| MPET |" in report and f"| {NAME} |" in report
    assert (out / "plots" / f"{NAME}.png").stat().st_size > 0
    assert (out / "plots" / "boxplot.png").stat().st_size > 0
    assert (out / "results" / f"{NAME}.csv").exists()


def test_recorded_log_on_another_clock_is_aligned_by_the_flags(against_set_points, tmp_path):
    """A 'recording' that is the simulation itself, logged 0.25 s late on a clock 0.1 %
    fast with +-20 us jitter: after the flag alignment it matches the model to interpolation
    accuracy (without the alignment the shift alone would be degrees)."""
    out, _ = against_set_points
    from acausal.result import Result
    res = Result.read(str(out / "results" / f"{NAME}.csv"))
    q = np.column_stack([res[f"mechanics.legs.leg[{i}].revolute.phi"] for i in range(1, 7)] +
                        [res["mechanics.platform.j_vertical.phi"]])
    logs = tmp_path / "logs"
    logs.mkdir()
    keep = np.append(np.diff(res.time) > 0, True)           # one row per instant
    q = q[keep]
    jitter = np.random.default_rng(7).uniform(-2e-5, 2e-5, keep.sum())   # a logger's clock
    t_log = 0.25 + 1.001 * res.time[keep] + jitter
    np.savetxt(logs / f"{NAME}.csv", np.column_stack([t_log, q]), delimiter=",",
               header="time,q1,q2,q3,q4,q5,q6,q7", comments="")
    summary = study.run_study(str(tmp_path / "rec"), [NAME], jobs=1, recorded=str(logs))
    assert summary["reference"] == "recorded logs"
    assert summary["statistics"].max < 0.02


def test_recorded_log_errors_name_the_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,q1\n0,1,2\n")
    with pytest.raises(ValueError, match=r"bad.csv:2: expected 8 numbers"):
        study.read_recorded_log(bad)


def test_study_command_rejects_an_unknown_trajectory(tmp_path):
    p = subprocess.run([sys.executable, str(ROOT / "models" / "sp7_study.py"), "--output",
                        str(tmp_path), "--trajectories", "TranslationW"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "unknown trajectory 'TranslationW'" in p.stderr


def test_flags_of_every_test_trajectory_are_the_head_and_tail_flags():
    """On the set-points of all 41 trajectories the flags are found where they are: the
    head flag's bottom at 1 s, the tail flag's top at 37 s."""
    from sp7 import trajectories as tr
    from sp7.geometry import SP7Geometry
    geometry = SP7Geometry()
    for name in tr.TEST_TRAJECTORIES:
        table = tr.joint_table(tr.make_test_trajectory(name, geometry), geometry)
        q = table[:, 1:8] * np.append(geometry.gain, 1.0)
        head, tail = study.flags_of(table[:, 0], q, geometry, study.flag_prominence(table))
        assert head == pytest.approx(1.0, abs=0.02), name
        assert tail == pytest.approx(37.0, abs=0.02), name


def test_recorded_log_formats(tmp_path):
    """Comments, a header, blanks or commas (a trailing one too) are read alike."""
    rows = [[0.0] + [0.1] * 7, [0.5] + [0.2] * 7]
    blank = tmp_path / "a.txt"
    blank.write_text("# logger v1, 120 Hz\ntime q1 q2 q3 q4 q5 q6 q7\n" +
                     "".join(" ".join(map(str, r)) + "\n" for r in rows))
    comma = tmp_path / "b.csv"
    comma.write_text("time,q1,q2,q3,q4,q5,q6,q7\n" +
                     "".join(",".join(map(str, r)) + ",\n" for r in rows))
    for path in (blank, comma):
        t, q = study.read_recorded_log(path)
        assert t.tolist() == [0.0, 0.5] and q.shape == (2, 7) and q[1, 6] == 0.2


def test_study_command_reports_a_missing_log_before_running(tmp_path):
    p = subprocess.run([sys.executable, str(ROOT / "models" / "sp7_study.py"), "--output",
                        str(tmp_path / "out"), "--trajectories", NAME, "--recorded",
                        str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "TranslationZ.csv" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "out").exists()
