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
    fast: after the flag alignment it matches the model to interpolation accuracy (without
    the alignment the shift alone would be degrees)."""
    out, _ = against_set_points
    from acausal.result import Result
    res = Result.read(str(out / "results" / f"{NAME}.csv"))
    q = np.column_stack([res[f"mechanics.legs.leg[{i}].revolute.phi"] for i in range(1, 7)] +
                        [res["mechanics.platform.j_vertical.phi"]])
    logs = tmp_path / "logs"
    logs.mkdir()
    t_log = 0.25 + 1.001 * res.time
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
