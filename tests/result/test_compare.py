"""Tube comparison: hand-checked verdicts and ratios, and agreement with the
independent reference tool shared/tools/compare_results.py (run as a subprocess)."""

import importlib
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from acausal.result import ComparisonReport, Result, compare
from acausal.result.compare import DEFAULT_ABS, DEFAULT_REL, MissingSignalError

REPO = Path(__file__).resolve().parents[2]
from shared_data import shared_path  # noqa: E402


def _one(t, y, name="y"):
    return Result(np.asarray(t, float), [name], np.asarray(y, float).reshape(-1, 1))


def _step(t_event, t_end=2.0, n=201):
    """0 before t_event, 1 after, the event instant written twice."""
    t = np.linspace(0.0, t_end, n)
    t = np.sort(np.concatenate([t[t != t_event], [t_event, t_event]]))
    y = (t > t_event).astype(float)
    y[np.flatnonzero(t == t_event)[1]] = 1.0        # right limit
    return t, y


# ---------------------------------------------------------------- known verdicts

def test_constant_offset_gives_the_expected_ratio():
    ref = _one([0.0, 10.0], [1.0, 1.0])
    res = _one(np.linspace(0, 10, 11), np.full(11, 1.005))
    rep = compare(ref, res, rel=1e-2, abs_tol=1e-9)
    s = rep["y"]
    assert s.value_tol == 1e-2 and s.time_tol == pytest.approx(0.1)
    assert s.ratio == pytest.approx(0.5, rel=1e-12)
    assert s.passed and rep.passed
    assert s.points_checked == 11 + 2 and s.points_outside == 0


def test_single_spike_fails_with_its_time_and_size():
    ref = _one([0.0, 10.0], [1.0, 1.0])
    y = np.ones(11)
    y[5] = 1.03
    rep = compare(ref, _one(np.linspace(0, 10, 11), y), rel=1e-2, abs_tol=1e-9)
    s = rep["y"]
    assert not s.passed and not rep.passed
    assert s.ratio == pytest.approx(3.0, rel=1e-12) and s.t_worst == 5.0
    assert s.value_at_worst == 1.03 and s.points_outside == 1
    assert s.tube_at_worst == pytest.approx((0.99, 1.01))


def test_step_shifted_within_the_time_tolerance_passes():
    ref = _one(*_step(1.0))
    res = _one(*_step(1.01))                 # dt = 2e-2 * 2 = 0.04
    s = compare(ref, res, rel=2e-2)["y"]
    assert s.passed and s.ratio == 0.0


def test_step_shifted_beyond_the_time_tolerance_fails():
    ref = _one([0.0, 1.0, 1.0, 2.0], [0.0, 0.0, 1.0, 1.0])
    res = _one([0.0, 1.05, 1.05, 2.0], [0.0, 0.0, 1.0, 1.0])
    s = compare(ref, res, rel=1e-2)["y"]     # dt = 0.02, dy = 0.01
    assert not s.passed
    assert s.ratio == pytest.approx(100.0) and s.t_worst == 1.05 and s.value_at_worst == 0.0
    assert s.points_outside == 1 and s.points_checked == 8


def test_coarse_result_fails_on_the_reference_grid():
    t = np.linspace(0, 1, 1001)
    ref = _one(t, np.sin(2 * np.pi * t))
    tc = np.linspace(0, 1, 5)
    coarse = _one(tc, np.sin(2 * np.pi * tc))     # its own samples are exact
    s = compare(ref, coarse)["y"]
    assert not s.passed and s.ratio > 40
    fine = compare(ref, _one(t, np.sin(2 * np.pi * t)))["y"]
    assert fine.passed and fine.ratio == 0.0


def test_result_that_stops_early_fails_coverage():
    t = np.linspace(0, 1, 101)
    ref = _one(t, t)
    rep = compare(ref, _one(t[:90], t[:90]))
    assert not rep.coverage_ok and not rep.passed
    assert "covers t=[0, 0.89]" in rep.coverage_message
    assert rep["y"].reason == "result does not cover the reference time span"
    empty = compare(ref, _one([], []))
    assert not empty.passed and empty["y"].points_checked == 0
    assert empty.coverage_message == "the result has no rows"


def test_explicit_time_tolerance_and_parameters_as_signals():
    ref = Result(np.array([0.0, 1.0, 1.0, 2.0]), ["y"], np.array([[0.0], [0.0], [1.0], [1.0]]),
                 parameters={"k": 2.0})
    res = Result(np.array([0.0, 1.05, 1.05, 2.0]), ["y"], np.array([[0.0], [0.0], [1.0], [1.0]]),
                 parameters={"k": 2.001})
    rep = compare(ref, res, rel=1e-2, time_tol=0.1, signals=["y", "k"])
    assert rep["y"].passed and rep["y"].time_tol == 0.1
    assert rep["k"].passed and rep["k"].ratio == pytest.approx(0.05)


def test_non_finite_result_values_fail_and_serialise():
    t = np.linspace(0, 1, 11)
    y = t.copy()
    y[-1] = np.nan
    rep = compare(_one(t, t), _one(t, y))
    s = rep["y"]
    assert not s.passed and math.isinf(s.ratio) and s.reason == "non-finite values in the result"
    data = json.loads(rep.to_json())
    assert data["signals"][0]["ratio"] is None and data["passed"] is False


def test_missing_signals_are_listed_with_close_matches():
    t = [0.0, 1.0]
    ref = Result(t, ["body.w", "body.phi"], np.zeros((2, 2)))
    res = Result(t, ["body.w", "body.phi_"], np.zeros((2, 2)))
    with pytest.raises(MissingSignalError) as err:
        compare(ref, res, signals=["body.phi", "boddy.w"])
    msg = str(err.value)
    assert "'body.phi' is not in the result; close matches: body.phi_" in msg
    assert "'boddy.w' is not in the reference; close matches: body.w" in msg
    assert isinstance(err.value, KeyError)


def test_invalid_inputs():
    t = [0.0, 1.0]
    r = _one(t, [1.0, 2.0])
    with pytest.raises(ValueError, match="both zero"):
        compare(r, r, rel=0, abs_tol=0)
    with pytest.raises(ValueError, match="positive time"):
        compare(_one([0.0], [1.0]), r)
    with pytest.raises(ValueError, match="must be finite"):
        compare(_one(t, [1.0, np.inf]), r)
    with pytest.raises(ValueError, match="identically zero"):
        compare(_one(t, [0.0, 0.0]), r, abs_tol=0)


def test_report_text_and_json(tmp_path):
    t = np.linspace(0, 1, 11)
    ref = Result(t, ["a", "b"], np.column_stack([t, t]))
    res = Result(t, ["a", "b"], np.column_stack([t, t + 0.1]))
    ref.to_csv(tmp_path / "ref.csv")
    rep = compare(tmp_path / "ref.csv", res)      # paths are read
    assert isinstance(rep, ComparisonReport)
    text = str(rep)
    assert "tube: rel=0.002 abs=1e-06 time=+-0.002" in text
    assert any(line.startswith("a ") and "PASS" in line for line in text.splitlines())
    assert any(line.startswith("b ") and "FAIL" in line for line in text.splitlines())
    assert text.splitlines()[-1] == "overall: FAIL (1/2 signals inside the tube)"
    data = json.loads(rep.to_json())
    assert data["n_failed"] == 1 and data["signals"][1]["name"] == "b"
    assert data["signals"][1]["ratio"] == pytest.approx(50.0)
    assert [s.name for s in rep.failed] == ["b"]
    assert DEFAULT_REL == 2e-3 and DEFAULT_ABS == 1e-6


def test_many_signals_are_processed_in_chunks(monkeypatch):
    module = importlib.import_module("acausal.result.compare")   # the package's `compare` is the function
    rng = np.random.default_rng(0)
    t = np.linspace(0, 1, 50)
    ref = Result(t, [f"s{i}" for i in range(7)], rng.standard_normal((50, 7)))
    res = Result(t, ref.names, ref.data + rng.standard_normal((50, 7)) * 1e-3)
    whole = compare(ref, res)
    monkeypatch.setattr(module, "_CHUNK_VALUES", 1)          # one signal per chunk
    assert compare(ref, res).to_dict() == whole.to_dict()


# ------------------------------------------------- agreement with the shared tool

def _tool(ref_csv, res_csv, rel, abs_tol, time_tol=None):
    tool = shared_path("tools", "compare_results.py")
    cmd = [sys.executable, str(tool), str(ref_csv), str(res_csv), "--json", "--check-ref-grid",
           "--rel", repr(rel), "--abs", repr(abs_tol)]
    if time_tol is not None:
        cmd += ["--time-tol", repr(time_tol)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode in (0, 1), proc.stderr
    return json.loads(proc.stdout)


def _assert_same(rep, tool):
    assert rep.passed == tool["passed"]
    assert rep.coverage_ok == tool["coverage_ok"]
    assert rep.time_tol == pytest.approx(tool["time_tol"], rel=1e-15)
    by_name = {s["signal"]: s for s in tool["signals"]}
    assert [s.name for s in rep.signals] == list(by_name)
    for s in rep.signals:
        other = by_name[s.name]
        assert s.passed == other["passed"], s.name
        assert s.ratio == pytest.approx(other["ratio"], rel=1e-12, abs=1e-12), s.name
        assert s.points_outside == other["points_outside"], s.name
        assert s.points_checked == other["points_checked"], s.name
        assert s.value_tol == pytest.approx(other["value_tol"], rel=1e-15), s.name
        if s.ratio > 0:
            assert s.t_worst == pytest.approx(other["t_worst"], abs=1e-12), s.name


def _synthetic_cases():
    t = np.linspace(0.0, 2.0, 501)
    tr = np.sort(np.random.default_rng(1).uniform(0, 2, 700))
    tr[0], tr[-1] = 0.0, 2.0
    sine = np.sin(3 * t) + 0.2
    ref = Result(t, ["sin", "ramp"], np.column_stack([sine, 5 * t]))
    dy = 1e-3 * 1.4
    cases = {
        "pass": (ref, Result(tr, ["sin", "ramp"],
                             np.column_stack([np.sin(3 * tr) + 0.2 + 0.3 * dy * np.cos(40 * tr),
                                              5 * tr]))),
        "fail": (ref, Result(tr, ["sin", "ramp"],
                             np.column_stack([1.01 * (np.sin(3 * tr) + 0.2), 5 * tr + 1e-3]))),
        "coarse": (ref, Result(t[::50], ["sin", "ramp"], ref.data[::50])),
        "short": (ref, Result(t[:450], ["sin", "ramp"], ref.data[:450])),
    }
    ts, ys = _step(1.0)
    for label, shift in (("step_small_shift", 0.5), ("step_large_shift", 3.0)):
        t2, y2 = _step(1.0 + shift * 1e-3 * 2.0)
        cases[label] = (_one(ts, ys), _one(t2, y2))
    # event rows in both files, several events, and a smooth signal alongside
    te = np.sort(np.concatenate([np.linspace(0, 3, 301), [0.7, 1.55, 2.2]]))
    saw = np.mod(te, 0.75)
    for k in np.flatnonzero(np.diff(te) == 0):
        saw[k], saw[k + 1] = 0.7 + 0.05 * k / len(te), 0.0
    smooth = np.exp(-te)
    ref_e = Result(te, ["saw", "smooth"], np.column_stack([saw, smooth]))
    res_e = Result(te + 1e-3, ["saw", "smooth"], np.column_stack([saw, smooth * 1.0015]))
    cases["event_rows"] = (ref_e, res_e)
    return cases


@pytest.mark.parametrize("case", ["pass", "fail", "coarse", "short", "step_small_shift",
                                  "step_large_shift", "event_rows"])
def test_agrees_with_reference_tool_on_synthetic_cases(tmp_path, case):
    ref, res = _synthetic_cases()[case]
    ref.to_csv(tmp_path / "ref.csv")
    res.to_csv(tmp_path / "res.csv")
    rep = compare(ref, res, rel=1e-3, abs_tol=1e-6)
    _assert_same(rep, _tool(tmp_path / "ref.csv", tmp_path / "res.csv", 1e-3, 1e-6))
    expected = {"pass": True, "fail": False, "coarse": False, "short": False,
                "step_small_shift": True, "step_large_shift": False}
    if case in expected:
        assert rep.passed == expected[case]


def test_agrees_with_reference_tool_with_explicit_time_tolerance(tmp_path):
    ref, res = _synthetic_cases()["step_large_shift"]
    ref.to_csv(tmp_path / "ref.csv")
    res.to_csv(tmp_path / "res.csv")
    rep = compare(ref, res, rel=1e-3, abs_tol=1e-6, time_tol=0.01)
    assert rep.passed
    _assert_same(rep, _tool(tmp_path / "ref.csv", tmp_path / "res.csv", 1e-3, 1e-6, 0.01))


def test_agrees_with_reference_tool_on_msl_first(tmp_path):
    FIRST_CSV = shared_path("reference", "msl", "First", "reference.csv")
    ref = Result.from_csv(FIRST_CSV)
    data = ref.data.copy()
    data[:, 0] *= 1.001                              # inside the tube (ratio 0.5)
    data[1000:1010, 1] += 0.02                       # a bump: outside
    data[:, 3] = np.interp(ref.time - 2e-4, ref.time, data[:, 3])   # a small time shift
    res = Result(ref.time, ref.names, data)
    res.to_csv(tmp_path / "perturbed.csv")
    rep = compare(FIRST_CSV, tmp_path / "perturbed.csv")
    assert [s.passed for s in rep.signals] == [True, False, True, True]
    assert rep["damper.phi_rel"].ratio == pytest.approx(0.5, rel=1e-6)
    assert rep["damper.w_rel"].ratio > 10
    _assert_same(rep, _tool(FIRST_CSV, tmp_path / "perturbed.csv", DEFAULT_REL, DEFAULT_ABS))
    unperturbed = compare(ref, ref)
    assert unperturbed.passed and all(s.ratio == 0 for s in unperturbed.signals)
