"""Events in FMUs: state events with reinit (bouncing ball), terminate, a discrete variable
with pre() (hysteresis), a nonlinear algebraic loop solved by Newton's method in the FMU;
every kind is validated and simulated by fmpy in a fresh process and compared with the
in-process simulation (and, for the ball, with the analytic impact times)."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from acausal.result import Result
from acausal.result.compare import compare
from acausal.simulate import simulate
from fmu_helpers import KIND_IDS, KINDS, ok, simulate_fresh_many, to_result
from fmu_models import (BouncingBall, DiodeRC, Hysteresis, Terminating)

CASES = {
    "BouncingBall": (BouncingBall, ["h", "v"]),
    "DiodeRC": (DiodeRC, ["v", "i", "vd"]),
    "Hysteresis": (Hysteresis, ["x", "on"]),
    "Terminating": (Terminating, ["x"]),
}


def diode_rc_reference():
    """DiodeRC by scipy: the diode current from brentq at every right-hand side."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq
    R, C, Rl, Is, Vt, A = 2.0, 0.2, 5.0, 1e-3, 0.1, 2.0

    def current(t, v):
        vs = A * np.sin(3 * t)
        return brentq(lambda i: i - Is * (np.exp((vs - v - R * i) / Vt) - 1),
                      -Is - 1e-12, (abs(vs) + abs(v)) / R + 1.0, xtol=1e-15, rtol=1e-14)

    t = np.linspace(0, 2.0, 1001)
    sol = solve_ivp(lambda t, y: [(current(t, y[0]) - y[0] / Rl) / C], (0, 2.0), [0.0],
                    t_eval=t, rtol=1e-10, atol=1e-12, method="LSODA")
    v = sol.y[0]
    i = np.array([current(tk, vk) for tk, vk in zip(t, v)])
    vd = A * np.sin(3 * t) - v - R * i
    return Result(t, ["v", "i", "vd"], np.column_stack([v, i, vd]))


@pytest.fixture(scope="module")
def in_process():
    """The reference of each case: the in-process simulation (DiodeRC: scipy)."""
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = diode_rc_reference() if name == "DiodeRC" else \
                simulate(CASES[name][0])
        return cache[name]
    return get


def _simulate_all_kinds(name, build_fmu, tmp_path, **kwargs):
    model, signals = CASES[name]
    fmus = [build_fmu(name, model, *k) for k in KINDS]
    jobs = [dict(fmu=f, output=signals, output_interval=model.experiment.interval, **kwargs)
            for f in fmus]
    return fmus, [ok(r) for r in simulate_fresh_many(jobs, tmp_path)]


@pytest.mark.parametrize("name", list(CASES))
def test_validates_and_matches_in_process(name, build_fmu, tmp_path, in_process):
    fmus, results = _simulate_all_kinds(name, build_fmu, tmp_path,
                                        early_return_allowed=True)
    ref = in_process(name)
    signals = CASES[name][1]
    for fmu, kind, arr in zip(fmus, KIND_IDS, results):
        assert validate_fmu(str(fmu)) == [], kind
        report = compare(ref, to_result(arr, signals), rel=2e-3, signals=signals)
        assert report.passed, f"{name} {kind}:\n{report}"


def test_bouncing_ball_impacts_at_the_analytic_instants(build_fmu, tmp_path):
    _, results = _simulate_all_kinds("BouncingBall", build_fmu, tmp_path)
    g, e, h0 = 9.81, 0.8, 1.0
    t1 = np.sqrt(2 * h0 / g)
    impacts = [t1]
    flight = 2 * t1 * e
    while impacts[-1] + flight < 2.5:
        impacts.append(impacts[-1] + flight)
        flight *= e
    for kind, arr in zip(KIND_IDS, results):
        t, v = arr["time"], arr["v"]
        # the velocity jumps up at each impact: find the sign changes of v from - to +
        jumps = t[1:][(v[:-1] < -0.1) & (v[1:] > 0.1)]
        assert len(jumps) == len(impacts), kind
        # the jump lies within the output interval that contains the impact
        assert np.all(np.abs(jumps - np.array(impacts)) <= 0.0051), (kind, jumps, impacts)
        assert np.min(arr["h"]) > -1e-6, kind


def test_terminate_ends_the_simulation_at_the_event(build_fmu, tmp_path):
    _, results = _simulate_all_kinds("Terminating", build_fmu, tmp_path,
                                     early_return_allowed=True)
    for kind, arr in zip(KIND_IDS, results):
        assert arr["time"][-1] == pytest.approx(0.555, abs=1e-6), kind
        assert arr["x"][-1] == pytest.approx(0.555, abs=1e-6), kind


def test_hysteresis_switches_at_the_thresholds(build_fmu, tmp_path):
    _, results = _simulate_all_kinds("Hysteresis", build_fmu, tmp_path)
    for kind, arr in zip(KIND_IDS, results):
        t, on = arr["time"], arr["on"].astype(float)
        # switched on where s passes 0.5 upwards, off where it passes -0.5 downwards
        rising = t[1:][(on[:-1] < 0.5) & (on[1:] > 0.5)]
        falling = t[1:][(on[:-1] > 0.5) & (on[1:] < 0.5)]
        expect_on = np.array([1 / 12 + k for k in range(3)])
        expect_off = np.array([7 / 12 + k for k in range(3)])
        assert np.allclose(rising, expect_on, atol=0.0035), (kind, rising)
        assert np.allclose(falling, expect_off, atol=0.0035), (kind, falling)
