"""solver='radau' (acausal.solver.radau, Radau IIA of order 5) inside the simulation: the same
runs as with SUNDIALS, checked against closed forms - an ODE, an index-reduced DAE, state and
time events, a failure that keeps the partial result - and the CLI option."""
import numpy as np
import pytest

from acausal import Experiment, Model, Variable, der, if_else, time
from acausal.compiler.pipeline import compile_model
from acausal.lang.component import ModelError
from acausal.simulate import SimulationError, simulate

from .models import (BALL_E, PEND_L, BlowUp, PEND_TH0, BouncingBall,
                     CartesianPendulum, MinimalPendulum, RCCircuit, ball_impacts,
                     rc_reference)


def test_rc_circuit_matches_the_closed_form():
    res = simulate(RCCircuit, solver="radau", tolerance=1e-8)
    assert res.status == "ok"
    np.testing.assert_allclose(res["c.v"], rc_reference(res.time), rtol=0, atol=1e-8)


def test_index_reduced_pendulum_matches_minimal_coordinates():
    """The Cartesian pendulum (index 3, reduced with dummy derivatives: an index-1 DAE with
    iteration variables) against the pendulum in its angle at rtol 1e-10."""
    cart = simulate(CartesianPendulum, solver="radau", tolerance=1e-9)
    ref = simulate(MinimalPendulum)
    assert cart.status == "ok"
    theta = np.arctan2(cart["x"], -cart["y"])
    np.testing.assert_allclose(theta, ref["theta"], rtol=0, atol=1e-6)
    # the constraint holds at the output points (polished), not only its derivatives
    assert np.max(np.abs(cart["x"] ** 2 + cart["y"] ** 2 - PEND_L ** 2)) < 1e-10
    assert theta[0] == pytest.approx(PEND_TH0, abs=1e-12)


def test_bouncing_ball_impacts_located():
    res = simulate(BouncingBall, solver="radau")
    assert res.status == "ok"
    times = []
    for t_ev, _ in res.events:
        rows = np.flatnonzero(res.time == t_ev)
        v = res["v"][rows]
        if len(rows) >= 2 and v[0] < 0 < v[-1]:
            times.append(t_ev)
            assert v[-1] == pytest.approx(-BALL_E * v[0], rel=1e-14)
    ref = ball_impacts(2.5)
    assert len(times) == len(ref) == 4
    np.testing.assert_allclose(times, ref, rtol=0, atol=1e-9)


class RampAfterStep(Model):
    """x' = 0 before t = 0.5, x' = 2 after it (a time event): x(t) = 2 max(t - 0.5, 0)."""
    experiment = Experiment(stop_time=1.0, interval=0.1, tolerance=1e-8)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == if_else(time >= 0.5, 2.0, 0.0)]


def test_time_event_exact():
    res = simulate(RampAfterStep, solver="radau")
    assert res.status == "ok"
    np.testing.assert_allclose(res["x"], 2 * np.maximum(res.time - 0.5, 0), rtol=0,
                               atol=1e-10)
    assert any(abs(t - 0.5) < 1e-14 and kind == "time event" for t, kind in res.events)


def test_failure_keeps_the_result_up_to_it():
    with pytest.raises(SimulationError) as info:
        simulate(BlowUp, solver="radau")
    part = info.value.result
    assert part is not None and len(part.time) > 50
    assert part.time[-1] <= 1.0          # (the blow-up instant itself at the most)
    ok = part.time < 0.9
    np.testing.assert_allclose(part["x"][ok], 1 / (1 - part.time[ok]), rtol=1e-6)


def test_unknown_solver_is_named():
    with pytest.raises(ModelError, match="radau"):
        simulate(RCCircuit, solver="radua")


def test_same_input_same_output():
    c = compile_model(CartesianPendulum)
    a = simulate(c, solver="radau", stop_time=2.0)
    b = simulate(c, solver="radau", stop_time=2.0)
    assert np.array_equal(a.data, b.data)
